// The execution-resampling threshold designs against independent answers: Brook and Evans' chain
// and R spc's published ARL for i.i.d. Gaussian increments, the augmented chain and a brute-force
// simulation of whole streams on a finite pool of executions, and a synthetic study of the
// bootstrap guarantee on a known in-control generator.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "repmon/error.hpp"
#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/threshold_design.hpp"

namespace repmon::monitor {
namespace {

// xcusum.arl(k = 0.5, h = 4, mu = 0) in R's spc: 336.4 (as in cusum_test.cpp).
constexpr double kPublishedArl = 336.0;

// I.i.d. N(0, 1) increments against drift 0.5: the model of spc's xcusum.arl.
class GaussianSteps final : public StepModel {
 public:
  std::size_t StateSize() const override { return 0; }
  void Start(RandomStream&, std::span<std::int32_t>) const override {}
  double Step(std::int64_t, RandomStream& random, std::span<std::int32_t>) const override {
    return random.Normal() - 0.5;
  }
  double Scale() const override { return 1.0; }
};

TEST(ResampledDesign, SimulatedGaussianArlMatchesTheChainAndSpc) {
  const GaussianSteps model;
  RunLengthSample sample(model, {4000, 7});
  sample.ExtendTo(4.0);
  const double arl = sample.AverageRunLength(4.0);
  const double se = sample.StandardError(4.0);
  EXPECT_NEAR(arl, kPublishedArl, 3.0 * se + 0.5);
  EXPECT_NEAR(arl, GaussianCusumAverageRunLength(0.0, 1.0, 0.5, 4.0), 3.0 * se);
  // Run lengths are near exponential: their sd near their mean.
  EXPECT_NEAR(se * std::sqrt(4000.0) / arl, 1.0, 0.1);
}

TEST(ResampledDesign, SimulatedGaussianThresholdBracketsTheChains) {
  const SimulatedDesign design = DesignBySimulation(GaussianSteps(), kPublishedArl, {4000, 11});
  const double chain = ThresholdForAverageRunLength(0.0, 1.0, 0.5, kPublishedArl);
  EXPECT_LT(design.threshold_low, chain);
  EXPECT_GT(design.threshold_high, chain);
  EXPECT_GE(design.average_run_length, kPublishedArl);
  EXPECT_LT(design.threshold_low, design.threshold);
  EXPECT_GT(design.threshold_high, design.threshold);
  EXPECT_EQ(design.paths, 4000);
}

TEST(ResampledDesign, ArlIsMonotoneInTheThresholdAndTheInversionExact) {
  const GaussianSteps model;
  RunLengthSample sample(model, {500, 3});
  const double h = sample.ThresholdFor(100.0);
  double previous = 0.0;
  for (double x = 0.0; x < sample.SimulatedTo(); x += sample.SimulatedTo() / 200.0) {
    const double arl = sample.AverageRunLength(x);
    EXPECT_GE(arl, previous);
    previous = arl;
  }
  EXPECT_GE(sample.AverageRunLength(h), 100.0);
  EXPECT_LT(sample.AverageRunLength(0.97 * h), 100.0);
}

TEST(ResampledDesign, SameSeedSameBitsOtherSeedOtherSample) {
  const GaussianSteps model;
  const double a = DesignBySimulation(model, 200.0, {300, 5}).threshold;
  const double b = DesignBySimulation(model, 200.0, {300, 5}).threshold;
  const double c = DesignBySimulation(model, 200.0, {300, 6}).threshold;
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// A pool of n executions as points of the plane, their distances Euclidean: a known,
// asymmetric-enough distance matrix (the consecutive distances are 1-dependent).
Eigen::MatrixXd PlanarPool(int n, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd points(n, 2);
  for (int i = 0; i < n; ++i) points.row(i) << normal(random), normal(random);
  Eigen::MatrixXd d(n, n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n; ++k) d(i, k) = (points.row(i) - points.row(k)).norm();
  }
  return d;
}

// Whole streams, with their own generator and no records: the CUSUM restarted from 0 after a
// uniformly drawn execution, run until it exceeds h. Without a neighbourhood each successor is
// drawn uniformly among the others; within one the stream heads one way (drawn at the start),
// each successor drawn among the next pool.neighbours executions that way, and it turns where
// none is left (by rejection: no shared index arithmetic).
double BruteForceArl(const ExecutionPool& pool, double h, int streams, double& standard_error) {
  std::mt19937_64 random(99);
  const auto n = static_cast<int>(pool.distances.rows());
  const long reach = pool.neighbours > 0 ? pool.neighbours : n;
  std::uniform_int_distribution<int> first(0, n - 1);
  std::uniform_int_distribution<int> coin(0, 1);
  double sum = 0.0, squares = 0.0;
  for (int s = 0; s < streams; ++s) {
    int last = first(random);
    int direction = coin(random) == 0 ? -1 : 1;
    double g = 0.0;
    long length = 0;
    while (g <= h) {
      if (pool.neighbours > 0 && (last + direction < 0 || last + direction >= n)) {
        direction = -direction;
      }
      int next = last;
      while (next == last || std::abs(next - last) > reach ||
             (pool.neighbours > 0 && (next - last) * direction < 0)) {
        next = first(random);
      }
      g = std::max(0.0, g + pool.distances(last, next) - pool.drift);
      last = next;
      ++length;
    }
    sum += static_cast<double>(length);
    squares += static_cast<double>(length) * static_cast<double>(length);
  }
  const double mean = sum / streams;
  standard_error = std::sqrt((squares / streams - mean * mean) / streams);
  return mean;
}

// The records-based simulation's ARL at h on `pool` (20,000 paths), checked against the brute
// force within their joint error; `se` is its standard error.
double SimulatedArlAgreeingWithBruteForce(const ExecutionPool& pool, double h, std::uint64_t seed,
                                          double& se) {
  const ConsecutiveDistanceModel model({pool}, {});
  RunLengthSample sample(model, {20000, seed});
  sample.ExtendTo(h);
  const double simulated = sample.AverageRunLength(h);
  se = sample.StandardError(h);
  double brute_se = 0.0;
  const double brute = BruteForceArl(pool, h, 20000, brute_se);
  EXPECT_NEAR(simulated, brute, 3.0 * std::hypot(se, brute_se));
  return simulated;
}

TEST(ResampledDesign, AugmentedChainSimulationAndBruteForceAgreeOnAPool) {
  const ExecutionPool pool{PlanarPool(7, 42), 1.6};
  const double h = 3.0;
  double se = 0.0;
  const double simulated = SimulatedArlAgreeingWithBruteForce(pool, h, 1, se);
  double brute_se = 0.0;
  const double brute = BruteForceArl(pool, h, 20000, brute_se);
  const double coarse = AugmentedChainAverageRunLength(pool, h, 60);
  const double chain = ExtrapolatedChainAverageRunLength(pool, h, 120);
  const double finer = ExtrapolatedChainAverageRunLength(pool, h, 140);
  // The extrapolated chain has settled (much less than the raw chain's own bias) ...
  EXPECT_LT(std::abs(chain - finer), 0.25 * std::abs(chain - coarse) + 0.01 * chain);
  // ... on the simulation's answer.
  EXPECT_NEAR(chain, simulated, 3.0 * se + 0.01 * chain);
  EXPECT_NEAR(chain, brute, 3.0 * brute_se + 0.01 * chain);
}

// The same three on a pool whose successors are drawn within two executions in commissioning
// order (fewer successors at the ends), with executions that drift apart along a line.
TEST(ResampledDesign, NeighbourhoodChainSimulationAndBruteForceAgree) {
  Eigen::MatrixXd d = PlanarPool(9, 7);
  for (int i = 0; i < 9; ++i) {
    for (int k = 0; k < 9; ++k) d(i, k) += 0.3 * std::abs(i - k);
  }
  const ExecutionPool pool{d, 1.7, 2};
  const double h = 2.5;
  double se = 0.0;
  const double simulated = SimulatedArlAgreeingWithBruteForce(pool, h, 3, se);
  const double chain = ExtrapolatedChainAverageRunLength(pool, h, 56);
  EXPECT_NEAR(chain, simulated, 3.0 * se + 0.01 * chain);
  // Drawn from anywhere, the distant pairs' larger distances shorten the run length.
  const ExecutionPool anywhere{d, 1.7, 0};
  EXPECT_LT(ExtrapolatedChainAverageRunLength(anywhere, h, 110), 0.8 * chain);
}

// A neighbourhood walk never steps back except at an end: between turns the executions it
// visits rise (or fall) strictly, each step at most W on, so no execution comes twice before
// the walk has crossed the pool.
TEST(ResampledDesign, NeighbourhoodWalkMovesOnAndTurnsOnlyAtTheEnds) {
  constexpr int n = 40, kNeighbours = 3;
  // Distances k + 1 from any i to k: each step's statistic says where it went.
  Eigen::MatrixXd index_of_next(n, n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n; ++k) index_of_next(i, k) = i == k ? 0.0 : k + 1.0;
  }
  const ConsecutiveDistanceModel model({{index_of_next, 0.0, kNeighbours}}, {});
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    RandomStream random(seed);
    std::vector<std::int32_t> state(model.StateSize());
    model.Start(random, state);
    int last = state[0], direction = 0, turns = 0;
    for (int j = 0; j < 200; ++j) {
      const int next = static_cast<int>(model.Step(j, random, state)) - 1;
      const int step = next - last;
      ASSERT_GE(std::abs(step), 1);
      ASSERT_LE(std::abs(step), kNeighbours);
      const int heading = step > 0 ? 1 : -1;
      if (direction != 0 && heading != direction) {
        ++turns;
        // A turn only where no execution was left the old way.
        EXPECT_TRUE(direction > 0 ? last == n - 1 : last == 0) << "turned at " << last;
      }
      direction = heading;
      last = next;
    }
    // 200 steps of 2 on average cross the pool of 40 about ten times.
    EXPECT_GE(turns, 4);
  }
}

