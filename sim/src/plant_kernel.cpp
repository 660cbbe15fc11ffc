#include "repmon/sim/plant_kernel.hpp"

#include <cmath>

namespace repmon::sim {

PlantKernel::PlantKernel(const PlantModel& m, const RippleParameters& ripple,
                         const PlantSwitches& switches, double temperature, const Vector2& wear)
    : friction_(switches.friction),
      ripple_(switches.torque_ripple),
      ripple_doubles_(ripple.order2 == 2.0 * ripple.order1) {
  for (int i = 0; i < kJoints; ++i) {
    const GearParameters& g = m.gear[i];
    const FrictionParameters& f = m.friction[i];
    Joint& j = joints_[i];
    j.ratio = g.ratio;
    j.inverse_inertia = 1.0 / m.motor[i].inertia;
    j.stiffness_high = g.stiffness_high;
    j.soft_term = (g.stiffness_high - g.stiffness_low) * g.soft_zone;
    j.inverse_soft_zone = 1.0 / g.soft_zone;
    j.damping = switches.gear_damping ? g.damping : 0.0;
    j.inverse_smoothing_speed = 1.0 / f.smoothing_speed;
    j.load_smoothing_squared = f.load_smoothing * f.load_smoothing;
    j.load_scale = g.ratio / g.nominal_load_torque;
    const double dt = temperature - f.reference_temperature;
    j.coulomb = f.coulomb * std::exp(-f.coulomb_temperature_rate * dt);
    j.coulomb_per_load = j.coulomb * f.load_coefficient;
    j.stribeck = f.stribeck;
    j.inverse_stribeck_speed = 1.0 / f.stribeck_speed;
    j.viscous = f.viscous * std::exp(-f.viscous_temperature_rate * dt);
    j.wear_scale = f.wear_gain * wear(i) / f.critical_wear;
    j.inverse_wear_speed = 1.0 / f.wear_speed;
    j.ripple1 = ripple.amplitude1;
    j.order1 = ripple.order1;
    j.ripple2 = ripple.amplitude2;
    j.order2 = ripple.order2;
    j.phase2 = ripple.phase2;
    j.phase2_sin = std::sin(ripple.phase2);
    j.phase2_cos = std::cos(ripple.phase2);
  }
  const ArmParameters& a = m.arm;
  const double moment2 = a.mass[1] * a.center_of_mass[1] + a.payload * a.length[1];
  const double moment1 = a.mass[0] * a.center_of_mass[0] + (a.mass[1] + a.payload) * a.length[0];
  i2_ = a.inertia[1] + a.mass[1] * a.center_of_mass[1] * a.center_of_mass[1] +
        a.payload * a.length[1] * a.length[1];
  m11_ = a.inertia[0] + a.mass[0] * a.center_of_mass[0] * a.center_of_mass[0] +
         (a.mass[1] + a.payload) * a.length[0] * a.length[0] + i2_;
  coupling_ = a.length[0] * moment2;
  gravity1_ = a.gravity * moment1;
  gravity2_ = a.gravity * moment2;
}

double PlantKernel::RippleOf(const Joint& j, double phi) const {
  const double s = std::sin(j.order1 * phi);
  if (!ripple_doubles_) return j.ripple1 * s + j.ripple2 * std::sin(j.order2 * phi + j.phase2);
  const double c = std::cos(j.order1 * phi);
  // sin(2 theta + phase) from sin and cos of theta.
  return j.ripple1 * s + j.ripple2 * (2.0 * s * c * j.phase2_cos + (c * c - s * s) * j.phase2_sin);
}

namespace {

// tanh(a) from e = exp(-2 |a|): absolute error of a few ulp, which is all the spring and the
// friction sign need (both multiply it by a bounded torque).
double TanhFrom(double a, double e) {
  return std::copysign((1.0 - e) / (1.0 + e), a);
}

}  // namespace

void PlantKernel::Derivative(const State& x, const Vector2& torque, State& dx) const {
  // The six exponentials that depend on the state alone, in one vectorised call: the springs'
  // and the friction signs' tanh, and the Stribeck terms.
  Eigen::Array<double, 6, 1> exponent;
  double deflection[kJoints];
  for (int i = 0; i < kJoints; ++i) {
    const Joint& j = joints_[i];
    deflection[i] = x(i) - j.ratio * x(4 + i);
    const double u = x(2 + i) * j.inverse_stribeck_speed;
    exponent(i) = -2.0 * std::abs(deflection[i] * j.inverse_soft_zone);
    exponent(2 + i) = -2.0 * std::abs(x(2 + i) * j.inverse_smoothing_speed);
    exponent(4 + i) = -u * u;
  }
  const Eigen::Array<double, 6, 1> e = exponent.exp();
  double spring[kJoints], sign[kJoints];
  Eigen::Array2d hump_exponent;
  for (int i = 0; i < kJoints; ++i) {
    const Joint& j = joints_[i];
    spring[i] = j.stiffness_high * deflection[i] - j.soft_term * TanhFrom(deflection[i], e(i)) +
                j.damping * (x(2 + i) - j.ratio * x(6 + i));
    sign[i] = TanhFrom(x(2 + i), e(2 + i));
    hump_exponent(i) = 1.0 - x(2 + i) * j.inverse_wear_speed * sign[i];
  }
  const Eigen::Array2d hump = hump_exponent.exp();
  for (int i = 0; i < kJoints; ++i) {
    const Joint& j = joints_[i];
    double drive = torque(i) - spring[i];
    if (ripple_) drive += RippleOf(j, x(i));
    if (friction_) {
      const double v = x(2 + i);
      const double load = spring[i] * j.load_scale;
      const double abs_load = std::sqrt(load * load + j.load_smoothing_squared);
      const double level = j.coulomb + j.coulomb_per_load * abs_load + j.stribeck * e(4 + i);
      drive -= level * sign[i] + j.viscous * v + j.wear_scale * v * j.inverse_wear_speed * hump(i);
    }
    dx(i) = x(2 + i);
    dx(2 + i) = drive * j.inverse_inertia;
  }
  ArmAcceleration(x, spring, dx);
}

void PlantKernel::ArmAcceleration(const State& x, const double* spring, State& dx) const {
  const double arm_torque1 = joints_[0].ratio * spring[0];
  const double arm_torque2 = joints_[1].ratio * spring[1];
  const double s1 = std::sin(x(4)), c1 = std::cos(x(4));
  const double s2 = std::sin(x(5)), c2 = std::cos(x(5));
  const double qd1 = x(6), qd2 = x(7);
  const double h = coupling_ * s2;
  const double g12 = gravity2_ * (c1 * c2 - s1 * s2);
  const double r1 = arm_torque1 + h * (2.0 * qd1 * qd2 + qd2 * qd2) - gravity1_ * c1 - g12;
  const double r2 = arm_torque2 - h * qd1 * qd1 - g12;
  const double m12 = i2_ + coupling_ * c2;
  const double m11 = m11_ + 2.0 * coupling_ * c2;
  const double inverse_det = 1.0 / (m11 * i2_ - m12 * m12);
  dx(4) = qd1;
  dx(5) = qd2;
  dx(6) = (i2_ * r1 - m12 * r2) * inverse_det;
  dx(7) = (m11 * r2 - m12 * r1) * inverse_det;
}

}  // namespace repmon::sim
