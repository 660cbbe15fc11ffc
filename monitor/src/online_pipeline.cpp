// The pipeline in pieces: the first log fixes each task's grid, reference and drift from its
// nominal executions; every execution, of the first log or a later one, is then estimated on
// its task's grid and compared with the task's reference and last estimate, one at a time.

#include <algorithm>
#include <map>
#include <span>

#include "pipeline_steps.hpp"
#include "repmon/error.hpp"
#include "repmon/monitor/indicators.hpp"
#include "repmon/monitor/pipeline.hpp"

namespace repmon::monitor {

namespace {

using namespace steps;

// A task's grid from its nominal executions: their range widened by kOnlineGridWidening of its
// width on each side, the size as options.grid says (auto included).
Grid OnlineGrid(const std::vector<Eigen::VectorXd>& nominal, const PipelineOptions& options) {
  double lo = nominal.front().minCoeff(), hi = nominal.front().maxCoeff();
  for (const Eigen::VectorXd& x : nominal) {
    lo = std::min(lo, x.minCoeff());
    hi = std::max(hi, x.maxCoeff());
  }
  const double widening = kOnlineGridWidening * (hi - lo);
  SharedGridOptions grid_options = options.grid;
  const std::vector<DensityEstimate> covering =
      EstimateOnSharedGrid(nominal, options.density, grid_options);
  grid_options.range =
      std::pair(covering.front().grid.lower - widening, covering.front().grid.upper + widening);
  return EstimateOnSharedGrid(nominal, options.density, grid_options).front().grid;
}

// A task's starting state from its first `nominal` executions; what the threshold design needs
// of them in `commissioning`.
OnlineTaskState StartTask(const std::string& name, const std::vector<Eigen::VectorXd>& nominal,
                          const PipelineOptions& options, TaskCommissioning& commissioning) {
  OnlineTaskState task;
  task.name = name;
  const Grid grid = OnlineGrid(nominal, options);
  std::vector<DensityEstimate> estimates;
  for (const Eigen::VectorXd& x : nominal) {
    estimates.push_back(EstimateDensity(x, grid, options.density));
  }
  task.reference = options.reference == ReferenceKind::kPooled
                       ? EstimateDensity(PooledSamples(nominal), grid, options.density)
                       : estimates.front();
  commissioning.increments = ConsecutiveIncrements(estimates, options.metric);
  task.drift =
      DriftFromNominal(commissioning.increments, commissioning.increments.size(), options.kappa);
  commissioning.drift = task.drift.Value();
  if (options.arl && options.arl_method == ArlMethod::kResampled) {
    commissioning.distances = DistanceMatrix(
        estimates, options.nominal, [&](const DensityEstimate& a, const DensityEstimate& b) {
          return Distance(a, b, options.metric);
        });
  }
  task.narrowest_bandwidth_in_steps = NarrowestBandwidthInSteps(estimates);
  return task;
}

// Whether a task has an estimate before this one: its first execution ends no increment.
bool HasLast(const OnlineTaskState& task) {
  return task.executions > 0;
}

// The monitored executions, one at a time against their task's state: distance to its
// reference, increment from its last estimate, then one CUSUM from the state's value.
void MonitorInOrder(const std::vector<const Eigen::VectorXd*>& executions,
                    const std::vector<std::size_t>& task_of, const PipelineOptions& options,
                    OnlineState& state, PipelineResult& r) {
  r.task_of = task_of;
  r.distance_to_reference.resize(static_cast<Eigen::Index>(executions.size()));
  std::vector<double> increments, drifts;
  for (std::size_t m = 0; m < executions.size(); ++m) {
    OnlineTaskState& task = state.tasks[task_of[m]];
    const Grid& grid = task.reference.grid;
    r.samples_outside_grid +=
        (executions[m]->array() < grid.lower || executions[m]->array() > grid.upper).count();
    DensityEstimate estimate = EstimateDensity(*executions[m], grid, options.density);
    r.distance_to_reference(static_cast<Eigen::Index>(m)) =
        Distance(task.reference, estimate, options.metric);
    if (HasLast(task)) {
      increments.push_back(Distance(task.last, estimate, options.metric));
      drifts.push_back(task.drift.Value());
      r.increment_end.push_back(m);
    }
    task.last = std::move(estimate);
    ++task.executions;
  }
  const auto n = static_cast<Eigen::Index>(increments.size());
  r.increments = Eigen::Map<const Eigen::VectorXd>(increments.data(), n);
  CusumOptions cusum_options;
  cusum_options.threshold = state.threshold;
  cusum_options.start = state.cusum;
  cusum_options.reset_after_alarm = options.reset_after_alarm;
  r.threshold = state.threshold;
  r.cusum_before = state.cusum;
  r.alarm_before = state.alarm;
  r.cusum =
      RunCusum(r.increments, Eigen::Map<const Eigen::VectorXd>(drifts.data(), n), cusum_options);
  if (n > 0) {
    state.alarm = r.cusum.alarm(n - 1);
    // After an alarm that restarts it, the CUSUM goes on from 0.
    state.cusum = state.alarm && options.reset_after_alarm ? 0.0 : r.cusum.statistic(n - 1);
  }
  state.executions += static_cast<long>(executions.size());
}

// The figures of each task as MonitorExecutions reports them.
void ReportTasks(const OnlineState& state, const std::vector<std::size_t>& task_of,
                 PipelineResult& r) {
  for (const OnlineTaskState& task : state.tasks) {
    TaskFigures figures;
    figures.name = task.name;
    figures.grid = task.reference.grid;
    figures.narrowest_bandwidth_in_steps = task.narrowest_bandwidth_in_steps;
    figures.drift = task.drift;
    r.tasks.push_back(figures);
  }
  for (const std::size_t t : task_of) ++r.tasks[t].executions;
}

/// An online monitor designs its threshold from its own first log: a design pooled over streams
/// is offline only.
void RefuseDeferredThreshold(const PipelineOptions& options) {
  if (options.defer_threshold) {
    throw InputError("a threshold designed later (pooled over streams) is for offline monitoring",
                     ErrorPlace::Parameter("defer_threshold"));
  }
}

}  // namespace

namespace steps {

PipelineResult MonitorOnCommissioningGrids(const std::vector<Eigen::VectorXd>& all_executions,
                                           const PipelineOptions& options,
                                           const std::vector<std::string>& all_labels,
                                           const std::vector<std::string>& all_tasks,
                                           OnlineState& state, const std::string& short_task_note) {
  CheckCounts(all_executions.size(), options);
  if (!all_tasks.empty() && all_tasks.size() != all_executions.size()) {
    throw InputError("tasks: expected one per execution");
  }
  CheckCusumOptions(options);
  options.CheckThresholdOptions();
  // The executions are not copied: only pointers to the monitored ones.
  const auto after_skip = std::span(all_executions).subspan(static_cast<std::size_t>(options.skip));
  const std::vector<std::string> tasks = AfterSkip(all_tasks, options.skip);
  PipelineResult r;
  const std::vector<const Eigen::VectorXd*> executions =
      MonitoredPointers(after_skip, AfterSkip(all_labels, options.skip), options.on_degenerate, r);
  CheckEnoughMonitored(executions.size(), options, r);
  const TaskGroups groups = GroupByTask(r.monitored, tasks);
  state = OnlineState();
  r.commissioning.resize(groups.names.size());
  for (std::size_t t = 0; t < groups.names.size(); ++t) {
    const std::vector<std::size_t>& members = groups.members[t];
    CheckTaskHoldsItsNominal(groups.names[t], members.size(), options, short_task_note);
    std::vector<Eigen::VectorXd> nominal;
    for (long k = 0; k < options.nominal; ++k) {
      nominal.push_back(*executions[members[static_cast<std::size_t>(k)]]);
    }
    state.tasks.push_back(StartTask(groups.names[t], nominal, options, r.commissioning[t]));
  }
  r.commissioning_task_order =
      CommissioningTaskOrder(groups.task_of, groups.names.size(), options.nominal);
  state.threshold = options.defer_threshold ? std::nullopt : options.threshold;
  if (options.arl && !options.defer_threshold) {
    auto [h, report] =
        DesignPipelineThreshold(r.commissioning, r.commissioning_task_order, options);
    state.threshold = h;
    r.design = std::move(report);
  }
  MonitorInOrder(executions, groups.task_of, options, state, r);
  ReportTasks(state, groups.task_of, r);
  return r;
}

}  // namespace steps

PipelineResult StartOnlineMonitoring(const std::vector<Eigen::VectorXd>& all_executions,
                                     const PipelineOptions& options,
                                     const std::vector<std::string>& all_labels,
                                     const std::vector<std::string>& all_tasks,
                                     OnlineState& state) {
  RefuseDeferredThreshold(options);
  if (options.grid_policy != GridPolicy::kCommissioning) {
    throw InputError("an online monitor cannot look ahead: its grids come from its commissioning",
                     ErrorPlace::Parameter("grid_policy"));
  }
  return MonitorOnCommissioningGrids(all_executions, options, all_labels, all_tasks, state,
                                     " (online, the first log must hold every task's)");
}

PipelineResult ContinueOnlineMonitoring(const std::vector<Eigen::VectorXd>& all_executions,
                                        const PipelineOptions& options,
                                        const std::vector<std::string>& labels,
                                        const std::vector<std::string>& tasks, OnlineState& state) {
  RefuseDeferredThreshold(options);
  if (!tasks.empty() && tasks.size() != all_executions.size()) {
    throw InputError("tasks: expected one per execution");
  }
  PipelineResult r;
  const std::vector<const Eigen::VectorXd*> executions =
      MonitoredPointers(std::span(all_executions), labels, options.on_degenerate, r);
  std::map<std::string, std::size_t, std::less<>> index_of;
  for (std::size_t t = 0; t < state.tasks.size(); ++t) index_of.emplace(state.tasks[t].name, t);
  std::vector<std::size_t> task_of;
  for (const std::size_t position : r.monitored) {
    const std::string& name = tasks.empty() ? std::string() : tasks[position];
    const auto at = index_of.find(name);
    if (at == index_of.end()) {
      throw InputError("task '" + name +
                       "' is not in the state: a task's nominal executions must be in the first "
                       "log");
    }
    task_of.push_back(at->second);
  }
  MonitorInOrder(executions, task_of, options, state, r);
  ReportTasks(state, task_of, r);
  return r;
}

}  // namespace repmon::monitor
