// The pooled design over a fleet's streams: the drift of all their nominal increments, the
// threshold of an in-control stream drawn from the whole fleet, and the rank test that says when
// the streams are not alike.

#include "repmon/monitor/pooled_design.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "repmon/error.hpp"
#include "special_functions.hpp"

namespace repmon::monitor {

std::optional<LevelTest> KruskalWallisTest(const std::vector<Eigen::VectorXd>& groups) {
  std::vector<std::pair<double, std::size_t>> all;  // value, group
  LevelTest test;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (!groups[g].allFinite()) throw InputError("level test: values must be finite");
    test.streams += groups[g].size() > 0;
    for (const double v : groups[g]) all.emplace_back(v, g);
  }
  if (test.streams < 2) return std::nullopt;
  std::sort(all.begin(), all.end());
  const auto n = static_cast<double>(all.size());
  std::vector<double> rank_sum(groups.size(), 0.0);
  double ties = 0.0;  // sum of t^3 - t over groups of tied values
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    while (j < all.size() && all[j].first == all[i].first) ++j;
    const double midrank = 0.5 * static_cast<double>(i + 1 + j);
    for (std::size_t k = i; k < j; ++k) rank_sum[all[k].second] += midrank;
    const auto t = static_cast<double>(j - i);
    ties += t * t * t - t;
    i = j;
  }
  const double correction = 1.0 - ties / (n * n * n - n);
  if (!(correction > 0.0)) return std::nullopt;  // every value equal: no ranks to compare
  double sum = 0.0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].size() > 0)
      sum += rank_sum[g] * rank_sum[g] / static_cast<double>(groups[g].size());
  }
  test.values = static_cast<long>(all.size());
  test.statistic = (12.0 / (n * (n + 1.0)) * sum - 3.0 * (n + 1.0)) / correction;
  const double degrees = static_cast<double>(test.streams - 1);
  test.p_value = 1.0 - RegularisedGammaP(0.5 * degrees, 0.5 * std::max(0.0, test.statistic));
  return test;
}

namespace {

/// Per task name (in order of first appearance): each stream's nominal increments of it (empty
/// where the stream has no such task; a task it has has at least 2).
struct TaskAcrossStreams {
  std::string name;
  std::vector<Eigen::VectorXd> increments;
};

std::vector<TaskAcrossStreams> TasksAcrossStreams(
    const std::vector<const PipelineResult*>& streams) {
  std::vector<TaskAcrossStreams> tasks;
  std::map<std::string, std::size_t> by_name;
  for (std::size_t s = 0; s < streams.size(); ++s) {
    const PipelineResult& run = *streams[s];
    for (std::size_t t = 0; t < run.tasks.size(); ++t) {
      const auto [at, is_new] = by_name.emplace(run.tasks[t].name, tasks.size());
      if (is_new) {
        tasks.push_back({run.tasks[t].name, std::vector<Eigen::VectorXd>(streams.size())});
      }
      tasks[at->second].increments[s] = run.commissioning[t].increments;
    }
  }
  return tasks;
}

Eigen::VectorXd Concatenated(const std::vector<Eigen::VectorXd>& parts) {
  Eigen::Index size = 0;
  for (const Eigen::VectorXd& part : parts) size += part.size();
  Eigen::VectorXd all(size);
  Eigen::Index at = 0;
  for (const Eigen::VectorXd& part : parts) {
    all.segment(at, part.size()) = part;
    at += part.size();
  }
  return all;
}

PooledTask PoolTask(const TaskAcrossStreams& task, double kappa) {
  PooledTask pooled;
  pooled.name = task.name;
  const Eigen::VectorXd all = Concatenated(task.increments);
  pooled.drift = DriftFromNominal(all, all.size(), kappa);
  pooled.increments = static_cast<long>(all.size());
  pooled.streams =
      static_cast<long>(std::count_if(task.increments.begin(), task.increments.end(),
                                      [](const Eigen::VectorXd& d) { return d.size() > 0; }));
  pooled.level = KruskalWallisTest(task.increments);
  if (all.size() >= kMinDiagnosedValues) pooled.diagnostics = DiagnoseCommissioning(all);
  return pooled;
}

/// The resampled design on the fleet: each stream's pools with the pooled drifts of its tasks.
SimulatedDesign PooledResampledDesign(const std::vector<const PipelineResult*>& streams,
                                      const std::vector<std::string>& names,
                                      const PooledDesign& design, const PipelineOptions& options) {
  std::map<std::string, double> drift_of;
  for (const PooledTask& task : design.tasks) drift_of[task.name] = task.drift.Value();
  std::vector<ConsecutiveDistanceModel> models;
  for (std::size_t s = 0; s < streams.size(); ++s) {
    const PipelineResult& run = *streams[s];
    std::vector<ExecutionPool> pools;
    for (std::size_t t = 0; t < run.tasks.size(); ++t) {
      const Eigen::MatrixXd& distances = run.commissioning[t].distances;
      const long neighbours = options.design_neighbours.value_or(ChooseNeighbours(distances));
      pools.push_back({distances, drift_of.at(run.tasks[t].name), neighbours});
    }
    try {
      models.emplace_back(std::move(pools), run.commissioning_task_order, false);
    } catch (const InputError& e) {
      throw InputError("stream '" + names[s] + "': " + e.message());
    }
  }
  // A path moves on after about as many steps as one stream's commissioning has increments.
  const double switch_probability = 1.0 / static_cast<double>(options.nominal - 1);
  return DesignBySimulation(PooledStreamsModel(std::move(models), switch_probability), *options.arl,
                            options.simulation);
}

double PooledThreshold(const std::vector<const PipelineResult*>& streams,
                       const std::vector<std::string>& names,
                       const std::vector<TaskAcrossStreams>& across, const PipelineOptions& options,
                       PooledDesign& design) {
  ThresholdReport& report = design.report.emplace();
  report.method = options.arl_method;
  report.target = *options.arl;
  for (const PooledTask& task : design.tasks) report.diagnostics.push_back(task.diagnostics);
  if (options.arl_method == ArlMethod::kResampled) {
    report.simulated = PooledResampledDesign(streams, names, design, options);
    return report.simulated->threshold;
  }
  std::vector<IncrementSource> sources;
  for (std::size_t k = 0; k < design.tasks.size(); ++k) {
    sources.push_back({Concatenated(across[k].increments), design.tasks[k].drift.Value(),
                       1.0 / static_cast<double>(design.tasks.size())});
  }
  return DesignThreshold(sources, *options.arl, options.arl_method);
}

}  // namespace

