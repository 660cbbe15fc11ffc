// multivariate: the paper's open question of Sec. 5 measured. On the designs of pd-temperature
// and pd-wear, Pd at a fixed Pf for four signals of the monitored joint: its torque (1-D, as
// measured and weighted) and two joint densities (2-D): torque with motor speed, which keeps the
// speed dependence the weighting is fitted for without fitting anything, and the two joints'
// torques. Then isolation: with joint 1 or joint 2 worn, does the two-joint density say which?

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <span>

#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/parallel.hpp"
#include "repmon/monitor/density2d.hpp"
#include "repmon/monitor/detection.hpp"
#include "studies.hpp"

namespace repmon::experiments::studies {
namespace {

/// The signals compared, in the order of every table.
enum class Signal { kRaw, kWeighted, kTorqueSpeed, kTwoJoints };
constexpr std::array<Signal, 4> kSignals = {Signal::kRaw, Signal::kWeighted, Signal::kTorqueSpeed,
                                            Signal::kTwoJoints};
constexpr std::size_t kSignalCount = kSignals.size();

const char* SignalName(Signal s) {
  switch (s) {
    case Signal::kRaw:
      return "raw";
    case Signal::kWeighted:
      return "weighted";
    case Signal::kTorqueSpeed:
      return "torque_speed";
    case Signal::kTwoJoints:
      break;
  }
  return "two_joints";
}

/// The grids of every estimate, fixed by the pilot execution.
struct StudyGrids {
  monitor::Grid raw, weighted;
  monitor::Grid2D torque_speed, two_joints;
};

/// One execution's estimates: the 1-D ones whole, the 2-D ones as Hellinger embeddings (all the
/// pairwise distances need), and for isolation the two marginals of the two-joint estimate.
struct ExecutionEstimates {
  monitor::DensityEstimate raw, weighted;
  Eigen::VectorXd torque_speed, two_joints;
  monitor::DensityEstimate joint1, joint2;
};

/// Wall time per signal summed over the threads, for timings.json only (not reproducible).
struct SignalCosts {
  std::array<std::atomic<long long>, kSignalCount> estimate_ns{};
  std::array<std::atomic<long long>, kSignalCount> pairs_ns{};
  std::atomic<long long> estimates{0};
  std::atomic<long long> pairs{0};
};

/// Runs `f` and adds its wall time to `ns`.
template <typename F>
auto Timed(std::atomic<long long>& ns, F&& f) {
  const auto start = std::chrono::steady_clock::now();
  auto result = f();
  ns +=
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start)
          .count();
  return result;
}

using Points = std::vector<std::pair<double, double>>;
using SignalPerformance = std::array<monitor::DetectionPerformance, kSignalCount>;

StudyGrids GridsFromPilot(const MultivariateConfig& c, const sim::Execution& pilot) {
  const int joint = c.common.monitored_joint;
  DensityConfig plane = c.common.density;
  plane.grid_size = c.grid_size_2d;
  return {
      PilotGrid(MonitoredTorque(pilot, joint), c.common.density),
      PilotGrid(WeightedTorque(pilot, joint, c.common.weighting), c.common.density),
      {PilotGrid(MonitoredTorque(pilot, joint), plane),
       PilotGrid(pilot.dphi.col(joint - 1), plane)},
      {PilotGrid(MonitoredTorque(pilot, 1), plane), PilotGrid(MonitoredTorque(pilot, 2), plane)}};
}

ExecutionEstimates Estimate(const sim::Execution& e, const MultivariateConfig& c,
                            const StudyGrids& grids, bool with_marginals, SignalCosts& costs) {
  const int joint = c.common.monitored_joint;
  const monitor::DensityOptions& options = c.common.density.options;
  monitor::Density2DOptions plane;
  plane.method = options.method;
  ExecutionEstimates out;
  auto& ns = costs.estimate_ns;
  out.raw = Timed(ns[0], [&] {
    return monitor::EstimateDensity(MonitoredTorque(e, joint), grids.raw, options);
  });
  out.weighted = Timed(ns[1], [&] {
    return monitor::EstimateDensity(WeightedTorque(e, joint, c.common.weighting), grids.weighted,
                                    options);
  });
  out.torque_speed = Timed(ns[2], [&] {
    return monitor::HellingerEmbedding2D(monitor::EstimateDensity2D(
        MonitoredTorque(e, joint), e.dphi.col(joint - 1), grids.torque_speed, plane));
  });
  const monitor::DensityEstimate2D two = Timed(ns[3], [&] {
    return monitor::EstimateDensity2D(MonitoredTorque(e, 1), MonitoredTorque(e, 2),
                                      grids.two_joints, plane);
  });
  out.two_joints = Timed(ns[3], [&] { return monitor::HellingerEmbedding2D(two); });
  if (with_marginals) {
    out.joint1 = monitor::MarginalX(two);
    out.joint2 = monitor::MarginalY(two);
  }
  ++costs.estimates;
  return out;
}

std::vector<ExecutionEstimates> EstimateJobs(const std::vector<Job>& jobs,
                                             const MultivariateConfig& c, const StudyGrids& grids,
                                             bool with_marginals, const StudyEnvironment& env,
                                             SignalCosts& costs) {
  std::vector<ExecutionEstimates> runs(jobs.size());
  RunJobs(jobs, env, [&](std::size_t j, const sim::Execution& e) {
    runs[j] = Estimate(e, c, grids, with_marginals, costs);
  });
  return runs;
}

double SignalDistance(Signal s, const ExecutionEstimates& a, const ExecutionEstimates& b) {
  switch (s) {
    case Signal::kRaw:
      return monitor::Distance(a.raw, b.raw);
    case Signal::kWeighted:
      return monitor::Distance(a.weighted, b.weighted);
    case Signal::kTorqueSpeed:
      return monitor::HellingerFromEmbeddings(a.torque_speed, b.torque_speed);
    case Signal::kTwoJoints:
      break;
  }
  return monitor::HellingerFromEmbeddings(a.two_joints, b.two_joints);
}

/// Each signal's detection performance on one point's runs (class 0 first), one signal per task.
SignalPerformance EvaluatePoint(const MultivariateConfig& c,
                                const std::vector<ExecutionEstimates>& runs,
                                const StudyEnvironment& env, SignalCosts& costs) {
  const monitor::DetectionOptions detection = DetectionOptionsOf(c.pf, c.confidence);
  const std::size_t per_class = runs.size() / 2;
  SignalPerformance performance;
  ParallelFor(static_cast<long>(kSignalCount), env.threads, [&](long t) {
    const auto s = static_cast<std::size_t>(t);
    const monitor::PairDistances pairs = Timed(costs.pairs_ns[s], [&] {
      return monitor::ComputePairDistances(
          per_class, per_class,
          [&](std::size_t a, std::size_t b) {
            return SignalDistance(kSignals[s], runs[a], runs[b]);
          },
          env.stop);
    });
    if (s == 0) costs.pairs += pairs.same_class.size() + pairs.cross_class.size();
    performance[s] = monitor::EvaluateDetection(pairs.same_class, pairs.cross_class, detection);
  });
  return performance;
}

/// Every point of one design, simulated and evaluated point by point (a point's 2-D estimates
/// are freed before the next is simulated); execution indices continue from `next_index`.
std::vector<SignalPerformance> RunDesign(const MultivariateConfig& c, const Points& points,
                                         const StudyGrids& grids, const sim::Task& task,
                                         const sim::Reference& reference, std::size_t& next_index,
                                         const StudyEnvironment& env, SignalCosts& costs) {
  std::vector<SignalPerformance> performance;
  for (const auto& [delta_t, wear] : points) {
    const std::vector<Job> jobs =
        TwoClassJobs(c.common, c.design, task, reference, delta_t, wear, next_index);
    const StudyEnvironment point_env = PointEnvironment(env, delta_t, wear);
    const auto runs = EstimateJobs(jobs, c, grids, false, point_env, costs);
    performance.push_back(EvaluatePoint(c, runs, point_env, costs));
  }
  return performance;
}

// --- isolation --------------------------------------------------------------------------------

/// Per worn execution: the evidence for each joint and the joint each rule names.
struct IsolationRow {
  int worn_joint = 1;
  std::array<double, 2> z{};        ///< marginal rule: standardised distance per joint
  int marginal_choice = 0;          ///< the joint with the larger z if above the threshold, or 0
  std::array<double, 2> nearest{};  ///< mean 2-D distance to the other runs worn at each joint
  int nearest_choice = 1;           ///< the joint whose worn runs are nearer
};

/// Runs without wear, then with joint 1 worn, then with joint 2 worn.
std::vector<Job> IsolationJobs(const MultivariateConfig& c, const sim::Task& task,
                               const sim::Reference& reference, std::size_t& next_index) {
  std::vector<Job> jobs;
  for (int worn = 0; worn <= 2; ++worn) {
    for (long k = 0; k < c.isolation_runs; ++k) {
      Job job = PlannedJobAtRandomTemperature(c.common, task, reference, next_index++,
                                              c.design.temperature_low, c.isolation_delta_t, 0.0);
      if (worn > 0) job.conditions.wear(worn - 1) = c.isolation_fault_wear;
      jobs.push_back(job);
    }
  }
  return jobs;
}

/// The mean of the nominal runs' marginals of one joint: the reference of the marginal rule.
Eigen::VectorXd MeanMarginal(std::span<const ExecutionEstimates> nominal, int joint) {
  Eigen::VectorXd mean =
      Eigen::VectorXd::Zero((joint == 1 ? nominal[0].joint1 : nominal[0].joint2).density.size());
  for (const auto& r : nominal) mean += (joint == 1 ? r.joint1 : r.joint2).density;
  return mean / static_cast<double>(nominal.size());
}

/// The marginal rule, which needs no worn runs to learn from: each joint's marginal against the
/// mean of the nominal runs' marginals, standardised by the distances of the nominal runs
/// themselves (each against the mean of the others), and the joint with the larger excess named.
std::vector<std::array<double, 2>> MarginalEvidence(const std::vector<ExecutionEstimates>& runs,
                                                    long per_class) {
  const auto n = static_cast<std::size_t>(per_class);
  const std::span<const ExecutionEstimates> nominal(runs.data(), n);
  std::vector<std::array<double, 2>> z(runs.size() - n);
  for (int joint = 1; joint <= 2; ++joint) {
    const monitor::Grid& grid = (joint == 1 ? runs[0].joint1 : runs[0].joint2).grid;
    const Eigen::VectorXd mean = MeanMarginal(nominal, joint);
    auto marginal = [&](std::size_t r) -> const Eigen::VectorXd& {
      return (joint == 1 ? runs[r].joint1 : runs[r].joint2).density;
    };
    Eigen::VectorXd own(static_cast<Eigen::Index>(n));
    for (std::size_t r = 0; r < n; ++r) {
      const Eigen::VectorXd others =
          (static_cast<double>(n) * mean - marginal(r)) / static_cast<double>(n - 1);
      own(static_cast<Eigen::Index>(r)) = monitor::Distance(grid, marginal(r), others);
    }
    const double mu = own.mean();
    const double sd = std::sqrt((own.array() - mu).square().sum() / static_cast<double>(n - 1));
    for (std::size_t r = n; r < runs.size(); ++r) {
      z[r - n][static_cast<std::size_t>(joint - 1)] =
          (monitor::Distance(grid, marginal(r), mean) - mu) / sd;
    }
  }
  return z;
}

/// The nearest-class rule, which learns from labelled worn runs: the mean two-joint distance of a
/// worn run to the other runs worn at joint 1 and to those worn at joint 2 (leave-one-out).
std::array<double, 2> NearestEvidence(const std::vector<ExecutionEstimates>& runs, std::size_t run,
                                      long per_class) {
  const auto n = static_cast<std::size_t>(per_class);
  std::array<double, 2> mean{};
  for (std::size_t joint = 0; joint < 2; ++joint) {
    const std::size_t first = n * (joint + 1);
    std::size_t count = 0;
    for (std::size_t r = first; r < first + n; ++r) {
      if (r == run) continue;
      mean[joint] += monitor::HellingerFromEmbeddings(runs[run].two_joints, runs[r].two_joints);
      ++count;
    }
    mean[joint] /= static_cast<double>(count);
  }
  return mean;
}

std::vector<IsolationRow> Isolate(const MultivariateConfig& c,
                                  const std::vector<ExecutionEstimates>& runs,
                                  const StudyEnvironment& env) {
  const std::vector<std::array<double, 2>> z = MarginalEvidence(runs, c.isolation_runs);
  const auto n = static_cast<std::size_t>(c.isolation_runs);
  std::vector<IsolationRow> rows(2 * n);
  ParallelFor(static_cast<long>(rows.size()), env.threads, [&](long k) {
    if (env.stop != nullptr && env.stop->load()) throw Interrupted(env.name + ": interrupted");
    const auto i = static_cast<std::size_t>(k);
    IsolationRow& row = rows[i];
    row.worn_joint = i < n ? 1 : 2;
    row.z = z[i];
    const int larger = row.z[1] > row.z[0] ? 2 : 1;
    row.marginal_choice =
        row.z[static_cast<std::size_t>(larger - 1)] > c.isolation_z_threshold ? larger : 0;
    row.nearest = NearestEvidence(runs, n + i, c.isolation_runs);
    row.nearest_choice = row.nearest[1] < row.nearest[0] ? 2 : 1;
  });
  return rows;
}

/// counts[worn - 1][named - 1] under one rule, and in column 2 the runs it named no joint for.
using Confusion = std::array<std::array<long, 3>, 2>;

Confusion ConfusionOf(const std::vector<IsolationRow>& rows, bool marginal) {
  Confusion counts{};
  for (const IsolationRow& r : rows) {
    const int named = marginal ? r.marginal_choice : r.nearest_choice;
    ++counts[static_cast<std::size_t>(r.worn_joint - 1)]
            [static_cast<std::size_t>(named == 0 ? 2 : named - 1)];
  }
  return counts;
}

/// The share of worn runs whose joint the rule named (naming none counts as wrong).
double Accuracy(const Confusion& m) {
  double all = 0.0;
  for (const auto& row : m) all += static_cast<double>(row[0] + row[1] + row[2]);
  return static_cast<double>(m[0][0] + m[1][1]) / all;
}

// --- output -----------------------------------------------------------------------------------

void WritePdTable(const std::filesystem::path& path, const Points& points,
                  const std::vector<SignalPerformance>& performance) {
  std::string header = "delta_t,fault_wear";
  for (Signal s : kSignals) {
    const std::string name = SignalName(s);
    header += ",pd_" + name + ",pd_" + name + "_lower,pd_" + name + "_upper,auc_" + name;
  }
  std::vector<std::vector<double>> rows;
  for (std::size_t p = 0; p < points.size(); ++p) {
    std::vector<double> row = {points[p].first, points[p].second};
    for (const monitor::DetectionPerformance& d : performance[p]) {
      row.insert(row.end(), {d.detection_probability, d.pd_lower, d.pd_upper, d.auc});
    }
    rows.push_back(std::move(row));
  }
  WriteTable(path, header, rows);
}

void WriteIsolationTable(const std::filesystem::path& path, const std::vector<IsolationRow>& rows) {
  std::vector<std::vector<double>> table;
  for (const IsolationRow& r : rows) {
    table.push_back({static_cast<double>(r.worn_joint), r.z[0], r.z[1],
                     static_cast<double>(r.marginal_choice), r.nearest[0], r.nearest[1],
                     static_cast<double>(r.nearest_choice)});
  }
  WriteTable(path,
             "worn_joint,z_joint1,z_joint2,marginal_choice,distance_to_joint1_worn,"
             "distance_to_joint2_worn,nearest_choice",
             table);
}

nlohmann::ordered_json DesignJson(const Points& points, bool over_temperature,
                                  const std::vector<SignalPerformance>& performance) {
  nlohmann::ordered_json design = DesignAxesJson(points, over_temperature);
  for (std::size_t s = 0; s < kSignalCount; ++s) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const SignalPerformance& p : performance) {
      list.push_back(PointPerformanceJson(p[s]));
    }
    design[std::string("pd_") + SignalName(kSignals[s])] = list;
  }
  return design;
}