// A short pool with one execution far from the rest, walked within a small neighbourhood: the
// walk passes the outlier once per crossing, so the run length jumps by orders of magnitude
// over a narrow range of h. Without censoring the search had to run every path past the jump
// and stopped at kMaxDesignSteps; with it the design is found in a bounded number of steps and
// its ARL agrees with whole streams simulated independently.
// A CUSUM that rises once to 1 and then falls for ever: every path is censored above 1 (found
// on a fleet whose commissioning executions wear out: the search then returned an infinite
// threshold and the ARL at it was an internal error). The sample's ARL is 1 below 1 and the
// censored run length above it; the threshold is finite, above 1, and its ARL meets the target.
class RiseOnceModel : public StepModel {
 public:
  std::size_t StateSize() const override { return 0; }
  void Start(RandomStream&, std::span<std::int32_t>) const override {}
  double Step(std::int64_t j, RandomStream&, std::span<std::int32_t>) const override {
    return j == 0 ? 1.0 : -1.0;
  }
  double Scale() const override { return 1.0; }
};

TEST(RunLengthSample, EveryPathCensoredAboveALevelGivesAFiniteThreshold) {
  const RiseOnceModel model;
  SimulationDesignOptions options;
  options.paths = 8;
  RunLengthSample sample(model, options);
  const double target = 50.0;
  const double h = sample.ThresholdFor(target);
  EXPECT_TRUE(std::isfinite(h));
  EXPECT_GT(h, 1.0);
  EXPECT_EQ(sample.AverageRunLength(0.5), 1.0);
  EXPECT_EQ(sample.AverageRunLength(h),
            std::ceil(RunLengthSample::kCensorFactor * target) + 1.0);  // censored, a lower bound
  const SimulatedDesign design = DesignBySimulation(model, target, options);
  EXPECT_EQ(design.threshold, h);
}

