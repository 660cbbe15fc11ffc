// benchmark: the paper's "should also be bench marked to existing methods" measured. On both
// Fig. 6 designs (the same executions for every detector), Pd at a fixed Pf and the AUC of:
// every distance between density estimates, on raw and on weighted torque; distances between the
// samples themselves (Wasserstein-1, Kolmogorov-Smirnov, energy), which need no bandwidth; and
// classical features of the raw torque (mean, RMS, standard deviation, kurtosis) and its mean in
// speed bins, a coarse friction curve compared by a Mahalanobis distance under the fault-free
// class's covariance; and a model-based baseline, the parameters of a static friction curve
// fitted to the samples at near-constant speed, compared the same way.

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <numeric>

#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/parallel.hpp"
#include "repmon/monitor/detection.hpp"
#include "repmon/monitor/features.hpp"
#include "repmon/monitor/friction_fit.hpp"
#include "repmon/monitor/sample_distance.hpp"
#include "studies.hpp"

namespace repmon::experiments::studies {
namespace {

constexpr std::array<monitor::Metric, 7> kDensityMetrics = {
    monitor::Metric::kHellinger,        monitor::Metric::kKullbackLeibler,
    monitor::Metric::kJensenShannon,    monitor::Metric::kTotalVariation,
    monitor::Metric::kBhattacharyya,    monitor::Metric::kWasserstein,
    monitor::Metric::kKolmogorovSmirnov};

/// What one execution keeps for every detector.
struct ExecutionFeatures {
  monitor::DensityEstimate raw, weighted;       ///< on the pilot's grids
  Eigen::VectorXd raw_sorted, weighted_sorted;  ///< the samples, for the sample distances
  monitor::SignalMoments moments;               ///< of the raw torque
  Eigen::VectorXd binned;                       ///< raw torque's mean per speed bin
  Eigen::VectorXd friction;  ///< the static friction curve's parameters at the steady samples
};

/// The pilot's grids and speed bins, and the samples the friction fit uses.
struct BenchmarkSetup {
  monitor::Grid raw_grid, weighted_grid;
  monitor::SpeedBins bins;
  std::vector<Eigen::Index> steady_rows;
};

/// Where a motion's acceleration is at most this share of its largest, it counts as steady...
/// (1 % leaves 25 of pick-and-place's 10,750 samples, 10 % 262: its cruise phases are short.)
constexpr double kSteadyAccelerationShare = 0.1;
/// ...when its speed is at least this share of its largest (stops and crawls left out).
constexpr double kSteadySpeedShare = 0.1;

/// The samples at which the reference moves the monitored joint at near-constant speed. There
/// the inertial torque is small and the motor torque is friction plus the load of gravity, the
/// other link and what inertia is left along the path; every execution of the task follows the
/// same reference, so the load repeats and a change of the fitted curve is a change of friction
/// (temperature or wear).
/// The reference, not the measured speed, decides: it is free of noise and known to the
/// controller.
std::vector<Eigen::Index> SteadyRows(const sim::Execution& e, int joint) {
  const Eigen::Index n = e.time.size();
  const Eigen::VectorXd q = e.q_ref.col(joint - 1);
  Eigen::VectorXd speed = Eigen::VectorXd::Zero(n), acceleration = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 1; k + 1 < n; ++k) {
    const double dt = e.time(k + 1) - e.time(k - 1);
    speed(k) = (q(k + 1) - q(k - 1)) / dt;
    acceleration(k) = (q(k + 1) - 2.0 * q(k) + q(k - 1)) / (0.25 * dt * dt);
  }
  const double top_speed = speed.cwiseAbs().maxCoeff();
  const double top_acceleration = acceleration.cwiseAbs().maxCoeff();
  std::vector<Eigen::Index> rows;
  for (Eigen::Index k = 1; k + 1 < n; ++k) {
    if (std::abs(acceleration(k)) <= kSteadyAccelerationShare * top_acceleration &&
        std::abs(speed(k)) >= kSteadySpeedShare * top_speed) {
      rows.push_back(k);
    }
  }
  return rows;
}

Eigen::VectorXd FrictionParameters(const sim::Execution& e, int joint,
                                   const std::vector<Eigen::Index>& rows) {
  const Eigen::VectorXd speed = e.dphi.col(joint - 1)(rows);
  const Eigen::VectorXd torque = e.tau.col(joint - 1)(rows);
  return monitor::FitStaticFriction(speed, torque).Parameters();
}

/// A detector's name, the family it belongs to, and its performance at each point.
struct DetectorResult {
  std::string name;
  std::string family;  ///< "density", "samples", "features" or "model"
  std::vector<monitor::DetectionPerformance> points;
};

BenchmarkSetup SetupFromPilot(const BenchmarkConfig& c, const sim::Execution& pilot) {
  const int joint = c.common.monitored_joint;
  BenchmarkSetup setup{
      PilotGrid(MonitoredTorque(pilot, joint), c.common.density),
      PilotGrid(WeightedTorque(pilot, joint, c.common.weighting), c.common.density),
      {},
      {}};
  setup.bins = PilotSpeedBins(pilot.dphi.col(joint - 1), c.speed_bins);
  setup.steady_rows = SteadyRows(pilot, joint);
  try {
    FrictionParameters(pilot, joint, setup.steady_rows);
  } catch (const InputError& e) {
    throw InputError("the task has too few steady samples for the friction fit (" +
                     std::to_string(setup.steady_rows.size()) + "): " + e.message());
  }
  return setup;
}

ExecutionFeatures Features(const sim::Execution& e, const BenchmarkConfig& c,
                           const BenchmarkSetup& setup) {
  const int joint = c.common.monitored_joint;
  const Eigen::VectorXd raw = MonitoredTorque(e, joint);
  const Eigen::VectorXd weighted = WeightedTorque(e, joint, c.common.weighting);
  const monitor::DensityOptions& options = c.common.density.options;
  return {monitor::EstimateDensity(raw, setup.raw_grid, options),
          monitor::EstimateDensity(weighted, setup.weighted_grid, options),
          monitor::SortedSample(raw),
          monitor::SortedSample(weighted),
          monitor::ComputeMoments(raw),
          monitor::SpeedBinnedMean(raw, e.dphi.col(joint - 1), setup.bins),
          FrictionParameters(e, joint, setup.steady_rows)};
}

using PairDistance = std::function<double(std::size_t, std::size_t)>;

/// A detector evaluated on one point: its pair distances, then Pd, its interval and the AUC.
struct PointTask {
  std::string name;
  std::string family;
  PairDistance distance;
};

/// The scalar and vector feature detectors of one point's runs (class 0 first); the vectors are
/// compared under the fault-free class's covariance.
std::vector<PointTask> FeatureTasks(const std::vector<ExecutionFeatures>& runs,
                                    std::size_t per_class) {
  std::vector<Eigen::VectorXd> nominal_bins, nominal_friction;
  for (std::size_t k = 0; k < per_class; ++k) {
    nominal_bins.push_back(runs[k].binned);
    nominal_friction.push_back(runs[k].friction);
  }
  const auto binned = std::make_shared<monitor::MahalanobisDistance>(nominal_bins);
  const auto friction = std::make_shared<monitor::MahalanobisDistance>(nominal_friction);
  auto moment = [&runs](double monitor::SignalMoments::*field) -> PairDistance {
    return [&runs, field](std::size_t a, std::size_t b) {
      return std::abs(runs[a].moments.*field - runs[b].moments.*field);
    };
  };
  return {{"mean", "features", moment(&monitor::SignalMoments::mean)},
          {"rms", "features", moment(&monitor::SignalMoments::rms)},
          {"sd", "features", moment(&monitor::SignalMoments::standard_deviation)},
          {"kurtosis", "features", moment(&monitor::SignalMoments::kurtosis)},
          {"speed_binned_mean", "features",
           [&runs, binned](std::size_t a, std::size_t b) {
             return (*binned)(runs[a].binned, runs[b].binned);
           }},
          {"friction_fit", "model", [&runs, friction](std::size_t a, std::size_t b) {
             return (*friction)(runs[a].friction, runs[b].friction);
           }}};
}

/// Every detector of the study on one point's runs, in the order of the tables.
std::vector<PointTask> PointTasks(const std::vector<ExecutionFeatures>& runs,
                                  std::size_t per_class) {
  std::vector<PointTask> tasks;
  for (const bool weighted : {false, true}) {
    const std::string data = weighted ? "weighted" : "raw";
    for (const monitor::Metric metric : kDensityMetrics) {
      tasks.push_back({monitor::ToString(metric) + "_" + data, "density",
                       [&runs, weighted, metric](std::size_t a, std::size_t b) {
                         return monitor::Distance(weighted ? runs[a].weighted : runs[a].raw,
                                                  weighted ? runs[b].weighted : runs[b].raw,
                                                  metric);
                       }});
    }
  }
  // The three sample distances come from one pass over a pair, so each data's pass is one task
  // whose other two distances are collected on the way (ComputePairDistances calls in order).
  for (const bool weighted : {false, true}) {
    const std::string data = weighted ? "weighted" : "raw";
    tasks.push_back({"sample_wasserstein_" + data, "samples", {}});
    tasks.push_back({"sample_ks_" + data, "samples", {}});
    tasks.push_back({"sample_energy_" + data, "samples", {}});
  }
  for (PointTask& t : FeatureTasks(runs, per_class)) tasks.push_back(std::move(t));
  return tasks;
}

/// The three sample distances of every pair of one data (raw or weighted), as pair distances.
std::array<monitor::PairDistances, 3> SamplePairs(const std::vector<ExecutionFeatures>& runs,
                                                  std::size_t per_class, bool weighted,
                                                  const std::atomic<bool>* stop) {
  std::vector<double> ks, energy;
  const monitor::PairDistances w1 = monitor::ComputePairDistances(
      per_class, per_class,
      [&](std::size_t a, std::size_t b) {
        const monitor::SampleDistances d =
            monitor::DistancesOfSorted(weighted ? runs[a].weighted_sorted : runs[a].raw_sorted,
                                       weighted ? runs[b].weighted_sorted : runs[b].raw_sorted);
        ks.push_back(d.kolmogorov_smirnov);
        energy.push_back(d.energy);
        return d.wasserstein;
      },
      stop);
  const Eigen::Index same = w1.same_class.size();
  auto split = [same](const std::vector<double>& all) {
    const Eigen::Map<const Eigen::VectorXd> v(all.data(), static_cast<Eigen::Index>(all.size()));
    return monitor::PairDistances{v.head(same), v.tail(v.size() - same)};
  };
  return {w1, split(ks), split(energy)};
}

/// Pd, interval and AUC of every detector on one point, the detectors on the study's threads.
std::vector<monitor::DetectionPerformance> EvaluatePoint(const BenchmarkConfig& c,
                                                         const std::vector<ExecutionFeatures>& runs,
                                                         const std::vector<PointTask>& tasks,
                                                         const StudyEnvironment& env) {
  const monitor::DetectionOptions detection = DetectionOptionsOf(c.pf, c.confidence);
  const std::size_t per_class = runs.size() / 2;
  std::vector<monitor::DetectionPerformance> out(tasks.size());
  ParallelFor(static_cast<long>(tasks.size()), env.threads, [&](long t) {
    const auto k = static_cast<std::size_t>(t);
    if (!tasks[k].distance) {
      // The first task of a sample-distance triple computes the triple.
      if (tasks[k].name.rfind("sample_wasserstein_", 0) != 0) return;
      const bool weighted = tasks[k].name.ends_with("weighted");
      const auto pairs = SamplePairs(runs, per_class, weighted, env.stop);
      for (std::size_t i = 0; i < 3; ++i) {
        out[k + i] =
            monitor::EvaluateDetection(pairs[i].same_class, pairs[i].cross_class, detection);
      }
      return;
    }
    const monitor::PairDistances pairs =
        monitor::ComputePairDistances(per_class, per_class, tasks[k].distance, env.stop);
    out[k] = monitor::EvaluateDetection(pairs.same_class, pairs.cross_class, detection);
  });
  return out;
}

/// Every point of one design, point by point; the results are appended per detector.
void RunDesign(const BenchmarkConfig& c, const std::vector<std::pair<double, double>>& points,
               const BenchmarkSetup& setup, const sim::Task& task, const sim::Reference& reference,
               std::size_t& next_index, const StudyEnvironment& env,
               std::vector<DetectorResult>& results) {
  for (const auto& [delta_t, wear] : points) {
    const std::vector<Job> jobs =
        TwoClassJobs(c.common, c.design, task, reference, delta_t, wear, next_index);
    const StudyEnvironment point_env = PointEnvironment(env, delta_t, wear);
    std::vector<ExecutionFeatures> runs(jobs.size());
    RunJobs(jobs, point_env,
            [&](std::size_t j, const sim::Execution& e) { runs[j] = Features(e, c, setup); });
    const std::vector<PointTask> tasks = PointTasks(runs, jobs.size() / 2);
    const auto performance = EvaluatePoint(c, runs, tasks, point_env);
    if (results.empty()) {
      for (const PointTask& t : tasks) results.push_back({t.name, t.family, {}});
    }
    for (std::size_t k = 0; k < tasks.size(); ++k) results[k].points.push_back(performance[k]);
  }
}

// --- output -----------------------------------------------------------------------------------

void WriteDesignTable(const std::filesystem::path& path,
                      const std::vector<std::pair<double, double>>& points,
                      const std::vector<DetectorResult>& results) {
  std::string text = "delta_t,fault_wear,detector,family,pd,pd_lower,pd_upper,auc\n";
  for (std::size_t p = 0; p < points.size(); ++p) {
    for (const DetectorResult& r : results) {
      const monitor::DetectionPerformance& d = r.points[p];
      text += FormatNumber(points[p].first) + ',' + FormatNumber(points[p].second) + ',' + r.name +
              ',' + r.family + ',' + FormatNumber(d.detection_probability) + ',' +
              FormatNumber(d.pd_lower) + ',' + FormatNumber(d.pd_upper) + ',' +
              FormatNumber(d.auc) + '\n';
    }
  }
  WriteTextAtomically(path, text);
}

double MeanOf(const DetectorResult& r, double monitor::DetectionPerformance::*field) {
  double sum = 0.0;
  for (const monitor::DetectionPerformance& d : r.points) sum += d.*field;
  return sum / static_cast<double>(r.points.size());
}

/// The detectors by mean Pd over the design's points, best first (ties by mean AUC, then name).
nlohmann::ordered_json Ranking(const std::vector<DetectorResult>& results) {
  std::vector<std::size_t> order(results.size());
  std::iota(order.begin(), order.end(), 0);
  const auto pd = &monitor::DetectionPerformance::detection_probability;
  const auto auc = &monitor::DetectionPerformance::auc;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const auto ka = std::tuple(-MeanOf(results[a], pd), -MeanOf(results[a], auc), results[a].name);
    const auto kb = std::tuple(-MeanOf(results[b], pd), -MeanOf(results[b], auc), results[b].name);
    return ka < kb;
  });
  nlohmann::ordered_json ranking = nlohmann::ordered_json::array();
  for (const std::size_t k : order) {
    ranking.push_back({{"detector", results[k].name},
                       {"mean_pd", MeanOf(results[k], pd)},
                       {"mean_auc", MeanOf(results[k], auc)}});
  }
  return ranking;
}

