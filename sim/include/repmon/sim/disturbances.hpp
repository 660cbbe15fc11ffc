#pragma once
// Measurement noise and random torque disturbances. Every stream is drawn from the execution's
// own seed.

#include <string>

#include "repmon/sim/plant.hpp"
#include "repmon/random.hpp"

namespace repmon::sim {

struct DisturbanceParameters {
  double encoder_counts_per_revolution = 262144.0;  ///< 18-bit encoder; 0 turns quantisation off
  double encoder_noise = 2e-5;                      ///< sd of the angle noise [rad]
  double torque_noise = 0.01;                       ///< sd of the torque measurement noise [N m]
  double disturbance_sd = 0.01;        ///< sd of the band-limited torque disturbance [N m]
  double disturbance_bandwidth = 5.0;  ///< its first-order cutoff [Hz]
  RippleParameters ripple;
  bool ripple_on = true;

  bool IsValid(std::string* why) const;
};

/// Stateful generators of one execution: one stream per phenomenon.
class DisturbanceGenerator {
 public:
  DisturbanceGenerator(const DisturbanceParameters& params, double sample_rate, std::uint64_t seed);
  /// Encoder reading of the true motor angles: noise, then quantisation.
  Vector2 MeasureAngle(const Vector2& phi);
  /// Torque measurement noise to add to the recorded torque.
  Vector2 TorqueNoise();
  /// Next sample of the band-limited torque disturbance (first-order filtered white noise with
  /// stationary sd disturbance_sd).
  Vector2 NextDisturbance();

 private:
  DisturbanceParameters params_;
  double pole_;
  double innovation_gain_;  // disturbance_sd sqrt(1 - pole^2): keeps the sd stationary
  double encoder_step_;     // 2 pi / counts per revolution, 0 without quantisation
  RandomStream encoder_;
  RandomStream torque_;
  RandomStream disturbance_;
  Vector2 state_;
};

}  // namespace repmon::sim
