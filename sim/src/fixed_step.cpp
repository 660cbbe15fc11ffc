#include "repmon/sim/fixed_step.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>

namespace repmon::sim {
namespace {

// Largest diagonal entries of the arm's inverse mass matrix over the elbow angle: the lightest
// inertia each joint's spring can see.
Vector2 LargestInverseInertia(const ArmParameters& arm) {
  Vector2 largest = Vector2::Zero();
  constexpr int kAngles = 360;
  for (int k = 0; k < kAngles; ++k) {
    const double q2 = 2.0 * M_PI * k / kAngles;
    const Matrix2 inverse = MassMatrix(arm, Vector2(0.0, q2)).inverse();
    largest = largest.cwiseMax(Vector2(inverse(0, 0), inverse(1, 1)));
  }
  return largest;
}

// Friction slope at standstill, where the smoothed sign is steepest, at the largest load the
// motor can transmit (ratio times torque limit).
double FrictionSlopeAtRest(const PlantModel& m, int i, double temperature, double wear) {
  const FrictionParameters& f = m.friction[i];
  const double max_load = m.gear[i].ratio * m.motor[i].torque_limit / m.gear[i].nominal_load_torque;
  const double dt = temperature - f.reference_temperature;
  const double coulomb = f.coulomb * std::exp(-f.coulomb_temperature_rate * dt) *
                         (1.0 + f.load_coefficient * max_load);
  const double viscous = f.viscous * std::exp(-f.viscous_temperature_rate * dt);
  const double wear_slope = f.wear_gain * wear / f.critical_wear * std::exp(1.0) / f.wear_speed;
  return (coulomb + f.stribeck) / f.smoothing_speed + viscous + wear_slope;
}

bool Rk4Stable(std::complex<double> z) {
  const std::complex<double> r = 1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)));
  return std::abs(r) <= 1.0;
}

struct Modes {
  std::complex<double> spring;    // the fastest spring mode's eigenvalue
  std::complex<double> friction;  // the fastest friction decay
};

Modes ModesOf(const PlantModel& m, const StiffnessEstimate& e, const Vector2& inverse_inertia) {
  const int i = e.oscillation_joint;
  const double n = m.gear[i].ratio;
  const double coupling = 1.0 / m.motor[i].inertia + n * n * inverse_inertia(i);
  const double damping_rate = 0.5 * m.gear[i].damping * coupling;
  return {{-damping_rate, e.oscillation}, {-e.decay, 0.0}};
}

bool StableAt(const Modes& modes, double h) {
  const double scale = h * kStabilityMargin;
  return Rk4Stable(scale * modes.spring) && Rk4Stable(scale * modes.friction);
}

}  // namespace

StiffnessEstimate EstimateStiffness(const PlantModel& m, double temperature, const Vector2& wear) {
  const Vector2 inverse_inertia = LargestInverseInertia(m.arm);
  StiffnessEstimate e;
  for (int i = 0; i < kJoints; ++i) {
    const double n = m.gear[i].ratio;
    const double omega = std::sqrt(m.gear[i].stiffness_high *
                                   (1.0 / m.motor[i].inertia + n * n * inverse_inertia(i)));
    if (omega > e.oscillation) e.oscillation = omega, e.oscillation_joint = i;
    const double decay = FrictionSlopeAtRest(m, i, temperature, wear(i)) / m.motor[i].inertia;
    if (decay > e.decay) e.decay = decay, e.decay_joint = i;
  }
  return e;
}

std::string FixedStepInstability(const PlantModel& m, double temperature, const Vector2& wear,
                                 double sample_period, int steps_per_sample) {
  const StiffnessEstimate e = EstimateStiffness(m, temperature, wear);
  const Modes modes = ModesOf(m, e, LargestInverseInertia(m.arm));
  const double h = sample_period / steps_per_sample;
  if (StableAt(modes, h)) return {};
  const bool spring = !Rk4Stable(h * kStabilityMargin * modes.spring);
  int needed = steps_per_sample;
  while (needed < kMaxStepsPerSample && !StableAt(modes, sample_period / needed)) ++needed;
  std::ostringstream text;
  text.precision(3);
  text << "the fixed step of " << h * 1e3 << " ms is unstable for this plant: ";
  if (spring) {
    const int i = e.oscillation_joint;
    text << "joint " << i + 1 << "'s gear spring (stiffness_high " << m.gear[i].stiffness_high
         << " N m/rad, ratio " << m.gear[i].ratio << ", motor inertia " << m.motor[i].inertia
         << " kg m²) oscillates at " << e.oscillation << " rad/s";
  } else {
    const int i = e.decay_joint;
    text << "joint " << i + 1 << "'s friction near standstill (coulomb " << m.friction[i].coulomb
         << " N m smoothed over smoothing_speed " << m.friction[i].smoothing_speed
         << " rad/s, motor inertia " << m.motor[i].inertia << " kg m²) decays at " << e.decay
         << " 1/s";
  }
  if (StableAt(modes, sample_period / needed)) {
    text << "; RK4 needs steps_per_sample >= " << needed << " here, or use method adams or bdf";
  } else {
    text << "; use method adams or bdf";
  }
  return text.str();
}

}  // namespace repmon::sim
