#include "repmon/sim/friction.hpp"

#include <cmath>

namespace repmon::sim {

bool FrictionParameters::IsValid(std::string* why) const {
  auto fail = [why](const char* message) {
    if (why != nullptr) *why = message;
    return false;
  };
  const double all[] = {coulomb,
                        coulomb_temperature_rate,
                        load_coefficient,
                        stribeck,
                        stribeck_speed,
                        viscous,
                        reference_temperature,
                        viscous_temperature_rate,
                        wear_gain,
                        critical_wear,
                        wear_speed,
                        smoothing_speed,
                        load_smoothing};
  for (double v : all) {
    if (!std::isfinite(v)) return fail("friction parameters must be finite");
  }
  if (coulomb < 0 || stribeck < 0 || viscous < 0 || wear_gain < 0 || load_coefficient < 0) {
    return fail("friction torques and coefficients must be >= 0");
  }
  if (stribeck_speed <= 0 || wear_speed <= 0 || smoothing_speed <= 0 || load_smoothing <= 0 ||
      critical_wear <= 0) {
    return fail("friction speed scales, smoothing and critical wear must be > 0");
  }
  return true;
}

FrictionTorque EvaluateFriction(const FrictionParameters& p, double v, double load,
                                double temperature, double wear) {
  // Smoothed sign and |load|.
  const double s = std::tanh(v / p.smoothing_speed);
  const double ds = (1.0 - s * s) / p.smoothing_speed;
  const double abs_load = std::sqrt(load * load + p.load_smoothing * p.load_smoothing);
  const double d_abs_load = load / abs_load;

  // Level terms that multiply the sign: Coulomb (rising with load) and Stribeck.
  const double thinning =
      std::exp(-p.coulomb_temperature_rate * (temperature - p.reference_temperature));
  const double coulomb = p.coulomb * thinning * (1.0 + p.load_coefficient * abs_load);
  const double u = v / p.stribeck_speed;
  const double stribeck = p.stribeck * std::exp(-u * u);
  const double d_stribeck = stribeck * (-2.0 * u / p.stribeck_speed);

  // Viscous, thinning with temperature.
  const double viscous =
      p.viscous * std::exp(-p.viscous_temperature_rate * (temperature - p.reference_temperature));

  // Wear: a hump over the low and medium speeds, zero at standstill, fading at high speed:
  // (v / v_w) exp(1 - |v| / v_w) peaks at v_w with value 1; |v| is smoothed like the sign.
  const double x = v / p.wear_speed;
  const double abs_x = x * s;  // smooth |x|
  const double d_abs_x = (s + v * ds) / p.wear_speed;
  const double hump = x * std::exp(1.0 - abs_x);
  const double d_hump = std::exp(1.0 - abs_x) * (1.0 / p.wear_speed - x * d_abs_x);
  const double wear_scale = p.wear_gain * wear / p.critical_wear;

  FrictionTorque f;
  f.value = (coulomb + stribeck) * s + viscous * v + wear_scale * hump;
  f.d_speed = d_stribeck * s + (coulomb + stribeck) * ds + viscous + wear_scale * d_hump;
  f.d_load = p.coulomb * thinning * p.load_coefficient * d_abs_load * s;
  return f;
}

}  // namespace repmon::sim
