#include "repmon/sim/plant.hpp"

#include <Eigen/LU>
#include <cmath>

namespace repmon::sim {

Vector2 RippleTorque(const RippleParameters& r, const Vector2& phi) {
  return phi.unaryExpr([&](double p) {
    return r.amplitude1 * std::sin(r.order1 * p) + r.amplitude2 * std::sin(r.order2 * p + r.phase2);
  });
}

namespace {

Vector2 RippleSlope(const RippleParameters& r, const Vector2& phi) {
  return phi.unaryExpr([&](double p) {
    return r.amplitude1 * r.order1 * std::cos(r.order1 * p) +
           r.amplitude2 * r.order2 * std::cos(r.order2 * p + r.phase2);
  });
}

struct SpringState {
  Vector2 torque;     // motor-side spring + damper torque
  Vector2 stiffness;  // d torque / d deflection
  Vector2 damping;
};

SpringState Springs(const PlantModel& m, const PlantSwitches& sw, const State& x) {
  SpringState s;
  for (int i = 0; i < kJoints; ++i) {
    const auto& g = m.gear[i];
    const double deflection = x(i) - g.ratio * x(4 + i);
    const double rate = x(2 + i) - g.ratio * x(6 + i);
    s.damping(i) = sw.gear_damping ? g.damping : 0.0;
    s.torque(i) = SpringTorque(g, deflection) + s.damping(i) * rate;
    s.stiffness(i) = SpringStiffness(g, deflection);
  }
  return s;
}

}  // namespace

Vector2 NormalisedLoad(const PlantModel& m, const State& x) {
  const SpringState s = Springs(m, PlantSwitches{}, x);
  return {m.gear[0].ratio * s.torque(0) / m.gear[0].nominal_load_torque,
          m.gear[1].ratio * s.torque(1) / m.gear[1].nominal_load_torque};
}

State PlantDerivative(const PlantModel& m, const RippleParameters& ripple, const PlantSwitches& sw,
                      const PlantInputs& in, const State& x) {
  const SpringState s = Springs(m, sw, x);
  const Vector2 phi = x.segment<2>(0);
  const Vector2 q = x.segment<2>(4);
  const Vector2 qd = x.segment<2>(6);
  Vector2 drive = in.motor_torque + in.disturbance - s.torque;
  if (sw.torque_ripple) drive += RippleTorque(ripple, phi);
  State dx;
  for (int i = 0; i < kJoints; ++i) {
    if (sw.friction) {
      const double load = m.gear[i].ratio * s.torque(i) / m.gear[i].nominal_load_torque;
      drive(i) -= Friction(m.friction[i], x(2 + i), load, in.temperature, in.wear(i));
    }
    dx(i) = x(2 + i);
    dx(2 + i) = drive(i) / m.motor[i].inertia;
  }
  const Vector2 arm_torque(m.gear[0].ratio * s.torque(0), m.gear[1].ratio * s.torque(1));
  dx.segment<2>(4) = qd;
  dx.segment<2>(6) = ForwardDynamics(m.arm, q, qd, arm_torque);
  return dx;
}

StateJacobian PlantJacobian(const PlantModel& m, const RippleParameters& ripple,
                            const PlantSwitches& sw, const PlantInputs& in, const State& x) {
  const SpringState s = Springs(m, sw, x);
  const Vector2 phi = x.segment<2>(0);
  const Vector2 q = x.segment<2>(4);
  const Vector2 qd = x.segment<2>(6);
  StateJacobian J = StateJacobian::Zero();
  // d(spring torque_i)/dx: phi_i: k, dphi_i: d, q_i: -n k, dq_i: -n d.
  Eigen::Matrix<double, 2, kStateSize> dspring = Eigen::Matrix<double, 2, kStateSize>::Zero();
  for (int i = 0; i < kJoints; ++i) {
    const double n = m.gear[i].ratio;
    dspring(i, i) = s.stiffness(i);
    dspring(i, 2 + i) = s.damping(i);
    dspring(i, 4 + i) = -n * s.stiffness(i);
    dspring(i, 6 + i) = -n * s.damping(i);
  }
  const Vector2 ripple_slope = sw.torque_ripple ? RippleSlope(ripple, phi) : Vector2::Zero();
  for (int i = 0; i < kJoints; ++i) {
    J(i, 2 + i) = 1.0;
    Eigen::Matrix<double, 1, kStateSize> ddrive = -dspring.row(i);
    ddrive(i) += ripple_slope(i);
    if (sw.friction) {
      const double n = m.gear[i].ratio;
      const double load = n * s.torque(i) / m.gear[i].nominal_load_torque;
      const FrictionTorque f =
          EvaluateFriction(m.friction[i], x(2 + i), load, in.temperature, in.wear(i));
      ddrive(2 + i) -= f.d_speed;
      ddrive -= f.d_load * (n / m.gear[i].nominal_load_torque) * dspring.row(i);
    }
    J.row(2 + i) = ddrive / m.motor[i].inertia;
  }
  J(4, 6) = 1.0;
  J(5, 7) = 1.0;
  // Arm: qdd = M^-1 (tau_s - c - g). d/dx of the right side through tau_s, c, g and M(q2).
  const Matrix2 mass = MassMatrix(m.arm, q);
  const Matrix2 mass_inv = mass.inverse();
  const Vector2 arm_torque(m.gear[0].ratio * s.torque(0), m.gear[1].ratio * s.torque(1));
  const Vector2 rhs = arm_torque - CoriolisTorque(m.arm, q, qd) - GravityTorque(m.arm, q);
  const Vector2 qdd = mass_inv * rhs;
  Eigen::Matrix<double, 2, kStateSize> drhs = Eigen::Matrix<double, 2, kStateSize>::Zero();
  drhs.row(0) = m.gear[0].ratio * dspring.row(0);
  drhs.row(1) = m.gear[1].ratio * dspring.row(1);
  // Coriolis and gravity partials, written out for the two-link arm.
  const auto& a = m.arm;
  const double moment2 = a.mass[1] * a.center_of_mass[1] + a.payload * a.length[1];
  const double moment1 = a.mass[0] * a.center_of_mass[0] + (a.mass[1] + a.payload) * a.length[0];
  const double l1 = a.length[0];
  const double s2 = std::sin(q(1));
  const double c2 = std::cos(q(1));
  const double h = l1 * moment2 * s2;
  const double dh = l1 * moment2 * c2;
  // c = [-h (2 qd1 qd2 + qd2^2), h qd1^2]
  drhs(0, 5) += dh * (2.0 * qd(0) * qd(1) + qd(1) * qd(1));
  drhs(0, 6) += h * 2.0 * qd(1);
  drhs(0, 7) += h * (2.0 * qd(0) + 2.0 * qd(1));
  drhs(1, 5) -= dh * qd(0) * qd(0);
  drhs(1, 6) -= h * 2.0 * qd(0);
  // g = [G m1' c1 + G m2' c12, G m2' c12]
  const double s1 = std::sin(q(0));
  const double s12 = std::sin(q(0) + q(1));
  drhs(0, 4) += a.gravity * (moment1 * s1 + moment2 * s12);
  drhs(0, 5) += a.gravity * moment2 * s12;
  drhs(1, 4) += a.gravity * moment2 * s12;
  drhs(1, 5) += a.gravity * moment2 * s12;
  // d(M^-1)/dq2 rhs = -M^-1 (dM/dq2) qdd, with dM/dq2 = -l1 moment2 s2 [[2, 1], [1, 0]].
  Matrix2 dmass;
  dmass << 2.0, 1.0, 1.0, 0.0;
  dmass *= -h;
  const Vector2 from_mass = -mass_inv * (dmass * qdd);
  J.block<2, kStateSize>(6, 0) = mass_inv * drhs;
  J.block<2, 1>(6, 5) += from_mass;
  return J;
}

double MechanicalEnergy(const PlantModel& m, const State& x) {
  const Vector2 q = x.segment<2>(4);
  const Vector2 qd = x.segment<2>(6);
  double energy = 0.5 * qd.dot(MassMatrix(m.arm, q) * qd) + GravityEnergy(m.arm, q);
  for (int i = 0; i < kJoints; ++i) {
    energy += 0.5 * m.motor[i].inertia * x(2 + i) * x(2 + i);
    energy += SpringEnergy(m.gear[i], x(i) - m.gear[i].ratio * x(4 + i));
  }
  return energy;
}

}  // namespace repmon::sim
