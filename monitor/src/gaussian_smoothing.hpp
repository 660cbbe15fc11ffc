#pragma once
// Internal to monitor/: the discrete Gaussian convolution of binned counts that the binned
// density estimates share (1-D, and the 2-D one axis at a time, its kernel being a product).

#include <Eigen/Core>

#include "repmon/monitor/grid.hpp"

namespace repmon::monitor::detail {

struct SampleRange {
  double lo = 0.0;
  double hi = 0.0;
};

/// How far the binning grid must reach beyond the requested one (same spacing) so that samples
/// just outside still put their kernel mass on it: at most the kernel's reach, `margin` steps.
struct Extension {
  Eigen::Index margin = 0;
  Eigen::Index below = 0;
  Eigen::Index above = 0;
};

/// The extension for samples spanning `range`, with a kernel of `bandwidth` cut at `cutoff`
/// bandwidths.
Extension ExtensionFor(SampleRange range, const Grid& grid, double bandwidth, double cutoff);

/// Convolves `counts`, binned on the grid extended by `extension`, with the Gaussian kernel of
/// `bandwidth`; returns the requested grid's part. Direct or by FFT, whichever costs less.
Eigen::VectorXd SmoothBinned(const Eigen::VectorXd& counts, const Extension& extension,
                             const Grid& grid, double bandwidth);

}  // namespace repmon::monitor::detail
