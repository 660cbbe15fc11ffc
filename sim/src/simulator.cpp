#include "repmon/sim/simulator.hpp"

#include "repmon/error.hpp"
#include "repmon/sim/fixed_step.hpp"
#include "repmon/sim/reference_samples.hpp"

#include "propagators.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace repmon::sim {

bool SimulationSetup::IsValid(std::string* why) const {
  if (!model.IsValid(why) || !nominal.IsValid(why) || !controller.IsValid(why) ||
      !disturbances.IsValid(why) || !integrator.IsValid(why)) {
    return false;
  }
  if (output_decimation < 1) {
    if (why != nullptr) *why = "output_decimation must be >= 1";
    return false;
  }
  return true;
}

State RestState(const PlantModel& m, const Vector2& q_ref) {
  State x = State::Zero();
  Vector2 q = q_ref;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Vector2 gravity = GravityTorque(m.arm, q);
    Vector2 next;
    for (int i = 0; i < kJoints; ++i) {
      const auto& g = m.gear[i];
      // Solve tau_s(d) = gravity_i / n by Newton (tau_s is monotone).
      const double target = gravity(i) / g.ratio;
      double d = target / g.stiffness_high;
      for (int k = 0; k < 50; ++k) d -= (SpringTorque(g, d) - target) / SpringStiffness(g, d);
      next(i) = q_ref(i) - d / g.ratio;
      x(i) = g.ratio * q_ref(i);
    }
    if ((next - q).cwiseAbs().maxCoeff() < 1e-15) break;
    q = next;
  }
  x.segment<2>(4) = q;
  return x;
}

double ControllerSampleCount(const SimulationSetup& setup, const Reference& reference) {
  const double dt = 1.0 / setup.controller.sample_rate;
  return std::floor(reference.Duration() / dt + 1e-9) + 1.0;
}

Execution Simulate(const SimulationSetup& setup, const Task& task, const Reference& reference,
                   const ExecutionConditions& conditions, const std::atomic<bool>* stop,
                   const ReferenceSamples* table) {
  // Ceres' order: check the options, then run. Everything below divides by the rates and the
  // decimation, so a setup that slipped past its config checks must stop here.
  std::string why;
  if (!setup.IsValid(&why)) throw InputError("simulation setup: " + why);
  if (!std::isfinite(conditions.temperature) || !conditions.wear.allFinite()) {
    throw InputError("execution conditions: temperature and wear must be finite");
  }
  Execution run;
  run.task = task.name;
  run.temperature = conditions.temperature;
  run.wear = conditions.wear.maxCoeff();
  run.seed = conditions.seed;
  const double dt = 1.0 / setup.controller.sample_rate;
  const double sample_count = ControllerSampleCount(setup, reference);
  if (!(sample_count <= kMaxControllerSamples)) {
    std::ostringstream message;
    message << std::setprecision(6) << "task '" << task.name << "' lasts " << reference.Duration()
            << " s: at " << setup.controller.sample_rate << " Hz that is more than the "
            << kMaxControllerSamples << " controller samples one execution may have";
    throw InputError(message.str());
  }
  if (setup.integrator.method == IntegrationMethod::kErk) {
    // Wear and temperature steepen the friction, so the step is checked at these conditions; an
    // unstable step would diverge, which is what a failed status reports.
    run.message = FixedStepInstability(setup.model, conditions.temperature, conditions.wear, dt,
                                       setup.integrator.steps_per_sample);
    if (!run.message.empty()) {
      run.status = ExecutionStatus::kFailed;
      run.message = "integrator: " + run.message;
      return run;
    }
  }
  const auto samples = static_cast<Eigen::Index>(sample_count);
  if (table != nullptr && table->size() != samples) {
    throw InternalError("Simulate: the reference table of task '" + task.name + "' has " +
                        std::to_string(table->size()) + " samples, the execution " +
                        std::to_string(samples));
  }
  const Eigen::Index recorded = (samples - 1) / setup.output_decimation + 1;
  run.time.resize(recorded);
  for (JointSeries* s : {&run.q_ref, &run.phi, &run.dphi, &run.tau, &run.q}) s->resize(recorded, 2);

  const std::unique_ptr<SamplePropagator> propagator = MakePropagator(setup, reference, conditions);
  DisturbanceGenerator disturbances(setup.disturbances, setup.controller.sample_rate,
                                    conditions.seed);
  ControllerState controller;
  State x = RestState(setup.model, reference.At(0.0).q);
  Eigen::Index row = 0;
  for (Eigen::Index k = 0; k < samples; ++k) {
    if (stop != nullptr && k % kSamplesBetweenStopChecks == 0 && stop->load()) {
      throw Interrupted("simulation stopped at t = " + std::to_string(static_cast<double>(k) * dt) +
                        " s");
    }
    const double t = static_cast<double>(k) * dt;
    const ReferencePoint ref = table != nullptr ? table->Point(k) : reference.At(t);
    const Vector2 feedforward =
        table != nullptr ? table->Feedforward(k) : SetupFeedforward(setup, ref);
    const Vector2 measured = disturbances.MeasureAngle(x.segment<2>(0));
    const Vector2 command =
        ControllerStep(setup.nominal, setup.controller, ref, feedforward, measured, controller);
    const Vector2 disturbance = disturbances.NextDisturbance();
    const Vector2 torque_noise = disturbances.TorqueNoise();
    for (int i = 0; i < kJoints; ++i) {
      run.max_tracking_error =
          std::max(run.max_tracking_error, std::abs(setup.model.gear[i].ratio * ref.q(i) - x(i)));
    }
    if (k % setup.output_decimation == 0) {
      run.time(row) = t;
      run.q_ref.row(row) = ref.q.transpose();
      run.phi.row(row) = x.segment<2>(0).transpose();
      run.dphi.row(row) = x.segment<2>(2).transpose();
      run.tau.row(row) = (command + torque_noise).transpose();
      run.q.row(row) = x.segment<2>(4).transpose();
      ++row;
    }
    if (k + 1 == samples) break;
    if (!propagator->Advance(t, command + disturbance, x)) {
      run.status = ExecutionStatus::kFailed;
      run.message = propagator->message();
      break;
    }
  }
  run.solver = propagator->statistics();
  return run;
}

}  // namespace repmon::sim
