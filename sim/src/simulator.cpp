#include "repmon/sim/simulator.hpp"

#include "repmon/error.hpp"

#include <algorithm>
#include <array>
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

namespace {

// The coordinates CVODE integrates, so that neither the held torque's jumps nor the size of the
// angles cost it accuracy or steps:
//  - The held torque u_k is split into a smooth part ubar and the rest e = u - ubar. ubar is the
//    uniform cubic B-spline whose segment on [t_k, t_(k+1)] has the control points
//    c_(k-3) .. c_k, where c is the held torque smoothed by a first-order filter (kSmoothing per
//    sample); all are known when the segment starts. ubar is C2 across samples (only its third
//    derivative jumps) and free of the sample-to-sample noise of the torque command, so the
//    multistep method's history stays valid and its steps can span whole samples. The motor
//    speed and angle are integrated less the motor's response to e alone, U(t)/J = int e/J and
//    W(t)/J = int U/J, which are polynomials in closed form.
//  - Every state is taken relative to the reference (motor side n q_ref) and offset by U/J and
//    W/J. Because ubar lags u, W grows over a run (by about the lag times int u / J), so CVODE
//    controls absolute errors only (IntegratorOptions).
// The applied torque is exactly u_k (ubar + e); nothing about the plant changes: the smoothing
// decides only how much of the torque's effect CVODE integrates and how much is closed form.
class DeviationCoordinates {
 public:
  DeviationCoordinates(const PlantModel& model, const Reference& reference, double dt)
      : model_(model), reference_(reference), dt_(dt) {}

  // Starts sample k at time t_k with held torque u_k.
  void BeginSample(double t_k, const Vector2& u_k) {
    if (!started_) {
      for (Vector2& p : control_) p = u_k;  // as if the first torque had always been held
      started_ = true;
    } else {
      // Close the previous interval: U and W at its end, then shift the control points.
      const Segment end = Integrals(1.0);
      w_ += u_integral_ * dt_ + held_torque_ * (dt_ * dt_ / 2.0) - end.double_integral;
      u_integral_ += held_torque_ * dt_ - end.integral;
      control_[0] = control_[1];
      control_[1] = control_[2];
      control_[2] = control_[3];
      control_[3] = control_[2] + kSmoothing * (u_k - control_[2]);
    }
    start_ = t_k;
    held_torque_ = u_k;
  }

  // Torque ubar(t) seen by the right side.
  Vector2 SmoothTorque(double t) const {
    const double s = Fraction(t);
    const double r = 1.0 - s;
    const double s2 = s * s;
    const double s3 = s2 * s;
    return (control_[0] * (r * r * r) + control_[1] * (3.0 * s3 - 6.0 * s2 + 4.0) +
            control_[2] * (-3.0 * s3 + 3.0 * s2 + 3.0 * s + 1.0) + control_[3] * s3) /
           6.0;
  }

  // The offsets that map y to the plant state x, and the part of d offset/dt that the right side
  // subtracts (what the angle offsets contribute through the speeds cancels in y's equations).
  void Offsets(double t, State& offset, State& rate) const {
    const double s = Fraction(t);
    const Segment seg = Integrals(s);
    const double elapsed = s * dt_;
    const Vector2 u_now = u_integral_ + held_torque_ * elapsed - seg.integral;
    const Vector2 w_now =
        w_ + u_integral_ * elapsed + held_torque_ * (elapsed * elapsed / 2.0) - seg.double_integral;
    const ReferencePoint ref = reference_.At(t);
    rate.setZero();
    for (int i = 0; i < kJoints; ++i) {
      const double n = model_.gear[i].ratio;
      const double inertia = model_.motor[i].inertia;
      offset(i) = w_now(i) / inertia + n * ref.q(i);
      offset(2 + i) = u_now(i) / inertia + n * ref.qd(i);
      offset(4 + i) = ref.q(i);
      offset(6 + i) = ref.qd(i);
      rate(2 + i) = n * ref.qdd(i);
      rate(6 + i) = ref.qdd(i);
    }
  }

  State Offset(double t) const {
    State offset, rate;
    Offsets(t, offset, rate);
    return offset;
  }

 private:
  struct Segment {
    Vector2 integral;         // int_(t_k)^t ubar
    Vector2 double_integral;  // int_(t_k)^t int_(t_k)^tau ubar
  };