TEST(ResampledDesign, AnOutlierInAShortWalkedPoolIsDesignedNotRefused) {
  constexpr int n = 60;
  std::mt19937_64 random(0);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd points(n, 3);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) points(i, c) = normal(random);  // one draw per statement
    points(i, 0) += 0.05 * i;
  }
  points.row(n / 2) *= 4.0;
  Eigen::MatrixXd d(n, n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n; ++k) d(i, k) = (points.row(i) - points.row(k)).norm();
  }
  const ExecutionPool pool{d, ConsecutiveDrift(d, 1.0), 8};
  const ConsecutiveDistanceModel model({pool}, {});
  const SimulatedDesign design = DesignBySimulation(model, 1000.0, {2000, 7});
  EXPECT_LT(static_cast<double>(design.steps),
            2000.0 * RunLengthSample::kCensorFactor * 1000.0 + 1.0);
  EXPECT_GE(design.average_run_length, 1000.0);
  double brute_se = 0.0;
  const double brute = BruteForceArl(pool, design.threshold, 4000, brute_se);
  EXPECT_NEAR(brute, design.average_run_length,
              3.0 * std::hypot(brute_se, design.standard_error) + 0.02 * brute);
}

// Closed forms: equal distances are exchangeable (all neighbours); distances that grow with the
// lag and have no spread among the increments allow only the narrowest walk (two successors).
TEST(ResampledDesign, ChooseNeighboursSeesExecutionsDriftApart) {
  const int n = 12;
  Eigen::MatrixXd flat = Eigen::MatrixXd::Constant(n, n, 1.0);
  flat.diagonal().setZero();
  EXPECT_EQ(ChooseNeighbours(flat), 0);
  Eigen::MatrixXd drifting(n, n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n; ++k) drifting(i, k) = i == k ? 0.0 : 1.0 + 0.1 * std::abs(i - k);
  }
  EXPECT_EQ(ChooseNeighbours(drifting), kMinNeighbours);
  // Increments with spread: the lag-l mean 3 + 0.1 (l - 1) passes the increments' mean plus
  // twice its standard error (sd 0.5 over 199 of them: 0.035) at lag 2, the cumulative mean a
  // lag or two later; far fewer than all.
  Eigen::MatrixXd noisy(200, 200);
  std::mt19937_64 random(5);
  std::normal_distribution<double> normal(0.0, 0.5);
  for (int i = 0; i < 200; ++i) {
    for (int k = 0; k < 200; ++k) {
      noisy(i, k) = i == k ? 0.0 : 3.0 + 0.1 * (std::abs(i - k) - 1) + normal(random);
    }
  }
  const long chosen = ChooseNeighbours(noisy);
  EXPECT_GE(chosen, 1);
  EXPECT_LE(chosen, 5);
  // Exchangeable executions: all of them, or a wide neighbourhood where noise stops it early;
  // too few to judge: all.
  const long exchangeable = ChooseNeighbours(PlanarPool(40, 11));
  EXPECT_TRUE(exchangeable == 0 || exchangeable > 10) << exchangeable;
  EXPECT_EQ(ChooseNeighbours(drifting.topLeftCorner(8, 8)), 0);
}

