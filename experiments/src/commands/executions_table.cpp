#include "executions_table.hpp"

#include <map>

#include "repmon/error.hpp"

namespace repmon::experiments {

Executions GroupByExecution(const CsvTable& table, const std::vector<std::string>& groups,
                            const Eigen::VectorXd& data) {
  Executions executions;
  std::map<std::string, std::size_t> index_of;
  std::vector<std::vector<double>> members;
  for (std::size_t r = 0; r < groups.size(); ++r) {
    auto [it, inserted] = index_of.emplace(groups[r], executions.labels.size());
    if (!inserted && it->second + 1 != executions.labels.size()) {
      throw InputError(
          "execution '" + groups[r] +
              "' appears again after other executions; the rows of each execution "
              "must be contiguous",
          ErrorPlace{table.source, static_cast<long>(table.line_numbers[r]), 0, {}, {}});
    }
    if (inserted) {
      executions.labels.push_back(groups[r]);
      members.emplace_back();
    }
    members[it->second].push_back(data(static_cast<Eigen::Index>(r)));
  }
  for (auto& m : members) {
    executions.samples.push_back(
        Eigen::Map<Eigen::VectorXd>(m.data(), static_cast<Eigen::Index>(m.size())));
  }
  return executions;
}

}  // namespace repmon::experiments
