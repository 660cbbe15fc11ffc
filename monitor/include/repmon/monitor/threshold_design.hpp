#pragma once
// CUSUM thresholds designed on the statistic as it is made (docs/method.md, "Thresholds that keep
// their promise"). A consecutive increment d_j = D(f_(j-1), f_j) shares an execution with the
// next one, so the increments are 1-dependent, not i.i.d.; in control the executions themselves
// are exchangeable. The designs here therefore resample executions, not increments:
//
// - DesignBySimulation: in-control streams drawn from a StepModel, the CUSUM run on each, ARL(h)
//   known for every h at once from each path's running-maximum records (common random numbers),
//   and ARL(h) = target inverted exactly for the sample, with its Monte Carlo standard error.
// - AugmentedChainAverageRunLength: Brook and Evans' chain on the pair (CUSUM bin, last
//   execution), the noise-free twin of the simulation for a finite pool of executions.
// - DesignGuaranteedThreshold: Gandy and Kvaløy's (2013) bootstrap over the commissioning
//   executions, so that the conditional in-control ARL reaches the target with a chosen
//   probability despite a short commissioning.

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "repmon/monitor/commissioning_diagnostics.hpp"
#include "repmon/random.hpp"

namespace repmon::monitor {

/// The in-control law of the CUSUM's steps (statistic minus its drift) along one simulated
/// stream. A path's state is a few integers (the last execution of each task, say); the model
/// itself is shared by every path and never changes.
class StepModel {
 public:
  virtual ~StepModel() = default;
  /// The integers of state each path keeps.
  virtual std::size_t StateSize() const = 0;
  /// A path's state before its first step.
  virtual void Start(RandomStream& random, std::span<std::int32_t> state) const = 0;
  /// Step j (0-based) of a path: its statistic minus the drift it is measured against.
  virtual double Step(std::int64_t j, RandomStream& random,
                      std::span<std::int32_t> state) const = 0;
  /// The size of a typical step that raises the CUSUM, where the search for a threshold starts.
  virtual double Scale() const = 0;
};

/// One task's commissioning executions by the distances between their estimates (on the
/// monitor's grid, with its metric and weighting), with the drift its increments are measured
/// against.
struct ExecutionPool {
  Eigen::MatrixXd distances;  ///< n x n, zero on the diagonal, n >= 2; (i, k): k after i
  double drift = 0.0;
  /// A step from execution i goes to one at most this far from i in commissioning order (0, or
  /// n - 1 and more: to any other, as for exchangeable executions).
  long neighbours = 0;

  /// The executions a step from i may go to: first .. last without i.
  Eigen::Index First(Eigen::Index i) const {
    return neighbours > 0 ? std::max<Eigen::Index>(0, i - neighbours) : 0;
  }
  Eigen::Index Last(Eigen::Index i) const {
    const Eigen::Index n = distances.rows();
    return neighbours > 0 ? std::min<Eigen::Index>(n - 1, i + neighbours) : n - 1;
  }
  /// How many executions a walk at i heading in `direction` (+1: later in commissioning order,
  /// -1: earlier) can step to: neighbours, or fewer near the end it heads for.
  Eigen::Index Ahead(Eigen::Index i, int direction) const {
    const Eigen::Index left = direction > 0 ? distances.rows() - 1 - i : i;
    return std::min<Eigen::Index>(neighbours, left);
  }
  /// The direction a walk at i heading `direction` takes its next step in: the same, or the
  /// other where no execution is left that way (it turns at the ends).
  int Heading(Eigen::Index i, int direction) const {
    return Ahead(i, direction) == 0 ? -direction : direction;
  }
  /// Whether some step would raise the CUSUM: a distance above the drift that a step may take.
  bool Rises() const;
};

/// The narrowest neighbourhood: with one successor per step a one-way walk would replay the
/// commissioning's increments in a fixed order, and its paths would differ only by where they
/// start.
inline constexpr long kMinNeighbours = 2;

/// The bias of the resampled increments' mean that ChooseNeighbours allows, in standard
/// deviations of the increments: a CUSUM near these thresholds changes its ARL by about a factor
/// exp(2 h / sd x bias), some 20 % for h = 5 sd.
inline constexpr double kNeighbourBiasBudget = 0.02;

/// The widest neighbourhood (ExecutionPool::neighbours) whose resampled increments are on
/// average at most kNeighbourBiasBudget sd above the consecutive ones: the pairs' distances are
/// fitted by a line in their lag over lags 1 .. W (every pair weighted alike), and the bias is
/// the mean pair's distance minus the line at lag 1. The fit pools all the pairs, so a drift is
/// seen long before it shows in the increments' own mean. Exchangeable executions give a flat
/// line and keep all (returned as 0); executions that drift apart over the commissioning (a
/// warm-up, the day's temperature) get the span over which the drift stays within the budget.
/// It is at least kMinNeighbours. Below kMinDiagnosedValues increments nothing is judged: 0.
long ChooseNeighbours(const Eigen::Ref<const Eigen::MatrixXd>& distances);

/// Consecutive increments of resampled executions, each step D[i_(j-1), i_j] - drift. With all
/// executions as successors (exchangeable ones) the task's next execution is uniform among its
/// pool's others (i_j != i_(j-1)). Within a neighbourhood W the stream walks through the pool in
/// one direction, each step 1 .. W executions on (uniform, fewer near the end), and turns at the
/// ends: a real stream never returns to an execution, and a walk that may step back revisits the
/// same few executions within one CUSUM excursion, which makes the resampled increments more
/// dependent than the real ones (measured: thresholds at ARL 1,000 that ran 1.2 - 1.4 x long).
/// A path starts at a uniform execution heading either way. Several tasks interleave in
/// `task_order` (a task index per step, repeated; empty for one task), each resampled within
/// its own pool.
class ConsecutiveDistanceModel final : public StepModel {
 public:
  /// `require_rise`: InputError when no step would raise the CUSUM (no threshold then has a
  /// finite run length); a stream of a fleet (PooledStreamsModel) may have none.
  ConsecutiveDistanceModel(std::vector<ExecutionPool> pools, std::vector<std::size_t> task_order,
                           bool require_rise = true);
  std::size_t StateSize() const override { return 2 * pools_.size(); }
  void Start(RandomStream& random, std::span<std::int32_t> state) const override;
  double Step(std::int64_t j, RandomStream& random, std::span<std::int32_t> state) const override;
  double Scale() const override { return scale_; }

