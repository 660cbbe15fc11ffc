#include "repmon/monitor/density2d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "repmon/error.hpp"

#include "distance_terms.hpp"
#include "gaussian_smoothing.hpp"

namespace repmon::monitor {
namespace {

/// Samples per block of the exact sum: its two kernel matrices stay at a few MiB.
constexpr Eigen::Index kExactBlock = 2048;

void CheckInputs(const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& y,
                 const Eigen::Ref<const Eigen::VectorXd>& sample_weights) {
  if (x.size() == 0) throw InputError("density 2-D: no samples");
  if (x.size() != y.size()) {
    throw InputError("density 2-D: expected as many y as x values, got " +
                     std::to_string(y.size()) + " and " + std::to_string(x.size()));
  }
  if (!x.allFinite() || !y.allFinite()) throw InputError("density 2-D: samples must be finite");
  CheckSampleWeights(sample_weights, x.size(), "density 2-D");
}

// Bilinear binning on the grid extended by the two extensions; samples off it are dropped (they
// lie beyond the kernel's reach of the requested grid).
Eigen::MatrixXd BilinearBinning(const Eigen::Ref<const Eigen::VectorXd>& x,
                                const Eigen::Ref<const Eigen::VectorXd>& y, const Grid2D& grid,
                                const detail::Extension& ex, const detail::Extension& ey,
                                const Eigen::Ref<const Eigen::VectorXd>& sample_weights) {
  const Eigen::Index nx = grid.x.size + ex.below + ex.above;
  const Eigen::Index ny = grid.y.size + ey.below + ey.above;
  const double x0 = grid.x.lower - static_cast<double>(ex.below) * grid.x.Step();
  const double y0 = grid.y.lower - static_cast<double>(ey.below) * grid.y.Step();
  const double inv_dx = 1.0 / grid.x.Step(), inv_dy = 1.0 / grid.y.Step();
  const double last_x = static_cast<double>(nx - 1), last_y = static_cast<double>(ny - 1);
  const bool weighted = sample_weights.size() > 0;
  Eigen::MatrixXd counts = Eigen::MatrixXd::Zero(nx, ny);
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    const double px = (x(k) - x0) * inv_dx, py = (y(k) - y0) * inv_dy;
    if (!(px >= 0.0 && px <= last_x && py >= 0.0 && py <= last_y)) continue;
    const auto i = std::min(static_cast<Eigen::Index>(px), nx - 2);
    const auto j = std::min(static_cast<Eigen::Index>(py), ny - 2);
    const double fx = px - static_cast<double>(i), fy = py - static_cast<double>(j);
    const double w = weighted ? sample_weights(k) : 1.0;
    counts(i, j) += w * (1.0 - fx) * (1.0 - fy);
    counts(i + 1, j) += w * fx * (1.0 - fy);
    counts(i, j + 1) += w * (1.0 - fx) * fy;
    counts(i + 1, j + 1) += w * fx * fy;
  }
  return counts;
}

Eigen::MatrixXd BinnedSum(const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& y, const Grid2D& grid,
                          const Bandwidth2D& h, double cutoff,
                          const Eigen::Ref<const Eigen::VectorXd>& sample_weights) {
  const detail::Extension ex =
      detail::ExtensionFor({x.minCoeff(), x.maxCoeff()}, grid.x, h.x, cutoff);
  const detail::Extension ey =
      detail::ExtensionFor({y.minCoeff(), y.maxCoeff()}, grid.y, h.y, cutoff);
  // Samples far beyond a small grid with wide kernels would extend it without bound.
  const Eigen::Index nx = grid.x.size + ex.below + ex.above;
  const Eigen::Index ny = grid.y.size + ey.below + ey.above;
  if (nx > kMaxGrid2DPoints / ny * 4) {
    throw InputError("density 2-D: the samples and the kernel reach " + std::to_string(nx) + " x " +
                     std::to_string(ny) + " points of binning grid, more than " +
                     std::to_string(4 * kMaxGrid2DPoints) +
                     "; cover the samples with the grid, or use the exact method");
  }
  const Eigen::MatrixXd counts = BilinearBinning(x, y, grid, ex, ey, sample_weights);
  // The product kernel separates: smooth every column along x, then every row along y. Columns
  // and rows without counts stay zero.
  Eigen::MatrixXd along_x = Eigen::MatrixXd::Zero(grid.x.size, counts.cols());
  for (Eigen::Index j = 0; j < counts.cols(); ++j) {
    if (counts.col(j).isZero(0.0)) continue;
    along_x.col(j) = detail::SmoothBinned(counts.col(j), ex, grid.x, h.x);
  }
  Eigen::MatrixXd smoothed = Eigen::MatrixXd::Zero(grid.x.size, grid.y.size);
  for (Eigen::Index i = 0; i < grid.x.size; ++i) {
    if (along_x.row(i).isZero(0.0)) continue;
    smoothed.row(i) = detail::SmoothBinned(along_x.row(i).transpose(), ey, grid.y, h.y).transpose();
  }
  return smoothed;
}

// exp(-((point - sample) / h)^2 / 2) for the grid's points (rows) and a block of samples
// (columns), each column times its sample's weight when `weights` is not empty.
Eigen::MatrixXd KernelMatrix(const Grid& grid, const Eigen::Ref<const Eigen::VectorXd>& samples,
                             double h, const Eigen::Ref<const Eigen::VectorXd>& weights) {
  const Eigen::ArrayXd points = grid.Points().array() / h;
  Eigen::MatrixXd k(grid.size, samples.size());
  for (Eigen::Index s = 0; s < samples.size(); ++s) {
    const double w = weights.size() > 0 ? weights(s) : 1.0;
    k.col(s) = w * (-0.5 * (points - samples(s) / h).square()).exp();
  }
  return k;
}

// The direct sum over all samples at every grid point (no kernel cutoff), as the product of the
// two axes' kernel matrices, block by block of samples.
Eigen::MatrixXd ExactSum(const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& y, const Grid2D& grid,
                         const Bandwidth2D& h,
                         const Eigen::Ref<const Eigen::VectorXd>& sample_weights) {
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(grid.x.size, grid.y.size);
  const bool weighted = sample_weights.size() > 0;
  for (Eigen::Index start = 0; start < x.size(); start += kExactBlock) {
    const Eigen::Index n = std::min(kExactBlock, x.size() - start);
    const Eigen::MatrixXd kx =
        KernelMatrix(grid.x, x.segment(start, n), h.x,
                     weighted ? sample_weights.segment(start, n) : sample_weights.segment(0, 0));
    const Eigen::MatrixXd ky =
        KernelMatrix(grid.y, y.segment(start, n), h.y, sample_weights.segment(0, 0));
    sum.noalias() += kx * ky.transpose();
  }
  return sum;
}

// Scott's rule on checked inputs (see ScottBandwidth2D).
Bandwidth2D ScottRule(const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& y,
                      const Eigen::Ref<const Eigen::VectorXd>& sample_weights) {
  if (x.size() < 2) throw InputError("density 2-D: a bandwidth rule needs at least 2 samples");
  const WeightedMoments mx = ComputeWeightedMoments(x, sample_weights);
  const WeightedMoments my = ComputeWeightedMoments(y, sample_weights);
  const double factor = std::pow(mx.effective_count, -1.0 / 6.0);
  const Bandwidth2D h{mx.standard_deviation * factor, my.standard_deviation * factor};
  if (!(h.x > 0.0 && std::isfinite(h.x) && h.y > 0.0 && std::isfinite(h.y))) {
    throw InputError(
        "density 2-D: an axis has no spread (all its samples equal); give the bandwidths");
  }
  return h;
}

}  // namespace

