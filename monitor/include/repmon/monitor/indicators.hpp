#pragma once
// Fault indicators over a sequence of executions' density estimates.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "repmon/monitor/density.hpp"
#include "repmon/monitor/distance.hpp"

namespace repmon::monitor {

/// d_j = D(p^ref, p^j) for every j (Ex. 2.2 of the paper uses ref = 0 and Hellinger).
Eigen::VectorXd DistanceToReference(std::span<const DensityEstimate> estimates,
                                    std::size_t reference = 0, Metric metric = Metric::kHellinger);

/// s_j = D(p^(j-1), p^j) for j = 1 .. M-1: M-1 consecutive increments (Sec. 3).
Eigen::VectorXd ConsecutiveIncrements(std::span<const DensityEstimate> estimates,
                                      Metric metric = Metric::kHellinger);

}  // namespace repmon::monitor
