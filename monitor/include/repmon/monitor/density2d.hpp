#pragma once
// Two-dimensional Gaussian kernel density estimates on a product grid: the multivariate case the
// paper leaves open (a joint density of torque and speed keeps the speed dependence the weighting
// is fitted for; one of two joints' torques may tell which joint wears). The kernel is a product
// of two Gaussians, one bandwidth per axis (a diagonal bandwidth matrix).

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "repmon/monitor/density.hpp"
#include "repmon/monitor/distance.hpp"
#include "repmon/monitor/grid.hpp"

namespace repmon::monitor {

/// The most points a 2-D grid may have: 2^22 (a 2048 x 2048 grid), 32 MiB per estimate.
inline constexpr Eigen::Index kMaxGrid2DPoints = Eigen::Index{1} << 22;

/// The most points per axis of a square 2-D grid.
inline constexpr Eigen::Index kMaxSquareGrid2DSize = 2048;
static_assert(kMaxSquareGrid2DSize * kMaxSquareGrid2DSize == kMaxGrid2DPoints);

/// Default points per axis of a 2-D grid (65,536 in all).
inline constexpr Eigen::Index kDefaultGrid2DSize = 256;

/// The product of a grid on x and a grid on y.
struct Grid2D {
  Grid x;
  Grid y;

  Eigen::Index Points() const { return x.size * y.size; }
  bool IsValid(std::string* why) const;
};

struct Bandwidth2D {
  double x = 0.0;
  double y = 0.0;
};

struct Density2DOptions {
  /// Given bandwidths; by default each axis gets Scott's rule, sigma n^(-1/6). (In two dimensions
  /// Silverman's normal reference rule, (4 / (d + 2))^(1 / (d + 4)) sigma n^(-1 / (d + 4)), is the
  /// same factor: the two rules coincide.)
  std::optional<Bandwidth2D> bandwidth;
  DensityMethod method = DensityMethod::kBinned;  ///< kExact: the direct sum, the reference
  double kernel_cutoff = kDefaultKernelCutoff;    ///< as in DensityOptions

  bool IsValid(std::string* why) const;
};

struct DensityEstimate2D {
  Grid2D grid;
  /// density(i, j) at (grid.x.Point(i), grid.y.Point(j)); integrates to 1 on the grid.
  Eigen::MatrixXd density;
  Bandwidth2D bandwidth;
  Eigen::Index sample_count = 0;
};

/// Scott's rule per axis: the (weighted) standard deviation times n^(-1/6), n the effective
/// sample count (sum w)^2 / sum w^2 when weighted. InputError for fewer than 2 samples or an axis
/// without spread.
Bandwidth2D ScottBandwidth2D(
    const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y,
    const Eigen::Ref<const Eigen::VectorXd>& sample_weights = Eigen::VectorXd());

/// A grid of `size` x `size` points covering the samples (x(k), y(k)) and reaching
/// `padding_bandwidths` bandwidths beyond them on each axis.
Grid2D CoveringGrid2D(const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& y, const Bandwidth2D& bandwidth,
                      Eigen::Index size = kDefaultGrid2DSize, double padding_bandwidths = 4.0);

/// The estimate of the samples (x(k), y(k)) on `grid`; `sample_weights` (optional, >= 0) weight
/// each sample's kernel. Binned: bilinear binning onto the grid extended by the kernel's reach,
/// then the Gaussian convolution one axis at a time (the product kernel separates). Exact: the
/// direct sum, evaluated as the product of the two axes' kernel matrices. Renormalised to
/// integrate to 1 on the grid, as the 1-D estimate is.
DensityEstimate2D EstimateDensity2D(
    const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y,
    const Grid2D& grid, const Density2DOptions& options = {},
    const Eigen::Ref<const Eigen::VectorXd>& sample_weights = Eigen::VectorXd());

/// Pairs (x(k), y(k)) of one sample set.
struct PairedSamples {
  Eigen::VectorXd x;
  Eigen::VectorXd y;
};

/// Each set's bandwidths (options.bandwidth, or Scott's rule per set) and one grid of `size`
/// points per axis covering every set and reaching `padding_bandwidths` of the largest bandwidths
/// beyond them: what comparing sets needs, before any estimate is made.
struct SharedGrid2D {
  Grid2D grid;
  std::vector<Bandwidth2D> bandwidths;  ///< one per set
};
SharedGrid2D PlanSharedGrid2D(std::span<const PairedSamples> sets, const Density2DOptions& options,
                              Eigen::Index size = kDefaultGrid2DSize,
                              double padding_bandwidths = 4.0);

/// The estimates of every set on the grid PlanSharedGrid2D gives them (padding 4 bandwidths).
std::vector<DensityEstimate2D> EstimateOnSharedGrid2D(std::span<const PairedSamples> sets,
                                                      const Density2DOptions& options = {},
                                                      Eigen::Index size = kDefaultGrid2DSize);

/// The trapezoid rule on the product grid.
double Integrate2D(const Grid2D& grid, const Eigen::Ref<const Eigen::MatrixXd>& values);

/// A distance between two estimates on the same grid: the overlap metrics (Hellinger, KL, JS, TV,
/// Bhattacharyya) as in 1-D, with the 2-D integral. Wasserstein-1 and Kolmogorov-Smirnov are
/// defined through a CDF and are refused here.
double Distance2D(const DensityEstimate2D& p, const DensityEstimate2D& q,
                  Metric metric = Metric::kHellinger);

/// Empty when two 2-D estimates can be compared by `metric` (the overlap metrics); otherwise why
/// not ("needs a CDF, ..."), which every refusal of Wasserstein-1 and Kolmogorov-Smirnov in 2-D
/// puts after the metric's name.
std::string WhyNot2DMetric(Metric metric);

/// The estimate's Hellinger embedding: sqrt(wx(i) wy(j) density(i, j)) in column order, w the
/// trapezoid weights of each axis (negative round-off taken as 0). Of two estimates on one grid,
/// the Hellinger distance is the Euclidean distance of their embeddings over sqrt(2), the same
/// sum Distance2D forms: many pairwise distances then cost one square root per point and
/// estimate instead of one per point and pair.
Eigen::VectorXd HellingerEmbedding2D(const DensityEstimate2D& estimate);

/// The Hellinger distance of two estimates from their embeddings (of equal size).
double HellingerFromEmbeddings(const Eigen::Ref<const Eigen::VectorXd>& p,
                               const Eigen::Ref<const Eigen::VectorXd>& q);

/// The marginal estimates: the integral of the density over y (the trapezoid rule) on grid.x,
/// and over x on grid.y, with that axis' bandwidth. Each integrates to 1 on its grid.
DensityEstimate MarginalX(const DensityEstimate2D& estimate);
DensityEstimate MarginalY(const DensityEstimate2D& estimate);

}  // namespace repmon::monitor
