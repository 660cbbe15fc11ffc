#pragma once
// RAII wrapper of SUNDIALS CVODE for the plant's 8 states: the SUNContext is created first and
// destroyed last, C++ exceptions never cross the C frames (the callbacks catch and return a
// recoverable error), and failures come back as a flag name, never an abort.

#include <functional>
#include <string>

#include "repmon/sim/plant.hpp"

namespace repmon::sim {

enum class LinearMultistepMethod { kAdams, kBdf };

struct IntegratorOptions {
  LinearMultistepMethod method = LinearMultistepMethod::kAdams;  // measured faster here
  /// Error control. The simulator integrates deviations from the reference (see simulator.cpp)
  /// whose offsets grow over a run, so by default the control is absolute only: a relative
  /// tolerance would loosen it wherever the offset is large. The absolute tolerances are on the
  /// motor side, per joint; the arm-side states get them divided by the joint's gear ratio (see
  /// the constructor). Tightening them tenfold moved the recorded torque by at most 0.06 % of its
  /// range on the shipped tasks (docs/performance.md; TorqueConvergesAndTrackingIsBounded).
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

class CvodeIntegrator {
 public:
  using Derivative = std::function<void(double t, const State& x, State& dx)>;
  using Jacobian = std::function<void(double t, const State& x, StateJacobian& jac)>;

  /// The states are (motor angles, motor speeds, arm angles, arm speeds) as in plant.hpp; the
  /// absolute tolerance of an arm-side state is the motor-side one over `gear_ratios(joint)`.
  CvodeIntegrator(Derivative derivative, Jacobian jacobian, const IntegratorOptions& options,
                  const Vector2& gear_ratios = Vector2::Ones());
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// Restarts the history at (t, x): needed after the held input jumps.
  void Reset(double t, const State& x);
  /// Integrates to exactly `t_stop`. Returns false with message() set on a CVODE failure.
  bool Advance(double t_stop, State& x);
  const std::string& message() const { return message_; }
  /// Statistics summed over every Reset.
  IntegratorStatistics statistics() const;

 private:
  friend struct CvodeCallbacks;  // the C trampolines, with SUNDIALS' own signatures
  void AccumulateStatistics();
  void Release();

  struct Handles;
  Handles* handles_;
  Derivative derivative_;
  Jacobian jacobian_;
  IntegratorOptions options_;
  State absolute_tolerances_;
  IntegratorStatistics totals_;
  std::string message_;
  std::string solver_message_;
  bool initialised_ = false;
  bool restarted_ = false;
  double restart_time_ = 0.0;
};

}  // namespace repmon::sim