bool Grid2D::IsValid(std::string* why) const {
  if (!x.IsValid(why) || !y.IsValid(why)) return false;
  if (Points() > kMaxGrid2DPoints) {
    if (why != nullptr) {
      *why = "a 2-D grid has at most " + std::to_string(kMaxGrid2DPoints) + " points, not " +
             std::to_string(x.size) + " x " + std::to_string(y.size);
    }
    return false;
  }
  return true;
}

bool Density2DOptions::IsValid(std::string* why) const {
  if (bandwidth && !(std::isfinite(bandwidth->x) && bandwidth->x > 0.0 &&
                     std::isfinite(bandwidth->y) && bandwidth->y > 0.0)) {
    if (why != nullptr) *why = "the bandwidths must be positive and finite";
    return false;
  }
  if (!(std::isfinite(kernel_cutoff) && kernel_cutoff >= 3.0)) {
    if (why != nullptr) *why = "kernel_cutoff must be >= 3 bandwidths";
    return false;
  }
  return true;
}

Bandwidth2D ScottBandwidth2D(const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& y,
                             const Eigen::Ref<const Eigen::VectorXd>& sample_weights) {
  CheckInputs(x, y, sample_weights);
  return ScottRule(x, y, sample_weights);
}

Grid2D CoveringGrid2D(const Eigen::Ref<const Eigen::VectorXd>& x,
                      const Eigen::Ref<const Eigen::VectorXd>& y, const Bandwidth2D& bandwidth,
                      Eigen::Index size, double padding_bandwidths) {
  CheckInputs(x, y, Eigen::VectorXd());
  const Grid2D grid{
      CoveringGrid(x.minCoeff(), x.maxCoeff(), padding_bandwidths * bandwidth.x, size),
      CoveringGrid(y.minCoeff(), y.maxCoeff(), padding_bandwidths * bandwidth.y, size)};
  std::string why;
  if (!grid.IsValid(&why)) throw InputError("density 2-D: " + why);
  return grid;
}

