#include "repmon/sim/simulator.hpp"

#include <cmath>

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

Execution Simulate(const SimulationSetup& setup, const Task& task, const Reference& reference,
                   const ExecutionConditions& conditions) {
  Execution run;
  run.task = task.name;
  run.temperature = conditions.temperature;
  run.wear = conditions.wear.maxCoeff();
  run.seed = conditions.seed;

  const double dt = 1.0 / setup.controller.sample_rate;
  const auto samples = static_cast<Eigen::Index>(std::floor(reference.Duration() / dt + 1e-9)) + 1;
  const Eigen::Index recorded = (samples - 1) / setup.output_decimation + 1;
  run.time.resize(recorded);
  for (JointSeries* s : {&run.q_ref, &run.phi, &run.dphi, &run.tau, &run.q}) s->resize(recorded, 2);

  PlantInputs inputs;
  inputs.temperature = conditions.temperature;
  inputs.wear = conditions.wear;
  RippleParameters ripple = setup.disturbances.ripple;
  PlantSwitches switches = setup.switches;
  switches.torque_ripple = switches.torque_ripple && setup.disturbances.ripple_on;
  CvodeIntegrator integrator(
      [&](double, const State& x, State& dx) {
        dx = PlantDerivative(setup.model, ripple, switches, inputs, x);
      },
      [&](double, const State& x, StateJacobian& jac) {
        jac = PlantJacobian(setup.model, ripple, switches, inputs, x);
      },
      setup.integrator);
  DisturbanceGenerator disturbances(setup.disturbances, setup.controller.sample_rate,
                                    conditions.seed);
  ControllerState controller;
  State x = RestState(setup.model, reference.At(0.0).q);
  Eigen::Index row = 0;
  for (Eigen::Index k = 0; k < samples; ++k) {
    const double t = static_cast<double>(k) * dt;
    const ReferencePoint ref = reference.At(t);
    const Vector2 measured = disturbances.MeasureAngle(x.segment<2>(0));
    inputs.motor_torque = ControllerStep(setup.nominal, setup.controller, ref, measured,
                                         setup.nominal_temperature, controller);
    inputs.disturbance = disturbances.NextDisturbance();
    const Vector2 torque_noise = disturbances.TorqueNoise();
    for (int i = 0; i < kJoints; ++i) {
      run.max_tracking_error = std::max(
          run.max_tracking_error, std::abs(setup.model.gear[i].ratio * ref.q(i) - x(i)));
    }
    if (k % setup.output_decimation == 0) {
      run.time(row) = t;
      run.q_ref.row(row) = ref.q.transpose();
      run.phi.row(row) = x.segment<2>(0).transpose();
      run.dphi.row(row) = x.segment<2>(2).transpose();
      run.tau.row(row) = (inputs.motor_torque + torque_noise).transpose();
      run.q.row(row) = x.segment<2>(4).transpose();
      ++row;
    }
    if (k + 1 == samples) break;
    if (k == 0 || setup.reset_at_samples) integrator.Reset(t, x);
    if (!integrator.Advance(t + dt, x)) {
      run.status = ExecutionStatus::kFailed;
      run.message = "CVODE failed: " + integrator.message();
      break;
    }
  }
  run.solver = integrator.statistics();
  return run;
}

}  // namespace repmon::sim
