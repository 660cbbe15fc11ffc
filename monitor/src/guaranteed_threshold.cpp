// The Gandy-Kvaløy (2013) bootstrap adjustment of a CUSUM threshold for estimated in-control
// parameters, with the execution-resampling design as its calibration q(P, xi): P is a pool of
// executions (the commissioning's, or a resample of them), xi the drift estimated from a
// commissioning.

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "repmon/error.hpp"
#include "repmon/monitor/detection.hpp"
#include "repmon/monitor/threshold_design.hpp"

namespace repmon::monitor {
namespace {

// Replicate b's draws come from a stream of their own, apart from every path's.
constexpr std::uint64_t kBootstrapStream = 0x6b76616c6f79ULL;

// A calibration q(P, xi): the design's paths on `pools` (kept, so that the run length at another
// threshold can be read off them later) and log h for `target`, or -infinity when even h -> 0
// runs longer than the target (a resample whose drift is large: any threshold keeps the
// promise). Without a rising step there are no paths: the CUSUM never leaves 0.
struct Calibration {
  std::unique_ptr<ConsecutiveDistanceModel> model;
  std::unique_ptr<RunLengthSample> sample;
  double log_threshold = -std::numeric_limits<double>::infinity();
};

Calibration Calibrate(std::vector<ExecutionPool> pools, const std::vector<std::size_t>& task_order,
                      double target, const SimulationDesignOptions& options) {
  Calibration out;
  const bool rises = std::any_of(pools.begin(), pools.end(),
                                 [](const ExecutionPool& pool) { return pool.Rises(); });
  if (!rises) return out;
  out.model = std::make_unique<ConsecutiveDistanceModel>(std::move(pools), task_order);
  out.sample = std::make_unique<RunLengthSample>(*out.model, options);
  try {
    out.log_threshold = std::log(out.sample->ThresholdFor(target));
  } catch (const InputError&) {
    const RunLengthSample& sample = *out.sample;
    if (!(sample.SimulatedTo() >= 0.0 && sample.AverageRunLength(0.0) >= target)) throw;
  }
  return out;
}

// The run length of a calibration's paths at threshold h; infinite without paths (the CUSUM
// never rises) or when the paths would pass the simulation's step limit before reaching h.
double RunLengthAt(Calibration& calibration, double h) {
  if (!calibration.sample) return std::numeric_limits<double>::infinity();
  RunLengthSample& sample = *calibration.sample;
  if (sample.SimulatedTo() <= h) {
    try {
      sample.ExtendTo(h);
    } catch (const InputError&) {
      return std::numeric_limits<double>::infinity();
    }
  }
  return sample.AverageRunLength(h);
}

// Each task's executions drawn with replacement: the resampled distance matrices, in the order
// of the draws (which is the resampled commissioning's order).
std::vector<Eigen::MatrixXd> Resample(const std::vector<CommissioningPool>& tasks,
                                      RandomStream& random) {
  std::vector<Eigen::MatrixXd> out;
  for (const CommissioningPool& task : tasks) {
    const Eigen::Index n = task.distances.rows();
    std::vector<Eigen::Index> pick(static_cast<std::size_t>(n));
    for (auto& i : pick) {
      i = static_cast<Eigen::Index>(random.UniformBelow(static_cast<std::uint32_t>(n)));
    }
    Eigen::MatrixXd d(n, n);
    for (Eigen::Index k = 0; k < n; ++k) {
      for (Eigen::Index i = 0; i < n; ++i) {
        d(i, k) =
            task.distances(pick[static_cast<std::size_t>(i)], pick[static_cast<std::size_t>(k)]);
      }
    }
    out.push_back(std::move(d));
  }
  return out;
}

// One bootstrap replicate: each task's executions resampled with replacement (P*) and the drift
// a commissioning like that would estimate (xi*); the calibrations q(P*, xi*) on the resample
// and q(P^, xi*) on the commissioning's own executions, which share their paths' seeds (common
// random numbers). Replicate b draws from a stream of its own, so it can be run again alone.
struct Replicate {
  double log_star = 0.0;
  Calibration hat;
  double Delta() const {
    // Both without a threshold: the replicate's error is nil, not inf - inf.
    return log_star == hat.log_threshold ? 0.0 : log_star - hat.log_threshold;
  }
};

Replicate RunReplicate(const std::vector<CommissioningPool>& tasks,
                       const std::vector<std::size_t>& task_order, double aim,
                       const GuaranteeOptions& options, long b, const DesignControl& control) {
  RandomStream random(DeriveSeed(DeriveSeed(options.simulation.seed, kBootstrapStream),
                                 static_cast<std::uint64_t>(b)));
  const std::vector<Eigen::MatrixXd> resampled = Resample(tasks, random);
  std::vector<ExecutionPool> star, hat;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const double drift = ConsecutiveDrift(resampled[t], options.kappa);
    star.push_back({resampled[t], drift});
    hat.push_back({tasks[t].distances, drift});
  }
  SimulationDesignOptions paths{options.bootstrap_paths, random.NextBits()};
  paths.control = control;
  Replicate out;
  out.log_star = Calibrate(std::move(star), task_order, aim, paths).log_threshold;
  out.hat = Calibrate(std::move(hat), task_order, aim, paths);
  return out;
}

// The bootstrap's conditional run lengths of the adjusted chart. In replicate b the chart a
// commissioning like P* would get, h_b = exp(log q(P*, xi*) - delta_used), runs on the executions
// the bootstrap takes as the truth (P^, with drift xi*): CARL*_b = ARL(h_b). CARL*_b reaches the
// aim exactly when Delta*_b >= delta_used (the ARL rises with h on common paths), so the share
// needs no run lengths; the quantiles take the CARL of the replicates at those ranks of Delta*,
// which orders the CARLs up to the replicates' different ARL slopes. Running every replicate to
// its h_b would cost far more than the design itself (the top decile runs many times the target).
void AddBootstrapRunLengths(const std::vector<CommissioningPool>& tasks,
                            const std::vector<std::size_t>& task_order, double aim,
                            const GuaranteeOptions& options, const DesignControl& control,
                            const std::vector<double>& deltas, GuaranteedDesign& design) {
  std::vector<long> order(deltas.size());
  for (std::size_t b = 0; b < order.size(); ++b) order[b] = static_cast<long>(b);
  std::stable_sort(order.begin(), order.end(), [&](long x, long y) {
    return deltas[static_cast<std::size_t>(x)] < deltas[static_cast<std::size_t>(y)];
  });
  auto run_length_at_rank = [&](std::size_t rank) {
    const long b = order[rank];
    Replicate replicate = RunReplicate(tasks, task_order, aim, options, b, control);
    return RunLengthAt(replicate.hat, std::exp(replicate.log_star - design.delta_used));
  };
  // R's type 7, as SortedQuantile: between the order statistics at floor and ceil of p (B - 1).
  auto quantile = [&](double p) {
    const double x = p * static_cast<double>(order.size() - 1);
    const auto low = static_cast<std::size_t>(std::floor(x));
    const double low_value = run_length_at_rank(low);
    if (x == std::floor(x)) return low_value;
    const double high_value = run_length_at_rank(low + 1);
    if (std::isinf(high_value)) return high_value;
    return low_value + (x - std::floor(x)) * (high_value - low_value);
  };
  design.carl_q10 = quantile(0.1);
  design.carl_q50 = quantile(0.5);
  design.carl_q90 = quantile(0.9);
  const auto reaching =
      std::count_if(deltas.begin(), deltas.end(), [&](double d) { return d >= design.delta_used; });
  design.share_reaching = static_cast<double>(reaching) / static_cast<double>(deltas.size());
}

}  // namespace

