// pd-temperature and pd-wear (the paper's Fig. 6): Pd at a fixed Pf for raw and weighted torque,
// fault-free class w = 0 against faulty class w = wc, temperatures T ~ U[T0, T0 + dT].

#include <algorithm>
#include <span>

#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/parallel.hpp"
#include "repmon/monitor/detection.hpp"
#include "studies.hpp"

namespace repmon::experiments::studies {
namespace {

/// Every execution's estimate, raw and weighted, in plan order: per point, the fault-free runs
/// then the faulty ones.
struct DetectionRuns {
  std::vector<monitor::DensityEstimate> raw, weighted;
};

/// Per point: the raw and the weighted detection performance.
struct PointPerformance {
  monitor::DetectionPerformance raw, weighted;
};

DetectionRuns SimulateDetection(const DetectionConfig& c, const StudyEnvironment& env) {
  const sim::Task& task = c.design.task.task;
  const sim::Reference reference(task);
  const auto points = c.Points();
  // Plan: for each point, runs fault-free then runs faulty executions; seeds by job index.
  std::vector<Job> jobs;
  std::size_t next_index = 0;
  for (const auto& [delta_t, wear] : points) {
    const std::vector<Job> point =
        TwoClassJobs(c.common, c.design, task, reference, delta_t, wear, next_index);
    jobs.insert(jobs.end(), point.begin(), point.end());
  }
  // Grids from a pilot execution at the middle of the widest temperature range, no wear.
  double max_dt = 0.0;
  for (const auto& point : points) max_dt = std::max(max_dt, point.first);
  const CommonConfig& common = c.common;
  const sim::Execution pilot =
      SimulatePilot(env, common, task, reference, c.design.temperature_low + max_dt / 2.0);
  const monitor::Grid raw_grid =
      PilotGrid(MonitoredTorque(pilot, common.monitored_joint), common.density);
  const monitor::Grid weighted_grid =
      PilotGrid(WeightedTorque(pilot, common.monitored_joint, common.weighting), common.density);
  DetectionRuns runs{std::vector<monitor::DensityEstimate>(jobs.size()),
                     std::vector<monitor::DensityEstimate>(jobs.size())};
  const monitor::DensityOptions& options = common.density.options;
  RunJobs(jobs, env, [&](std::size_t j, const sim::Execution& e) {
    runs.raw[j] =
        monitor::EstimateDensity(MonitoredTorque(e, common.monitored_joint), raw_grid, options);
    runs.weighted[j] = monitor::EstimateDensity(
        WeightedTorque(e, common.monitored_joint, common.weighting), weighted_grid, options);
  });
  return runs;
}

/// Each point's detection performance, raw and weighted, on the study's threads: the pairwise
/// distances (about 20,000 per evaluation at 100 runs per class) would otherwise be the serial
/// part that keeps two threads from halving the time.
std::vector<PointPerformance> Evaluate(const DetectionConfig& c, const DetectionRuns& runs,
                                       const StudyEnvironment& env) {
  const monitor::DetectionOptions detection = DetectionOptionsOf(c.pf, c.confidence);
  const auto per_class = static_cast<std::size_t>(c.design.runs_per_class);
  std::vector<PointPerformance> performance(c.Points().size());
  // Task 2p is point p raw, 2p + 1 weighted.
  ParallelFor(static_cast<long>(2 * performance.size()), env.threads, [&](long e) {
    const auto p = static_cast<std::size_t>(e / 2);
    const std::span<const monitor::DensityEstimate> all(e % 2 == 0 ? runs.raw : runs.weighted);
    const auto point = all.subspan(2 * p * per_class, 2 * per_class);
    const monitor::PairDistances pairs = monitor::ComputePairDistances(
        point.first(per_class), point.subspan(per_class), monitor::Metric::kHellinger, env.stop);
    (e % 2 == 0 ? performance[p].raw : performance[p].weighted) =
        monitor::EvaluateDetection(pairs.same_class, pairs.cross_class, detection);
  });
  return performance;
}

void WriteDetectionTables(const DetectionConfig& c, std::span<const PointPerformance> performance,
                          const std::filesystem::path& out) {
  const auto points = c.Points();
  std::vector<std::vector<double>> rows, roc_rows;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const auto& [dt, wear] = points[p];
    const monitor::DetectionPerformance& r = performance[p].raw;
    const monitor::DetectionPerformance& w = performance[p].weighted;
    rows.push_back({dt, wear, r.detection_probability, r.pd_lower, r.pd_upper, r.auc,
                    w.detection_probability, w.pd_lower, w.pd_upper, w.auc});
    for (Eigen::Index k = 0; k < r.roc_pf.size(); ++k) {
      roc_rows.push_back({dt, wear, 0.0, r.roc_pf(k), r.roc_pd(k)});
      roc_rows.push_back({dt, wear, 1.0, w.roc_pf(k), w.roc_pd(k)});
    }
  }
  WriteTable(out / "pd.csv",
             "delta_t,fault_wear,pd_raw,pd_raw_lower,pd_raw_upper,auc_raw,pd_weighted,"
             "pd_weighted_lower,pd_weighted_upper,auc_weighted",
             rows);
  WriteTable(out / "roc.csv", "delta_t,fault_wear,weighted,pf,pd", roc_rows);
}

nlohmann::ordered_json PerformanceJson(const monitor::DetectionPerformance& d) {
  nlohmann::ordered_json point = PointPerformanceJson(d);
  point["threshold"] = d.threshold;
  return point;
}

/// Pd and AUC per point; with several points the point's value is in the name ("pd_raw@dt=25").
KeyFigures DetectionFigures(const DetectionConfig& c,
                            std::span<const PointPerformance> performance) {
  const auto points = c.Points();
  KeyFigures figures;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const double value = c.over_temperature ? points[p].first : points[p].second;
    const std::string suffix =
        points.size() == 1 ? "" : (c.over_temperature ? "@dt=" : "@wc=") + FormatNumber(value);
    figures.push_back({"pd_raw" + suffix, performance[p].raw.detection_probability});
    figures.push_back({"pd_weighted" + suffix, performance[p].weighted.detection_probability});
    figures.push_back({"auc_raw" + suffix, performance[p].raw.auc});
    figures.push_back({"auc_weighted" + suffix, performance[p].weighted.auc});
  }
  return figures;
}

