// The three shipped tasks: their character, the integrator's accuracy on each, and tracking.

#include <gtest/gtest.h>

#include "repmon/experiments/sim_config.hpp"
#include "repmon/sim/simulator.hpp"
#include "test_paths.hpp"

namespace repmon::experiments {
namespace {

class ShippedTask : public ::testing::TestWithParam<std::string> {
 protected:
  sim::Task task =
      LoadTask(std::string(repmon::testing::kSourceDir) + "/configs/tasks/" + GetParam() + ".json");
};

TEST_P(ShippedTask, LastsEightToTwelveSeconds) {
  const sim::Reference reference(task);
  EXPECT_GE(reference.Duration(), 8.0);
  EXPECT_LE(reference.Duration(), 12.0);
}

// The default integrator against CVODE's BDF at tolerances of 1e-10: the recorded torque within
// 0.01 % of its range on both joints, with the noise sources on and with all of them off.
// Quantisation is off in both: one flipped encoder count moves a torque sample by ~0.01 N m and
// would measure the encoder, not the integrator.
sim::SimulationSetup TightBdf(sim::SimulationSetup setup) {
  setup.integrator.method = sim::IntegrationMethod::kBdf;
  setup.integrator.fixed_point_iteration = false;
  setup.integrator.angle_tolerance = 1e-10;
  setup.integrator.speed_tolerance = 1e-10;
  setup.integrator.max_steps = 1000000;
  return setup;
}

void ExpectDefaultMatchesTightBdf(const sim::Task& task, const sim::SimulationSetup& setup) {
  const sim::Reference reference(task);
  const sim::ExecutionConditions conditions{55.0, sim::Vector2(35.0, 0.0), 21};
  const sim::Execution fast = sim::Simulate(setup, task, reference, conditions);
  const sim::Execution exact = sim::Simulate(TightBdf(setup), task, reference, conditions);
  ASSERT_EQ(fast.status, sim::ExecutionStatus::kOk) << fast.message;
  ASSERT_EQ(exact.status, sim::ExecutionStatus::kOk) << exact.message;
  for (int joint = 0; joint < 2; ++joint) {
    const double range = exact.tau.col(joint).maxCoeff() - exact.tau.col(joint).minCoeff();
    const double change = (fast.tau.col(joint) - exact.tau.col(joint)).cwiseAbs().maxCoeff();
    EXPECT_LT(change, 1e-4 * range) << "joint " << joint << ": " << change << " of " << range;
  }
  // docs/model.md states the bound: 0.05 rad motor side (under 0.25 mrad at joint 1's arm).
  EXPECT_LT(fast.max_tracking_error, 0.05);
}

TEST_P(ShippedTask, TorqueMatchesTightBdfWithNoise) {
  sim::SimulationSetup setup;
  setup.disturbances.encoder_counts_per_revolution = 0.0;
  ExpectDefaultMatchesTightBdf(task, setup);
}

TEST_P(ShippedTask, TorqueMatchesTightBdfWithoutNoise) {
  sim::SimulationSetup setup;
  setup.disturbances.encoder_counts_per_revolution = 0.0;
  setup.disturbances.encoder_noise = 0.0;
  setup.disturbances.torque_noise = 0.0;
  setup.disturbances.disturbance_sd = 0.0;
  ExpectDefaultMatchesTightBdf(task, setup);
}

INSTANTIATE_TEST_SUITE_P(Tasks, ShippedTask,
                         ::testing::Values("pick-and-place", "stop-and-go", "continuous"));

TEST(ShippedTasks, DifferInCharacterAndReachHighSpeeds) {
  double fastest = 0.0;
  for (const char* name : {"pick-and-place", "continuous"}) {
    const sim::Task task =
        LoadTask(std::string(repmon::testing::kSourceDir) + "/configs/tasks/" + name + ".json");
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
