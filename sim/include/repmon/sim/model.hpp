#pragma once
// Immutable parameters of the plant: a planar two-link arm in the vertical plane, each joint driven
// by a motor through an elastic gearbox with friction. Units SI; motor-side quantities where noted.

#include <array>
#include <string>

#include "repmon/sim/friction.hpp"

namespace repmon::sim {

inline constexpr int kJoints = 2;

/// Rigid links. Angles: q1 from the horizontal, q2 relative to link 1.
struct ArmParameters {
  std::array<double, kJoints> mass = {56.5, 61.0};          ///< [kg]
  std::array<double, kJoints> length = {0.65, 0.60};        ///< [m]
  std::array<double, kJoints> center_of_mass = {0.325, 0.25};  ///< from the joint [m]
  std::array<double, kJoints> inertia = {1.99, 1.83};       ///< about the centre of mass [kg m^2]
  double payload = 15.0;                                    ///< point mass at the tip [kg]
  double gravity = 9.81;                                    ///< [m/s^2]

  bool IsValid(std::string* why) const;
};

/// Gearbox of one joint with a smooth soft-zone spring on the motor side:
/// tau_s(d) = k_hi d - (k_hi - k_lo) d_s tanh(d / d_s), stiffness k_lo at zero deflection, k_hi
/// far from it. Deflection d = phi - ratio * q (motor side).
struct GearParameters {
  double ratio = 210.0;
  double stiffness_high = 8.0;       ///< [N m/rad], motor side
  double stiffness_low = 1.336;      ///< [N m/rad]: 16.7/100 of stiffness_high (Moberg-Ohr)
  double soft_zone = 0.05;           ///< d_s [rad], motor side
  double damping = 0.01;             ///< [N m s/rad], motor side
  double nominal_load_torque = 1000.0;  ///< arm-side torque that normalises the load [N m]

  bool IsValid(std::string* why) const;
};

struct MotorParameters {
  double inertia = 1.3e-3;     ///< rotor inertia [kg m^2]
  double torque_limit = 15.0;  ///< [N m]

  bool IsValid(std::string* why) const;
};

struct PlantModel {
  ArmParameters arm;
  std::array<GearParameters, kJoints> gear;
  std::array<MotorParameters, kJoints> motor;
  std::array<FrictionParameters, kJoints> friction;

  /// The defaults documented in docs/model.md (Manutec r3 axes 2 and 3).
  static PlantModel Default();
  bool IsValid(std::string* why) const;
};

/// Spring torque of the gear and its stiffness d tau_s / d d.
double SpringTorque(const GearParameters& gear, double deflection);
double SpringStiffness(const GearParameters& gear, double deflection);
/// Potential energy of the spring, the integral of SpringTorque from 0.
double SpringEnergy(const GearParameters& gear, double deflection);

}  // namespace repmon::sim
