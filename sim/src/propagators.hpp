#pragma once
// What advances one execution's plant over a controller sample with the held torque: CVODE (the
// fixed-step path runs batches of executions, fixed_step_lanes.hpp). Internal to the simulator.

#include <memory>
#include <string>

#include "repmon/sim/simulator.hpp"

namespace repmon::sim {

class SamplePropagator {
 public:
  virtual ~SamplePropagator() = default;
  /// Advances x from t to t + one sample with `held` (command plus disturbance) applied. Returns
  /// false with message() set when the integration fails.
  virtual bool Advance(double t, const Vector2& held, State& x) = 0;
  virtual IntegratorStatistics statistics() const = 0;
  const std::string& message() const { return message_; }

 protected:
  std::string message_;
};

/// CVODE's propagator (method adams or bdf), for one execution.
std::unique_ptr<SamplePropagator> MakePropagator(const SimulationSetup& setup,
                                                 const Reference& reference,
                                                 const ExecutionConditions& conditions);

}  // namespace repmon::sim
