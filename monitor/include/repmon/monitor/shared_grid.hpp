#pragma once
// Estimating several sample sets on one grid that covers them all, so that they can be compared.

#include <Eigen/Core>
#include <initializer_list>
#include <optional>
#include <span>
#include <vector>

#include "repmon/monitor/density.hpp"

namespace repmon::monitor {

struct SharedGridOptions {
  Eigen::Index grid_size = kDefaultGridSize;
  /// The grid reaches this many (largest) bandwidths beyond the pooled data range.
  double padding_bandwidths = 4.0;
  /// A fixed range instead of the covering one.
  std::optional<std::pair<double, double>> range;

  bool IsValid(std::string* why) const;
};

/// Each set's bandwidth by options.bandwidth, one grid covering every set, and the estimates.
std::vector<DensityEstimate> EstimateOnSharedGrid(std::span<const Eigen::VectorXd> sample_sets,
                                                  const DensityOptions& density_options = {},
                                                  const SharedGridOptions& grid_options = {});
/// The same for sets written in place: EstimateOnSharedGrid({a, b}).
inline std::vector<DensityEstimate> EstimateOnSharedGrid(
    std::initializer_list<Eigen::VectorXd> sample_sets, const DensityOptions& density_options = {},
    const SharedGridOptions& grid_options = {}) {
  return EstimateOnSharedGrid(std::span(sample_sets.begin(), sample_sets.size()), density_options,
                              grid_options);
}

}  // namespace repmon::monitor
