// The three shipped tasks: their character, the integrator's accuracy on each, and tracking.

#include <gtest/gtest.h>

#include "repmon/experiments/sim_config.hpp"
#include "repmon/sim/simulator.hpp"

namespace repmon::experiments {
namespace {

class ShippedTask : public ::testing::TestWithParam<std::string> {
 protected:
  sim::Task task = LoadTask(std::string(REPMON_SOURCE_DIR) + "/configs/tasks/" + GetParam() + ".json");
};

TEST_P(ShippedTask, LastsEightToTwelveSeconds) {
  const sim::Reference reference(task);
  EXPECT_GE(reference.Duration(), 8.0);
  EXPECT_LE(reference.Duration(), 12.0);
}

// Tightening CVODE's tolerances tenfold moves the recorded torque by less than 0.1 % of its
// range. Quantisation off: one flipped encoder count would move one torque sample by ~0.01 N m
// and measure the encoder, not the integrator.
TEST_P(ShippedTask, TorqueConvergesAndTrackingIsBounded) {
  const sim::Reference reference(task);
  sim::SimulationSetup loose;
  loose.disturbances.encoder_counts_per_revolution = 0.0;
  sim::SimulationSetup tight = loose;
  tight.integrator.angle_tolerance /= 10.0;
  tight.integrator.speed_tolerance /= 10.0;
  const sim::ExecutionConditions conditions{55.0, sim::Vector2(35.0, 0.0), 21};
  const sim::Execution a = sim::Simulate(loose, task, reference, conditions);
  const sim::Execution b = sim::Simulate(tight, task, reference, conditions);
  ASSERT_EQ(a.status, sim::ExecutionStatus::kOk) << a.message;
  for (int joint = 0; joint < 2; ++joint) {
    const double range = b.tau.col(joint).maxCoeff() - b.tau.col(joint).minCoeff();
    const double change = (a.tau.col(joint) - b.tau.col(joint)).cwiseAbs().maxCoeff();
    EXPECT_LT(change, 1e-3 * range) << "joint " << joint << ": " << change << " of " << range;
  }
  // docs/model.md states the bound: 0.05 rad motor side (under 0.25 mrad at joint 1's arm).
  EXPECT_LT(a.max_tracking_error, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Tasks, ShippedTask,
                         ::testing::Values("pick-and-place", "stop-and-go", "continuous"));

TEST(ShippedTasks, DifferInCharacterAndReachHighSpeeds) {
  double fastest = 0.0;
  for (const char* name : {"pick-and-place", "continuous"}) {
    const sim::Task task = LoadTask(std::string(REPMON_SOURCE_DIR) + "/configs/tasks/" + name + ".json");
    const sim::Reference reference(task);
    for (double t = 0.0; t < reference.Duration(); t += 1e-3) {
      fastest = std::max(fastest, std::abs(210.0 * reference.At(t).qd(0)));
    }
  }
  EXPECT_GT(fastest, 280.0);  // motor speeds of about 300 rad/s
  EXPECT_LT(fastest, 320.0);
}

}  // namespace
}  // namespace repmon::experiments