TEST(ResampledDesign, ConsecutiveIncrementsNeedALongerThresholdThanIidOnes) {
  // The same pool's consecutive distances taken as i.i.d. draws: their positive lag-1
  // dependence makes the resampled streams alarm sooner at the same h, so the design that
  // models it needs a larger threshold (the alarms study's excess of false alarms).
  const Eigen::MatrixXd d = PlanarPool(40, 5);
  std::vector<double> off;
  for (int k = 0; k < 40; ++k) {
    for (int i = 0; i < 40; ++i) {
      if (i != k) off.push_back(d(i, k));
    }
  }
  const Eigen::VectorXd all =
      Eigen::Map<Eigen::VectorXd>(off.data(), static_cast<long>(off.size()));
  const double drift = all.mean() + 0.5 * std::sqrt((all.array() - all.mean()).square().mean());
  const double consecutive =
      DesignBySimulation(ConsecutiveDistanceModel({{d, drift}}, {}), 300.0, {4000, 2}).threshold;
  const double iid =
      DesignBySimulation(IndependentDrawModel(all, drift), 300.0, {4000, 2}).threshold;
  EXPECT_GT(consecutive, iid * 1.05);
}

TEST(ResampledDesign, IndependentDrawsMatchTheEmpiricalChain) {
  Eigen::VectorXd values(30);
  for (int i = 0; i < 30; ++i) values(i) = 0.1 + 0.01 * i + 0.002 * (i % 7);
  const double drift = values.mean() + 0.5 * 0.09;
  const IndependentDrawModel model(values, drift);
  RunLengthSample sample(model, {20000, 8});
  sample.ExtendTo(0.3);
  const double chain = EmpiricalCusumAverageRunLength(values, drift, 0.3, 1600);
  EXPECT_NEAR(sample.AverageRunLength(0.3), chain, 3.0 * sample.StandardError(0.3) + 0.01 * chain);
}

