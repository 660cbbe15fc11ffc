// The monitoring pipeline with several tasks (Sec. 3.2): each task is monitored against itself,
// exactly as the pipeline monitors that task's executions alone, and one CUSUM runs over all
// increments in log order, each against its own task's drift.

#include "repmon/monitor/pipeline.hpp"

#include <gtest/gtest.h>

#include <random>

#include "repmon/error.hpp"

namespace repmon::monitor {
namespace {

// Executions of two tasks with different torque levels, wear shifting both after execution 12.
struct TwoTaskLog {
  std::vector<Eigen::VectorXd> executions;
  std::vector<std::string> labels, tasks;
};

TwoTaskLog MakeTwoTaskLog() {
  TwoTaskLog log;
  std::mt19937_64 random(42);
  std::normal_distribution<double> noise(0.0, 1.0);
  // An irregular interleaving: A A B A B B A B ...
  const std::string pattern = "AABABBABAABBBAABABAB";
  for (std::size_t j = 0; j < pattern.size(); ++j) {
    const bool a = pattern[j] == 'A';
    const double wear = j < 12 ? 0.0 : 0.3 * static_cast<double>(j - 11);
    Eigen::VectorXd x(400);
    for (auto& v : x) v = (a ? 0.0 : 5.0) + (a ? 1.0 : 2.0) * noise(random) + wear;
    log.executions.push_back(x);
    log.labels.push_back(std::to_string(j));  // (a "e" + ... here trips GCC 12's -Wrestrict)
    log.tasks.emplace_back(1, pattern[j]);
  }
  return log;
}

PipelineOptions Options() {
  PipelineOptions options;
  options.nominal = 4;
  options.threshold = 0.2;
  return options;
}

// On the commissioning grid (the default) the mass of an execution beyond the commissioning's
// range counts: half of one execution's samples moved far beyond the grid makes it as far from
// the reference as the Hellinger distance of two laws sharing half their mass,
// sqrt(1 - sqrt(1/2)) = 0.541; without the overflow cells that half would be dropped and the
// rest renormalised, and the execution would look like the reference. (Two in-control
// executions here are 0.03 apart; the split one came within 0.0004 of the closed form, and
// sampling noise enters it only at second order, so 0.01 is a wide bound.)
TEST(PipelineGrid, MassBeyondTheCommissioningRangeCounts) {
  std::mt19937_64 random(8);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<Eigen::VectorXd> executions;
  for (int j = 0; j < 8; ++j) {
    Eigen::VectorXd x(2000);
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      x(i) = noise(random) + (j == 6 && i % 2 == 1 ? 40.0 : 0.0) + (j == 7 ? 40.0 : 0.0);
    }
    executions.push_back(x);
  }
  PipelineOptions options;
  options.nominal = 5;
  options.threshold = 0.1;
  // One bandwidth for all (the normal rule would widen the split execution's kernels).
  options.density.bandwidth = {BandwidthRule::kFixed, 0.3};
  const PipelineResult r = MonitorExecutions(executions, options);
  EXPECT_LT(r.tasks[0].grid.upper, 20.0);      // the far samples lie beyond the grid
  EXPECT_LT(r.distance_to_reference(5), 0.1);  // in control
  EXPECT_NEAR(r.distance_to_reference(6), std::sqrt(1.0 - std::sqrt(0.5)), 0.01);
  EXPECT_NEAR(r.distance_to_reference(7), 1.0, 1e-12);  // wholly beyond
  options.density.overflow_cells = false;
  options.grid_policy = GridPolicy::kLookAhead;
  options.grid.range = std::pair(r.tasks[0].grid.lower, r.tasks[0].grid.upper);
  const std::vector<Eigen::VectorXd> first_seven(executions.begin(), executions.begin() + 7);
  const PipelineResult renormalised = MonitorExecutions(first_seven, options);
  EXPECT_LT(renormalised.distance_to_reference(6), 0.1);  // the half beyond went unseen
}

TEST(PipelineTasks, EachTaskIsMonitoredAsItWouldBeAlone) {
  const TwoTaskLog log = MakeTwoTaskLog();
  const PipelineResult r = MonitorExecutions(log.executions, Options(), log.labels, log.tasks);
  ASSERT_EQ(r.tasks.size(), 2u);
  EXPECT_EQ(r.tasks[0].name, "A");
  EXPECT_EQ(r.tasks[1].name, "B");
  Eigen::VectorXd drift_per_step(r.increments.size());
  for (std::size_t t = 0; t < 2; ++t) {
    std::vector<Eigen::VectorXd> alone;
    std::vector<std::size_t> positions;
    for (std::size_t j = 0; j < log.executions.size(); ++j) {
      if (log.tasks[j] == r.tasks[t].name) {
        alone.push_back(log.executions[j]);
        positions.push_back(j);
      }
    }
    const PipelineResult single = MonitorExecutions(alone, Options());
    EXPECT_EQ(r.tasks[t].executions, alone.size());
    EXPECT_EQ(r.tasks[t].drift.Value(), single.tasks[0].drift.Value());
    EXPECT_EQ(r.tasks[t].grid.lower, single.tasks[0].grid.lower);
    for (std::size_t k = 0; k < positions.size(); ++k) {
      EXPECT_EQ(r.distance_to_reference(static_cast<Eigen::Index>(positions[k])),
                single.distance_to_reference(static_cast<Eigen::Index>(k)));
      EXPECT_EQ(r.task_of[positions[k]], t);
    }
    // The task's increments appear, in order, at the executions that end them.
    std::size_t k = 0;
    for (std::size_t i = 0; i < r.increment_end.size(); ++i) {
      if (r.task_of[r.increment_end[i]] != t) continue;
      EXPECT_EQ(r.increment_end[i], positions[k + 1]);
      EXPECT_EQ(r.increments(static_cast<Eigen::Index>(i)),
                single.increments(static_cast<Eigen::Index>(k)));
      drift_per_step(static_cast<Eigen::Index>(i)) = single.tasks[0].drift.Value();
      ++k;
    }
    EXPECT_EQ(k, alone.size() - 1);
  }
  // One CUSUM over all increments, each against its task's drift.
  const CusumResult expected = RunCusum(r.increments, drift_per_step, {0.2, false});
  EXPECT_EQ(r.cusum.statistic, expected.statistic);
  ASSERT_TRUE(r.cusum.first_alarm.has_value());
  EXPECT_GE(r.increment_end[static_cast<std::size_t>(*r.cusum.first_alarm)], 12u);
}

TEST(PipelineTasks, OneTaskLabelIsNoTaskLabel) {
  const TwoTaskLog log = MakeTwoTaskLog();
  PipelineOptions options = Options();
  options.threshold.reset();
  options.arl = 500.0;
  options.kappa = 0.5;  // at 3, none of 4 nominal executions' distances exceeds the drift
  const PipelineResult plain = MonitorExecutions(log.executions, options, log.labels);
  const PipelineResult labelled = MonitorExecutions(
      log.executions, options, log.labels, std::vector<std::string>(log.executions.size(), "T"));
  EXPECT_EQ(plain.distance_to_reference, labelled.distance_to_reference);
  EXPECT_EQ(plain.increments, labelled.increments);
  EXPECT_EQ(plain.cusum.statistic, labelled.cusum.statistic);
  EXPECT_EQ(plain.threshold, labelled.threshold);
  EXPECT_EQ(labelled.tasks[0].name, "T");
}

TEST(PipelineTasks, ATaskWithTooFewExecutionsIsNamed) {
  TwoTaskLog log = MakeTwoTaskLog();
  log.tasks.back().assign(1, 'C');  // (assigning "C" trips GCC 12's -Wrestrict)
  try {
    MonitorExecutions(log.executions, Options(), log.labels, log.tasks);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("task 'C' has 1 monitored executions, fewer than the 4"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(MonitorExecutions(log.executions, Options(), log.labels, {"A", "B"}), InputError);
}

// The resampled design's exchangeability check: nominal executions whose level drifts (a warm-up)
// have distances to the first that trend, stationary ones do not; and the design is reproducible.
TEST(PipelineResampledDesign, FlagsNominalExecutionsThatDriftApart) {
  std::mt19937_64 random(21);
  std::normal_distribution<double> normal;
  auto log = [&](double drift_per_execution) {
    std::vector<Eigen::VectorXd> executions;
    for (int j = 0; j < 30; ++j) {
      Eigen::VectorXd x(400);
      for (auto& v : x) v = normal(random) + drift_per_execution * j;
      executions.push_back(std::move(x));
    }
    return executions;
  };
  PipelineOptions options;
  options.nominal = 20;
  options.kappa = 0.5;
  options.arl = 100.0;
  options.simulation.paths = 500;
  const PipelineResult stable = MonitorExecutions(log(0.0), options);
  const PipelineResult warming = MonitorExecutions(log(0.05), options);
  ASSERT_TRUE(stable.design && warming.design);
  ASSERT_TRUE(stable.design->exchangeability.at(0) && warming.design->exchangeability.at(0));
  EXPECT_FALSE(stable.design->exchangeability[0]->Trends());
  EXPECT_TRUE(warming.design->exchangeability[0]->Trends());
  EXPECT_EQ(stable.design->simulated->paths, 500);
  ASSERT_TRUE(stable.threshold.has_value());
  EXPECT_EQ(*stable.threshold, stable.design->simulated->threshold);
  // The drifting log's successors are drawn near in time, which shortens the threshold against
  // drawing them from anywhere (distant pairs differ by the drift as well).
  ASSERT_EQ(warming.design->neighbours.size(), 1U);
  EXPECT_GT(warming.design->neighbours[0], 0);
  EXPECT_LT(warming.design->neighbours[0], 10);
  options.design_neighbours = 0;
  const PipelineResult anywhere = MonitorExecutions(log(0.05), options);
  ASSERT_TRUE(anywhere.design && anywhere.threshold && warming.threshold);
  EXPECT_EQ(anywhere.design->neighbours.at(0), 0);
  EXPECT_GT(*anywhere.threshold, *warming.threshold);
  // The guarantee's bootstrap takes the executions as exchangeable: no neighbourhood with it.
  options.design_neighbours = 3;
  options.arl_guarantee = 0.9;
  EXPECT_THROW(MonitorExecutions(log(0.0), options), InputError);
}

}  // namespace
}  // namespace repmon::monitor
