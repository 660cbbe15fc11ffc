#include "repmon/monitor/pipeline.hpp"

#include "repmon/error.hpp"
#include "repmon/monitor/indicators.hpp"

#include <algorithm>
#include <map>

namespace repmon::monitor {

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

// The monitored executions by task, tasks in order of first appearance.
struct TaskGroups {
  std::vector<std::string> names;
  std::vector<std::vector<std::size_t>> members;  ///< per task: indices into the monitored ones
  std::vector<std::size_t> task_of;               ///< per monitored execution
};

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
// its drift, mixed by its share of all increments.
double DesignedThreshold(const std::vector<TaskRun>& runs, const PipelineOptions& options,
                         Eigen::Index total_increments) {
  std::vector<IncrementSource> sources;
  for (const TaskRun& run : runs) {
    sources.push_back(
        {run.increments.head(options.nominal - 1), run.figures.drift.Value(),
         static_cast<double>(run.increments.size()) / static_cast<double>(total_increments)});
  }
  return DesignThreshold(sources, *options.arl, options.arl_method);
}

}  // namespace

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
    if (members.size() < static_cast<std::size_t>(options.nominal)) {
      throw InputError("task '" + groups.names[t] + "' has " + std::to_string(members.size()) +
                       " monitored executions, fewer than the " + std::to_string(options.nominal) +
                       " nominal ones");
    }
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
  if (options.arl) cusum_options.threshold = DesignedThreshold(runs, options, r.increments.size());
  r.threshold = cusum_options.threshold;
  r.cusum = RunCusum(r.increments, drifts, cusum_options);
  return r;
}

}  // namespace repmon::monitor
