#include "repmon/monitor/pipeline.hpp"

#include "pipeline_steps.hpp"
#include "repmon/error.hpp"
#include "repmon/monitor/indicators.hpp"

#include <algorithm>

namespace repmon::monitor {

namespace {

using namespace steps;

// One task monitored against itself: its estimates on a shared grid, each one's distance to the
// task's reference, the consecutive increments and the drift of the first nominal ones.
struct TaskRun {
  TaskFigures figures;
  Eigen::VectorXd distances;
  Eigen::VectorXd increments;
};

TaskRun MonitorTask(const std::vector<Eigen::VectorXd>& executions, const PipelineOptions& options,
                    const std::string& name) {
  const std::vector<DensityEstimate> estimates =
      EstimateOnSharedGrid(executions, options.density, options.grid);
  TaskRun run;
  run.figures.name = name;
  run.figures.executions = executions.size();
  run.figures.grid = estimates.front().grid;
  run.figures.narrowest_bandwidth_in_steps = NarrowestBandwidthInSteps(estimates);
  if (options.reference == ReferenceKind::kPooled) {
    const DensityEstimate pooled = EstimateDensity(
        PooledSamples(std::span(executions).first(static_cast<std::size_t>(options.nominal))),
        estimates.front().grid, options.density);
    run.distances.resize(static_cast<Eigen::Index>(estimates.size()));
    for (std::size_t j = 0; j < estimates.size(); ++j) {
      run.distances(static_cast<Eigen::Index>(j)) = Distance(pooled, estimates[j], options.metric);
    }
  } else {
    run.distances = DistanceToReference(estimates, 0, options.metric);
  }
  run.increments = ConsecutiveIncrements(estimates, options.metric);
  // n nominal executions give n - 1 nominal increments.
  run.figures.drift = DriftFromNominal(run.increments, options.nominal - 1, options.kappa);
  return run;
}

// The tasks' increments in log order (by the execution each ends at), each with its task's drift.
void MergeIncrements(const std::vector<TaskRun>& runs, PipelineResult& r, Eigen::VectorXd& drifts) {
  std::vector<std::size_t> seen(runs.size(), 0);
  std::vector<double> increments, drift_per_step;
  for (std::size_t m = 0; m < r.task_of.size(); ++m) {
    const std::size_t t = r.task_of[m];
    const std::size_t k = seen[t]++;
    if (k == 0) continue;  // a task's first execution ends no increment
    increments.push_back(runs[t].increments(static_cast<Eigen::Index>(k - 1)));
    drift_per_step.push_back(runs[t].figures.drift.Value());
    r.increment_end.push_back(m);
  }
  const auto n = static_cast<Eigen::Index>(increments.size());
  r.increments = Eigen::Map<const Eigen::VectorXd>(increments.data(), n);
  drifts = Eigen::Map<const Eigen::VectorXd>(drift_per_step.data(), n);
}

// The threshold for an in-control run length of `arl`: each task's nominal increments against
// its drift, the tasks equally likely (as in the mixed-tasks study; the share of each in the
// rest of the log is unknown to an online monitor, which must design the same threshold).
double DesignedThreshold(const std::vector<TaskRun>& runs, const PipelineOptions& options) {
  std::vector<IncrementSource> sources;
  for (const TaskRun& run : runs) {
    sources.push_back({run.increments.head(options.nominal - 1), run.figures.drift.Value(),
                       1.0 / static_cast<double>(runs.size())});
  }
  return DesignThreshold(sources, *options.arl, options.arl_method);
}

}  // namespace

std::vector<long> IncrementOfEachExecution(const PipelineResult& r) {
  std::vector<long> increment_of(r.monitored.size(), -1);
  for (std::size_t k = 0; k < r.increment_end.size(); ++k) {
    increment_of[r.increment_end[k]] = static_cast<long>(k);
  }
  return increment_of;
}

DegeneratePolicy ParseDegeneratePolicy(const std::string& text) {
  if (text == "error") return DegeneratePolicy::kError;
  if (text == "skip") return DegeneratePolicy::kSkip;
  throw InputError("expected error or skip, found '" + text + "'");
}

std::string ToString(DegeneratePolicy policy) {
  return policy == DegeneratePolicy::kSkip ? "skip" : "error";
}

ReferenceKind ParseReferenceKind(const std::string& text) {
  if (text == "first") return ReferenceKind::kFirst;
  if (text == "pooled") return ReferenceKind::kPooled;
  throw InputError("expected first or pooled, found '" + text + "'");
}

std::string ToString(ReferenceKind kind) {
  return kind == ReferenceKind::kPooled ? "pooled" : "first";
}

PipelineResult MonitorExecutions(const std::vector<Eigen::VectorXd>& all_executions,
                                 const PipelineOptions& options,
                                 const std::vector<std::string>& all_labels,
                                 const std::vector<std::string>& all_tasks) {
  CheckCounts(all_executions.size(), options);
  if (!all_tasks.empty() && all_tasks.size() != all_executions.size()) {
    throw InputError("tasks: expected one per execution (" + std::to_string(all_executions.size()) +
                     "), got " + std::to_string(all_tasks.size()));
  }
  CusumOptions cusum_options;
  cusum_options.threshold = options.threshold;
  std::string why;
  if (!cusum_options.IsValid(&why)) throw InputError(why);
  const std::vector<Eigen::VectorXd> after_skip(all_executions.begin() + options.skip,
                                                all_executions.end());
  const std::vector<std::string> labels = AfterSkip(all_labels, options.skip);
  const std::vector<std::string> tasks = AfterSkip(all_tasks, options.skip);
  PipelineResult r;
  const std::vector<Eigen::VectorXd> executions =
      MonitoredExecutions(after_skip, labels, options.on_degenerate, r);
  if (executions.size() < static_cast<std::size_t>(options.nominal)) {
    throw InputError(std::to_string(executions.size()) + " executions can be monitored (" +
                     std::to_string(r.left_out.size()) + " left out), fewer than the " +
                     std::to_string(options.nominal) + " nominal ones");
  }
  const TaskGroups groups = GroupByTask(r.monitored, tasks);
  r.task_of = groups.task_of;
  r.distance_to_reference.resize(static_cast<Eigen::Index>(executions.size()));
  std::vector<TaskRun> runs;
  for (std::size_t t = 0; t < groups.names.size(); ++t) {
    const std::vector<std::size_t>& members = groups.members[t];
    CheckTaskHoldsItsNominal(groups.names[t], members.size(), options, "");
    std::vector<Eigen::VectorXd> samples;
    for (const std::size_t m : members) samples.push_back(executions[m]);
    runs.push_back(MonitorTask(samples, options, groups.names[t]));
    for (std::size_t k = 0; k < members.size(); ++k) {
      r.distance_to_reference(static_cast<Eigen::Index>(members[k])) =
          runs.back().distances(static_cast<Eigen::Index>(k));
    }
    r.tasks.push_back(runs.back().figures);
  }
  Eigen::VectorXd drifts;
  MergeIncrements(runs, r, drifts);
  if (options.arl) cusum_options.threshold = DesignedThreshold(runs, options);
  r.threshold = cusum_options.threshold;
  r.cusum = RunCusum(r.increments, drifts, cusum_options);
  return r;
}

}  // namespace repmon::monitor
