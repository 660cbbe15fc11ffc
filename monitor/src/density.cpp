#include "repmon/monitor/density.hpp"

#include "repmon/error.hpp"

#include "gaussian_smoothing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace repmon::monitor {
namespace {

using detail::Extension;
using detail::ExtensionFor;
using detail::SampleRange;
using detail::SmoothBinned;

// Validates the inputs and returns the sample range. Eigen's reductions vectorise; a hand-written
// fused loop with NaN-aware min/max does not, and costs more than three vectorised passes.
SampleRange CheckInputs(const Eigen::Ref<const Eigen::VectorXd>& samples, const Grid& grid,
                        const Eigen::Ref<const Eigen::VectorXd>& sample_weights) {
  if (samples.size() == 0) throw InputError("density: no samples");
  if (!samples.allFinite()) throw InputError("density: samples must be finite");
  const SampleRange range{samples.minCoeff(), samples.maxCoeff()};
  std::string why;
  if (!grid.IsValid(&why)) throw InputError("density: " + why);
  CheckSampleWeights(sample_weights, samples.size(), "density");
  return range;
}

void Normalise(const Grid& grid, Eigen::VectorXd& density) {
  density = density.cwiseMax(0.0);  // FFT round-off can leave tiny negative values
  const double mass = Integrate(grid, density);
  if (!(mass > 0.0)) {
    throw InputError("density: no probability mass on the grid (samples far outside)");
  }
  density /= mass;
}

// Linear binning of `samples` onto counts(0 .. size-1) at lower + i * step; `weight(i)` gives
// each sample's weight and `outside(value)` sees every sample that falls off the grid (NaN too).
template <typename Weight, typename Outside>
void BinSamples(const Eigen::Ref<const Eigen::VectorXd>& samples, double lower, double step,
                Eigen::VectorXd& counts, Weight weight, Outside outside) {
  const Eigen::Index size = counts.size();
  const double inv_step = 1.0 / step;
  const double last = static_cast<double>(size - 1);
  double* out = counts.data();
  for (Eigen::Index i = 0; i < samples.size(); ++i) {
    const double position = (samples(i) - lower) * inv_step;
    if (!(position >= 0.0 && position <= last)) {
      outside(samples(i));
      continue;
    }
    const double w = weight(i);
    auto left = static_cast<Eigen::Index>(position);
    if (left == size - 1) left = size - 2;
    const double fraction = position - static_cast<double>(left);
    out[left] += w * (1.0 - fraction);
    out[left + 1] += w * fraction;
  }
}

Eigen::VectorXd ExactSum(const Eigen::Ref<const Eigen::VectorXd>& samples, const Grid& grid,
                         double bandwidth, const Eigen::Ref<const Eigen::VectorXd>& sample_weights,
                         double cutoff) {
  const double step = grid.Step();
  const double inv_h = 1.0 / bandwidth;
  const double reach = cutoff * bandwidth;
  Eigen::VectorXd density = Eigen::VectorXd::Zero(grid.size);
  const bool weighted = sample_weights.size() > 0;
  for (Eigen::Index i = 0; i < samples.size(); ++i) {
    const double y = samples(i);
    const double w = weighted ? sample_weights(i) : 1.0;
    if (w == 0.0) continue;
    // Only grid points within the kernel's reach contribute above double precision.
    const auto first =
        static_cast<Eigen::Index>(std::max(0.0, std::ceil((y - reach - grid.lower) / step)));
    const auto last = static_cast<Eigen::Index>(
        std::min(static_cast<double>(grid.size - 1), std::floor((y + reach - grid.lower) / step)));
    for (Eigen::Index g = first; g <= last; ++g) {
      const double u = (grid.Point(g) - y) * inv_h;
      density(g) += w * std::exp(-0.5 * u * u);
    }
  }
  return density;
}

Eigen::VectorXd BinnedSum(const Eigen::Ref<const Eigen::VectorXd>& samples, SampleRange range,
                          const Grid& grid, double bandwidth,
                          const Eigen::Ref<const Eigen::VectorXd>& sample_weights, double cutoff) {
  const Extension extension = ExtensionFor(range, grid, bandwidth, cutoff);
  const Eigen::Index size = grid.size + extension.below + extension.above;
  const double lower = grid.lower - static_cast<double>(extension.below) * grid.Step();
  const Eigen::VectorXd counts = LinearBinning(samples, lower, grid.Step(), size, sample_weights);
  return SmoothBinned(counts, extension, grid, bandwidth);
}

// The paper's common case, unweighted samples with the normal rule, in three passes over the data:
// mean, squared deviations (both vectorised by Eigen), and one binning pass on the requested grid
// that notes whether samples fell off it; only then a second pass bins those on the extension, once
// the bandwidth says how far it reaches. A NaN or infinity shows up as a non-finite standard
// deviation.
DensityEstimate NormalRuleBinned(const Eigen::Ref<const Eigen::VectorXd>& samples, const Grid& grid,
                                 double cutoff) {
  SampleSummary summary;
  summary.count = samples.size();
  summary.mean = samples.mean();
  summary.standard_deviation = std::sqrt((samples.array() - summary.mean).square().sum() /
                                         static_cast<double>(summary.count - 1));
  summary.all_finite = std::isfinite(summary.standard_deviation);
  if (!summary.all_finite) throw InputError("density: samples must be finite");

  // The hot loop only counts the samples off the grid and widens the range by them: collecting
  // them there (a push_back) costs the loop registers and about 15 % of its speed.
  Eigen::VectorXd inside = Eigen::VectorXd::Zero(grid.size);
  Eigen::Index off_grid = 0;
  SampleRange range{grid.lower, grid.upper};
  BinSamples(
      samples, grid.lower, grid.Step(), inside, [](Eigen::Index) { return 1.0; },
      [&](double v) {
        ++off_grid;
        range.lo = std::min(range.lo, v);
        range.hi = std::max(range.hi, v);
      });

  DensityEstimate estimate;
  estimate.grid = grid;
  estimate.bandwidth = NormalRuleBandwidth(summary);
  estimate.sample_count = samples.size();
  const Extension extension = ExtensionFor(range, grid, estimate.bandwidth, cutoff);
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(grid.size + extension.below + extension.above);
  counts.segment(extension.below, grid.size) = inside;
  if (off_grid > 0) {
    // A second pass bins the off-grid samples on the extension (those beyond the kernel's reach
    // fall off it too and are dropped, as in the general path).
    const double lower = grid.lower - static_cast<double>(extension.below) * grid.Step();
    const double inv_step = 1.0 / grid.Step();
    const double last = static_cast<double>(grid.size - 1);
    Eigen::VectorXd outside = Eigen::VectorXd::Zero(counts.size());
    BinSamples(
        samples, lower, grid.Step(), outside,
        [&](Eigen::Index i) {
          const double position = (samples(i) - grid.lower) * inv_step;
          return position >= 0.0 && position <= last ? 0.0 : 1.0;
        },
        [](double) {});
    counts += outside;
  }
  estimate.density = SmoothBinned(counts, extension, grid, estimate.bandwidth);
  return estimate;
}

}  // namespace

