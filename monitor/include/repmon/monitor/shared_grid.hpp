#pragma once
// Estimating several sample sets on one grid that covers them all, so that they can be compared.

#include <Eigen/Core>
#include <initializer_list>
#include <optional>
#include <span>
#include <vector>

#include "repmon/monitor/density.hpp"

namespace repmon::monitor {

/// grid_size meaning: the smallest power of two from kDefaultGridSize up that gives the narrowest
/// bandwidth at least kAutoStepsPerBandwidth grid steps (at most kMaxGridSize points).
inline constexpr Eigen::Index kAutoGridSize = 0;
inline constexpr double kAutoStepsPerBandwidth = 4.0;
/// Under this many grid steps per bandwidth, estimates and distances move with the grid size:
/// the commands warn.
inline constexpr double kMinStepsPerBandwidth = 2.0;

/// The narrowest bandwidth of `estimates` in steps of their grid.
double NarrowestBandwidthInSteps(std::span<const DensityEstimate> estimates);

struct SharedGridOptions {
  Eigen::Index grid_size = kDefaultGridSize;  ///< or kAutoGridSize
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
