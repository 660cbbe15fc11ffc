#pragma once
// A long-format log's rows grouped into executions by their labels, for the commands and the
// Python module that read one.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "repmon/error.hpp"

namespace repmon::experiments {

/// The executions of a log in order of first appearance, each a contiguous run of rows.
struct ExecutionRows {
  std::vector<std::string> labels;
  std::vector<Eigen::Index> first_row;  ///< where each execution's rows start
  std::vector<Eigen::Index> row_count;

  /// `data` (one value per row) cut into one vector per execution.
  std::vector<Eigen::VectorXd> Split(const Eigen::VectorXd& data) const;
};

/// The refusal of an execution whose label `label` comes back, at `place`, after other
/// executions: GroupRows', and that of a log read in blocks.
InputError ExecutionAppearsAgain(std::string_view label, ErrorPlace place);

/// Groups rows by the labels in `groups`. The rows of one execution must be contiguous: a label
/// seen again after others is most likely a second log appended (ids 0..7 then 0..7 again),
/// which must not merge silently; InputError at `place_of(row)`.
ExecutionRows GroupRows(const std::vector<std::string>& groups,
                        const std::function<ErrorPlace(std::size_t row)>& place_of);
/// The same with each row's label given by `label_of(row)` (no copy of a log's label column).
ExecutionRows GroupRows(std::size_t row_count,
                        const std::function<std::string_view(std::size_t row)>& label_of,
                        const std::function<ErrorPlace(std::size_t row)>& place_of);

}  // namespace repmon::experiments