DensityMethod ParseDensityMethod(std::string_view text) {
  if (text == "binned") return DensityMethod::kBinned;
  if (text == "exact") return DensityMethod::kExact;
  throw InputError("expected binned or exact, found '" + std::string(text) + "'",
                   ErrorPlace::Parameter("method"));
}

std::string ToString(DensityMethod method) {
  return method == DensityMethod::kBinned ? "binned" : "exact";
}

bool DensityOptions::IsValid(std::string* why) const {
  if (!bandwidth.IsValid(why)) return false;
  if (!(std::isfinite(kernel_cutoff) && kernel_cutoff >= 3.0)) {
    if (why != nullptr) *why = "kernel_cutoff must be >= 3 bandwidths";
    return false;
  }
  return true;
}

Eigen::VectorXd LinearBinning(const Eigen::Ref<const Eigen::VectorXd>& samples, double lower,
                              double step, Eigen::Index size,
                              const Eigen::Ref<const Eigen::VectorXd>& sample_weights) {
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(size);
  if (sample_weights.size() > 0) {
    BinSamples(
        samples, lower, step, counts, [&](Eigen::Index i) { return sample_weights(i); },
        [](double) {});
  } else {
    BinSamples(
        samples, lower, step, counts, [](Eigen::Index) { return 1.0; }, [](double) {});
  }
  return counts;
}

namespace {

// The estimate itself, once the inputs are checked and their range known.
DensityEstimate Estimate(const Eigen::Ref<const Eigen::VectorXd>& samples, SampleRange range,
                         const Grid& grid, double bandwidth, DensityMethod method,
                         const Eigen::Ref<const Eigen::VectorXd>& sample_weights,
                         double kernel_cutoff) {
  if (!(std::isfinite(bandwidth) && bandwidth > 0.0)) {
    throw InputError("density: bandwidth must be positive and finite");
  }
  DensityEstimate estimate;
  estimate.grid = grid;
  estimate.bandwidth = bandwidth;
  estimate.sample_count = samples.size();
  estimate.density =
      method == DensityMethod::kExact
          ? ExactSum(samples, grid, bandwidth, sample_weights, kernel_cutoff)
          : BinnedSum(samples, range, grid, bandwidth, sample_weights, kernel_cutoff);
  Normalise(grid, estimate.density);
  return estimate;
}

}  // namespace

DensityEstimate EstimateDensityWithBandwidth(
    const Eigen::Ref<const Eigen::VectorXd>& samples, const Grid& grid, double bandwidth,
    DensityMethod method, const Eigen::Ref<const Eigen::VectorXd>& sample_weights,
    double kernel_cutoff) {
  const SampleRange range = CheckInputs(samples, grid, sample_weights);
  return Estimate(samples, range, grid, bandwidth, method, sample_weights, kernel_cutoff);
}