TEST(ResampledDesign, TasksInterleaveInTheirOrder) {
  // Task 0 from a pool, task 1 a pool whose every step is 0 (its distances equal its drift),
  // interleaved 0, 1, 0, 1, ...: the CUSUM moves on task 0's steps only, so an alarm at task 0's
  // k-th step comes at step 2k - 1, and ARL = 2 ARL(task 0 alone) - 1.
  const Eigen::MatrixXd d = PlanarPool(8, 9);
  const ExecutionPool pool{d, 0.6 * d.maxCoeff()};
  const ExecutionPool flat{Eigen::MatrixXd::Constant(5, 5, 0.7), 0.7};
  const ConsecutiveDistanceModel alone({pool}, {});
  const ConsecutiveDistanceModel interleaved({pool, flat}, {0, 1});
  RunLengthSample single(alone, {20000, 4});
  RunLengthSample two(interleaved, {20000, 5});
  single.ExtendTo(4.0);
  two.ExtendTo(4.0);
  EXPECT_GT(single.AverageRunLength(4.0), 20.0);
  EXPECT_NEAR(two.AverageRunLength(4.0), 2.0 * single.AverageRunLength(4.0) - 1.0,
              3.0 * std::hypot(two.StandardError(4.0), 2.0 * single.StandardError(4.0)));
  EXPECT_THROW(ConsecutiveDistanceModel({pool, pool}, {}), InputError);
  EXPECT_THROW(ConsecutiveDistanceModel({pool}, {1}), InputError);
}

TEST(ResampledDesign, RefusesWhatHasNoRunLength) {
  const Eigen::MatrixXd d = PlanarPool(5, 1);
  EXPECT_THROW(ConsecutiveDistanceModel({{d, d.maxCoeff() + 1.0}}, {}), InputError);
  // A drift just under the largest distance: even h -> 0 runs for very long.
  const ConsecutiveDistanceModel rare({{d, d.maxCoeff() - 1e-9}}, {});
  EXPECT_THROW(DesignBySimulation(rare, 5.0, {200, 1}), InputError);
  EXPECT_THROW(DesignBySimulation(GaussianSteps(), 1.0, {200, 1}), InputError);
  EXPECT_THROW(RunLengthSample(GaussianSteps(), {1, 1}), InputError);
  EXPECT_THROW(AugmentedChainAverageRunLength({d, 1.0}, 1.0, 1000), InputError);
}

TEST(ResampledDesign, ConsecutiveDriftIsTheMeanPlusKappaSdOfTheChain) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(4, 4);
  d(0, 1) = d(1, 0) = 1.0;
  d(1, 2) = d(2, 1) = 2.0;
  d(2, 3) = d(3, 2) = 4.0;
  d(0, 3) = d(3, 0) = 100.0;  // not consecutive: unused
  // increments 1, 2, 4: mean 7/3, sd sqrt(7/3)
  EXPECT_NEAR(ConsecutiveDrift(d, 2.0), 7.0 / 3.0 + 2.0 * std::sqrt(7.0 / 3.0), 1e-12);
}

// --- the bootstrap guarantee on a known in-control generator ------------------------------------

TEST(ResampledDesign, GuaranteeHoldsInASyntheticStudy) {
  // The truth: executions are points of the plane drawn N(0, I), represented by a pool of 1,500
  // of them (a commissioning of 40 draws from it). Each commissioning designs a guaranteed
  // threshold for ARL 60 with coverage 0.9; its conditional ARL is the truth's ARL for the
  // commissioning's drift and threshold.
  constexpr int kCommissionings = 60, kCommissioningSize = 40, kTruthSize = 1500;
  constexpr double kTarget = 60.0, kKappa = 0.5;
  const Eigen::MatrixXd truth = PlanarPool(kTruthSize, 2024);
  std::mt19937_64 random(17);
  std::uniform_int_distribution<int> pick(0, kTruthSize - 1);
  int kept = 0, kept_unadjusted = 0;
  for (int r = 0; r < kCommissionings; ++r) {
    std::vector<int> members(kCommissioningSize);
    for (int& m : members) m = pick(random);
    Eigen::MatrixXd d(kCommissioningSize, kCommissioningSize);
    for (int k = 0; k < kCommissioningSize; ++k) {
      for (int i = 0; i < kCommissioningSize; ++i) d(i, k) = truth(members[i], members[k]);
    }
    GuaranteeOptions options;
    options.kappa = kKappa;
    options.replicates = 100;
    options.bootstrap_paths = 300;
    options.simulation = {1000, static_cast<std::uint64_t>(r)};
    const GuaranteedDesign design = DesignGuaranteedThreshold({{d}}, {}, kTarget, options);
    ASSERT_TRUE(std::isfinite(design.threshold)) << design.threshold;
    EXPECT_GE(design.threshold, design.unadjusted.threshold);
    // The bootstrap's own CARLs at the adjusted threshold: those of the replicates whose error
    // is at least the one the adjustment used reach the target, so their share is the coverage
    // and their 10th percentile sits at the target (within the paths' error).
    EXPECT_GE(design.share_reaching, 0.9 - 1e-12);
    EXPECT_LE(design.share_reaching, 0.95);
    EXPECT_NEAR(design.carl_q10, kTarget, 0.25 * kTarget);
    EXPECT_LE(design.carl_q10, design.carl_q50);
    EXPECT_LE(design.carl_q50, design.carl_q90);
    const ConsecutiveDistanceModel model({{truth, ConsecutiveDrift(d, kKappa)}}, {});
    RunLengthSample carl(model, {1500, 1000 + static_cast<std::uint64_t>(r)});
    carl.ExtendTo(std::max(design.threshold, design.unadjusted.threshold));
    kept += carl.AverageRunLength(design.threshold) >= kTarget;
    kept_unadjusted += carl.AverageRunLength(design.unadjusted.threshold) >= kTarget;
  }
  const double share = static_cast<double>(kept) / kCommissionings;
  const double binomial_se = std::sqrt(0.9 * 0.1 / kCommissionings);
  EXPECT_NEAR(share, 0.9, 3.0 * binomial_se) << kept << " of " << kCommissionings;
  RecordProperty("kept", kept);
  RecordProperty("kept_unadjusted", kept_unadjusted);
  // Without the adjustment about half the commissionings fall short.
  EXPECT_LT(static_cast<double>(kept_unadjusted) / kCommissionings, 0.75);
}

