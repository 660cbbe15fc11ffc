#include "repmon/sim/model.hpp"

#include <cmath>

namespace repmon::sim {
namespace {

bool Fail(std::string* why, const std::string& message) {
  if (why != nullptr) *why = message;
  return false;
}

bool Positive(double v) {
  return std::isfinite(v) && v > 0.0;
}

}  // namespace

bool ArmParameters::IsValid(std::string* why) const {
  for (int i = 0; i < kJoints; ++i) {
    if (!Positive(mass[i]) || !Positive(length[i]) || !Positive(inertia[i])) {
      return Fail(why, "arm masses, lengths and inertias must be positive");
    }
    if (!(center_of_mass[i] >= 0.0 && center_of_mass[i] <= length[i])) {
      return Fail(why, "a link's centre of mass must lie on the link");
    }
  }
  if (!(payload >= 0.0) || !std::isfinite(payload)) return Fail(why, "payload must be >= 0");
  if (!(gravity >= 0.0) || !std::isfinite(gravity)) return Fail(why, "gravity must be >= 0");
  return true;
}

bool GearParameters::IsValid(std::string* why) const {
  if (!Positive(ratio) || !Positive(stiffness_high) || !Positive(stiffness_low) ||
      !Positive(soft_zone) || !Positive(nominal_load_torque)) {
    return Fail(why, "gear ratio, stiffnesses, soft zone and nominal torque must be positive");
  }
  if (stiffness_low > stiffness_high)
    return Fail(why, "stiffness_low must not exceed stiffness_high");
  if (!(damping >= 0.0) || !std::isfinite(damping)) return Fail(why, "gear damping must be >= 0");
  return true;
}

bool MotorParameters::IsValid(std::string* why) const {
  if (!Positive(inertia) || !Positive(torque_limit)) {
    return Fail(why, "motor inertia and torque limit must be positive");
  }
  return true;
}

PlantModel PlantModel::Default() {
  PlantModel model;
  // Axis 3 of the Manutec r3: gear ratio 60, spring 58 N m/rad, damping 0.04 N m s/rad.
  model.gear[1].ratio = 60.0;
  model.gear[1].stiffness_high = 58.0;
  model.gear[1].stiffness_low = 58.0 * 16.7 / 100.0;
  model.gear[1].soft_zone = 0.02;
  model.gear[1].damping = 0.04;
  model.gear[1].nominal_load_torque = 350.0;
  model.gear[0].stiffness_low = 8.0 * 16.7 / 100.0;
  return model;
}

bool PlantModel::IsValid(std::string* why) const {
  if (!arm.IsValid(why)) return false;
  for (int i = 0; i < kJoints; ++i) {
    if (!gear[i].IsValid(why) || !motor[i].IsValid(why) || !friction[i].IsValid(why)) return false;
  }
  return true;
}

double SpringTorque(const GearParameters& g, double d) {
  return g.stiffness_high * d -
         (g.stiffness_high - g.stiffness_low) * g.soft_zone * std::tanh(d / g.soft_zone);
}

double SpringStiffness(const GearParameters& g, double d) {
  const double t = std::tanh(d / g.soft_zone);
  return g.stiffness_high - (g.stiffness_high - g.stiffness_low) * (1.0 - t * t);
}

double SpringEnergy(const GearParameters& g, double d) {
  // int k_hi x - (k_hi - k_lo) d_s tanh(x/d_s) dx = k_hi d^2/2 - (k_hi - k_lo) d_s^2 log
  // cosh(d/d_s)
  const double z = std::abs(d / g.soft_zone);
  const double log_cosh = z + std::log1p(std::exp(-2.0 * z)) - std::log(2.0);  // overflow-safe
  return 0.5 * g.stiffness_high * d * d -
         (g.stiffness_high - g.stiffness_low) * g.soft_zone * g.soft_zone * log_cosh;
}

}  // namespace repmon::sim
