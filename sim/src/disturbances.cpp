#include "repmon/sim/disturbances.hpp"

#include <cmath>
#include <numbers>

namespace repmon::sim {

bool DisturbanceParameters::IsValid(std::string* why) const {
  if (!(encoder_counts_per_revolution >= 0 && encoder_noise >= 0 && torque_noise >= 0 &&
        disturbance_sd >= 0 && disturbance_bandwidth > 0)) {
    if (why != nullptr) *why = "noise levels must be >= 0 and the disturbance bandwidth > 0";
    return false;
  }
  return true;
}

namespace {

/// Two normal draws for the two joints, in a defined order: joint 2's first. (The order of
/// function arguments is unspecified; `Vector2(s.Normal(), s.Normal())` gave g++'s right-to-left
/// order, with which every result so far was made, and clang the other: now every compiler draws
/// as g++ did.)
Vector2 NormalPair(RandomStream& stream) {
  const double joint2 = stream.Normal();
  const double joint1 = stream.Normal();
  return {joint1, joint2};
}

}  // namespace

DisturbanceGenerator::DisturbanceGenerator(const DisturbanceParameters& params, double sample_rate,
                                           std::uint64_t seed)
    : params_(params),
      pole_(std::exp(-2.0 * std::numbers::pi * params.disturbance_bandwidth / sample_rate)),
      innovation_gain_(params.disturbance_sd * std::sqrt(1.0 - pole_ * pole_)),
      encoder_step_(params.encoder_counts_per_revolution > 0
                        ? 2.0 * std::numbers::pi / params.encoder_counts_per_revolution
                        : 0.0),
      encoder_(DeriveSeed(seed, 1)),
      torque_(DeriveSeed(seed, 2)),
      disturbance_(DeriveSeed(seed, 3)) {
  // Start the disturbance in its stationary distribution.
  state_ = NormalPair(disturbance_) * params_.disturbance_sd;
}

Vector2 DisturbanceGenerator::MeasureAngle(const Vector2& phi) {
  Vector2 measured = phi;
  for (int i = 0; i < kJoints; ++i) {
    measured(i) += params_.encoder_noise * encoder_.Normal();
    if (encoder_step_ > 0.0) {
      measured(i) = encoder_step_ * std::floor(measured(i) / encoder_step_);
    }
  }
  return measured;
}

Vector2 DisturbanceGenerator::TorqueNoise() {
  return NormalPair(torque_) * params_.torque_noise;
}

Vector2 DisturbanceGenerator::NextDisturbance() {
  state_ = pole_ * state_ + innovation_gain_ * NormalPair(disturbance_);
  return state_;
}

}  // namespace repmon::sim
