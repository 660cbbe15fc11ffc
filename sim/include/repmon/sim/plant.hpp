#pragma once
// The continuous plant between two controller samples: state derivative and its Jacobian.
// State x = [phi1, phi2, dphi1, dphi2, q1, q2, dq1, dq2]: motor angles and speeds (motor side),
// arm angles and speeds.

#include <Eigen/Core>

#include "repmon/sim/arm_dynamics.hpp"
#include "repmon/sim/model.hpp"

namespace repmon::sim {

inline constexpr int kStateSize = 4 * kJoints;
using State = Eigen::Matrix<double, kStateSize, 1>;
using StateJacobian = Eigen::Matrix<double, kStateSize, kStateSize>;

/// What is held constant over one controller sample, plus the conditions of the execution.
struct PlantInputs {
  Vector2 motor_torque = Vector2::Zero();  ///< commanded torque after saturation [N m]
  Vector2 disturbance = Vector2::Zero();   ///< random torque disturbance [N m]
  double temperature = 30.0;               ///< joint temperature [deg C], both joints
  Vector2 wear = Vector2::Zero();          ///< wear level per joint
};

/// Which phenomena are on. Turning friction, damping and ripple off (and holding zero torque)
/// leaves a conservative system, which the energy test uses.
struct PlantSwitches {
  bool friction = true;
  bool gear_damping = true;
  bool torque_ripple = true;
};

/// Torque ripple: harmonics of the motor angle, amplitude_k sin(order_k phi + phase_k).
struct RippleParameters {
  double amplitude1 = 0.010;  ///< [N m]
  double order1 = 6.0;        ///< periods per motor revolution
  double amplitude2 = 0.004;
  double order2 = 12.0;
  double phase2 = 0.7;
};

Vector2 RippleTorque(const RippleParameters& ripple, const Vector2& phi);

/// Load torque of each joint over its nominal maximum (arm-side transmitted torque).
Vector2 NormalisedLoad(const PlantModel& model, const State& x);

State PlantDerivative(const PlantModel& model, const RippleParameters& ripple,
                      const PlantSwitches& switches, const PlantInputs& inputs, const State& x);

/// d PlantDerivative / d x, analytic.
StateJacobian PlantJacobian(const PlantModel& model, const RippleParameters& ripple,
                            const PlantSwitches& switches, const PlantInputs& inputs,
                            const State& x);

/// Kinetic plus potential energy (links, payload, motors, springs).
double MechanicalEnergy(const PlantModel& model, const State& x);

}  // namespace repmon::sim
