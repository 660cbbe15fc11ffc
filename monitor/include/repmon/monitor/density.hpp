#pragma once
// Gaussian kernel density estimates on a shared grid (the paper's NSEDE, Eq. 3).

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "repmon/monitor/bandwidth.hpp"
#include "repmon/monitor/grid.hpp"

namespace repmon::monitor {

enum class DensityMethod {
  kBinned,  ///< linear binning onto the grid, then a discrete convolution (direct or FFT)
  kExact,   ///< the direct sum over samples at every grid point: the reference
};

DensityMethod ParseDensityMethod(std::string_view text);
std::string ToString(DensityMethod method);

/// Where the Gaussian kernel is cut, in bandwidths (see DensityOptions::kernel_cutoff).
inline constexpr double kDefaultKernelCutoff = 8.0;

struct DensityOptions {
  BandwidthSpec bandwidth;                        ///< default: the paper's normal rule
  DensityMethod method = DensityMethod::kBinned;  ///< default: binned
  /// The Gaussian kernel is cut where it falls below exp(-cutoff^2/2) of its peak; 8 bandwidths
  /// leave a relative truncation error of about 1e-14.
  double kernel_cutoff = kDefaultKernelCutoff;
  /// Keep the estimate's mass beyond the grid's ends (the kernels' tails past them, samples
  /// beyond them) in two overflow cells, DensityEstimate::below and above, instead of spreading
  /// it over the grid: on a grid fixed in advance an execution far off it is then far, not
  /// empty or renormalised. False: the paper's estimate, renormalised onto the grid.
  bool overflow_cells = false;

  bool IsValid(std::string* why) const;
};

/// Default number of grid points of an estimate.

struct DensityEstimate {
  Grid grid;
  /// Values at grid.Points(); they integrate to 1 - below - above on the grid.
  Eigen::VectorXd density;
  double bandwidth = 0.0;
  Eigen::Index sample_count = 0;
  /// With DensityOptions::overflow_cells, the mass below grid.lower and above grid.upper (each
  /// sample's Gaussian kernel mass beyond the end, weighted); else 0.
  double below = 0.0, above = 0.0;
};

/// Estimates the density of `samples` on `grid` with the bandwidth from options.bandwidth.
/// `sample_weights` (optional, same size, >= 0) weight each sample's kernel. The estimate is
/// renormalised to integrate to 1 on the grid, so mass falling outside the grid is redistributed,
/// unless options.overflow_cells keeps it beyond the ends (then samples all far off the grid
/// give a density of zeros and all the mass in the cells).
DensityEstimate EstimateDensity(
    const Eigen::Ref<const Eigen::VectorXd>& samples, const Grid& grid,
    const DensityOptions& options = {},
    const Eigen::Ref<const Eigen::VectorXd>& sample_weights = Eigen::VectorXd());

/// As above with a bandwidth already chosen (> 0).
DensityEstimate EstimateDensityWithBandwidth(
    const Eigen::Ref<const Eigen::VectorXd>& samples, const Grid& grid, double bandwidth,
    DensityMethod method = DensityMethod::kBinned,
    const Eigen::Ref<const Eigen::VectorXd>& sample_weights = Eigen::VectorXd(),
    double kernel_cutoff = kDefaultKernelCutoff);

/// Linear binning: each sample's weight is split between its two neighbouring points of a grid
/// starting at `lower` with spacing `step` and `size` points; samples outside are dropped.
/// Returns the binned weights (not normalised).
Eigen::VectorXd LinearBinning(
    const Eigen::Ref<const Eigen::VectorXd>& samples, double lower, double step, Eigen::Index size,
    const Eigen::Ref<const Eigen::VectorXd>& sample_weights = Eigen::VectorXd());

}  // namespace repmon::monitor
