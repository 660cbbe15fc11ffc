// The wear test (Ex. 2.1, 2.2, 3.1; Figs. 2, 3): executions of one task at constant temperature
// with rising wear; distance to the first execution, consecutive increments, drift, CUSUM.

#include <cmath>

#include "repmon/experiments/sim_config.hpp"
#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/indicators.hpp"
#include "repmon/monitor/rank_correlation.hpp"
#include "repmon/sim/wear_profile.hpp"
#include "studies.hpp"

namespace repmon::experiments::studies {

nlohmann::ordered_json RunWearTest(JsonObject& config, const StudyEnvironment& env) {
  const CommonConfig common = ParseCommon(config);
  const sim::Task task = LoadStudyTask(config, "task", env);
  const sim::Reference reference(task);
  const long executions = config.Integer("executions", 33);
  const long nominal = config.Integer("nominal_executions", 5);
  if (nominal < 3) config.Fail("nominal_executions", "expected at least 3 (2 increments)");
  if (executions <= nominal)
    config.Fail("executions", "expected more executions than nominal ones");
  const double temperature = config.Number("temperature", 30.0);
  // Wear: zero over the nominal executions, then by default the profile of Eq. 9 (slow, then
  // accelerating, then levelling off, as the paper models a real wear process after Blau, 2009)
  // with its midpoint a third of the way into the remaining executions, so that the run ends
  // with the wear levelled off; "final_wear" asks for a linear ramp instead.
  const bool linear = config.Has("final_wear");
  if (linear && config.Has("wear_profile"))
    config.Fail("final_wear", "give either final_wear (a linear ramp) or wear_profile, not both");
  const double final_wear = linear ? config.Number("final_wear", 50.0) : 0.0;
  if (!(final_wear >= 0.0)) config.Fail("final_wear", "expected a value >= 0");
  const double midpoint = static_cast<double>(nominal + (executions - nominal) / 3);
  const sim::WearProfile profile =
      linear ? sim::WearProfile{}
             : ParseWearProfile(config.Object("wear_profile"),
                                sim::WearProfile{0.0, 50.0, midpoint, 1.0});
  const double kappa = config.Number("kappa", 3.0);
  const MonitoredSignal signal = ParseMonitoredSignal(config, common);
  config.RejectUnknownKeys();
  if (env.validate_only) return {};

  std::vector<double> wear(static_cast<std::size_t>(executions));
  std::vector<Job> jobs;
  for (long j = 0; j < executions; ++j) {
    const double ramp = final_wear * static_cast<double>(j - nominal + 1) /
                        static_cast<double>(executions - nominal);
    wear[static_cast<std::size_t>(j)] =
        j < nominal ? 0.0 : (linear ? ramp : profile(static_cast<double>(j)));
    Job job{&common.setup, &task, &reference, {}};
    job.conditions = {temperature, sim::Vector2::Zero(), ExecutionSeedOf(common.seed, jobs.size())};
    job.conditions.wear(common.joint - 1) = wear[static_cast<std::size_t>(j)];
    jobs.push_back(job);
  }
  const sim::Execution pilot =
      SimulateOne(env, common.setup, task, reference,
                  {temperature, sim::Vector2::Zero(), sim::DeriveSeed(common.seed, 999999)});
  const monitor::Grid grid = PilotGrid(signal(pilot), common.grid_padding, common.grid_size);
  std::vector<monitor::DensityEstimate> estimates(jobs.size());
  const std::size_t last = jobs.size() - 1;
  std::vector<Eigen::VectorXd> kept_torque(3);  // executions 0, 1 and the last, for Fig. 2
  Eigen::VectorXd time;
  RunJobs(jobs, env, [&](std::size_t j, const sim::Execution& e) {
    const Eigen::VectorXd tau = MonitoredTorque(e, common.joint);
    estimates[j] = monitor::EstimateDensity(signal(e), grid, common.density);
    if (j == 0) time = e.time;
    if (j == 0 || j == 1 || j == last) kept_torque[j == last ? 2 : j] = tau;
  });
  const Eigen::VectorXd distance = monitor::DistanceToReference(estimates);
  const Eigen::VectorXd increments = monitor::ConsecutiveIncrements(estimates);
  const monitor::Drift drift = monitor::DriftFromNominal(increments, nominal - 1, kappa);
  const monitor::CusumResult cusum = monitor::RunCusum(increments, drift.Value());

  std::vector<std::vector<double>> rows;
  nlohmann::ordered_json increments_json = nlohmann::ordered_json::array();
  nlohmann::ordered_json cusum_json = nlohmann::ordered_json::array();
  for (long j = 0; j < executions; ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    const double increment = j == 0 ? std::nan("") : increments(i - 1);
    const double statistic = j == 0 ? 0.0 : cusum.statistic(i - 1);
    rows.push_back({static_cast<double>(j), wear[static_cast<std::size_t>(j)], distance(i),
                    increment, statistic});
    increments_json.push_back(j == 0 ? nlohmann::ordered_json(nullptr)
                                     : nlohmann::ordered_json(increment));
    cusum_json.push_back(statistic);
  }
  WriteTable(env.out / "indicators.csv", "execution,wear,distance_to_reference,increment,cusum",
             rows);
  std::vector<std::vector<double>> density_rows;
  for (Eigen::Index g = 0; g < grid.size; ++g) {
    density_rows.push_back({grid.Point(g), estimates[0].density(g), estimates[1].density(g),
                            estimates[last].density(g)});
  }
  WriteTable(env.out / "densities.csv",
             std::string(signal.weighted ? "weighted_torque" : "torque") + ",first,second,last",
             density_rows);
  std::vector<std::vector<double>> torque_rows;
  for (Eigen::Index r = 0; r < time.size(); ++r) {
    torque_rows.push_back({time(r), kept_torque[0](r), kept_torque[1](r), kept_torque[2](r)});
  }
  WriteTable(env.out / "torques.csv", "t,first,second,last", torque_rows);
  std::vector<std::vector<double>> friction_rows;
  const auto& friction = common.setup.model.friction[common.joint - 1];
  for (long j = 0; j < executions; ++j) {
    for (int v = 0; v <= 80; v += 2) {
      friction_rows.push_back(
          {static_cast<double>(j), static_cast<double>(v),
           sim::Friction(friction, v, 0.3, temperature, wear[static_cast<std::size_t>(j)])});
    }
  }
  WriteTable(env.out / "friction_curves.csv", "execution,speed,friction", friction_rows);

  nlohmann::ordered_json summary;
  summary["study"] = "wear-test";
  summary["data"] = signal.weighted ? "weighted" : "raw";
  summary["wear"] = wear;
  summary["distance_to_reference"] = ToJson(distance);
  // Does the distance follow the wear monotonically? (null when the wear is constant)
  const double spearman = monitor::SpearmanCorrelation(
      Eigen::Map<const Eigen::VectorXd>(wear.data(), static_cast<Eigen::Index>(wear.size())),
      distance);
  summary["spearman_wear_distance"] =
      std::isfinite(spearman) ? nlohmann::ordered_json(spearman) : nlohmann::ordered_json(nullptr);
  summary["increments"] = increments_json;
  summary["drift"] = {{"value", drift.Value()},
                      {"mean", drift.mean},
                      {"standard_deviation", drift.standard_deviation},
                      {"kappa", drift.kappa},
                      {"nominal_increments", nominal - 1}};
  summary["cusum"] = cusum_json;
  return summary;
}

}  // namespace repmon::experiments::studies
