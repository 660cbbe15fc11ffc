#include "repmon/experiments/execution_rows.hpp"

#include <set>

namespace repmon::experiments {

InputError ExecutionAppearsAgain(std::string_view label, ErrorPlace place) {
  return InputError("execution '" + std::string(label) +
                        "' appears again after other executions; the rows of each execution "
                        "must be contiguous",
                    std::move(place));
}

ExecutionRows GroupRows(const std::vector<std::string>& groups,
                        const std::function<ErrorPlace(std::size_t row)>& place_of) {
  return GroupRows(
      groups.size(), [&](std::size_t row) { return std::string_view(groups[row]); }, place_of);
}

ExecutionRows GroupRows(std::size_t row_count,
                        const std::function<std::string_view(std::size_t row)>& label_of,
                        const std::function<ErrorPlace(std::size_t row)>& place_of) {
  ExecutionRows executions;
  std::set<std::string, std::less<>> seen;
  for (std::size_t r = 0; r < row_count; ++r) {
    const std::string_view label = label_of(r);
    if (!executions.labels.empty() && label == executions.labels.back()) {
      ++executions.row_count.back();
      continue;
    }
    if (!seen.emplace(label).second) throw ExecutionAppearsAgain(label, place_of(r));
    executions.labels.emplace_back(label);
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