  // The B-spline basis integrated once and twice from the segment's start to fraction s.
  Segment Integrals(double s) const {
    const double r = 1.0 - s;
    const double r4 = r * r * r * r;
    const double s2 = s * s;
    const double s3 = s2 * s;
    const double s4 = s3 * s;
    const double s5 = s4 * s;
    const double b0 = (1.0 - r4) / 24.0;
    const double b1 = (0.75 * s4 - 2.0 * s3 + 4.0 * s) / 6.0;
    const double b2 = (-0.75 * s4 + s3 + 1.5 * s2 + s) / 6.0;
    const double b3 = s4 / 24.0;
    const double c0 = (s - (1.0 - r4 * r) / 5.0) / 24.0;
    const double c1 = (0.15 * s5 - 0.5 * s4 + 2.0 * s2) / 6.0;
    const double c2 = (-0.15 * s5 + 0.25 * s4 + 0.5 * s3 + 0.5 * s2) / 6.0;
    const double c3 = s5 / 120.0;
    Segment seg;
    seg.integral =
        (control_[0] * b0 + control_[1] * b1 + control_[2] * b2 + control_[3] * b3) * dt_;
    seg.double_integral =
        (control_[0] * c0 + control_[1] * c1 + control_[2] * c2 + control_[3] * c3) * (dt_ * dt_);
    return seg;
  }

  double Fraction(double t) const { return std::clamp((t - start_) / dt_, 0.0, 1.0); }

  // Weight of the newest held torque in the control points: a time constant of 9 samples. Measured
  // on pick-and-place at an angle tolerance of 1e-5 rad: 0.1 takes 24k CVODE steps for 21.5k
  // samples; 1 (no smoothing) 30k, and 0.01 hardly fewer than 0.1 (23.9k) for a lag, and so
  // offsets, ten times longer.
  static constexpr double kSmoothing = 0.1;

  const PlantModel& model_;
  const Reference& reference_;
  double dt_;
  bool started_ = false;
  double start_ = 0.0;
  std::array<Vector2, 4> control_{};  // c_(k-3) .. c_k, the smoothed held torques
  Vector2 held_torque_ = Vector2::Zero();
  Vector2 u_integral_ = Vector2::Zero();  // U at the start of the current sample
  Vector2 w_ = Vector2::Zero();           // W at the start of the current sample
};

}  // namespace

Execution Simulate(const SimulationSetup& setup, const Task& task, const Reference& reference,
                   const ExecutionConditions& conditions) {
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
  const double sample_count = std::floor(reference.Duration() / dt + 1e-9) + 1.0;
  if (!(sample_count <= kMaxControllerSamples)) {
    std::ostringstream message;
    message << std::setprecision(6) << "task '" << task.name << "' lasts " << reference.Duration()
            << " s: at " << setup.controller.sample_rate << " Hz that is more than the "
            << kMaxControllerSamples << " controller samples one execution may have";
    throw InputError(message.str());
  }
  const auto samples = static_cast<Eigen::Index>(sample_count);
  const Eigen::Index recorded = (samples - 1) / setup.output_decimation + 1;
  run.time.resize(recorded);
  for (JointSeries* s : {&run.q_ref, &run.phi, &run.dphi, &run.tau, &run.q}) s->resize(recorded, 2);

  PlantInputs inputs;
  inputs.temperature = conditions.temperature;
  inputs.wear = conditions.wear;
  RippleParameters ripple = setup.disturbances.ripple;
  PlantSwitches switches = setup.switches;
  switches.torque_ripple = switches.torque_ripple && setup.disturbances.ripple_on;
  DeviationCoordinates coordinates(setup.model, reference, dt);
  // y = x - offset(t); dy/dt = f(x) - d offset/dt, where the angle rows of d offset/dt are the
  // speed offsets themselves, so dy_angle/dt = y_speed.
  CvodeIntegrator integrator(
      [&](double t, const State& y, State& dy) {
        State offset, rate;
        coordinates.Offsets(t, offset, rate);
        PlantInputs at = inputs;
        at.motor_torque = coordinates.SmoothTorque(t);  // command and disturbance, both held
        at.disturbance.setZero();
        const State x = y + offset;
        dy = PlantDerivative(setup.model, ripple, switches, at, x) - rate;
        dy.segment<2>(0) = y.segment<2>(2);
        dy.segment<2>(4) = y.segment<2>(6);
      },
      [&](double t, const State& y, StateJacobian& jac) {
        jac = PlantJacobian(setup.model, ripple, switches, inputs, y + coordinates.Offset(t));
      },
      setup.integrator, Vector2(setup.model.gear[0].ratio, setup.model.gear[1].ratio));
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
      run.max_tracking_error =
          std::max(run.max_tracking_error, std::abs(setup.model.gear[i].ratio * ref.q(i) - x(i)));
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
    coordinates.BeginSample(t, inputs.motor_torque + inputs.disturbance);
    if (k == 0 || setup.reset_at_samples) integrator.Reset(t, x - coordinates.Offset(t));
    State y;
    if (!integrator.Advance(t + dt, y)) {
      run.status = ExecutionStatus::kFailed;
      run.message = "CVODE failed: " + integrator.message();
      break;
    }
    x = y + coordinates.Offset(t + dt);
  }
  run.solver = integrator.statistics();
  return run;
}

}  // namespace repmon::sim