nlohmann::ordered_json DesignJson(const std::vector<std::pair<double, double>>& points,
                                  bool over_temperature,
                                  const std::vector<DetectorResult>& results) {
  nlohmann::ordered_json design = DesignAxesJson(points, over_temperature);
  nlohmann::ordered_json detectors;
  for (const DetectorResult& r : results) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const monitor::DetectionPerformance& d : r.points) {
      list.push_back(PointPerformanceJson(d));
    }
    detectors[r.name] = list;
  }
  design["detectors"] = detectors;
  design["ranking"] = Ranking(results);
  return design;
}

/// Per detector and design, the mean Pd and mean AUC over the points: what a sweep tabulates.
void AddFigures(KeyFigures& figures, const std::vector<DetectorResult>& results,
                const std::string& design) {
  for (const DetectorResult& r : results) {
    figures.push_back({"mean_pd_" + r.name + "@" + design,
                       MeanOf(r, &monitor::DetectionPerformance::detection_probability)});
    figures.push_back(
        {"mean_auc_" + r.name + "@" + design, MeanOf(r, &monitor::DetectionPerformance::auc)});
  }
}

double PerPoint(const BenchmarkConfig& c) {
  return 2.0 * static_cast<double>(c.design.runs_per_class);
}

/// Refuses, before anything runs, a study that plans too many executions.
void CheckPlan(const BenchmarkConfig& c, const StudyEnvironment& env) {
  CheckPlannedWork(static_cast<double>(c.designs.PointCount()) * PerPoint(c), 0.0, env,
                   "/runs_per_class, /over_temperature/delta_t, /over_wear/fault_wear");
}

