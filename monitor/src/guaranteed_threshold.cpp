// The Gandy-Kvaløy (2013) bootstrap adjustment of a CUSUM threshold for estimated in-control
// parameters, with the execution-resampling design as its calibration q(P, xi): P is a pool of
// executions (the commissioning's, or a resample of them), xi the drift estimated from a
// commissioning.

#include <algorithm>
#include <cmath>
#include <limits>

#include "repmon/error.hpp"
#include "repmon/monitor/detection.hpp"
#include "repmon/monitor/threshold_design.hpp"

namespace repmon::monitor {
namespace {

// Replicate b's draws come from a stream of their own, apart from every path's.
constexpr std::uint64_t kBootstrapStream = 0x6b76616c6f79ULL;

// log h of the design for `target` on `pools`, or -infinity when even h -> 0 runs longer than
// the target (a resample whose drift is large: any threshold keeps the promise).
double LogThreshold(std::vector<ExecutionPool> pools, const std::vector<std::size_t>& task_order,
                    double target, const SimulationDesignOptions& options) {
  const bool rises = std::any_of(pools.begin(), pools.end(),
                                 [](const ExecutionPool& pool) { return pool.Rises(); });
  if (!rises) return -std::numeric_limits<double>::infinity();  // the CUSUM never leaves 0
  const ConsecutiveDistanceModel model(std::move(pools), task_order);
  RunLengthSample sample(model, options);
  try {
    return std::log(sample.ThresholdFor(target));
  } catch (const InputError&) {
    if (sample.SimulatedTo() >= 0.0 && sample.AverageRunLength(0.0) >= target) {
      return -std::numeric_limits<double>::infinity();
    }
    throw;
  }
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
  GuaranteedDesign design;
  design.unadjusted = DesignBySimulation(ConsecutiveDistanceModel(original, task_order),
                                         target_run_length, options.simulation);
  const double log_aimed = options.tolerance == 0.0
                               ? std::log(design.unadjusted.threshold)
                               : LogThreshold(original, task_order, aim, options.simulation);
  std::vector<double> deltas;
  for (long b = 0; b < options.replicates; ++b) {
    RandomStream random(DeriveSeed(DeriveSeed(options.simulation.seed, kBootstrapStream),
                                   static_cast<std::uint64_t>(b)));
    const std::vector<Eigen::MatrixXd> resampled = Resample(tasks, random);
    std::vector<ExecutionPool> star, hat;
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      const double drift = ConsecutiveDrift(resampled[t], options.kappa);
      star.push_back({resampled[t], drift});
      hat.push_back({tasks[t].distances, drift});
    }
    // Both calibrations of a replicate share their paths' seeds (common random numbers).
    const SimulationDesignOptions paths{options.bootstrap_paths, random.NextBits()};
    const double q_star = LogThreshold(std::move(star), task_order, aim, paths);
    const double q_hat = LogThreshold(std::move(hat), task_order, aim, paths);
    // Both without a threshold: the replicate's error is nil, not inf - inf.
    deltas.push_back(q_star == q_hat ? 0.0 : q_star - q_hat);
  }
  std::sort(deltas.begin(), deltas.end());
  design.replicates = options.replicates;
  design.delta_q10 = SortedQuantile(deltas, 0.1);
  design.delta_q50 = SortedQuantile(deltas, 0.5);
  design.delta_q90 = SortedQuantile(deltas, 0.9);
  design.delta_used = SortedQuantile(deltas, 1.0 - options.coverage);
  if (!std::isfinite(design.delta_used)) {
    throw InputError(
        "threshold design: too many bootstrap resamples of the commissioning need no threshold "
        "at all (their drift alone keeps the CUSUM down): the guarantee is undefined; use a "
        "smaller kappa or more commissioning executions");
  }
  design.threshold = std::exp(log_aimed - design.delta_used);
  return design;
}

}  // namespace repmon::monitor
