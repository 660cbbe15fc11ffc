#pragma once
// A task: a joint-space reference path for both joints, and the smooth reference it becomes.

#include <string>
#include <vector>

#include "repmon/sim/arm_dynamics.hpp"

namespace repmon::sim {

/// A point-to-point move of both joints, ending at rest, then a dwell.
struct Move {
  Vector2 target = Vector2::Zero();  ///< arm angles [rad]
  double dwell = 0.0;                ///< [s] at rest after arriving
};

/// A continuous motion superposed on the start pose: amplitude sin(2 pi f t + phase) per joint,
/// faded in and out over `ramp` seconds by a smooth window.
struct Harmonic {
  Vector2 amplitude = Vector2::Zero();  ///< [rad]
  double frequency = 0.0;               ///< [Hz]
  Vector2 phase = Vector2::Zero();      ///< [rad]
};

struct Task {
  std::string name;
  Vector2 start = Vector2::Zero();
  Vector2 max_velocity = {1.3, 4.5};       ///< arm side [rad/s]
  Vector2 max_acceleration = {6.0, 20.0};  ///< [rad/s^2]
  Vector2 max_jerk = {60.0, 200.0};        ///< [rad/s^3]
  std::vector<Move> moves;                 ///< executed in order
  std::vector<Harmonic> harmonics;         ///< continuous part (needs duration > 0)
  double duration = 0.0;                   ///< of the continuous part [s]
  double ramp = 1.0;                       ///< fade in/out of the continuous part [s]
  double initial_dwell = 0.5;              ///< at rest before the first move [s]

  bool IsValid(std::string* why) const;
};

struct ReferencePoint {
  Vector2 q = Vector2::Zero();
  Vector2 qd = Vector2::Zero();
  Vector2 qdd = Vector2::Zero();
};

/// The smooth reference of a task: each move is a minimum-jerk (quintic) segment whose duration
/// is the shortest that respects every limit on both joints; then the continuous part.
class Reference {
 public:
  explicit Reference(const Task& task);
  double Duration() const { return duration_; }
  ReferencePoint At(double t) const;

 private:
  struct Segment {
    double start_time, length;
    Vector2 from, to;
  };
  Task task_;
  std::vector<Segment> segments_;
  double continuous_start_ = 0.0;
  Vector2 continuous_pose_ = Vector2::Zero();
  double duration_ = 0.0;
};

}  // namespace repmon::sim
