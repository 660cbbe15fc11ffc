#pragma once
// The steps the pipeline and its online form share: which executions are monitored, which task
// each belongs to, and the checks of the options' counts. Internal to repmon_monitor.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "repmon/monitor/pipeline.hpp"

namespace repmon::monitor::steps {

/// The executions that can be monitored (the others refused or left out, as the policy says),
/// with their positions in `r.monitored` and the left-out ones in `r.left_out`; an execution
/// refused is named by `labels` (or its index).
std::vector<Eigen::VectorXd> MonitoredExecutions(const std::vector<Eigen::VectorXd>& executions,
                                                 const std::vector<std::string>& labels,
                                                 DegeneratePolicy policy, PipelineResult& r);

/// The nominal executions' samples in one vector.
Eigen::VectorXd PooledSamples(std::span<const Eigen::VectorXd> nominal);

/// The options' counts against the log's executions.
void CheckCounts(std::size_t execution_count, const PipelineOptions& options);

/// `items` without the first `skip` (all of them when there are fewer).
std::vector<std::string> AfterSkip(const std::vector<std::string>& items, long skip);

/// The monitored executions by task, tasks in order of first appearance.
struct TaskGroups {
  std::vector<std::string> names;
  std::vector<std::vector<std::size_t>> members;  ///< per task: indices into the monitored ones
  std::vector<std::size_t> task_of;               ///< per monitored execution
};

/// `tasks`: one label per execution (indexed like `monitored`'s values), or empty for one task.
TaskGroups GroupByTask(const std::vector<std::size_t>& monitored,
                       const std::vector<std::string>& tasks);

/// InputError unless the task `name` (empty: the only one) has at least options.nominal
/// monitored executions; `note` ends the message.
void CheckTaskHoldsItsNominal(const std::string& name, std::size_t executions,
                              const PipelineOptions& options, const std::string& note);

}  // namespace repmon::monitor::steps
