#include "repmon/monitor/pipeline.hpp"

#include <algorithm>
#include <limits>
#include <span>

#include "pipeline_steps.hpp"
#include "repmon/error.hpp"
#include "repmon/monitor/density2d.hpp"
#include "repmon/monitor/indicators.hpp"

namespace repmon::monitor {

namespace {

using namespace steps;

// One task monitored against itself: its estimates on a shared grid, each one's distance to the
// task's reference, the consecutive increments and the drift of the first nominal ones.
struct TaskRun {
  TaskFigures figures;
  Eigen::VectorXd distances;
  Eigen::VectorXd increments;
  TaskCommissioning commissioning;  ///< its nominal executions, for the threshold design
};

// Whether the threshold design needs the distances between every two nominal executions.
bool NeedsDistanceMatrix(const PipelineOptions& options) {
  return options.arl && options.arl_method == ArlMethod::kResampled;
}

// The run's commissioning figures: its nominal increments and drift, and (when the design
// resamples executions) the distances between its nominal estimates.
template <typename Estimate, typename DistanceFn>
void SetCommissioning(const std::vector<Estimate>& nominal, const PipelineOptions& options,
                      DistanceFn&& distance, TaskRun& run) {
  run.commissioning.increments = run.increments.head(options.nominal - 1);
  run.commissioning.drift = run.figures.drift.Value();
  if (NeedsDistanceMatrix(options)) {
    run.commissioning.distances = DistanceMatrix(nominal, options.nominal, distance);
  }
}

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
  SetCommissioning(
      estimates, options,
      [&](const DensityEstimate& a, const DensityEstimate& b) {
        return Distance(a, b, options.metric);
      },
      run);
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

GridPolicy ParseGridPolicy(const std::string& text) {
  if (text == "commissioning") return GridPolicy::kCommissioning;
  if (text == "look-ahead") return GridPolicy::kLookAhead;
  throw InputError("expected commissioning or look-ahead, found '" + text + "'");
}

std::string ToString(GridPolicy policy) {
  return policy == GridPolicy::kLookAhead ? "look-ahead" : "commissioning";
}

ReferenceKind ParseReferenceKind(const std::string& text) {
  if (text == "first") return ReferenceKind::kFirst;
  if (text == "pooled") return ReferenceKind::kPooled;
  throw InputError("expected first or pooled, found '" + text + "'");
}

std::string ToString(ReferenceKind kind) {
  return kind == ReferenceKind::kPooled ? "pooled" : "first";
}

namespace {

/// The pipeline over executions of any kind: `monitor_task(samples, name)` estimates one task's
/// executions and measures them (a TaskRun); the rest (skip, degenerate executions, tasks,
/// increments in log order, threshold, CUSUM) is the same for 1-D and 2-D estimates.
template <typename Samples, typename MonitorTaskFn>
PipelineResult MonitorAll(const std::vector<Samples>& all_executions,
                          const PipelineOptions& options,
                          const std::vector<std::string>& all_labels,
                          const std::vector<std::string>& all_tasks, MonitorTaskFn&& monitor_task) {
  CheckCounts(all_executions.size(), options);
  if (!all_tasks.empty() && all_tasks.size() != all_executions.size()) {
    throw InputError("tasks: expected one per execution (" + std::to_string(all_executions.size()) +
                     "), got " + std::to_string(all_tasks.size()));
  }
  CusumOptions cusum_options = CheckCusumOptions(options);
  options.CheckThresholdOptions();
  const std::vector<Samples> after_skip(all_executions.begin() + options.skip,
                                        all_executions.end());
  const std::vector<std::string> labels = AfterSkip(all_labels, options.skip);
  const std::vector<std::string> tasks = AfterSkip(all_tasks, options.skip);
  PipelineResult r;
  const std::vector<Samples> executions =
      MonitoredExecutions(after_skip, labels, options.on_degenerate, r);
  CheckEnoughMonitored(executions.size(), options, r);
  const TaskGroups groups = GroupByTask(r.monitored, tasks);
  r.task_of = groups.task_of;
  r.distance_to_reference.resize(static_cast<Eigen::Index>(executions.size()));
  std::vector<TaskRun> runs;
  for (std::size_t t = 0; t < groups.names.size(); ++t) {
    const std::vector<std::size_t>& members = groups.members[t];
    CheckTaskHoldsItsNominal(groups.names[t], members.size(), options, "");
    std::vector<Samples> samples;
    for (const std::size_t m : members) samples.push_back(executions[m]);
    runs.push_back(monitor_task(samples, groups.names[t]));
    for (std::size_t k = 0; k < members.size(); ++k) {
      r.distance_to_reference(static_cast<Eigen::Index>(members[k])) =
          runs.back().distances(static_cast<Eigen::Index>(k));
    }
    r.tasks.push_back(runs.back().figures);
  }
  Eigen::VectorXd drifts;
  MergeIncrements(runs, r, drifts);
  for (TaskRun& run : runs) r.commissioning.push_back(std::move(run.commissioning));
  r.commissioning_task_order = CommissioningTaskOrder(r.task_of, runs.size(), options.nominal);
  if (options.defer_threshold) {
    cusum_options.threshold.reset();
  } else if (options.arl) {
    auto [h, report] =
        DesignPipelineThreshold(r.commissioning, r.commissioning_task_order, options);
    cusum_options.threshold = h;
    r.design = std::move(report);
  }
  r.threshold = cusum_options.threshold;
  r.cusum = RunCusum(r.increments, drifts, cusum_options);
  return r;
}

/// The 2-D estimates' options from the pipeline's: the normal reference rule (Scott's per axis),
/// the method and cut-off as given, points per axis (auto: the 2-D default).
Density2DOptions Density2DOf(const PipelineOptions& options, Eigen::Index& size) {
  if (options.density.bandwidth.rule != BandwidthRule::kNormal) {
    throw InputError(
        "bandwidth: a 2-D estimate takes the normal reference rule (Scott's, per axis)");
  }
  if (options.grid.range) throw InputError("grid: a fixed range is for 1-D estimates");
  if (const std::string why = WhyNot2DMetric(options.metric); !why.empty()) {
    throw InputError("metric: " + ToString(options.metric) + " " + why);
  }
  size = options.grid.grid_size == kAutoGridSize ? kDefaultGrid2DSize : options.grid.grid_size;
  Density2DOptions out;
  out.method = options.density.method;
  out.kernel_cutoff = options.density.kernel_cutoff;
  return out;
}

/// A grid axis widened on each side by kOnlineGridWidening of the samples' range.
Grid Widened(Grid axis, double lo, double hi) {
  axis.lower -= kOnlineGridWidening * (hi - lo);
  axis.upper += kOnlineGridWidening * (hi - lo);
  return axis;
}

/// A task's 2-D grid and every execution's bandwidths, as options.grid_policy says: covering
/// all executions, or its nominal ones' grid widened on each axis as a 1-D commissioning grid is.
SharedGrid2D PlanTaskGrid2D(const std::vector<PairedSamples>& executions,
                            const Density2DOptions& density, Eigen::Index size,
                            const PipelineOptions& options) {
  const double padding = options.grid.padding_bandwidths;
  if (options.grid_policy == GridPolicy::kLookAhead) {
    return PlanSharedGrid2D(executions, density, size, padding);
  }
  const auto nominal = std::span(executions).first(static_cast<std::size_t>(options.nominal));
  SharedGrid2D plan = PlanSharedGrid2D(nominal, density, size, padding);
  double x_lo = nominal.front().x.minCoeff(), x_hi = nominal.front().x.maxCoeff();
  double y_lo = nominal.front().y.minCoeff(), y_hi = nominal.front().y.maxCoeff();
  for (const PairedSamples& set : nominal) {
    x_lo = std::min(x_lo, set.x.minCoeff()), x_hi = std::max(x_hi, set.x.maxCoeff());
    y_lo = std::min(y_lo, set.y.minCoeff()), y_hi = std::max(y_hi, set.y.maxCoeff());
  }
  plan.grid = {Widened(plan.grid.x, x_lo, x_hi), Widened(plan.grid.y, y_lo, y_hi)};
  for (std::size_t k = nominal.size(); k < executions.size(); ++k) {  // each its own bandwidths
    const PairedSamples& set = executions[k];
    plan.bandwidths.push_back(density.bandwidth ? *density.bandwidth
                                                : ScottBandwidth2D(set.x, set.y));
  }
  return plan;
}

/// One task of two-signal executions: the estimates are made one at a time on the task's shared
/// grid, and only the reference and the previous one are kept.
TaskRun MonitorTask2D(const std::vector<PairedSamples>& executions, const PipelineOptions& options,
                      const std::string& name) {
  Eigen::Index size = 0;
  const Density2DOptions density = Density2DOf(options, size);
  const SharedGrid2D plan = PlanTaskGrid2D(executions, density, size, options);
  TaskRun run;
  run.figures.name = name;
  run.figures.executions = executions.size();
  run.figures.grid = plan.grid.x;
  run.figures.grid_y = plan.grid.y;
  run.figures.narrowest_bandwidth_in_steps = std::numeric_limits<double>::infinity();
  for (const Bandwidth2D& h : plan.bandwidths) {
    run.figures.narrowest_bandwidth_in_steps =
        std::min({run.figures.narrowest_bandwidth_in_steps, h.x / plan.grid.x.Step(),
                  h.y / plan.grid.y.Step()});
  }
  auto estimate = [&](std::size_t k) {
    Density2DOptions own = density;
    own.bandwidth = plan.bandwidths[k];
    return EstimateDensity2D(executions[k].x, executions[k].y, plan.grid, own);
  };
  // The nominal executions' pairs together, estimated by the rule on the pooled set.
  auto pooled = [&] {
    std::vector<Eigen::VectorXd> xs, ys;
    for (long k = 0; k < options.nominal; ++k) {
      xs.push_back(executions[static_cast<std::size_t>(k)].x);
      ys.push_back(executions[static_cast<std::size_t>(k)].y);
    }
    return EstimateDensity2D(PooledSamples(xs), PooledSamples(ys), plan.grid, density);
  };
  // Each estimate is made once; the first is the reference unless the nominal ones pooled are.
  // The nominal ones are kept for the threshold design's distances between them.
  std::vector<DensityEstimate2D> nominal;
  DensityEstimate2D previous = estimate(0);
  const DensityEstimate2D reference =
      options.reference == ReferenceKind::kPooled ? pooled() : previous;
  const auto n = static_cast<Eigen::Index>(executions.size());
  run.distances.resize(n);
  run.increments.resize(n - 1);
  run.distances(0) = Distance2D(reference, previous, options.metric);
  const bool keep_nominal = NeedsDistanceMatrix(options);
  if (keep_nominal) nominal.push_back(previous);
  for (std::size_t k = 1; k < executions.size(); ++k) {
    DensityEstimate2D current = estimate(k);
    const auto i = static_cast<Eigen::Index>(k);
    run.distances(i) = Distance2D(reference, current, options.metric);
    run.increments(i - 1) = Distance2D(previous, current, options.metric);
    if (keep_nominal && i < options.nominal) nominal.push_back(current);
    previous = std::move(current);
  }
  run.figures.drift = DriftFromNominal(run.increments, options.nominal - 1, options.kappa);
  SetCommissioning(
      nominal, options,
      [&](const DensityEstimate2D& a, const DensityEstimate2D& b) {
        return Distance2D(a, b, options.metric);
      },
      run);
  return run;
}

}  // namespace

std::string WhyNoDensity(const Eigen::VectorXd& samples) {
  return steps::DegenerateReason(samples);
}

PipelineResult MonitorExecutions(const std::vector<Eigen::VectorXd>& executions,
                                 const PipelineOptions& options,
                                 const std::vector<std::string>& labels,
                                 const std::vector<std::string>& tasks) {
  if (options.grid_policy == GridPolicy::kCommissioning) {
    OnlineState state;  // what an online monitor would keep; offline, it is dropped
    return MonitorOnCommissioningGrids(executions, options, labels, tasks, state, "");
  }
  return MonitorAll(executions, options, labels, tasks,
                    [&](const std::vector<Eigen::VectorXd>& samples, const std::string& name) {
                      return MonitorTask(samples, options, name);
                    });
}

PipelineResult MonitorExecutions2D(const std::vector<PairedSamples>& executions,
                                   const PipelineOptions& options,
                                   const std::vector<std::string>& labels,
                                   const std::vector<std::string>& tasks) {
  Eigen::Index size = 0;
  Density2DOf(options, size);  // the options are refused before anything is estimated
  return MonitorAll(executions, options, labels, tasks,
                    [&](const std::vector<PairedSamples>& samples, const std::string& name) {
                      return MonitorTask2D(samples, options, name);
                    });
}

}  // namespace repmon::monitor
