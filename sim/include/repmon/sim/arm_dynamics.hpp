#pragma once
// Rigid-body dynamics of the two-link arm: M(q) qdd + c(q, qd) + g(q) = tau (arm side).
// Free functions over the immutable parameters; nothing is cached.

#include <Eigen/Core>

#include "repmon/sim/model.hpp"

namespace repmon::sim {

using Vector2 = Eigen::Vector2d;
using Matrix2 = Eigen::Matrix2d;

Matrix2 MassMatrix(const ArmParameters& arm, const Vector2& q);
/// Coriolis and centrifugal torques c(q, qd) (a vector, not the matrix C).
Vector2 CoriolisTorque(const ArmParameters& arm, const Vector2& q, const Vector2& qd);
Vector2 GravityTorque(const ArmParameters& arm, const Vector2& q);
/// Potential energy of the links and payload in gravity (zero with both links horizontal).
double GravityEnergy(const ArmParameters& arm, const Vector2& q);

/// tau = M qdd + c + g.
Vector2 InverseDynamics(const ArmParameters& arm, const Vector2& q, const Vector2& qd,
                        const Vector2& qdd);
/// qdd = M^-1 (tau - c - g).
Vector2 ForwardDynamics(const ArmParameters& arm, const Vector2& q, const Vector2& qd,
                        const Vector2& tau);

}  // namespace repmon::sim
