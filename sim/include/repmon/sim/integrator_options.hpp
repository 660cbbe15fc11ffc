#pragma once
// How the plant is integrated between controller samples: the fixed-step path (the default) or
// CVODE, kept as the adaptive reference. Both hold the controller's torque over each sample.

#include <string>

namespace repmon::sim {

enum class IntegrationMethod {
  kErk,    ///< classical RK4, steps_per_sample fixed steps per controller sample (fixed_step.hpp)
  kAdams,  ///< CVODE, Adams-Moulton, adaptive
  kBdf,    ///< CVODE, BDF, adaptive
};

/// The most fixed steps one controller sample may take.
inline constexpr int kMaxStepsPerSample = 1000;

struct IntegratorOptions {
  /// RK4 at one step per 0.5 ms sample is within 0.01 % of the torque range of a BDF run at
  /// 1e-10 on the shipped tasks, noise on and off, and the fastest method measured
  /// (docs/performance.md; tests/sim/accuracy_test.cpp).
  IntegrationMethod method = IntegrationMethod::kErk;
  int steps_per_sample = 1;  ///< erk only

  // CVODE only (adams, bdf) from here.
  /// Error control. The CVODE path integrates deviations from the reference (cvode_propagator.cpp)
  /// whose offsets grow over a run, so by default the control is absolute only: a relative
  /// tolerance would loosen it wherever the offset is large. The absolute tolerances are on the
  /// motor side, per joint; the arm-side states get them divided by the joint's gear ratio.
  double relative_tolerance = 0.0;
  double angle_tolerance = 1e-6;  ///< [rad] on the motor angles
  double speed_tolerance = 1e-3;  ///< [rad/s] on the motor speeds
  long max_steps = 5000;          ///< per Advance call (one controller sample: 1-3 steps normally)
  int max_order = 5;
  /// Solve each step's implicit equation by fixed-point (functional) iteration instead of Newton
  /// with the dense Jacobian: no linear algebra, fine where the step times the plant's fastest
  /// rate stays well below 1, as at 2 kHz. Newton remains for stiff setups.
  bool fixed_point_iteration = true;

  bool IsValid(std::string* why) const;
};

struct IntegratorStatistics {
  long steps = 0;
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
  long error_test_failures = 0;
  long nonlinear_iterations = 0;
};

}  // namespace repmon::sim