nlohmann::ordered_json IsolationJson(const MultivariateConfig& c,
                                     const std::vector<IsolationRow>& rows) {
  nlohmann::ordered_json out = {{"runs_per_class", c.isolation_runs},
                                {"delta_t", c.isolation_delta_t},
                                {"fault_wear", c.isolation_fault_wear},
                                {"z_threshold", c.isolation_z_threshold}};
  // Rows: joint 1 worn, joint 2 worn; columns: joint 1 named, joint 2 named, none named.
  for (const bool marginal : {true, false}) {
    const Confusion m = ConfusionOf(rows, marginal);
    out[marginal ? "marginal_rule" : "nearest_class_rule"] = {{"confusion", {m[0], m[1]}},
                                                              {"accuracy", Accuracy(m)}};
  }
  return out;
}

KeyFigures Figures(const Points& points, bool over_temperature,
                   const std::vector<SignalPerformance>& performance) {
  KeyFigures figures;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const std::string at = over_temperature ? "@dt=" + FormatNumber(points[p].first)
                                            : "@wc=" + FormatNumber(points[p].second);
    for (std::size_t s = 0; s < kSignalCount; ++s) {
      figures.push_back({std::string("pd_") + SignalName(kSignals[s]) + at,
                         performance[p][s].detection_probability});
    }
  }
  return figures;
}

