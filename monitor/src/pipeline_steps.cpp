#include "pipeline_steps.hpp"

#include <algorithm>
#include <map>

#include "repmon/error.hpp"

namespace repmon::monitor::steps {

namespace {

// Why an execution has no density estimate of its own (it needs samples with spread for its
// bandwidth); empty when it has one.
std::string DegenerateReason(const Eigen::VectorXd& x) {
  if (x.size() < 2) {
    return "has " + std::to_string(x.size()) + " sample(s); a density estimate needs at least 2";
  }
  if (x.allFinite() && x.maxCoeff() == x.minCoeff()) {
    return "all " + std::to_string(x.size()) + " samples are equal (" + std::to_string(x(0)) +
           "), so they have no spread to estimate from";
  }
  return "";
}

}  // namespace

// The executions after `skip` that can be monitored (the others refused or left out, as the
// policy says), with their positions in `r.monitored` and the left-out ones in `r.left_out`.
std::vector<Eigen::VectorXd> MonitoredExecutions(const std::vector<Eigen::VectorXd>& executions,
                                                 const std::vector<std::string>& labels,
                                                 DegeneratePolicy policy, PipelineResult& r) {
  std::vector<Eigen::VectorXd> kept;
  for (std::size_t j = 0; j < executions.size(); ++j) {
    const std::string why = DegenerateReason(executions[j]);
    if (why.empty()) {
      kept.push_back(executions[j]);
      r.monitored.push_back(j);
    } else if (policy == DegeneratePolicy::kSkip) {
      r.left_out.emplace_back(j, why);
    } else {
      const std::string name = j < labels.size() ? labels[j] : std::to_string(j);
      throw InputError("execution '" + name + "'" + (why.rfind("has ", 0) == 0 ? " " : ": ") + why);
    }
  }
  return kept;
}

// The nominal executions' samples in one vector.
Eigen::VectorXd PooledSamples(std::span<const Eigen::VectorXd> nominal) {
  Eigen::Index total = 0;
  for (const auto& x : nominal) total += x.size();
  Eigen::VectorXd pooled(total);
  Eigen::Index at = 0;
  for (const auto& x : nominal) {
    pooled.segment(at, x.size()) = x;
    at += x.size();
  }
  return pooled;
}

// The options' counts against the log's executions.
void CheckCounts(std::size_t execution_count, const PipelineOptions& options) {
  if (options.nominal < kMinNominalExecutions) {
    throw InputError("nominal: expected at least " + std::to_string(kMinNominalExecutions) +
                     " executions (their increments set the drift)");
  }
  if (options.skip < 0) throw InputError("skip: expected 0 or more executions");
  if (execution_count < static_cast<std::size_t>(options.skip + options.nominal)) {
    throw InputError(std::to_string(execution_count) + " executions, fewer than the " +
                     (options.skip > 0 ? std::to_string(options.skip) + " skipped and the " : "") +
                     std::to_string(options.nominal) + " nominal ones");
  }
  if (options.threshold && options.arl) throw InputError("give a threshold or an ARL, not both");
}

// `items` without the first `skip` (all of them when there are fewer).
std::vector<std::string> AfterSkip(const std::vector<std::string>& items, long skip) {
  const auto first = std::min(static_cast<std::size_t>(skip), items.size());
  return std::vector<std::string>(items.begin() + static_cast<long>(first), items.end());
}

TaskGroups GroupByTask(const std::vector<std::size_t>& monitored,
                       const std::vector<std::string>& tasks) {
  TaskGroups groups;
  std::map<std::string, std::size_t, std::less<>> index_of;
  for (std::size_t m = 0; m < monitored.size(); ++m) {
    const std::string& name = tasks.empty() ? std::string() : tasks[monitored[m]];
    const auto [at, is_new] = index_of.emplace(name, groups.names.size());
    if (is_new) {
      groups.names.push_back(name);
      groups.members.emplace_back();
    }
    groups.members[at->second].push_back(m);
    groups.task_of.push_back(at->second);
  }
  return groups;
}

void CheckTaskHoldsItsNominal(const std::string& name, std::size_t executions,
                              const PipelineOptions& options, const std::string& note) {
  if (executions < static_cast<std::size_t>(options.nominal)) {
    const std::string who = name.empty() ? std::string("the log") : "task '" + name + "'";
    throw InputError(who + " has " + std::to_string(executions) +
                     " monitored executions, fewer than the " + std::to_string(options.nominal) +
                     " nominal ones" + note);
  }
}

}  // namespace repmon::monitor::steps