DensityEstimate2D EstimateDensity2D(const Eigen::Ref<const Eigen::VectorXd>& x,
                                    const Eigen::Ref<const Eigen::VectorXd>& y, const Grid2D& grid,
                                    const Density2DOptions& options,
                                    const Eigen::Ref<const Eigen::VectorXd>& sample_weights) {
  std::string why;
  if (!options.IsValid(&why) || !grid.IsValid(&why)) throw InputError("density 2-D: " + why);
  CheckInputs(x, y, sample_weights);
  DensityEstimate2D estimate;
  estimate.grid = grid;
  estimate.sample_count = x.size();
  estimate.bandwidth = options.bandwidth ? *options.bandwidth : ScottRule(x, y, sample_weights);
  estimate.density =
      options.method == DensityMethod::kExact
          ? ExactSum(x, y, grid, estimate.bandwidth, sample_weights)
          : BinnedSum(x, y, grid, estimate.bandwidth, options.kernel_cutoff, sample_weights);
  estimate.density = estimate.density.cwiseMax(0.0);  // FFT round-off
  const double mass = Integrate2D(grid, estimate.density);
  if (!(mass > 0.0)) {
    throw InputError("density 2-D: no probability mass on the grid (samples far outside)");
  }
  estimate.density /= mass;
  return estimate;
}

SharedGrid2D PlanSharedGrid2D(std::span<const PairedSamples> sets, const Density2DOptions& options,
                              Eigen::Index size, double padding_bandwidths) {
  if (sets.empty()) throw InputError("density 2-D: no sample sets");
  std::string why;
  if (!options.IsValid(&why)) throw InputError("density 2-D: " + why);
  SharedGrid2D plan;
  Bandwidth2D widest;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  detail::SampleRange x_range{kInf, -kInf}, y_range{kInf, -kInf};  // pooled over the sets
  for (const PairedSamples& set : sets) {
    CheckInputs(set.x, set.y, Eigen::VectorXd());
    plan.bandwidths.push_back(options.bandwidth ? *options.bandwidth
                                                : ScottRule(set.x, set.y, Eigen::VectorXd()));
    widest = {std::max(widest.x, plan.bandwidths.back().x),
              std::max(widest.y, plan.bandwidths.back().y)};
    x_range = {std::min(x_range.lo, set.x.minCoeff()), std::max(x_range.hi, set.x.maxCoeff())};
    y_range = {std::min(y_range.lo, set.y.minCoeff()), std::max(y_range.hi, set.y.maxCoeff())};
  }
  plan.grid = {CoveringGrid(x_range.lo, x_range.hi, padding_bandwidths * widest.x, size),
               CoveringGrid(y_range.lo, y_range.hi, padding_bandwidths * widest.y, size)};
  return plan;
}

std::vector<DensityEstimate2D> EstimateOnSharedGrid2D(std::span<const PairedSamples> sets,
                                                      const Density2DOptions& options,
                                                      Eigen::Index size) {
  const SharedGrid2D plan = PlanSharedGrid2D(sets, options, size);
  std::vector<DensityEstimate2D> estimates;
  for (std::size_t s = 0; s < sets.size(); ++s) {
    Density2DOptions own = options;
    own.bandwidth = plan.bandwidths[s];
    estimates.push_back(EstimateDensity2D(sets[s].x, sets[s].y, plan.grid, own));
  }
  return estimates;
}