nlohmann::ordered_json CostJson(const SignalCosts& costs) {
  nlohmann::ordered_json out;
  for (std::size_t s = 0; s < kSignalCount; ++s) {
    out[SignalName(kSignals[s])] = {
        {"estimate_ms_per_execution",
         1e-6 * static_cast<double>(costs.estimate_ns[s]) / static_cast<double>(costs.estimates)},
        {"distance_us_per_pair",
         1e-3 * static_cast<double>(costs.pairs_ns[s]) / static_cast<double>(costs.pairs)}};
  }
  return out;
}

/// Refuses, before anything runs, a study that plans too many executions or whose largest
/// batch (a point, or the isolation's three classes) would keep too much.
void CheckWork(const MultivariateConfig& c, const StudyEnvironment& env) {
  const auto points = static_cast<double>(c.designs.PointCount());
  const double per_point = 2.0 * static_cast<double>(c.design.runs_per_class);
  const double isolation = 3.0 * static_cast<double>(c.isolation_runs);
  const std::string keys =
      "/runs_per_class, /over_temperature/delta_t, /over_wear/fault_wear, "
      "/isolation/runs_per_class";
  CheckPlannedWork(points * per_point + isolation, 0.0, env, keys);
  const double plane = static_cast<double>(c.grid_size_2d) * static_cast<double>(c.grid_size_2d);
  const double line = static_cast<double>(c.common.density.grid_size);
  const double bytes = 8.0 * (4.0 * line + 2.0 * plane + 4.0 * static_cast<double>(c.grid_size_2d));
  CheckPlannedWork(std::max(per_point, isolation), bytes, env, keys + ", /grid_size_2d");
}

}  // namespace

