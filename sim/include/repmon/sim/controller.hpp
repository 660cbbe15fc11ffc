#pragma once
// The discrete joint controller: rigid-body feedforward from the reference plus a cascaded
// P (position) / PI (speed) loop per joint on the measured motor angle, with torque saturation.

#include <string>

#include "repmon/sim/model.hpp"
#include "repmon/sim/plant.hpp"
#include "repmon/sim/task.hpp"

namespace repmon::sim {

struct ControllerParameters {
  double sample_rate = 2000.0;           ///< [Hz]
  Vector2 position_gain = {40.0, 40.0};  ///< Kp [1/s]: speed reference per angle error
  Vector2 speed_gain = {0.25, 0.25};     ///< Kv [N m s/rad]
  Vector2 integral_rate = {25.0, 25.0};  ///< Ki / Kv [1/s]
  double speed_filter_cutoff = 400.0;    ///< first-order filter on the angle difference [Hz]
  bool feedforward = true;

  bool IsValid(std::string* why) const;
};

/// Controller memory between samples (the workspace of ControllerStep).
struct ControllerState {
  Vector2 integral = Vector2::Zero();
  Vector2 filtered_speed = Vector2::Zero();
  Vector2 last_angle = Vector2::Zero();
  double filter_gain = 0.0;  ///< the speed filter's, fixed by the sample rate at the first sample
  double dt = 0.0;           ///< the sample period, likewise
  bool started = false;
};

/// Feedforward motor torque for a reference point with the nominal model and nominal friction.
Vector2 FeedforwardTorque(const PlantModel& nominal, const ReferencePoint& ref,
                          double nominal_temperature);

/// One controller sample: from the measured motor angles, the reference and its feedforward torque
/// (SetupFeedforward, or a table of the reference: reference_samples.hpp), the saturated torque.
Vector2 ControllerStep(const PlantModel& nominal, const ControllerParameters& params,
                       const ReferencePoint& ref, const Vector2& feedforward,
                       const Vector2& measured_angle, ControllerState& state);

}  // namespace repmon::sim
