// pd-temperature and pd-wear (the paper's Fig. 6): Pd at a fixed Pf for raw and weighted torque,
// fault-free class w = 0 against faulty class w = wc, temperatures T ~ U[T0, T0 + dT].

#include <cmath>

#include "repmon/experiments/parallel.hpp"
#include "repmon/monitor/detection.hpp"
#include "repmon/sim/random.hpp"
#include "studies.hpp"

namespace repmon::experiments::studies {

nlohmann::ordered_json RunDetectionSweep(JsonObject& config, const StudyEnvironment& env,
                                         bool over_temperature) {
  const CommonConfig common = ParseCommon(config);
  const sim::Task task = LoadStudyTask(config, "task", env);
  const sim::Reference reference(task);
  const long runs = config.Integer("runs_per_class", 100);
  if (runs < 2) config.Fail("runs_per_class", "expected at least 2 runs per class");
  const double pf = config.Number("pf", 0.01);
  if (!(pf > 0.0 && pf < 1.0)) config.Fail("pf", "expected a probability in (0, 1)");
  const double confidence = config.Number("confidence", 0.95);
  if (!(confidence > 0.0 && confidence < 1.0))
    config.Fail("confidence", "expected a value in (0, 1)");
  const double t_low = config.Number("temperature_low", 30.0);
  std::vector<double> delta_t;
  std::vector<double> wear;
  if (over_temperature) {
    delta_t = config.NumberArray("delta_t", {0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50});
    wear = std::vector<double>(delta_t.size(), config.Number("fault_wear", 35.0));
  } else {
    wear = config.NumberArray("fault_wear", {5, 10, 15, 20, 25, 30, 35, 40, 45, 50});
    delta_t = std::vector<double>(wear.size(), config.Number("delta_t", 25.0));
  }
  const std::string swept = over_temperature ? "delta_t" : "fault_wear";
  if (delta_t.empty()) config.Fail(swept, "expected at least one value");
  for (std::size_t p = 0; p < delta_t.size(); ++p) {
    if (!(delta_t[p] >= 0.0)) config.Fail("delta_t", "expected values >= 0");
    if (!(wear[p] >= 0.0)) config.Fail("fault_wear", "expected values >= 0");
  }

  config.RejectUnknownKeys();
  if (env.validate_only) return {};

  // Plan: for each point, runs fault-free then runs faulty executions; seeds by job index.
  std::vector<Job> jobs;
  for (std::size_t p = 0; p < delta_t.size(); ++p) {
    for (long c = 0; c < 2 * runs; ++c) {
      Job job{&common.setup, &task, &reference, {}};
      job.conditions.seed = ExecutionSeedOf(common.seed, jobs.size());
      sim::RandomStream draw(sim::DeriveSeed(job.conditions.seed, 100));
      job.conditions.temperature = t_low + delta_t[p] * draw.Uniform();
      job.conditions.wear = sim::Vector2::Zero();
      job.conditions.wear(common.joint - 1) = c < runs ? 0.0 : wear[p];
      jobs.push_back(job);
    }
  }
  // Grids from a pilot execution at the middle of the widest temperature range, no wear.
  const double max_dt = *std::max_element(delta_t.begin(), delta_t.end());
  const sim::Execution pilot = SimulateOne(
      env, common.setup, task, reference,
      {t_low + max_dt / 2.0, sim::Vector2::Zero(), sim::DeriveSeed(common.seed, 999999)});
  const monitor::Grid raw_grid =
      PilotGrid(MonitoredTorque(pilot, common.joint), common.grid_padding, common.grid_size);
  const monitor::Grid weighted_grid = PilotGrid(
      WeightedTorque(pilot, common.joint, common.weighting), common.grid_padding, common.grid_size);

  std::vector<monitor::DensityEstimate> raw(jobs.size());
  std::vector<monitor::DensityEstimate> weighted(jobs.size());
  RunJobs(jobs, env, [&](std::size_t j, const sim::Execution& e) {
    raw[j] = monitor::EstimateDensity(MonitoredTorque(e, common.joint), raw_grid, common.density);
    weighted[j] = monitor::EstimateDensity(WeightedTorque(e, common.joint, common.weighting),
                                           weighted_grid, common.density);
  });

  monitor::DetectionOptions detection;
  detection.false_alarm_probability = pf;
  detection.confidence_level = confidence;
  nlohmann::ordered_json pd_raw = nlohmann::ordered_json::array();
  nlohmann::ordered_json pd_weighted = nlohmann::ordered_json::array();
  std::vector<std::vector<double>> rows;
  std::vector<std::vector<double>> roc_rows;
  // Each point's detection performance, raw and weighted, on the study's threads: the pairwise
  // distances (about 20,000 per evaluation at 100 runs per class) would otherwise be the serial
  // part that keeps two threads from halving the time. Entry 2p is point p raw, 2p + 1 weighted.
  std::vector<monitor::DetectionPerformance> performance(2 * delta_t.size());
  ParallelFor(static_cast<long>(performance.size()), env.threads, [&](long e) {
    const auto p = static_cast<std::size_t>(e / 2);
    const std::vector<monitor::DensityEstimate>& all = e % 2 == 0 ? raw : weighted;
    const auto begin =
        all.begin() + static_cast<std::ptrdiff_t>(p * static_cast<std::size_t>(2 * runs));
    const std::vector<monitor::DensityEstimate> c0(begin, begin + runs);
    const std::vector<monitor::DensityEstimate> c1(begin + runs, begin + 2 * runs);
    const monitor::PairDistances pairs = monitor::ComputePairDistances(c0, c1);
    performance[static_cast<std::size_t>(e)] =
        monitor::EvaluateDetection(pairs.same_class, pairs.cross_class, detection);
  });
  for (std::size_t p = 0; p < delta_t.size(); ++p) {
    const monitor::DetectionPerformance& r = performance[2 * p];
    const monitor::DetectionPerformance& w = performance[2 * p + 1];
    pd_raw.push_back({{"pd", r.detection_probability},
                      {"lower", r.pd_lower},
                      {"upper", r.pd_upper},
                      {"auc", r.auc},
                      {"threshold", r.threshold}});
    pd_weighted.push_back({{"pd", w.detection_probability},
                           {"lower", w.pd_lower},
                           {"upper", w.pd_upper},
                           {"auc", w.auc},
                           {"threshold", w.threshold}});
    rows.push_back({delta_t[p], wear[p], r.detection_probability, r.pd_lower, r.pd_upper, r.auc,
                    w.detection_probability, w.pd_lower, w.pd_upper, w.auc});
    for (Eigen::Index k = 0; k < r.roc_pf.size(); ++k) {
      roc_rows.push_back({delta_t[p], wear[p], 0.0, r.roc_pf(k), r.roc_pd(k)});
      roc_rows.push_back({delta_t[p], wear[p], 1.0, w.roc_pf(k), w.roc_pd(k)});
    }
  }
  WriteTable(env.out / "pd.csv",
             "delta_t,fault_wear,pd_raw,pd_raw_lower,pd_raw_upper,auc_raw,pd_weighted,"
             "pd_weighted_lower,pd_weighted_upper,auc_weighted",
             rows);
  WriteTable(env.out / "roc.csv", "delta_t,fault_wear,weighted,pf,pd", roc_rows);

  nlohmann::ordered_json summary;
  summary["study"] = over_temperature ? "pd-temperature" : "pd-wear";
  summary["pf"] = pf;
  summary["runs_per_class"] = runs;
  summary["delta_t"] =
      over_temperature ? nlohmann::ordered_json(delta_t) : nlohmann::ordered_json(delta_t.front());
  summary["wear"] =
      over_temperature ? nlohmann::ordered_json(wear.front()) : nlohmann::ordered_json(wear);
  summary["pd_raw"] = pd_raw;
  summary["pd_weighted"] = pd_weighted;
  return summary;
}

}  // namespace repmon::experiments::studies
