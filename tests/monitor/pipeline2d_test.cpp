// The pipeline on two-signal executions: its streamed estimates against the batch ones of
// EstimateOnSharedGrid2D and against estimates on the commissioning grid, the symmetry of swapping
// the two signals, a shift that the CUSUM must see only once it starts, and the options a 2-D
// estimate cannot take.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "repmon/error.hpp"
#include "repmon/monitor/density2d.hpp"
#include "repmon/monitor/pipeline.hpp"

namespace repmon::monitor {
namespace {

// Correlated pairs (x, y) per execution; from execution `shift_from` on, y moves up by `shift`
// per execution (a wear-like drift in the second signal only).
std::vector<PairedSamples> PairedLog(std::size_t count, std::size_t shift_from, double shift) {
  std::mt19937_64 random(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<PairedSamples> log;
  for (std::size_t j = 0; j < count; ++j) {
    const double offset = j < shift_from ? 0.0 : shift * static_cast<double>(j - shift_from + 1);
    PairedSamples s{Eigen::VectorXd(600), Eigen::VectorXd(600)};
    for (Eigen::Index k = 0; k < 600; ++k) {
      const double a = noise(random);
      const double b = noise(random);
      s.x(k) = 2.0 * a;
      s.y(k) = 0.6 * a + 0.8 * b + offset;
    }
    log.push_back(s);
  }
  return log;
}

PipelineOptions Options() {
  PipelineOptions options;
  options.grid.grid_size = 96;
  options.nominal = 6;
  options.threshold = 0.05;
  return options;
}

// The look-ahead grid covers every execution: the batch estimates' grid.
TEST(Pipeline2D, StreamedDistancesAreTheBatchEstimatesDistances) {
  const std::vector<PairedSamples> log = PairedLog(10, 6, 0.2);
  PipelineOptions options = Options();
  options.grid_policy = GridPolicy::kLookAhead;
  const PipelineResult r = MonitorExecutions2D(log, options);
  const std::vector<DensityEstimate2D> batch = EstimateOnSharedGrid2D(log, {}, 96);
  ASSERT_EQ(r.tasks.size(), 1u);
  EXPECT_EQ(r.tasks[0].grid, batch[0].grid.x);
  ASSERT_TRUE(r.tasks[0].grid_y.has_value());
  EXPECT_EQ(*r.tasks[0].grid_y, batch[0].grid.y);
  for (std::size_t k = 0; k < log.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    EXPECT_EQ(r.distance_to_reference(i), Distance2D(batch[0], batch[k])) << k;
    if (k > 0) {
      EXPECT_EQ(r.increments(i - 1), Distance2D(batch[k - 1], batch[k])) << k;
    }
  }
}

// The commissioning grid (the default) is the nominal executions' covering grid widened on each
// axis by half their samples' range; every execution is estimated on it with its own bandwidths.
TEST(Pipeline2D, OnTheCommissioningGridTheNominalExecutionsFixTheGrid) {
  const std::vector<PairedSamples> log = PairedLog(10, 6, 0.4);
  const PipelineOptions options = Options();
  const PipelineResult r = MonitorExecutions2D(log, options);
  const std::vector<PairedSamples> nominal(log.begin(), log.begin() + options.nominal);
  Grid2D grid = PlanSharedGrid2D(nominal, {}, 96).grid;
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
  for (const PairedSamples& s : nominal) {
    x_lo = std::min(x_lo, s.x.minCoeff()), x_hi = std::max(x_hi, s.x.maxCoeff());
    y_lo = std::min(y_lo, s.y.minCoeff()), y_hi = std::max(y_hi, s.y.maxCoeff());
  }
  grid.x.lower -= 0.5 * (x_hi - x_lo), grid.x.upper += 0.5 * (x_hi - x_lo);
  grid.y.lower -= 0.5 * (y_hi - y_lo), grid.y.upper += 0.5 * (y_hi - y_lo);
  EXPECT_EQ(r.tasks[0].grid, grid.x);
  EXPECT_EQ(*r.tasks[0].grid_y, grid.y);
  std::vector<DensityEstimate2D> estimates;
  for (const PairedSamples& s : log) {
    Density2DOptions own;
    own.bandwidth = PlanSharedGrid2D(std::vector<PairedSamples>{s}, {}, 96).bandwidths.front();
    estimates.push_back(EstimateDensity2D(s.x, s.y, grid, own));
  }
  for (std::size_t k = 0; k < log.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    EXPECT_EQ(r.distance_to_reference(i), Distance2D(estimates[0], estimates[k])) << k;
    if (k > 0) {
      EXPECT_EQ(r.increments(i - 1), Distance2D(estimates[k - 1], estimates[k])) << k;
    }
  }
}

// Swapping x and y transposes every estimate and its grid; the distances are sums over the same
// points in another order, so they agree to round-off.
TEST(Pipeline2D, SwappingTheSignalsChangesNoDistance) {
  const std::vector<PairedSamples> log = PairedLog(9, 5, 0.3);
  std::vector<PairedSamples> swapped;
  for (const PairedSamples& s : log) swapped.push_back({s.y, s.x});
  PipelineOptions options = Options();
  options.reference = ReferenceKind::kPooled;
  const PipelineResult a = MonitorExecutions2D(log, options);
  const PipelineResult b = MonitorExecutions2D(swapped, options);
  EXPECT_EQ(a.tasks[0].grid, *b.tasks[0].grid_y);
  for (Eigen::Index k = 0; k < a.distance_to_reference.size(); ++k) {
    EXPECT_NEAR(a.distance_to_reference(k), b.distance_to_reference(k), 1e-12) << k;
  }
  for (Eigen::Index k = 0; k < a.increments.size(); ++k) {
    EXPECT_NEAR(a.increments(k), b.increments(k), 1e-12) << k;
  }
}

TEST(Pipeline2D, AShiftInTheSecondSignalAlarmsOnlyOnceItStarts) {
  const std::vector<PairedSamples> log = PairedLog(16, 10, 0.25);
  const PipelineResult r = MonitorExecutions2D(log, Options());
  ASSERT_TRUE(r.cusum.first_alarm.has_value());
  // Increment k ends at execution k + 1; the shift starts at execution 10.
  EXPECT_GE(*r.cusum.first_alarm + 1, 10);
  for (Eigen::Index k = 0; k + 1 < 10; ++k) EXPECT_EQ(r.cusum.statistic(k), 0.0) << k;
  EXPECT_GT(r.distance_to_reference(15), 5.0 * r.distance_to_reference(5));
}

TEST(Pipeline2D, OptionsA2DEstimateCannotTakeAreRefused) {
  const std::vector<PairedSamples> log = PairedLog(8, 8, 0.0);
  PipelineOptions sj = Options();
  sj.density.bandwidth.rule = BandwidthRule::kSheatherJones;
  EXPECT_THROW(MonitorExecutions2D(log, sj), InputError);
  PipelineOptions w1 = Options();
  w1.metric = Metric::kWasserstein;
  EXPECT_THROW(MonitorExecutions2D(log, w1), InputError);
  PipelineOptions range = Options();
  range.grid.range = std::pair(-1.0, 1.0);
  EXPECT_THROW(MonitorExecutions2D(log, range), InputError);
  std::vector<PairedSamples> flat = log;
  flat[3].y.setConstant(1.0);
  try {
    MonitorExecutions2D(flat, Options(), {"a", "b", "c", "d", "e", "f", "g", "h"});
    ADD_FAILURE() << "accepted a constant second signal";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("execution 'd': its second signal"), std::string::npos)
        << e.what();
  }
  PipelineOptions skip = Options();
  skip.on_degenerate = DegeneratePolicy::kSkip;
  const PipelineResult r = MonitorExecutions2D(flat, skip);
  ASSERT_EQ(r.left_out.size(), 1u);
  EXPECT_EQ(r.left_out[0].first, 3u);
}

}  // namespace
}  // namespace repmon::monitor
