#include "repmon/sim/arm_dynamics.hpp"

#include <Eigen/LU>
#include <cmath>

namespace repmon::sim {
namespace {

// First moments that recur: link 2 with payload about joint 2, and everything about joint 1.
double Moment2(const ArmParameters& a) {
  return a.mass[1] * a.center_of_mass[1] + a.payload * a.length[1];
}

}  // namespace

Matrix2 MassMatrix(const ArmParameters& a, const Vector2& q) {
  const double c2 = std::cos(q(1));
  const double l1 = a.length[0];
  const double i2 = a.inertia[1] + a.mass[1] * a.center_of_mass[1] * a.center_of_mass[1] +
                    a.payload * a.length[1] * a.length[1];  // link 2 + payload about joint 2
  const double coupling = l1 * Moment2(a) * c2;
  Matrix2 m;
  m(0, 0) = a.inertia[0] + a.mass[0] * a.center_of_mass[0] * a.center_of_mass[0] +
            (a.mass[1] + a.payload) * l1 * l1 + i2 + 2.0 * coupling;
  m(0, 1) = i2 + coupling;
  m(1, 0) = m(0, 1);
  m(1, 1) = i2;
  return m;
}

Vector2 CoriolisTorque(const ArmParameters& a, const Vector2& q, const Vector2& qd) {
  const double h = a.length[0] * Moment2(a) * std::sin(q(1));
  return {-h * (2.0 * qd(0) * qd(1) + qd(1) * qd(1)), h * qd(0) * qd(0)};
}

Vector2 GravityTorque(const ArmParameters& a, const Vector2& q) {
  const double c1 = std::cos(q(0));
  const double c12 = std::cos(q(0) + q(1));
  const double moment1 = a.mass[0] * a.center_of_mass[0] + (a.mass[1] + a.payload) * a.length[0];
  const double g2 = a.gravity * Moment2(a) * c12;
  return {a.gravity * moment1 * c1 + g2, g2};
}

double GravityEnergy(const ArmParameters& a, const Vector2& q) {
  const double moment1 = a.mass[0] * a.center_of_mass[0] + (a.mass[1] + a.payload) * a.length[0];
  return a.gravity * (moment1 * std::sin(q(0)) + Moment2(a) * std::sin(q(0) + q(1)));
}

Vector2 InverseDynamics(const ArmParameters& a, const Vector2& q, const Vector2& qd,
                        const Vector2& qdd) {
  return MassMatrix(a, q) * qdd + CoriolisTorque(a, q, qd) + GravityTorque(a, q);
}

Vector2 ForwardDynamics(const ArmParameters& a, const Vector2& q, const Vector2& qd,
                        const Vector2& tau) {
  return MassMatrix(a, q).inverse() * (tau - CoriolisTorque(a, q, qd) - GravityTorque(a, q));
}

}  // namespace repmon::sim