double Integrate2D(const Grid2D& grid, const Eigen::Ref<const Eigen::MatrixXd>& values) {
  if (values.rows() != grid.x.size || values.cols() != grid.y.size) {
    throw InputError("Integrate2D: expected " + std::to_string(grid.x.size) + " x " +
                     std::to_string(grid.y.size) + " values, got " + std::to_string(values.rows()) +
                     " x " + std::to_string(values.cols()));
  }
  // The 1-D rule along y for every x, then along x: the product rule.
  const Eigen::MatrixXd along_y = values.transpose();
  Eigen::VectorXd inner(grid.x.size);
  for (Eigen::Index i = 0; i < grid.x.size; ++i) inner(i) = Integrate(grid.y, along_y.col(i));
  return Integrate(grid.x, inner);
}

std::string WhyNot2DMetric(Metric metric) {
  if (detail::IsOverlapMetric(metric)) return "";
  return "needs a CDF, which a 2-D density does not have; use hellinger, kl, js, tv or "
         "bhattacharyya";
}

double Distance2D(const DensityEstimate2D& p, const DensityEstimate2D& q, Metric metric) {
  if (p.grid.x != q.grid.x || p.grid.y != q.grid.y) {
    throw InputError("distance 2-D: the two estimates are on different grids");
  }
  if (const std::string why = WhyNot2DMetric(metric); !why.empty()) {
    throw InputError("distance 2-D: " + ToString(metric) + " " + why);
  }
  const Eigen::Index n = p.density.size();
  const Eigen::VectorXd integrand =
      detail::OverlapIntegrand(metric, Eigen::Map<const Eigen::VectorXd>(p.density.data(), n),
                               Eigen::Map<const Eigen::VectorXd>(q.density.data(), n));
  const double integral = Integrate2D(
      p.grid, Eigen::Map<const Eigen::MatrixXd>(integrand.data(), p.grid.x.size, p.grid.y.size));
  return detail::OverlapDistance(metric, integral, p.density == q.density);
}

Eigen::VectorXd HellingerEmbedding2D(const DensityEstimate2D& estimate) {
  const Grid2D& grid = estimate.grid;
  const Eigen::VectorXd wx = TrapezoidWeights(grid.x);
  const Eigen::VectorXd wy = TrapezoidWeights(grid.y);
  Eigen::VectorXd embedding(grid.Points());
  for (Eigen::Index j = 0; j < grid.y.size; ++j) {
    for (Eigen::Index i = 0; i < grid.x.size; ++i) {
      const double mass = wx(i) * wy(j) * std::max(estimate.density(i, j), 0.0);
      embedding(j * grid.x.size + i) = std::sqrt(mass);
    }
  }
  return embedding;
}

double HellingerFromEmbeddings(const Eigen::Ref<const Eigen::VectorXd>& p,
                               const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (p.size() != q.size()) {
    throw InputError("Hellinger from embeddings: expected equal sizes, got " +
                     std::to_string(p.size()) + " and " + std::to_string(q.size()));
  }
  return detail::OverlapDistance(Metric::kHellinger, (p - q).squaredNorm(), false);
}

DensityEstimate MarginalX(const DensityEstimate2D& estimate) {
  const Grid2D& grid = estimate.grid;
  DensityEstimate marginal{grid.x, Eigen::VectorXd(grid.x.size), estimate.bandwidth.x,
                           estimate.sample_count};
  const Eigen::MatrixXd along_y = estimate.density.transpose();
  for (Eigen::Index i = 0; i < grid.x.size; ++i) {
    marginal.density(i) = Integrate(grid.y, along_y.col(i));
  }
  return marginal;
}

DensityEstimate MarginalY(const DensityEstimate2D& estimate) {
  const Grid2D& grid = estimate.grid;
  DensityEstimate marginal{grid.y, Eigen::VectorXd(grid.y.size), estimate.bandwidth.y,
                           estimate.sample_count};
  for (Eigen::Index j = 0; j < grid.y.size; ++j) {
    marginal.density(j) = Integrate(grid.x, estimate.density.col(j));
  }
  return marginal;
}

}  // namespace repmon::monitor
