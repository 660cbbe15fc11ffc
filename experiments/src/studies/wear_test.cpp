// The wear test (Ex. 2.1, 2.2, 3.1; Figs. 2, 3): executions of one task at constant temperature
// with rising wear; distance to the first execution, consecutive increments, drift, CUSUM.

#include <array>
#include <cmath>

#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/indicators.hpp"
#include "repmon/monitor/rank_correlation.hpp"
#include "studies.hpp"

namespace repmon::experiments::studies {
namespace {

/// What the executions leave behind: each one's estimate, and the torque of three for Fig. 2.
struct WearTestRuns {
  std::vector<double> wear;
  monitor::Grid grid;
  std::vector<monitor::DensityEstimate> estimates;
  std::array<Eigen::VectorXd, 3> kept_torque;  ///< executions 0, 1 and the last
  Eigen::VectorXd time;
};

/// The indicators of Sec. 2-3 over the estimates.
struct WearTestIndicators {
  Eigen::VectorXd distance;
  Eigen::VectorXd increments;
  monitor::Drift drift;
  monitor::CusumResult cusum;
  double spearman = 0.0;  ///< wear against distance; NaN when the wear is constant
};

WearTestRuns SimulateWearTest(const WearTestConfig& c, const StudyEnvironment& env,
                              const MonitoredSignal& signal) {
  const sim::Reference reference(c.task.task);
  WearTestRuns runs;
  std::vector<Job> jobs;
  for (long j = 0; j < c.executions; ++j) {
    runs.wear.push_back(c.WearOf(j));
    jobs.push_back(
        PlannedJob(c.common, c.task.task, reference, jobs.size(), c.temperature, runs.wear.back()));
  }
  const sim::Execution pilot = SimulatePilot(env, c.common, c.task.task, reference, c.temperature);
  runs.grid = PilotGrid(signal(pilot), c.common.density);
  runs.estimates.resize(jobs.size());
  const std::size_t last = jobs.size() - 1;
  RunJobs(jobs, env, [&](std::size_t j, const sim::Execution& e) {
    runs.estimates[j] = monitor::EstimateDensity(signal(e), runs.grid, c.common.density.options);
    if (j == 0) runs.time = e.time;
    if (j == 0 || j == 1 || j == last) {
      runs.kept_torque[j == last ? 2 : j] = MonitoredTorque(e, c.common.monitored_joint);
    }
  });
  return runs;
}

WearTestIndicators Evaluate(const WearTestConfig& c, const WearTestRuns& runs) {
  WearTestIndicators r;
  r.distance = monitor::DistanceToReference(runs.estimates);
  r.increments = monitor::ConsecutiveIncrements(runs.estimates);
  r.drift = monitor::DriftFromNominal(r.increments, c.nominal_executions - 1, c.kappa);
  r.cusum = monitor::RunCusum(r.increments, r.drift.Value());
  r.spearman = monitor::SpearmanCorrelation(
      Eigen::Map<const Eigen::VectorXd>(runs.wear.data(),
                                        static_cast<Eigen::Index>(runs.wear.size())),
      r.distance);
  return r;
}

void WriteWearTestTables(const WearTestConfig& c, const MonitoredSignal& signal,
                         const WearTestRuns& runs, const WearTestIndicators& r,
                         const std::filesystem::path& out) {
  std::vector<std::vector<double>> rows;
  for (long j = 0; j < c.executions; ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    rows.push_back({static_cast<double>(j), runs.wear[static_cast<std::size_t>(j)], r.distance(i),
                    j == 0 ? std::nan("") : r.increments(i - 1),
                    j == 0 ? 0.0 : r.cusum.statistic(i - 1)});
  }
  WriteTable(out / "indicators.csv", "execution,wear,distance_to_reference,increment,cusum", rows);
  const std::size_t last = runs.estimates.size() - 1;
  rows.clear();
  for (Eigen::Index g = 0; g < runs.grid.size; ++g) {
    rows.push_back({runs.grid.Point(g), runs.estimates[0].density(g), runs.estimates[1].density(g),
                    runs.estimates[last].density(g)});
  }
  WriteTable(out / "densities.csv",
             std::string(signal.weighted ? "weighted_torque" : "torque") + ",first,second,last",
             rows);
  rows.clear();
  for (Eigen::Index t = 0; t < runs.time.size(); ++t) {
    rows.push_back(
        {runs.time(t), runs.kept_torque[0](t), runs.kept_torque[1](t), runs.kept_torque[2](t)});
  }
  WriteTable(out / "torques.csv", "t,first,second,last", rows);
  rows.clear();
  const auto& friction = c.common.simulation.setup.model.friction[c.common.monitored_joint - 1];
  for (long j = 0; j < c.executions; ++j) {
    for (int v = 0; v <= 80; v += 2) {
      rows.push_back(
          {static_cast<double>(j), static_cast<double>(v),
           sim::Friction(friction, v, 0.3, c.temperature, runs.wear[static_cast<std::size_t>(j)])});
    }
  }
  WriteTable(out / "friction_curves.csv", "execution,speed,friction", rows);
}

StudyOutcome Summarise(const WearTestConfig& c, const MonitoredSignal& signal,
                       const WearTestRuns& runs, const WearTestIndicators& r) {
  nlohmann::ordered_json increments = nlohmann::ordered_json::array({nullptr});
  nlohmann::ordered_json cusum = nlohmann::ordered_json::array({0.0});
  for (Eigen::Index k = 0; k < r.increments.size(); ++k) {
    increments.push_back(r.increments(k));
    cusum.push_back(r.cusum.statistic(k));
  }
  StudyOutcome outcome;
  nlohmann::ordered_json& s = outcome.summary;
  s["study"] = "wear-test";
  s["data"] = signal.Name();
  s["wear"] = runs.wear;
  s["distance_to_reference"] = ToJson(r.distance);
  s["spearman_wear_distance"] = std::isfinite(r.spearman) ? nlohmann::ordered_json(r.spearman)
                                                          : nlohmann::ordered_json(nullptr);
  s["increments"] = increments;
  s["drift"] = {{"value", r.drift.Value()},
                {"mean", r.drift.mean},
                {"standard_deviation", r.drift.standard_deviation},
                {"kappa", r.drift.kappa},
                {"nominal_increments", c.nominal_executions - 1}};
  s["cusum"] = cusum;
  // The CUSUM starts at g_0 = 0 and there is at least one increment (executions > nominal >= 3).
  const Eigen::VectorXd& g = r.cusum.statistic;
  outcome.figures = {{"drift", r.drift.Value()},
                     {"distance_last", r.distance(r.distance.size() - 1)},
                     {"cusum_last", g(g.size() - 1)},
                     {"cusum_max", std::max(0.0, g.maxCoeff())},
                     {"spearman_wear_distance", r.spearman}};
  return outcome;
}

}  // namespace

StudyOutcome RunWearTest(const WearTestConfig& c, const StudyEnvironment& env) {
  CheckPlannedWork(static_cast<double>(c.executions),
                   8.0 * static_cast<double>(c.common.density.grid_size), env,
                   "/executions, /density/grid_size");
  const MonitoredSignal signal = SignalOf(c.data, c.common);
  const WearTestRuns runs = SimulateWearTest(c, env, signal);
  const WearTestIndicators indicators = Evaluate(c, runs);
  WriteWearTestTables(c, signal, runs, indicators, env.out);
  return Summarise(c, signal, runs, indicators);
}

}  // namespace repmon::experiments::studies
