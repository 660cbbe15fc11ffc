#pragma once
// What every integration path does at a controller sample: read the encoder, run the controller,
// draw the disturbances, record. Internal to the simulator; the CVODE path runs one loop, the
// fixed-step path one per lane of a batch.

#include <atomic>
#include <string>

#include "repmon/sim/reference_samples.hpp"
#include "repmon/sim/simulator.hpp"

namespace repmon::sim {

/// The sample grid of one execution of `reference` under `setup`.
struct ExecutionPlan {
  double dt = 0.0;            ///< controller sample period [s]
  Eigen::Index samples = 0;   ///< controller samples, t_k = k dt
  Eigen::Index recorded = 0;  ///< of which every output_decimation-th is recorded
};

/// Checks the setup, the task's length against kMaxControllerSamples and the table's size
/// (InputError or InternalError) and returns the grid.
ExecutionPlan PlanExecution(const SimulationSetup& setup, const Task& task,
                            const Reference& reference, const ReferenceSamples* table);

/// Throws Interrupted at sample k when `stop` reads true (looked at every
/// kSamplesBetweenStopChecks samples).
/// At every kSamplesBetweenStopChecks-th sample k: counts the samples since the last look
/// (`lanes` executions advanced together) and throws Interrupted when the stop flag is set.
void CheckStop(const RunControl& control, Eigen::Index k, double dt, int lanes = 1);

class ExecutionLoop {
 public:
  /// Checks the conditions (InputError when not finite) and sizes the recorded series.
  ExecutionLoop(const SimulationSetup& setup, const Task& task, const Reference& reference,
                const ExecutionConditions& conditions, const ExecutionPlan& plan,
                const ReferenceSamples* table);

  /// Controller sample k with the plant at x: records what is due and returns the torque to hold
  /// until the next sample (the command plus the torque disturbance). Called for k = 0, 1, 2 ...
  /// in turn.
  Vector2 Sample(Eigen::Index k, const State& x) { return Respond(k, x, Measure(x)); }

  /// Sample's two halves, for a batch that runs each half for all its lanes in turn (so that the
  /// lanes' chains of divisions overlap): the encoder's reading of the plant at x, then the
  /// controller's response to it.
  Vector2 Measure(const State& x);
  Vector2 Respond(Eigen::Index k, const State& x, const Vector2& measured);

  /// Ends the execution as failed with `message`; later samples are not run.
  void Fail(std::string message);
  /// Fails the execution before its first sample: nothing is recorded.
  void Refuse(std::string message);
  bool failed() const { return run_.status == ExecutionStatus::kFailed; }

  Execution& run() { return run_; }

 private:
  const SimulationSetup& setup_;
  const Reference& reference_;
  const ReferenceSamples* table_;
  double dt_;
  DisturbanceGenerator disturbances_;
  ControllerState controller_;
  Eigen::Index row_ = 0;
  int samples_to_record_ = 0;  // until the next recorded sample: a counter, not k % decimation
  Execution run_;
};

}  // namespace repmon::sim
