#pragma once
// The steps the pipeline and its online form share: which executions are monitored, which task
// each belongs to, and the checks of the options' counts. Internal to repmon_monitor.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "repmon/error.hpp"
#include "repmon/monitor/density2d.hpp"
#include "repmon/monitor/pipeline.hpp"

namespace repmon::monitor::steps {

/// Why an execution has no density estimate of its own (fewer than 2 samples, or no spread);
/// empty when it has one.
std::string DegenerateReason(const Eigen::VectorXd& x);

/// The same for a two-signal execution: either signal without spread, or unequal lengths.
std::string DegenerateReason(const PairedSamples& samples);

/// The executions that can be monitored (the others refused or left out, as the policy says),
/// as pointers into `executions` (which must outlive them), with their positions in
/// `r.monitored` and the left-out ones in `r.left_out`; an execution refused is named by
/// `labels` (or its index).
template <typename Samples>
std::vector<const Samples*> MonitoredPointers(std::span<const Samples> executions,
                                              const std::vector<std::string>& labels,
                                              DegeneratePolicy policy, PipelineResult& r) {
  std::vector<const Samples*> kept;
  for (std::size_t j = 0; j < executions.size(); ++j) {
    const std::string why = DegenerateReason(executions[j]);
    if (why.empty()) {
      kept.push_back(&executions[j]);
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

/// The same, copied.
template <typename Samples>
std::vector<Samples> MonitoredExecutions(const std::vector<Samples>& executions,
                                         const std::vector<std::string>& labels,
                                         DegeneratePolicy policy, PipelineResult& r) {
  std::vector<Samples> kept;
  for (const Samples* samples : MonitoredPointers(std::span(executions), labels, policy, r)) {
    kept.push_back(*samples);
  }
  return kept;
}

/// The nominal executions' samples in one vector.
Eigen::VectorXd PooledSamples(std::span<const Eigen::VectorXd> nominal);

/// The options' counts against the log's executions.
void CheckCounts(std::size_t execution_count, const PipelineOptions& options);

/// The CUSUM's options from the pipeline's (InputError for a bad threshold).
CusumOptions CheckCusumOptions(const PipelineOptions& options);

/// InputError when fewer than options.nominal executions are left to monitor.
void CheckEnoughMonitored(std::size_t monitored, const PipelineOptions& options,
                          const PipelineResult& r);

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

/// D(estimates[i], estimates[k]) for i, k < count (the metric need not be symmetric).
template <typename Estimate, typename DistanceFn>
Eigen::MatrixXd DistanceMatrix(const std::vector<Estimate>& estimates, long count,
                               DistanceFn&& distance) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(count, count);
  for (long k = 0; k < count; ++k) {
    for (long i = 0; i < count; ++i) {
      if (i != k) {
        d(i, k) = distance(estimates[static_cast<std::size_t>(i)],
                           estimates[static_cast<std::size_t>(k)]);
      }
    }
  }
  return d;
}

/// The task of each nominal increment in log order (`task_of`: per monitored execution), as the
/// resampled design interleaves them; empty for one task.
std::vector<std::size_t> CommissioningTaskOrder(const std::vector<std::size_t>& task_of,
                                                std::size_t tasks, long nominal);

/// The pipeline on each task's commissioning grid, one estimate at a time (the nominal ones kept
/// for the design): fills `state` as an online monitor's first log does, and the result's
/// commissioning; with options.defer_threshold designs nothing. `short_task_note` ends the
/// message for a task with too few executions.
PipelineResult MonitorOnCommissioningGrids(const std::vector<Eigen::VectorXd>& all_executions,
                                           const PipelineOptions& options,
                                           const std::vector<std::string>& all_labels,
                                           const std::vector<std::string>& all_tasks,
                                           OnlineState& state, const std::string& short_task_note);

/// The threshold for options.arl (its method, the guarantee if asked) and how it was designed.
std::pair<double, ThresholdReport> DesignPipelineThreshold(
    const std::vector<TaskCommissioning>& tasks, const std::vector<std::size_t>& task_order,
    const PipelineOptions& options);

}  // namespace repmon::monitor::steps
