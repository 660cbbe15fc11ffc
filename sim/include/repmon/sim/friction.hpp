#pragma once
// Joint friction on the motor side: Coulomb + Stribeck + viscous in the motor speed, extended with
// the normalised load torque, the joint temperature and the wear level. The fault lives here.

#include <string>

namespace repmon::sim {

/// Every value is motor-side: torques in N m, speeds in rad/s. See docs/model.md for the
/// calibration behind the defaults.
struct FrictionParameters {
  double coulomb = 0.30;                 ///< F_c at no load and the reference temperature [N m]
  double coulomb_temperature_rate = 0.0025;  ///< F_c(T) = F_c exp(-rate (T - T_ref)) [1/deg C]
  double load_coefficient = 0.60;        ///< F_c grows by this fraction per unit |tau_l|
  double stribeck = 0.10;                ///< extra breakaway torque at standstill [N m]
  double stribeck_speed = 10.0;          ///< v_s of exp(-(v/v_s)^2) [rad/s]
  double viscous = 2.5e-3;               ///< F_v at the reference temperature [N m s/rad]
  double reference_temperature = 30.0;   ///< [deg C]
  double viscous_temperature_rate = 0.012;  ///< F_v(T) = F_v exp(-rate (T - T_ref)) [1/deg C]
  double wear_gain = 0.090;              ///< added torque at critical wear, at its peak speed [N m]
  double critical_wear = 35.0;           ///< the wear level wear_gain refers to
  double wear_speed = 22.0;              ///< speed where the wear term peaks [rad/s]
  double smoothing_speed = 0.2;          ///< the sign is smoothed as tanh(v / this) [rad/s]
  double load_smoothing = 1e-3;          ///< |tau_l| is smoothed as sqrt(tau_l^2 + this^2)

  bool IsValid(std::string* why) const;
};

/// Friction torque and its partial derivatives (for the integrator's Jacobian).
struct FrictionTorque {
  double value = 0.0;
  double d_speed = 0.0;  ///< d tau_f / d v
  double d_load = 0.0;   ///< d tau_f / d tau_l
};

/// tau_f(v, tau_l, T, w). Odd and smooth in v; tau_l is the load torque over its nominal maximum.
FrictionTorque EvaluateFriction(const FrictionParameters& p, double speed, double load,
                                double temperature, double wear);

/// The friction value alone.
inline double Friction(const FrictionParameters& p, double speed, double load, double temperature,
                       double wear) {
  return EvaluateFriction(p, speed, load, temperature, wear).value;
}

}  // namespace repmon::sim
