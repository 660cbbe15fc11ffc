// The mixed-tasks study (Ex. 3.2, Fig. 4): three tasks under the wear profile of Eq. 9, a drift
// per task from its fault-free runs, and the envelope of the CUSUM over random mixes of the
// tasks' increments.

#include "repmon/experiments/sim_config.hpp"
#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/indicators.hpp"
#include "repmon/sim/random.hpp"
#include "repmon/sim/wear_profile.hpp"
#include "studies.hpp"

namespace repmon::experiments::studies {

nlohmann::ordered_json RunMixedTasks(JsonObject& config, const StudyEnvironment& env) {
  const CommonConfig common = ParseCommon(config);
  std::vector<sim::Task> tasks;
  const nlohmann::json& task_list = config.Raw("tasks");
  if (!task_list.is_array() || task_list.size() < 2) {
    config.Fail("tasks", "expected an array of at least 2 task files");
  }
  for (std::size_t k = 0; k < task_list.size(); ++k) {
    if (!task_list[k].is_string())
      config.Fail("tasks/" + std::to_string(k), "expected a file name");
    std::filesystem::path path = task_list[k].get<std::string>();
    if (path.is_relative()) path = env.config_dir / path;
    tasks.push_back(LoadTask(path));
  }
  std::vector<sim::Reference> references;
  for (const auto& t : tasks) references.emplace_back(t);
  const long executions = config.Integer("executions_per_task", 150);
  // Fault-free runs per task for its drift. Ten were too few: they put pick-and-place's
  // nu = mu + 3 sigma at 0.0025 where 20 and 30 runs agree on 0.0032, and the envelope then
  // strayed above 0 before the transition in 2 of 5 seeds (none of 5 with 30).
  const long nominal_runs = config.Integer("nominal_runs", 30);
  if (nominal_runs < 3) config.Fail("nominal_runs", "expected at least 3");
  if (executions < 2) config.Fail("executions_per_task", "expected at least 2");
  const long mixes = config.Integer("mixes", 10000);
  if (mixes < 1) config.Fail("mixes", "expected at least 1");
  const double kappa = config.Number("kappa", 3.0);
  const double temperature = config.Number("temperature", 30.0);
  const sim::WearProfile profile =
      ParseWearProfile(config.Object("wear_profile"), sim::WearProfile{});
  const MonitoredSignal signal = ParseMonitoredSignal(config, common);
  config.RejectUnknownKeys();
  if (env.validate_only) return {};

  // Plan per task: its nominal (fault-free) runs, then its executions under the wear profile.
  std::vector<Job> jobs;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    for (long j = 0; j < nominal_runs + executions; ++j) {
      Job job{&common.setup, &tasks[t], &references[t], {}};
      const double wear = j < nominal_runs ? 0.0 : profile(static_cast<double>(j - nominal_runs));
      job.conditions = {temperature, sim::Vector2::Zero(),
                        ExecutionSeedOf(common.seed, jobs.size())};
      job.conditions.wear(common.joint - 1) = wear;
      jobs.push_back(job);
    }
  }
  std::vector<monitor::Grid> grids;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const sim::Execution pilot =
        SimulateOne(env, common.setup, tasks[t], references[t],
                    {temperature, sim::Vector2::Zero(), sim::DeriveSeed(common.seed, 999999 + t)});
    grids.push_back(PilotGrid(signal(pilot), common.grid_padding, common.grid_size));
  }
  const std::size_t per_task = static_cast<std::size_t>(nominal_runs + executions);
  std::vector<monitor::DensityEstimate> estimates(jobs.size());
  RunJobs(jobs, env, [&](std::size_t j, const sim::Execution& e) {
    estimates[j] = monitor::EstimateDensity(signal(e), grids[j / per_task], common.density);
  });

  // Per task: drift from the increments of its nominal runs, increments of its profile runs.
  std::vector<double> drifts;
  std::vector<Eigen::VectorXd> increments;
  nlohmann::ordered_json drift_json = nlohmann::ordered_json::object();
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const auto begin = estimates.begin() + static_cast<std::ptrdiff_t>(t * per_task);
    const std::vector<monitor::DensityEstimate> nominal(begin, begin + nominal_runs);
    const std::vector<monitor::DensityEstimate> profiled(
        begin + nominal_runs, begin + static_cast<std::ptrdiff_t>(per_task));
    const Eigen::VectorXd nominal_increments = monitor::ConsecutiveIncrements(nominal);
    const monitor::Drift drift =
        monitor::DriftFromNominal(nominal_increments, nominal_increments.size(), kappa);
    drifts.push_back(drift.Value());
    increments.push_back(monitor::ConsecutiveIncrements(profiled));
    drift_json[tasks[t].name] = {{"value", drift.Value()},
                                 {"mean", drift.mean},
                                 {"standard_deviation", drift.standard_deviation}};
  }
  // Random mixes: at each index the increment of a task drawn uniformly, with that task's drift.
  const Eigen::Index steps = executions - 1;
  Eigen::VectorXd low = Eigen::VectorXd::Constant(steps, INFINITY);
  Eigen::VectorXd high = Eigen::VectorXd::Constant(steps, -INFINITY);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(steps);
  sim::RandomStream draws(sim::DeriveSeed(common.seed, 777777));
  Eigen::VectorXd mixed(steps), drift_per_step(steps);
  for (long m = 0; m < mixes; ++m) {
    for (Eigen::Index j = 0; j < steps; ++j) {
      const auto t = static_cast<std::size_t>(draws.NextBits() % tasks.size());
      mixed(j) = increments[t](j);
      drift_per_step(j) = drifts[t];
    }
    const monitor::CusumResult cusum = monitor::RunCusum(mixed, drift_per_step);
    low = low.cwiseMin(cusum.statistic);
    high = high.cwiseMax(cusum.statistic);
    mean += cusum.statistic / static_cast<double>(mixes);
  }
  std::vector<std::vector<double>> rows;
  nlohmann::ordered_json wear_json = nlohmann::ordered_json::array();
  for (Eigen::Index j = 0; j < steps; ++j) {
    const double wear = profile(static_cast<double>(j + 1));
    rows.push_back({static_cast<double>(j + 1), wear, low(j), high(j), mean(j)});
    wear_json.push_back(wear);
  }
  WriteTable(env.out / "envelope.csv", "execution,wear,envelope_min,envelope_max,mean", rows);
  std::vector<std::vector<double>> increment_rows;
  for (Eigen::Index j = 0; j < steps; ++j) {
    std::vector<double> row = {static_cast<double>(j + 1)};
    for (const auto& inc : increments) row.push_back(inc(j));
    increment_rows.push_back(row);
  }
  std::string header = "execution";
  for (const auto& t : tasks) header += "," + t.name;
  WriteTable(env.out / "increments.csv", header, increment_rows);

  nlohmann::ordered_json summary;
  summary["study"] = "mixed-tasks";
  summary["data"] = signal.weighted ? "weighted" : "raw";
  summary["mixes"] = mixes;
  summary["wear"] = wear_json;
  summary["envelope_min"] = ToJson(low);
  summary["envelope_max"] = ToJson(high);
  summary["drift_per_task"] = drift_json;
  return summary;
}

}  // namespace repmon::experiments::studies