 private:
  std::vector<ExecutionPool> pools_;
  std::vector<std::size_t> task_order_;
  double scale_ = 0.0;
};

/// In-control streams of a fleet whose streams are taken as alike (a pooled design): a path
/// starts in a uniformly chosen stream and walks through its executions as that stream's
/// ConsecutiveDistanceModel does; before each later step it moves, with `switch_probability`,
/// to a uniformly chosen stream (perhaps the same), starting afresh there. Pairs are always of
/// one stream (distances between machines are no increment of any), consecutive increments
/// share their execution except at a move, and a long path sees the whole fleet instead of one
/// stream's few executions, so that a stream whose own steps never rise under the pooled drift
/// does not make the run length infinite. One stream alone gives exactly its own model's paths.
class PooledStreamsModel final : public StepModel {
 public:
  PooledStreamsModel(std::vector<ConsecutiveDistanceModel> streams, double switch_probability);
  std::size_t StateSize() const override { return 1 + state_size_; }
  void Start(RandomStream& random, std::span<std::int32_t> state) const override;
  double Step(std::int64_t j, RandomStream& random, std::span<std::int32_t> state) const override;
  double Scale() const override { return scale_; }

 private:
  void EnterStream(RandomStream& random, std::span<std::int32_t> state) const;
  std::vector<ConsecutiveDistanceModel> streams_;
  double switch_probability_ = 1.0;
  std::size_t state_size_ = 0;
  double scale_ = 0.0;
};

/// Statistics drawn independently and uniformly from `values` (the commissioning executions'
/// distances to a reference, or increments taken as i.i.d.), each step value - drift.
class IndependentDrawModel final : public StepModel {
 public:
  IndependentDrawModel(Eigen::VectorXd values, double drift);
  std::size_t StateSize() const override { return 0; }
  void Start(RandomStream&, std::span<std::int32_t>) const override {}
  double Step(std::int64_t j, RandomStream& random, std::span<std::int32_t> state) const override;
  double Scale() const override { return scale_; }

