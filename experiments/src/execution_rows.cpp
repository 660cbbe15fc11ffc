#include "repmon/experiments/execution_rows.hpp"

#include <set>

namespace repmon::experiments {

ExecutionRows GroupRows(const std::vector<std::string>& groups,
                        const std::function<ErrorPlace(std::size_t row)>& place_of) {
  ExecutionRows executions;
  std::set<std::string> seen;
  for (std::size_t r = 0; r < groups.size(); ++r) {
    if (!executions.labels.empty() && groups[r] == executions.labels.back()) {
      ++executions.row_count.back();
      continue;
    }
    if (!seen.insert(groups[r]).second) {
      throw InputError("execution '" + groups[r] +
                           "' appears again after other executions; the rows of each execution "
                           "must be contiguous",
                       place_of(r));
    }
    executions.labels.push_back(groups[r]);
    executions.first_row.push_back(static_cast<Eigen::Index>(r));
    executions.row_count.push_back(1);
  }
  return executions;
}

std::vector<Eigen::VectorXd> ExecutionRows::Split(const Eigen::VectorXd& data) const {
  std::vector<Eigen::VectorXd> parts;
  parts.reserve(labels.size());
  for (std::size_t j = 0; j < labels.size(); ++j) {
    parts.emplace_back(data.segment(first_row[j], row_count[j]));
  }
  return parts;
}

}  // namespace repmon::experiments