// --- the design's control: a stop flag and progress, no part of the result ---------------------

TEST(ResampledDesign, ADesignTellsItsProgressAndStopsWhenAsked) {
  const GaussianSteps model;
  SimulationDesignOptions options{1000, 5};
  const double plain = DesignBySimulation(model, 500.0, options).threshold;
  std::vector<long long> done;
  options.control.progress = [&](long long d, long long total, const char* what) {
    EXPECT_EQ(total, static_cast<long long>(kMaxDesignSteps));
    EXPECT_STREQ(what, kDesignStepsCounted);
    done.push_back(d);
  };
  const SimulatedDesign told = DesignBySimulation(model, 500.0, options);
  EXPECT_EQ(told.threshold, plain);
  ASSERT_FALSE(done.empty());
  EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
  // Told at every 65,536th increment of the design, however its paths divide them.
  EXPECT_EQ(static_cast<long long>(done.size()), told.steps / 65536);
  EXPECT_EQ(done.front(), 65536);
  std::atomic<bool> stop{false};
  long calls = 0;
  options.control.stop = &stop;
  options.control.progress = [&](long long, long long, const char*) {
    if (++calls == 3) stop = true;
  };
  EXPECT_THROW(DesignBySimulation(model, 500.0, options), Interrupted);
  EXPECT_EQ(calls, 3);  // the next poll stops it
}

TEST(ResampledDesign, AGuaranteeTellsItsReplicatesAndStopsWhenAsked) {
  const Eigen::MatrixXd d = PlanarPool(30, 9);
  GuaranteeOptions options;
  options.kappa = 0.5;
  options.replicates = 20;
  options.bootstrap_paths = 200;
  options.simulation = {400, 3};
  const double plain = DesignGuaranteedThreshold({{d}}, {}, 50.0, options).threshold;
  std::vector<long long> done;
  options.simulation.control.progress = [&](long long n, long long total, const char* what) {
    EXPECT_EQ(total, 20);
    EXPECT_STREQ(what, kReplicatesCounted);
    done.push_back(n);
  };
  EXPECT_EQ(DesignGuaranteedThreshold({{d}}, {}, 50.0, options).threshold, plain);
  // Told again from inside a replicate's designs (the count unchanged) as they poll.
  EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
  done.erase(std::unique(done.begin(), done.end()), done.end());
  std::vector<long long> each(21);
  std::iota(each.begin(), each.end(), 0LL);
  EXPECT_EQ(done, each);
  std::atomic<bool> stop{false};
  options.simulation.control.stop = &stop;
  options.simulation.control.progress = [&](long long n, long long, const char*) {
    if (n == 5) stop = true;
  };
  EXPECT_THROW(DesignGuaranteedThreshold({{d}}, {}, 50.0, options), Interrupted);
}

}  // namespace
}  // namespace repmon::monitor