 private:
  std::vector<double> steps_;
  double scale_ = 0.0;
};

/// The Monte Carlo design's defaults and limits.
inline constexpr long kDefaultDesignPaths = 4000;
inline constexpr long kMaxDesignPaths = 10'000'000;
/// Increments simulated by one design at most (about 10 s of work): a target run length so long,
/// or a drift so large, that the search would pass it is refused.
inline constexpr double kMaxDesignSteps = 2e9;

/// A long design's link to its caller, no part of its result: `stop`, polled every 65,536
/// simulated increments (once it is set the design throws Interrupted), and `progress`, told at
/// the same points how far the design is: (done, total, what is counted). A plain design counts
/// its increments against kMaxDesignSteps, the most it may take (so the total is a limit, not a
/// forecast); a guaranteed one its bootstrap replicates.
struct DesignControl {
  const std::atomic<bool>* stop = nullptr;
  std::function<void(long long done, long long total, const char* what)> progress;
  /// Throws Interrupted when `stop` is set; tells `progress` otherwise.
  void Poll(long long done, long long total, const char* what) const;
};

/// What a plain design's progress counts, and a guaranteed one's.
inline constexpr const char* kDesignStepsCounted = "in-control increments (the design's limit)";
inline constexpr const char* kReplicatesCounted = "bootstrap replicates";

struct SimulationDesignOptions {
  // A constructor, not an aggregate: {paths, seed} leaves the control at its default.
  SimulationDesignOptions(long paths_simulated = kDefaultDesignPaths,  // NOLINT: {paths, seed}
                          std::uint64_t seed_of_paths = 20121)
      : paths(paths_simulated), seed(seed_of_paths) {}
  /// In-control paths simulated; the run length's relative standard error is about
  /// 1/sqrt(paths) (run lengths are near exponential, their sd near their mean).
  long paths;
  /// Path p draws from RandomStream(DeriveSeed(seed, p)): the design is reproducible and does
  /// not depend on the order in which paths are run.
  std::uint64_t seed;
  DesignControl control;
  bool IsValid(std::string* why) const;
};

/// The simulated paths' first passages for every threshold at once: path p's records are the
/// successive new maxima of its CUSUM and the steps at which they were reached, so that its run
/// length at h is the step of its first record above h. Paths are simulated until every one has
/// passed `simulated_to`, and extended on request. It keeps a pointer to the model, which must
/// outlive it.
class RunLengthSample {
 public:
  RunLengthSample(const StepModel& model, const SimulationDesignOptions& options);

  /// Simulates every path on until its CUSUM exceeds `level` (InputError past kMaxDesignSteps).
  void ExtendTo(double level);
  /// Every path's run length is known for thresholds below this (> the last ExtendTo level).
  double SimulatedTo() const { return simulated_to_; }
  long long StepsSimulated() const { return steps_; }
  long Paths() const { return static_cast<long>(paths_.size()); }

  /// The mean run length (in steps, counting the alarm's) at threshold 0 <= h < SimulatedTo().
  double AverageRunLength(double h) const;
  /// Its Monte Carlo standard error: the run lengths' sd over sqrt(paths).
  double StandardError(double h) const;
  /// The threshold at which the sample's ARL first reaches `target` (ARL(h) is a step function
  /// of h, non-decreasing; this is the middle of the step where it does), extending the paths as
  /// needed. From then on a path is censored after kCensorFactor x target steps: its run length
  /// at thresholds above the highest CUSUM it reached counts as that many steps, a lower bound.
  /// A path runs that long with probability about exp(-30) where the ARL is the target, so the
  /// threshold is exact in all but pathological samples, and in those (a pool whose run length
  /// jumps by orders of magnitude over a narrow range of h) the search stays within
  /// paths x kCensorFactor x target steps instead of running every path past the jump.
  double ThresholdFor(double target);
  /// The run length, as a multiple of the target, after which ThresholdFor censors a path.
  static constexpr double kCensorFactor = 30.0;

 private:
  struct Record {
    double level;
    std::int64_t step;  ///< 1-based: the run length of a threshold just below `level`
  };
  struct Path {
    RandomStream random;
    std::vector<std::int32_t> state;
    double cusum = 0.0;
    std::int64_t step = 0;
    std::vector<Record> records;
  };
  std::int64_t RunLengthOf(const Path& path, double h) const;

