#include "execution_loop.hpp"

#include <cmath>

#include "repmon/error.hpp"

namespace repmon::sim {

ExecutionPlan PlanExecution(const SimulationSetup& setup, const Task& task,
                            const Reference& reference, const ReferenceSamples* table) {
  // Ceres' order: check the options, then run. Everything below divides by the rates and the
  // decimation, so a setup that slipped past its config checks must stop here.
  std::string why;
  if (!setup.IsValid(&why)) throw InputError("simulation setup: " + why);
  ExecutionPlan plan;
  plan.dt = 1.0 / setup.controller.sample_rate;
  const double sample_count = ControllerSampleCount(setup, reference);
  why = WhyTooManyControllerSamples(setup, task.name, reference);
  if (!why.empty()) throw InputError(why + " (the rate is the config's controller.sample_rate)");
  plan.samples = static_cast<Eigen::Index>(sample_count);
  if (table != nullptr && table->size() != plan.samples) {
    throw InternalError("Simulate: the reference table of task '" + task.name + "' has " +
                        std::to_string(table->size()) + " samples, the execution " +
                        std::to_string(plan.samples));
  }
  plan.recorded = static_cast<Eigen::Index>(RecordedSampleCount(setup, reference));
  return plan;
}

void CheckStop(const RunControl& control, Eigen::Index k, double dt, int lanes) {
  if (k % kSamplesBetweenStopChecks != 0) return;
  if (control.samples_done != nullptr && k > 0) {
    control.samples_done->fetch_add(kSamplesBetweenStopChecks * lanes, std::memory_order_relaxed);
  }
  const std::atomic<bool>* stop = control.stop;
  if (stop != nullptr && stop->load()) {
    throw Interrupted("simulation stopped at t = " + std::to_string(static_cast<double>(k) * dt) +
                      " s");
  }
}

ExecutionLoop::ExecutionLoop(const SimulationSetup& setup, const Task& task,
                             const Reference& reference, const ExecutionConditions& conditions,
                             const ExecutionPlan& plan, const ReferenceSamples* table)
    : setup_(setup),
      reference_(reference),
      table_(table),
      dt_(plan.dt),
      disturbances_(setup.disturbances, setup.controller.sample_rate, conditions.seed) {
  if (!std::isfinite(conditions.temperature) || !conditions.wear.allFinite()) {
    throw InputError("execution conditions: temperature and wear must be finite");
  }
  run_.task = task.name;
  run_.temperature = conditions.temperature;
  run_.wear = conditions.wear.maxCoeff();
  run_.seed = conditions.seed;
  run_.time.resize(plan.recorded);
  for (JointSeries* s : run_.Series()) s->resize(plan.recorded, 2);
}

Vector2 ExecutionLoop::Measure(const State& x) {
  return disturbances_.MeasureAngle(x.segment<2>(0));
}

Vector2 ExecutionLoop::Respond(Eigen::Index k, const State& x, const Vector2& measured) {
  const double t = static_cast<double>(k) * dt_;
  const ReferencePoint ref = table_ != nullptr ? table_->Point(k) : reference_.At(t);
  const Vector2 feedforward =
      table_ != nullptr ? table_->Feedforward(k) : SetupFeedforward(setup_, ref);
  const Vector2 command =
      ControllerStep(setup_.nominal, setup_.controller, ref, feedforward, measured, controller_);
  const Vector2 disturbance = disturbances_.NextDisturbance();
  const Vector2 torque_noise = disturbances_.TorqueNoise();
  for (int i = 0; i < kJoints; ++i) {
    run_.max_tracking_error =
        std::max(run_.max_tracking_error, std::abs(setup_.model.gear[i].ratio * ref.q(i) - x(i)));
  }
  if (samples_to_record_-- == 0) {
    samples_to_record_ = setup_.output_decimation - 1;
    run_.time(row_) = t;
    run_.q_ref.row(row_) = ref.q.transpose();
    run_.phi.row(row_) = x.segment<2>(0).transpose();
    run_.dphi.row(row_) = x.segment<2>(2).transpose();
    run_.tau.row(row_) = (command + torque_noise).transpose();
    run_.q.row(row_) = x.segment<2>(4).transpose();
    ++row_;
  }
  return command + disturbance;
}

void ExecutionLoop::Fail(std::string message) {
  run_.status = ExecutionStatus::kFailed;
  run_.message = std::move(message);
  // The rows sized for the whole execution that it did not reach would hold no values.
  run_.time.conservativeResize(row_);
  for (JointSeries* s : run_.Series()) s->conservativeResize(row_, 2);
}

void ExecutionLoop::Refuse(std::string message) {
  row_ = 0;
  Fail(std::move(message));
}

}  // namespace repmon::sim