namespace {

/// Each sample's Gaussian kernel mass below grid.lower and above grid.upper, weighted (the weights
/// normalised): the overflow cells. Samples deeper inside than the kernel's cut-off add nothing.
std::pair<double, double> KernelMassBeyond(const Eigen::Ref<const Eigen::VectorXd>& samples,
                                           const Eigen::Ref<const Eigen::VectorXd>& weights,
                                           const Grid& grid, double bandwidth, double cutoff) {
  const bool weighted = weights.size() > 0;
  const double total = weighted ? weights.sum() : static_cast<double>(samples.size());
  const double inv_h = 1.0 / bandwidth;
  double below = 0.0, above = 0.0;
  for (Eigen::Index i = 0; i < samples.size(); ++i) {
    const double w = weighted ? weights(i) : 1.0;
    const double from_lower = (samples(i) - grid.lower) * inv_h;  // in bandwidths, > 0 inside
    const double to_upper = (grid.upper - samples(i)) * inv_h;
    if (from_lower < cutoff) below += w * 0.5 * std::erfc(from_lower / std::sqrt(2.0));
    if (to_upper < cutoff) above += w * 0.5 * std::erfc(to_upper / std::sqrt(2.0));
  }
  return {below / total, above / total};
}

/// `estimate` (renormalised onto its grid, or zeros) with its overflow cells, the part on the grid
/// scaled to the mass left there.
DensityEstimate WithCells(DensityEstimate estimate,
                          const Eigen::Ref<const Eigen::VectorXd>& samples,
                          const Eigen::Ref<const Eigen::VectorXd>& sample_weights, double cutoff) {
  std::tie(estimate.below, estimate.above) =
      KernelMassBeyond(samples, sample_weights, estimate.grid, estimate.bandwidth, cutoff);
  estimate.density *= std::max(0.0, 1.0 - estimate.below - estimate.above);
  return estimate;
}

/// The estimate with overflow cells: the renormalised one scaled to the mass the grid holds; or,
/// when no sample's kernel reaches the grid, zeros on it.
DensityEstimate EstimateWithOverflow(const Eigen::Ref<const Eigen::VectorXd>& samples,
                                     const Grid& grid, DensityOptions options,
                                     const Eigen::Ref<const Eigen::VectorXd>& sample_weights) {
  options.overflow_cells = false;
  CheckInputs(samples, grid, sample_weights);
  // Whether some weighted sample lies within `margin` of the grid.
  auto any_within = [&](double margin) {
    for (Eigen::Index i = 0; i < samples.size(); ++i) {
      const bool weighs = sample_weights.size() == 0 || sample_weights(i) > 0.0;
      if (weighs && samples(i) > grid.lower - margin && samples(i) < grid.upper + margin) {
        return true;
      }
    }
    return false;
  };
  // A sample on the grid puts mass on it; only when none does is the bandwidth needed here (a
  // kernel one bandwidth short of its cut-off still puts some mass on the grid). The estimate
  // selects it itself otherwise, so it is not selected twice.
  if (any_within(0.0))
    return WithCells(EstimateDensity(samples, grid, options, sample_weights), samples,
                     sample_weights, options.kernel_cutoff);
  const double bandwidth = SelectBandwidth(samples, options.bandwidth, sample_weights);
  DensityEstimate estimate;
  if (any_within((options.kernel_cutoff - 1.0) * bandwidth)) {
    estimate = EstimateDensity(samples, grid, options, sample_weights);
  } else {
    estimate.grid = grid;
    estimate.density = Eigen::VectorXd::Zero(grid.size);
    estimate.bandwidth = bandwidth;
    estimate.sample_count = samples.size();
  }
  return WithCells(std::move(estimate), samples, sample_weights, options.kernel_cutoff);
}

}  // namespace

DensityEstimate EstimateDensity(const Eigen::Ref<const Eigen::VectorXd>& samples, const Grid& grid,
                                const DensityOptions& options,
                                const Eigen::Ref<const Eigen::VectorXd>& sample_weights) {
  if (options.overflow_cells) {
    std::string why;
    if (!options.IsValid(&why)) throw InputError("density: " + why);
    return EstimateWithOverflow(samples, grid, options, sample_weights);
  }
  std::string why;
  if (!options.IsValid(&why)) throw InputError("density: " + why);
  if (samples.size() == 0) throw InputError("density: no samples");
  if (samples.size() == 1 && options.bandwidth.rule != BandwidthRule::kFixed) {
    throw InputError(
        "density: a bandwidth rule needs at least 2 samples; give a fixed bandwidth for one");
  }
  if (options.bandwidth.rule == BandwidthRule::kNormal && sample_weights.size() == 0 &&
      options.method == DensityMethod::kBinned) {
    if (!grid.IsValid(&why)) throw InputError("density: " + why);
    DensityEstimate estimate = NormalRuleBinned(samples, grid, options.kernel_cutoff);
    Normalise(grid, estimate.density);
    return estimate;
  }
  const double bandwidth = SelectBandwidth(samples, options.bandwidth, sample_weights);
  return EstimateDensityWithBandwidth(samples, grid, bandwidth, options.method, sample_weights,
                                      options.kernel_cutoff);
}

}  // namespace repmon::monitor