  const StepModel* model_;
  DesignControl control_;
  std::vector<Path> paths_;
  std::int64_t censor_after_ = 0;  ///< steps after which a path is censored (0: never)
  double simulated_to_ = -1.0;
  long long steps_ = 0;
  /// The control is polled (and the step limit checked) every kPollEvery increments.
  static constexpr long long kPollEvery = 1 << 16;
  long long next_poll_ = kPollEvery;
};

/// What a simulated design found.
struct SimulatedDesign {
  double threshold = 0.0;
  double target = 0.0;
  double average_run_length = 0.0;  ///< the sample's ARL at `threshold` (>= target)
  double standard_error = 0.0;      ///< of average_run_length
  /// The thresholds at which the sample's ARL is target -/+ 2 standard errors: the range the
  /// Monte Carlo error leaves the threshold in.
  double threshold_low = 0.0, threshold_high = 0.0;
  long paths = 0;
  long long steps = 0;  ///< increments simulated
};

/// The threshold whose in-control ARL under `model` is `target_run_length` (> 1), by simulation.
SimulatedDesign DesignBySimulation(const StepModel& model, double target_run_length,
                                   const SimulationDesignOptions& options = {});

/// Most states (bins x executions x directions, 2 within a neighbourhood) the augmented chain
/// solves densely (its matrix is 32 MB).
inline constexpr long kMaxAugmentedChainStates = 2048;

/// The in-control ARL of the CUSUM on consecutive distances of one pool's executions (one task),
/// from g = 0 after an execution drawn uniformly (heading either way), by Brook and Evans' chain
/// on (CUSUM bin, last execution, direction): `bins` bins on [0, h] (the first the half-width
/// bin at 0), each step as ConsecutiveDistanceModel takes it. Its error falls as 1/bins.
double AugmentedChainAverageRunLength(const ExecutionPool& pool, double threshold, int bins);

/// The same with the 1/bins bias removed by Richardson extrapolation: 2 L(2 bins) - L(bins).
double ExtrapolatedChainAverageRunLength(const ExecutionPool& pool, double threshold, int bins);

// --- a guarantee against a short commissioning ----------------------------------------------

/// One task's commissioning as the design estimates from it: the distances between its n
/// executions, in commissioning order (so that increment k is distances(k-1, k)).
struct CommissioningPool {
  Eigen::MatrixXd distances;
};

/// The default number of bootstrap replicates (spcadjust's nrep) and its limit.
inline constexpr long kDefaultBootstrapReplicates = 200;
inline constexpr long kMaxBootstrapReplicates = 100'000;
/// Paths per calibration inside the bootstrap: its error in log h is far below the bootstrap's
/// own spread.
inline constexpr long kDefaultBootstrapPaths = 600;

struct GuaranteeOptions {
  /// The probability that the conditional in-control ARL reaches the target (spcadjust's
  /// covprob), in (0, 1).
  double coverage = 0.9;
  /// Aim at (1 - tolerance) x target instead (P(CARL >= (1 - tolerance) target) = coverage).
  double tolerance = 0.0;
  long replicates = kDefaultBootstrapReplicates;
  long bootstrap_paths = kDefaultBootstrapPaths;
  double kappa = 3.0;  ///< the drift's nu = mean + kappa sd, re-estimated in each replicate
  /// Of the design on the commissioning itself; its control's stop is polled in every
  /// replicate, its progress told the replicates done.
  SimulationDesignOptions simulation;
  bool IsValid(std::string* why) const;
};

struct GuaranteedDesign {
  SimulatedDesign unadjusted;  ///< for the target itself, from the commissioning as it is
  double threshold = 0.0;      ///< adjusted: exp(log q(P^, xi^) - quantile_(1-coverage)(Delta*))
  /// log-threshold errors Delta*_b = q(P*, xi*) - q(P^, xi*) over the replicates: their 10th,
  /// 50th and 90th percentiles, and the quantile the adjustment used.
  double delta_q10 = 0.0, delta_q50 = 0.0, delta_q90 = 0.0, delta_used = 0.0;
  /// The bootstrap's CARL of the adjusted chart (replicate b: the threshold a commissioning
  /// like its resample would get, run on the commissioning's executions with that resample's
  /// drift): its 10th, 50th and 90th percentiles, taken at those ranks of Delta* (infinite where
  /// the CUSUM never reaches h), and the share of replicates whose CARL reaches the aim,
  /// (1 - tolerance) x target: those with Delta*_b >= delta_used, about the coverage.
  double carl_q10 = 0.0, carl_q50 = 0.0, carl_q90 = 0.0, share_reaching = 0.0;
  long replicates = 0;
};

/// The Gandy-Kvaløy threshold for ARL `target_run_length` guaranteed with probability
/// options.coverage: every replicate resamples each task's executions with replacement,
/// re-estimates its drift from the resampled commissioning's consecutive increments, and
/// calibrates the chart with that drift both on the resampled executions and on the original
/// ones. Tasks interleave in `task_order` as for ConsecutiveDistanceModel.
GuaranteedDesign DesignGuaranteedThreshold(const std::vector<CommissioningPool>& tasks,
                                           const std::vector<std::size_t>& task_order,
                                           double target_run_length,
                                           const GuaranteeOptions& options);

/// The drift nu = mean + kappa sd (n - 1) of a commissioning's consecutive increments
/// distances(k-1, k), k = 1 .. n-1 (n >= 3).
double ConsecutiveDrift(const Eigen::Ref<const Eigen::MatrixXd>& distances, double kappa);

}  // namespace repmon::monitor
