#include "repmon/monitor/shared_grid.hpp"

#include "repmon/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>

namespace repmon::monitor {

bool SharedGridOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (grid_size != kAutoGridSize && grid_size < 3) return fail("the grid needs at least 3 points");
  if (!(padding_bandwidths >= 0.0 && std::isfinite(padding_bandwidths))) {
    return fail("padding_bandwidths must be finite and >= 0");
  }
  if (range && !(std::isfinite(range->first) && std::isfinite(range->second) &&
                 range->first < range->second)) {
    return fail("the grid range must be finite with lower < upper");
  }
  return true;
}

double NarrowestBandwidthInSteps(std::span<const DensityEstimate> estimates) {
  double narrowest = std::numeric_limits<double>::infinity();
  for (const DensityEstimate& e : estimates)
    narrowest = std::min(narrowest, e.bandwidth / e.grid.Step());
  return narrowest;
}

std::vector<DensityEstimate> EstimateOnSharedGrid(std::span<const Eigen::VectorXd> sample_sets,
                                                  const DensityOptions& density_options,
                                                  const SharedGridOptions& grid_options) {
  std::string why;
  if (!grid_options.IsValid(&why)) throw InputError("shared grid: " + why);
  if (!density_options.IsValid(&why)) throw InputError("shared grid: " + why);
  if (sample_sets.empty()) throw InputError("shared grid: no sample sets");
  std::vector<double> bandwidths;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  double widest = 0.0;
  for (std::size_t s = 0; s < sample_sets.size(); ++s) {
    const auto& samples = sample_sets[s];
    if (samples.size() < 2 && density_options.bandwidth.rule != BandwidthRule::kFixed) {
      throw InputError("shared grid: set " + std::to_string(s) +
                       " has fewer than 2 "
                       "samples");
    }
    if (samples.size() == 0) throw InputError("shared grid: an empty sample set");
    bandwidths.push_back(SelectBandwidth(samples, density_options.bandwidth));
    widest = std::max(widest, bandwidths.back());
    lo = std::min(lo, samples.minCoeff());
    hi = std::max(hi, samples.maxCoeff());
  }
  const double padding = grid_options.padding_bandwidths * widest;
  Eigen::Index size = grid_options.grid_size;
  if (size == kAutoGridSize) {
    const double span = grid_options.range ? grid_options.range->second - grid_options.range->first
                                           : hi - lo + 2.0 * padding;
    const double narrowest = *std::min_element(bandwidths.begin(), bandwidths.end());
    size = kDefaultGridSize;
    while (size < kMaxGridSize &&
           span / static_cast<double>(size - 1) > narrowest / kAutoStepsPerBandwidth) {
      size *= 2;
    }
  }
  const Grid grid = grid_options.range
                        ? Grid{grid_options.range->first, grid_options.range->second, size}
                        : CoveringGrid(lo, hi, padding, size);
  std::vector<DensityEstimate> estimates;
  estimates.reserve(sample_sets.size());
  for (std::size_t s = 0; s < sample_sets.size(); ++s) {
    estimates.push_back(EstimateDensityWithBandwidth(sample_sets[s], grid, bandwidths[s],
                                                     density_options.method, Eigen::VectorXd(),
                                                     density_options.kernel_cutoff));
  }
  return estimates;
}

}  // namespace repmon::monitor
