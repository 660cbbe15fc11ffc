// The mixed-tasks study (Ex. 3.2, Fig. 4): three tasks under the wear profile of Eq. 9, a drift
// per task from its fault-free runs, and the envelope of the CUSUM over random mixes of the
// tasks' increments.

#include <limits>
#include <span>

#include "repmon/experiments/progress.hpp"
#include "repmon/experiments/random_streams.hpp"
#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/indicators.hpp"
#include "repmon/random.hpp"
#include "studies.hpp"

namespace repmon::experiments::studies {
namespace {

/// Per task: the drift from its nominal runs and the increments of its profile runs.
struct TaskIndicators {
  std::vector<monitor::Drift> drifts;
  std::vector<Eigen::VectorXd> increments;
};

/// The CUSUM envelope over the mixes, per step.
struct Envelope {
  Eigen::VectorXd low, high, mean;
};

std::vector<monitor::DensityEstimate> SimulateMixedTasks(const MixedTasksConfig& c,
                                                         const StudyEnvironment& env,
                                                         const MonitoredSignal& signal) {
  std::vector<sim::Reference> references;
  for (const auto& t : c.tasks) references.emplace_back(t.task);
  // Plan per task: its nominal (fault-free) runs, then its executions under the wear profile.
  std::vector<Job> jobs;
  for (std::size_t t = 0; t < c.tasks.size(); ++t) {
    for (long j = 0; j < c.nominal_runs + c.executions_per_task; ++j) {
      const double wear =
          j < c.nominal_runs ? 0.0 : c.wear_profile(static_cast<double>(j - c.nominal_runs));
      jobs.push_back(
          PlannedJob(c.common, c.tasks[t].task, references[t], jobs.size(), c.temperature, wear));
    }
  }
  std::vector<monitor::Grid> grids;
  for (std::size_t t = 0; t < c.tasks.size(); ++t) {
    const sim::Execution pilot =
        SimulatePilot(env, c.common, c.tasks[t].task, references[t], c.temperature, t);
    grids.push_back(PilotGrid(signal(pilot), c.common.density));
  }
  const auto per_task = static_cast<std::size_t>(c.nominal_runs + c.executions_per_task);
  std::vector<monitor::DensityEstimate> estimates(jobs.size());
  RunJobs(jobs, env, [&](std::size_t j, const sim::Execution& e) {
    estimates[j] =
        monitor::EstimateDensity(signal(e), grids[j / per_task], c.common.density.options);
  });
  return estimates;
}

TaskIndicators EvaluateTasks(const MixedTasksConfig& c,
                             std::span<const monitor::DensityEstimate> estimates) {
  const auto per_task = static_cast<std::size_t>(c.nominal_runs + c.executions_per_task);
  const auto nominal = static_cast<std::size_t>(c.nominal_runs);
  TaskIndicators r;
  for (std::size_t t = 0; t < c.tasks.size(); ++t) {
    const auto runs = estimates.subspan(t * per_task, per_task);
    const Eigen::VectorXd nominal_increments = monitor::ConsecutiveIncrements(runs.first(nominal));
    r.drifts.push_back(
        monitor::DriftFromNominal(nominal_increments, nominal_increments.size(), c.kappa));
    r.increments.push_back(monitor::ConsecutiveIncrements(runs.subspan(nominal)));
  }
  return r;
}

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Random mixes: at each index the increment of a task drawn uniformly, with that task's drift.
Envelope MixEnvelope(const MixedTasksConfig& c, const TaskIndicators& tasks,
                     const StudyEnvironment& env) {
  const Eigen::Index steps = c.executions_per_task - 1;
  Envelope e{Eigen::VectorXd::Constant(steps, kInfinity),
             Eigen::VectorXd::Constant(steps, -kInfinity), Eigen::VectorXd::Zero(steps)};
  RandomStream draws(DeriveSeed(c.common.seed, kMixStream));
  Eigen::VectorXd mixed(steps), drift_per_step(steps);
  ProgressLine progress("run " + env.name, "random mixes", c.mixes, env.quiet,
                        ProgressLine::Final::kIfBegun);
  for (long m = 0; m < c.mixes; ++m) {
    if (env.stop != nullptr && env.stop->load()) throw Interrupted(env.name + ": interrupted");
    if (m % 256 == 0) progress.Update(m);
    for (Eigen::Index j = 0; j < steps; ++j) {
      const auto t = static_cast<std::size_t>(draws.NextBits() % c.tasks.size());
      mixed(j) = tasks.increments[t](j);
      drift_per_step(j) = tasks.drifts[t].Value();
    }
    const monitor::CusumResult cusum = monitor::RunCusum(mixed, drift_per_step);
    e.low = e.low.cwiseMin(cusum.statistic);
    e.high = e.high.cwiseMax(cusum.statistic);
    e.mean += cusum.statistic / static_cast<double>(c.mixes);
  }
  progress.Update(c.mixes);
  return e;
}

void WriteMixedTasksTables(const MixedTasksConfig& c, const TaskIndicators& tasks,
                           const Envelope& e, const std::filesystem::path& out) {
  std::vector<std::vector<double>> rows;
  for (Eigen::Index j = 0; j < e.low.size(); ++j) {
    rows.push_back({static_cast<double>(j + 1), c.wear_profile(static_cast<double>(j + 1)),
                    e.low(j), e.high(j), e.mean(j)});
  }
  WriteTable(out / "envelope.csv", "execution,wear,envelope_min,envelope_max,mean", rows);
  rows.clear();
  for (Eigen::Index j = 0; j < e.low.size(); ++j) {
    std::vector<double> row = {static_cast<double>(j + 1)};
    for (const auto& inc : tasks.increments) row.push_back(inc(j));
    rows.push_back(row);
  }
  std::string header = "execution";
  for (const auto& t : c.tasks) header += "," + t.task.name;
  WriteTable(out / "increments.csv", header, rows);
}

StudyOutcome Summarise(const MixedTasksConfig& c, const MonitoredSignal& signal,
                       const TaskIndicators& tasks, const Envelope& e) {
  StudyOutcome outcome;
  nlohmann::ordered_json wear = nlohmann::ordered_json::array();
  for (Eigen::Index j = 0; j < e.low.size(); ++j) {
    wear.push_back(c.wear_profile(static_cast<double>(j + 1)));
  }
  nlohmann::ordered_json drifts = nlohmann::ordered_json::object();
  const Eigen::Index last = e.low.size() - 1;
  outcome.figures = {{"envelope_min_last", e.low(last)}, {"envelope_max_last", e.high(last)}};
  for (std::size_t t = 0; t < c.tasks.size(); ++t) {
    const monitor::Drift& d = tasks.drifts[t];
    drifts[c.tasks[t].task.name] = {
        {"value", d.Value()}, {"mean", d.mean}, {"standard_deviation", d.standard_deviation}};
  }
  // One figure per task name (a name given twice keeps its last drift, as in the summary).
  for (const auto& [name, drift] : drifts.items()) {
    outcome.figures.push_back({"drift_" + name, drift["value"].get<double>()});
  }
  nlohmann::ordered_json& s = outcome.summary;
  s["study"] = "mixed-tasks";
  s["data"] = signal.Name();
  s["mixes"] = c.mixes;
  s["wear"] = wear;
  s["envelope_min"] = ToJson(e.low);
  s["envelope_max"] = ToJson(e.high);
  s["drift_per_task"] = drifts;
  return outcome;
}

}  // namespace

StudyOutcome RunMixedTasks(const MixedTasksConfig& c, const StudyEnvironment& env) {
  CheckPlannedWork(static_cast<double>(c.tasks.size()) *
                       static_cast<double>(c.nominal_runs + c.executions_per_task),
                   8.0 * static_cast<double>(c.common.density.grid_size), env,
                   "/tasks, /nominal_runs, /executions_per_task, /density/grid_size");
  const MonitoredSignal signal = SignalOf(c.data, c.common);
  const std::vector<monitor::DensityEstimate> estimates = SimulateMixedTasks(c, env, signal);
  const TaskIndicators tasks = EvaluateTasks(c, estimates);
  const Envelope envelope = MixEnvelope(c, tasks, env);
  WriteMixedTasksTables(c, tasks, envelope, env.out);
  return Summarise(c, signal, tasks, envelope);
}

}  // namespace repmon::experiments::studies
