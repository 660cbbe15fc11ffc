// The reference table: each sample is what Simulate computes without it, and an execution that
// reads it is the same to the bit as one that does not.

#include <gtest/gtest.h>

#include "repmon/error.hpp"
#include "repmon/sim/reference_samples.hpp"

namespace repmon::sim {
namespace {

// A move, a dwell and a harmonic part, so that both branches of Reference::At are sampled.
Task MovingTask() {
  Task task;
  task.name = "test-table";
  task.start = Vector2(0.2, -0.3);
  task.moves = {{Vector2(1.0, -1.2), 0.2}, {Vector2(0.3, 0.2), 0.1}};
  task.harmonics = {{Vector2(0.2, 0.3), 0.7, Vector2(0.0, 1.0)}};
  task.duration = 2.0;
  task.ramp = 0.5;
  return task;
}

TEST(ReferenceSamples, HoldTheReferenceAndFeedforwardAtEachSample) {
  const Task task = MovingTask();
  const Reference reference(task);
  SimulationSetup setup;
  const ReferenceSamples table(setup, reference);
  ASSERT_EQ(static_cast<double>(table.size()), ControllerSampleCount(setup, reference));
  const double dt = 1.0 / setup.controller.sample_rate;
  EXPECT_NEAR(static_cast<double>(table.size() - 1) * dt, reference.Duration(), dt);
  for (Eigen::Index k = 0; k < table.size(); ++k) {
    const ReferencePoint expected = reference.At(static_cast<double>(k) * dt);
    ASSERT_TRUE(table.Point(k).q == expected.q && table.Point(k).qd == expected.qd &&
                table.Point(k).qdd == expected.qdd)
        << "sample " << k;
    ASSERT_TRUE(table.Feedforward(k) ==
                FeedforwardTorque(setup.nominal, expected, setup.nominal_temperature))
        << "sample " << k;
  }
  setup.controller.feedforward = false;
  const ReferenceSamples without(setup, reference);
  for (Eigen::Index k = 0; k < without.size(); ++k) {
    ASSERT_TRUE(without.Feedforward(k) == Vector2::Zero());
  }
}

void ExpectSameExecution(const Execution& a, const Execution& b) {
  ASSERT_EQ(a.status, ExecutionStatus::kOk) << a.message;
  ASSERT_EQ(b.status, ExecutionStatus::kOk) << b.message;
  EXPECT_TRUE(a.time == b.time);
  EXPECT_TRUE(a.q_ref == b.q_ref);
  EXPECT_TRUE(a.phi == b.phi);
  EXPECT_TRUE(a.dphi == b.dphi);
  EXPECT_TRUE(a.tau == b.tau);
  EXPECT_TRUE(a.q == b.q);
  EXPECT_EQ(a.max_tracking_error, b.max_tracking_error);
}

TEST(ReferenceSamples, AnExecutionReadingTheTableIsTheSameToTheBit) {
  const Task task = MovingTask();
  const Reference reference(task);
  for (const IntegrationMethod method : {IntegrationMethod::kErk, IntegrationMethod::kAdams}) {
    SimulationSetup setup;  // every disturbance on
    setup.integrator.method = method;
    const auto table = TabulateReference(setup, reference);
    ASSERT_NE(table, nullptr);
    const ExecutionConditions conditions{41.0, Vector2(12.0, 3.0), 99};
    ExpectSameExecution(Simulate(setup, task, reference, conditions),
                        Simulate(setup, task, reference, conditions, nullptr, table.get()));
  }
}

TEST(ReferenceSamples, ALongTaskIsNotTabulated) {
  Task task = MovingTask();
  task.moves.back().dwell = 1100.0;  // 2.2 million samples at 2 kHz, over kMaxTabulatedSamples
  const Reference reference(task);
  const SimulationSetup setup;
  ASSERT_GT(ControllerSampleCount(setup, reference), static_cast<double>(kMaxTabulatedSamples));
  EXPECT_EQ(TabulateReference(setup, reference), nullptr);
  EXPECT_THROW((void)ReferenceSamples(setup, reference), InputError);
}

TEST(ReferenceSamples, ATableOfAnotherLengthIsRefused) {
  const Task task = MovingTask();
  Task shorter = task;
  shorter.duration = 1.5;
  const Reference reference(task);
  const SimulationSetup setup;
  const ReferenceSamples other(setup, Reference(shorter));
  EXPECT_THROW(Simulate(setup, task, reference, {30.0, Vector2::Zero(), 1}, nullptr, &other),
               InternalError);
}

}  // namespace
}  // namespace repmon::sim
