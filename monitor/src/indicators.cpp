#include "repmon/monitor/indicators.hpp"

#include "repmon/error.hpp"

#include <span>
#include <stdexcept>
#include <string>

namespace repmon::monitor {

Eigen::VectorXd DistanceToReference(std::span<const DensityEstimate> estimates,
                                    std::size_t reference, Metric metric) {
  if (reference >= estimates.size()) {
    throw InputError("indicators: reference " + std::to_string(reference) + " is outside the " +
                     std::to_string(estimates.size()) + " estimates");
  }
  Eigen::VectorXd distances(static_cast<Eigen::Index>(estimates.size()));
  for (std::size_t j = 0; j < estimates.size(); ++j) {
    distances(static_cast<Eigen::Index>(j)) = Distance(estimates[reference], estimates[j], metric);
  }
  return distances;
}

Eigen::VectorXd ConsecutiveIncrements(std::span<const DensityEstimate> estimates, Metric metric) {
  if (estimates.empty()) return Eigen::VectorXd();
  Eigen::VectorXd increments(static_cast<Eigen::Index>(estimates.size() - 1));
  for (std::size_t j = 1; j < estimates.size(); ++j) {
    increments(static_cast<Eigen::Index>(j - 1)) = Distance(estimates[j - 1], estimates[j], metric);
  }
  return increments;
}

}  // namespace repmon::monitor