double ConsecutiveDrift(const Eigen::Ref<const Eigen::MatrixXd>& distances, double kappa) {
  const Eigen::Index n = distances.rows();
  if (n < 3 || distances.cols() != n) {
    throw InputError("threshold design: a drift needs at least 3 commissioning executions");
  }
  Eigen::VectorXd increments(n - 1);
  for (Eigen::Index k = 1; k < n; ++k) increments(k - 1) = distances(k - 1, k);
  const double mean = increments.mean();
  const double variance =
      (increments.array() - mean).square().sum() / static_cast<double>(increments.size() - 1);
  return mean + kappa * std::sqrt(variance);
}

bool GuaranteeOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(coverage > 0.0 && coverage < 1.0)) return fail("the ARL guarantee must lie in (0, 1)");
  if (!(tolerance >= 0.0 && tolerance < 1.0)) return fail("the ARL tolerance must lie in [0, 1)");
  if (replicates < 10 || replicates > kMaxBootstrapReplicates) {
    return fail("the bootstrap replicates must be 10 .. " +
                std::to_string(kMaxBootstrapReplicates) + ", got " + std::to_string(replicates));
  }
  if (bootstrap_paths < 2 || bootstrap_paths > kMaxDesignPaths) {
    return fail("the bootstrap's paths must be 2 .. " + std::to_string(kMaxDesignPaths));
  }
  if (!std::isfinite(kappa)) return fail("kappa must be finite");
  return simulation.IsValid(why);
}

