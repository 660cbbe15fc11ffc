#pragma once
// RAII wrapper of SUNDIALS CVODE for the plant's 8 states: the SUNContext is created first and
// destroyed last, C++ exceptions never cross the C frames (the callbacks catch and return a
// recoverable error), and failures come back as a flag name, never an abort.

#include <functional>
#include <string>

#include "repmon/sim/integrator_options.hpp"
#include "repmon/sim/plant.hpp"

namespace repmon::sim {

class CvodeIntegrator {
 public:
  using Derivative = std::function<void(double t, const State& x, State& dx)>;
  using Jacobian = std::function<void(double t, const State& x, StateJacobian& jac)>;

  /// The states are (motor angles, motor speeds, arm angles, arm speeds) as in plant.hpp; the
  /// absolute tolerance of an arm-side state is the motor-side one over `gear_ratios(joint)`.
  /// `options.method` must be adams or bdf.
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
