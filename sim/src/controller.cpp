#include "repmon/sim/controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace repmon::sim {

bool ControllerParameters::IsValid(std::string* why) const {
  auto fail = [why](const char* message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (!(sample_rate > 0.0 && std::isfinite(sample_rate))) return fail("sample_rate must be > 0");
  if (!(position_gain.minCoeff() >= 0 && speed_gain.minCoeff() >= 0 &&
        integral_rate.minCoeff() >= 0)) {
    return fail("controller gains must be >= 0");
  }
  if (!(speed_filter_cutoff > 0.0 && speed_filter_cutoff < sample_rate / 2.0)) {
    return fail("speed_filter_cutoff must lie in (0, sample_rate / 2)");
  }
  return true;
}

Vector2 FeedforwardTorque(const PlantModel& m, const ReferencePoint& ref,
                          double nominal_temperature) {
  const Vector2 arm = InverseDynamics(m.arm, ref.q, ref.qd, ref.qdd);
  Vector2 torque;
  for (int i = 0; i < kJoints; ++i) {
    const double n = m.gear[i].ratio;
    const double load = arm(i) / m.gear[i].nominal_load_torque;
    torque(i) = m.motor[i].inertia * n * ref.qdd(i) + arm(i) / n +
                Friction(m.friction[i], n * ref.qd(i), load, nominal_temperature, 0.0);
  }
  return torque;
}

Vector2 ControllerStep(const PlantModel& m, const ControllerParameters& p,
                       const ReferencePoint& ref, const Vector2& feedforward,
                       const Vector2& measured_angle, ControllerState& state) {
  if (!state.started) {
    state.dt = 1.0 / p.sample_rate;
    state.last_angle = measured_angle;
    state.filtered_speed = Vector2(m.gear[0].ratio * ref.qd(0), m.gear[1].ratio * ref.qd(1));
    // Speed from the angle difference, low-pass filtered (exact discretisation of a first order).
    state.filter_gain = 1.0 - std::exp(-2.0 * std::numbers::pi * p.speed_filter_cutoff * state.dt);
    state.started = true;
  }
  const double dt = state.dt;
  const Vector2 raw_speed = (measured_angle - state.last_angle) / dt;
  state.filtered_speed += state.filter_gain * (raw_speed - state.filtered_speed);
  state.last_angle = measured_angle;

  Vector2 torque;
  for (int i = 0; i < kJoints; ++i) {
    const double n = m.gear[i].ratio;
    const double speed_ref =
        n * ref.qd(i) + p.position_gain(i) * (n * ref.q(i) - measured_angle(i));
    const double speed_error = speed_ref - state.filtered_speed(i);
    const double unsaturated = feedforward(i) + p.speed_gain(i) * (speed_error + state.integral(i));
    const double limit = m.motor[i].torque_limit;
    torque(i) = std::clamp(unsaturated, -limit, limit);
    // Anti-windup: integrate only while the output is not saturated.
    if (torque(i) == unsaturated) state.integral(i) += p.integral_rate(i) * speed_error * dt;
  }
  return torque;
}

}  // namespace repmon::sim