GuaranteedDesign DesignGuaranteedThreshold(const std::vector<CommissioningPool>& tasks,
                                           const std::vector<std::size_t>& task_order,
                                           double target_run_length,
                                           const GuaranteeOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("threshold design: " + why);
  if (tasks.empty()) throw InputError("threshold design: needs at least one task's executions");
  std::vector<ExecutionPool> original;
  for (const CommissioningPool& task : tasks) {
    original.push_back({task.distances, ConsecutiveDrift(task.distances, options.kappa)});
  }
  const double aim = (1.0 - options.tolerance) * target_run_length;
  // The designs inside poll the stop flag, and tell the caller's progress the replicates done so
  // far whenever they poll, so that a line still comes when one replicate runs long.
  const DesignControl& control = options.simulation.control;
  long finished = 0;
  DesignControl inside{control.stop, nullptr};
  if (control.progress) {
    inside.progress = [&](long long, long long, const char*) {
      control.progress(finished, options.replicates, kReplicatesCounted);
    };
  }
  SimulationDesignOptions simulation = options.simulation;
  simulation.control = inside;
  control.Poll(0, options.replicates, kReplicatesCounted);
  GuaranteedDesign design;
  design.unadjusted = DesignBySimulation(ConsecutiveDistanceModel(original, task_order),
                                         target_run_length, simulation);
  const double log_aimed = options.tolerance == 0.0
                               ? std::log(design.unadjusted.threshold)
                               : Calibrate(original, task_order, aim, simulation).log_threshold;
  std::vector<double> deltas;
  for (long b = 0; b < options.replicates; ++b) {
    deltas.push_back(RunReplicate(tasks, task_order, aim, options, b, inside).Delta());
    finished = b + 1;
    control.Poll(finished, options.replicates, kReplicatesCounted);
  }
  std::vector<double> sorted = deltas;
  std::sort(sorted.begin(), sorted.end());
  design.replicates = options.replicates;
  design.delta_q10 = SortedQuantile(sorted, 0.1);
  design.delta_q50 = SortedQuantile(sorted, 0.5);
  design.delta_q90 = SortedQuantile(sorted, 0.9);
  design.delta_used = SortedQuantile(sorted, 1.0 - options.coverage);
  if (!std::isfinite(design.delta_used)) {
    throw InputError(
        "threshold design: too many bootstrap resamples of the commissioning need no threshold "
        "at all (their drift alone keeps the CUSUM down): the guarantee is undefined; use a "
        "smaller kappa or more commissioning executions");
  }
  AddBootstrapRunLengths(tasks, task_order, aim, options, inside, deltas, design);
  design.threshold = std::exp(log_aimed - design.delta_used);
  return design;
}

}  // namespace repmon::monitor
