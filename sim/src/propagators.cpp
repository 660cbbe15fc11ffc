#include "propagators.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "repmon/sim/cvode_integrator.hpp"

namespace repmon::sim {

namespace {

// The coordinates the CVODE path integrates, so that neither the held torque's jumps nor the size
// of the angles cost it accuracy or steps:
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

// CVODE on the deviation coordinates: y = x - offset(t); dy/dt = f(x) - d offset/dt, where the
// angle rows of d offset/dt are the speed offsets themselves, so dy_angle/dt = y_speed.
class CvodePropagator final : public SamplePropagator {
 public:
  CvodePropagator(const SimulationSetup& setup, const Reference& reference,
                  const ExecutionConditions& conditions, const RippleParameters& ripple,
                  const PlantSwitches& switches)
      : setup_(setup),
        ripple_(ripple),
        switches_(switches),
        dt_(1.0 / setup.controller.sample_rate),
        coordinates_(setup.model, reference, dt_),
        integrator_([this](double t, const State& y, State& dy) { Derivative(t, y, dy); },
                    [this](double t, const State& y, StateJacobian& jac) {
                      jac = PlantJacobian(setup_.model, ripple_, switches_, inputs_,
                                          y + coordinates_.Offset(t));
                    },
                    setup.integrator,
                    Vector2(setup.model.gear[0].ratio, setup.model.gear[1].ratio)) {
    inputs_.temperature = conditions.temperature;
    inputs_.wear = conditions.wear;
  }

  bool Advance(double t, const Vector2& held, State& x) override {
    inputs_.motor_torque = held;  // what the Jacobian sees; the right side uses the spline
    coordinates_.BeginSample(t, held);
    if (first_ || setup_.reset_at_samples) integrator_.Reset(t, x - coordinates_.Offset(t));
    first_ = false;
    State y;
    if (!integrator_.Advance(t + dt_, y)) {
      message_ = "CVODE failed: " + integrator_.message();
      return false;
    }
    x = y + coordinates_.Offset(t + dt_);
    return true;
  }

  IntegratorStatistics statistics() const override { return integrator_.statistics(); }

 private:
  void Derivative(double t, const State& y, State& dy) {
    State offset, rate;
    coordinates_.Offsets(t, offset, rate);
    PlantInputs at = inputs_;
    at.motor_torque = coordinates_.SmoothTorque(t);  // command and disturbance, both held
    at.disturbance.setZero();
    const State x = y + offset;
    dy = PlantDerivative(setup_.model, ripple_, switches_, at, x) - rate;
    dy.segment<2>(0) = y.segment<2>(2);
    dy.segment<2>(4) = y.segment<2>(6);
  }

  const SimulationSetup& setup_;
  RippleParameters ripple_;
  PlantSwitches switches_;
  PlantInputs inputs_;
  double dt_;
  DeviationCoordinates coordinates_;
  CvodeIntegrator integrator_;
  bool first_ = true;
};

}  // namespace

std::unique_ptr<SamplePropagator> MakePropagator(const SimulationSetup& setup,
                                                 const Reference& reference,
                                                 const ExecutionConditions& conditions) {
  return std::make_unique<CvodePropagator>(setup, reference, conditions, setup.disturbances.ripple,
                                           setup.SwitchesInEffect());
}

}  // namespace repmon::sim