StudyOutcome Summarise(const DetectionConfig& c, std::span<const PointPerformance> performance) {
  nlohmann::ordered_json pd_raw = nlohmann::ordered_json::array();
  nlohmann::ordered_json pd_weighted = nlohmann::ordered_json::array();
  for (const PointPerformance& p : performance) {
    pd_raw.push_back(PerformanceJson(p.raw));
    pd_weighted.push_back(PerformanceJson(p.weighted));
  }
  StudyOutcome outcome;
  nlohmann::ordered_json& s = outcome.summary;
  s["study"] = c.over_temperature ? "pd-temperature" : "pd-wear";
  s["pf"] = c.pf;
  s["runs_per_class"] = c.design.runs_per_class;
  s["delta_t"] = c.over_temperature ? nlohmann::ordered_json(c.delta_t_points)
                                    : nlohmann::ordered_json(c.delta_t);
  s["wear"] = c.over_temperature ? nlohmann::ordered_json(c.fault_wear)
                                 : nlohmann::ordered_json(c.fault_wear_points);
  s["pd_raw"] = pd_raw;
  s["pd_weighted"] = pd_weighted;
  outcome.figures = DetectionFigures(c, performance);
  return outcome;
}

}  // namespace

StudyOutcome RunDetectionSweep(const DetectionConfig& c, const StudyEnvironment& env) {
  // Two estimates (raw, weighted) per execution.
  CheckPlannedWork(
      2.0 * static_cast<double>(c.design.runs_per_class) * static_cast<double>(c.Points().size()),
      16.0 * static_cast<double>(c.common.density.grid_size), env,
      c.over_temperature ? "/runs_per_class, /delta_t, /density/grid_size"
                         : "/runs_per_class, /fault_wear, /density/grid_size");
  const DetectionRuns runs = SimulateDetection(c, env);
  const std::vector<PointPerformance> performance = Evaluate(c, runs, env);
  WriteDetectionTables(c, performance, env.out);
  return Summarise(c, performance);
}

}  // namespace repmon::experiments::studies