StudyOutcome RunMultivariate(const MultivariateConfig& c, const StudyEnvironment& env) {
  CheckWork(c, env);
  const sim::Task& task = c.design.task.task;
  const sim::Reference reference(task);
  const Points over_temperature = c.designs.TemperaturePoints();
  const Points over_wear = c.designs.WearPoints();
  const double max_dt = std::max(c.designs.LargestSpread(), c.isolation_delta_t);
  const StudyGrids grids = GridsFromPilot(
      c, SimulatePilot(env, c.common, task, reference, c.design.temperature_low + max_dt / 2.0));
  SignalCosts costs;
  std::size_t next_index = 0;
  const auto temperature_performance =
      RunDesign(c, over_temperature, grids, task, reference, next_index, env, costs);
  const auto wear_performance =
      RunDesign(c, over_wear, grids, task, reference, next_index, env, costs);
  StudyEnvironment isolation_env = env;
  isolation_env.name = env.name + " (isolation)";
  const auto isolation_runs = EstimateJobs(IsolationJobs(c, task, reference, next_index), c, grids,
                                           true, isolation_env, costs);
  const std::vector<IsolationRow> isolation = Isolate(c, isolation_runs, env);

  WritePdTable(env.out / "pd_temperature.csv", over_temperature, temperature_performance);
  WritePdTable(env.out / "pd_wear.csv", over_wear, wear_performance);
  WriteIsolationTable(env.out / "isolation.csv", isolation);
  StudyOutcome outcome;
  nlohmann::ordered_json& s = outcome.summary;
  s["study"] = "multivariate";
  s["pf"] = c.pf;
  s["runs_per_class"] = c.design.runs_per_class;
  for (Signal signal : kSignals) s["signals"].push_back(SignalName(signal));
  s["over_temperature"] = DesignJson(over_temperature, true, temperature_performance);
  s["over_wear"] = DesignJson(over_wear, false, wear_performance);
  s["isolation"] = IsolationJson(c, isolation);
  outcome.figures = Figures(over_temperature, true, temperature_performance);
  const KeyFigures wear_figures = Figures(over_wear, false, wear_performance);
  outcome.figures.insert(outcome.figures.end(), wear_figures.begin(), wear_figures.end());
  outcome.figures.push_back(
      {"isolation_accuracy_marginal", s["isolation"]["marginal_rule"]["accuracy"].get<double>()});
  outcome.figures.push_back({"isolation_accuracy_nearest_class",
                             s["isolation"]["nearest_class_rule"]["accuracy"].get<double>()});
  outcome.timings = CostJson(costs);
  return outcome;
}

}  // namespace repmon::experiments::studies