PooledDesign DesignPooled(const std::vector<const PipelineResult*>& streams,
                          const std::vector<std::string>& names, const PipelineOptions& options) {
  if (streams.empty() || names.size() != streams.size()) {
    throw InputError("pooled design: expected one name per stream, and at least one stream");
  }
  options.CheckThresholdOptions();
  if (options.arl_guarantee) {
    throw InputError(
        "the guarantee's bootstrap is not built for a pooled design: pool without it, or design "
        "each stream on its own",
        ErrorPlace::Parameter("arl_guarantee"));
  }
  for (std::size_t s = 0; s < streams.size(); ++s) {
    if (streams[s]->commissioning.size() != streams[s]->tasks.size()) {
      throw InputError("pooled design: stream '" + names[s] +
                       "' was run without its commissioning (an online run?)");
    }
  }
  const std::vector<TaskAcrossStreams> across = TasksAcrossStreams(streams);
  PooledDesign design;
  for (const TaskAcrossStreams& task : across)
    design.tasks.push_back(PoolTask(task, options.kappa));
  if (options.threshold) {
    design.threshold = options.threshold;
  } else if (options.arl) {
    design.threshold = PooledThreshold(streams, names, across, options, design);
  }
  return design;
}

void ApplyPooledDesign(const PooledDesign& design, const PipelineOptions& options,
                       PipelineResult& run) {
  std::map<std::string, Drift> drift_of;
  for (const PooledTask& task : design.tasks) drift_of[task.name] = task.drift;
  for (TaskFigures& task : run.tasks) {
    const auto found = drift_of.find(task.name);
    if (found == drift_of.end()) {
      throw InputError("pooled design: it has no task '" + task.name + "'");
    }
    task.drift = found->second;
  }
  Eigen::VectorXd drifts(run.increments.size());
  for (std::size_t k = 0; k < run.increment_end.size(); ++k) {
    drifts(static_cast<Eigen::Index>(k)) =
        run.tasks[run.task_of[run.increment_end[k]]].drift.Value();
  }
  CusumOptions cusum;
  cusum.threshold = design.threshold;
  cusum.reset_after_alarm = options.reset_after_alarm;
  run.threshold = design.threshold;
  run.design.reset();
  run.cusum = RunCusum(run.increments, drifts, cusum);
}

}  // namespace repmon::monitor
