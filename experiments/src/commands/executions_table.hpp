#pragma once
// A long-format log's rows grouped into executions, for the commands that read one.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "repmon/experiments/csv.hpp"

namespace repmon::experiments {

/// The samples of each execution, in order of first appearance.
struct Executions {
  std::vector<std::string> labels;
  std::vector<Eigen::VectorXd> samples;
};

/// Groups `data` (one entry per row) by the labels in `groups`. The rows of one execution must
/// be contiguous: a label seen again after others is most likely a second log appended (ids 0..7
/// then 0..7 again), which must not merge silently; InputError naming the row's line.
Executions GroupByExecution(const CsvTable& table, const std::vector<std::string>& groups,
                            const Eigen::VectorXd& data);

}  // namespace repmon::experiments
