// Closed-loop executions: tracking, reproducibility, and failures as a status.

#include <gtest/gtest.h>

#include "repmon/sim/simulator.hpp"

namespace repmon::sim {
namespace {

Task PickAndPlace() {
  Task task;
  task.name = "test-pick-and-place";
  task.start = Vector2(0.2, -0.3);
  task.moves = {{Vector2(1.0, -1.2), 0.3}, {Vector2(0.3, 0.2), 0.3}, {Vector2(0.2, -0.3), 0.3}};
  return task;
}

TEST(Simulator, TracksTheReferenceOnTheMotorSide) {
  const Task task = PickAndPlace();
  const Reference reference(task);
  const Execution e = Simulate(SimulationSetup{}, task, reference, {30.0, Vector2::Zero(), 1});
  ASSERT_EQ(e.status, ExecutionStatus::kOk) << e.message;
  // Bound documented in docs/model.md: 0.05 rad on the motor side (0.24 mrad on joint 1's arm).
  EXPECT_LT(e.max_tracking_error, 0.05);
  EXPECT_GT(e.dphi.col(0).cwiseAbs().maxCoeff(), 200.0) << "the task reaches high motor speeds";
  EXPECT_EQ(e.time.size(), e.tau.rows());
  EXPECT_NEAR(e.time(1) - e.time(0), 1e-3, 1e-15);
}

TEST(Simulator, SameSeedSameRunOtherSeedOtherNoise) {
  const Task task = PickAndPlace();
  const Reference reference(task);
  const SimulationSetup setup;
  const Execution a = Simulate(setup, task, reference, {40.0, Vector2(10.0, 0.0), 7});
  const Execution b = Simulate(setup, task, reference, {40.0, Vector2(10.0, 0.0), 7});
  const Execution c = Simulate(setup, task, reference, {40.0, Vector2(10.0, 0.0), 8});
  EXPECT_TRUE(a.tau == b.tau);
  EXPECT_TRUE(a.phi == b.phi);
  EXPECT_FALSE(a.tau == c.tau);
  // Different noise, same task: the torques differ only by noise-sized amounts.
  EXPECT_LT((a.tau - c.tau).cwiseAbs().maxCoeff(), 0.5);
}

TEST(Simulator, WearRaisesTheTorqueNeededAtLowSpeed) {
  const Task task = PickAndPlace();
  const Reference reference(task);
  SimulationSetup setup;
  setup.disturbances.torque_noise = 0.0;
  const Execution fresh = Simulate(setup, task, reference, {30.0, Vector2::Zero(), 3});
  const Execution worn = Simulate(setup, task, reference, {30.0, Vector2(35.0, 0.0), 3});
  double fresh_sum = 0, worn_sum = 0;
  for (Eigen::Index i = 0; i < fresh.tau.rows(); ++i) {
    const double v = fresh.dphi(i, 0);
    if (v > 10.0 && v < 60.0) {
      fresh_sum += fresh.tau(i, 0);
      worn_sum += worn.tau(i, 0);
    }
  }
  EXPECT_GT(worn_sum, fresh_sum);
}

TEST(Simulator, SolverFailureIsAStatusWithTheFlagName) {
  const Task task = PickAndPlace();
  const Reference reference(task);
  SimulationSetup setup;
  setup.model.gear[0].stiffness_high = 1e12;  // absurd stiffness
  setup.model.gear[0].stiffness_low = 1e12;
  setup.integrator.max_steps = 50;
  const Execution e = Simulate(setup, task, reference, {30.0, Vector2::Zero(), 1});
  EXPECT_EQ(e.status, ExecutionStatus::kFailed);
  EXPECT_NE(e.message.find("CV_"), std::string::npos) << e.message;
}

}  // namespace
}  // namespace repmon::sim

namespace repmon::sim {
namespace {

// Accuracy: tightening CVODE's tolerances tenfold moves the recorded torque by less than 0.1 % of
// its range. Encoder quantisation is off here: a state difference far below the tolerance can flip
// one encoder count and so one torque sample, which measures the encoder, not the integrator.
TEST(Simulator, TorqueConvergesWhenTolerancesTighten) {
  const Task task = PickAndPlace();
  const Reference reference(task);
  SimulationSetup loose;
  loose.disturbances.encoder_counts_per_revolution = 0.0;
  SimulationSetup tight = loose;
  tight.integrator.relative_tolerance /= 10.0;
  tight.integrator.absolute_tolerance /= 10.0;
  const Execution a = Simulate(loose, task, reference, {50.0, Vector2(20.0, 0.0), 5});
  const Execution b = Simulate(tight, task, reference, {50.0, Vector2(20.0, 0.0), 5});
  for (int joint = 0; joint < 2; ++joint) {
    const double range = b.tau.col(joint).maxCoeff() - b.tau.col(joint).minCoeff();
    const double change = (a.tau.col(joint) - b.tau.col(joint)).cwiseAbs().maxCoeff();
    EXPECT_LT(change, 1e-3 * range) << "joint " << joint << ": change " << change << " of " << range;
  }
}

}  // namespace
}  // namespace repmon::sim