/// Refuses, once the pilot says how many samples an execution has, a point that would keep too
/// much: two estimates and two sorted copies of the samples per execution.
void CheckPointMemory(const BenchmarkConfig& c, const sim::Execution& pilot,
                      const StudyEnvironment& env) {
  const double samples = static_cast<double>(pilot.tau.rows());
  const double bytes =
      8.0 * (2.0 * static_cast<double>(c.common.density.grid_size) + 2.0 * samples + 16.0);
  CheckPlannedWork(PerPoint(c), bytes, env, "/runs_per_class, /density/grid_size");
}

}  // namespace

StudyOutcome RunBenchmark(const BenchmarkConfig& c, const StudyEnvironment& env) {
  CheckPlan(c, env);
  const sim::Task& task = c.design.task.task;
  const sim::Reference reference(task);
  const auto over_temperature = c.designs.TemperaturePoints();
  const auto over_wear = c.designs.WearPoints();
  const sim::Execution pilot = SimulatePilot(
      env, c.common, task, reference, c.design.temperature_low + c.designs.LargestSpread() / 2.0);
  CheckPointMemory(c, pilot, env);
  const BenchmarkSetup setup = SetupFromPilot(c, pilot);
  std::size_t next_index = 0;
  std::vector<DetectorResult> temperature, wear;
  RunDesign(c, over_temperature, setup, task, reference, next_index, env, temperature);
  RunDesign(c, over_wear, setup, task, reference, next_index, env, wear);

  WriteDesignTable(env.out / "pd_temperature.csv", over_temperature, temperature);
  WriteDesignTable(env.out / "pd_wear.csv", over_wear, wear);
  StudyOutcome outcome;
  nlohmann::ordered_json& s = outcome.summary;
  s["study"] = "benchmark";
  s["pf"] = c.pf;
  s["runs_per_class"] = c.design.runs_per_class;
  s["speed_bins"] = {
      {"lower", setup.bins.speed_min}, {"upper", setup.bins.speed_max}, {"bins", setup.bins.bins}};
  s["friction_fit"] = {{"steady_samples", setup.steady_rows.size()},
                       {"samples", pilot.time.size()},
                       {"acceleration_share", kSteadyAccelerationShare},
                       {"speed_share", kSteadySpeedShare}};
  nlohmann::ordered_json families;
  for (const DetectorResult& r : temperature) families[r.name] = r.family;
  s["families"] = families;
  s["over_temperature"] = DesignJson(over_temperature, true, temperature);
  s["over_wear"] = DesignJson(over_wear, false, wear);
  AddFigures(outcome.figures, temperature, "temperature");
  AddFigures(outcome.figures, wear, "wear");
  return outcome;
}

}  // namespace repmon::experiments::studies
