#include "pipeline_steps.hpp"

#include <algorithm>
#include <map>

#include "repmon/error.hpp"

namespace repmon::monitor::steps {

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

std::string DegenerateReason(const PairedSamples& samples) {
  if (samples.x.size() != samples.y.size()) {
    return "has " + std::to_string(samples.x.size()) + " x and " +
           std::to_string(samples.y.size()) + " y samples; a 2-D estimate needs pairs";
  }
  for (const bool first : {true, false}) {
    const std::string why = DegenerateReason(first ? samples.x : samples.y);
    if (!why.empty()) return (first ? "its first signal " : "its second signal ") + why;
  }
  return "";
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

CusumOptions CheckCusumOptions(const PipelineOptions& options) {
  CusumOptions cusum;
  cusum.threshold = options.threshold;
  cusum.reset_after_alarm = options.reset_after_alarm;
  std::string why;
  if (!cusum.IsValid(&why)) throw InputError(why);
  return cusum;
}

void CheckEnoughMonitored(std::size_t monitored, const PipelineOptions& options,
                          const PipelineResult& r) {
  if (monitored < static_cast<std::size_t>(options.nominal)) {
    throw InputError(std::to_string(monitored) + " executions can be monitored (" +
                     std::to_string(r.left_out.size()) + " left out), fewer than the " +
                     std::to_string(options.nominal) + " nominal ones");
  }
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
