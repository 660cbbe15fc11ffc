#pragma once
// The reference and the controller's feedforward torque at each controller sample of a task. They
// depend on the task and the setup alone, not on an execution's conditions or seed, so a study
// tabulates them once per task and every execution of the task reads the table; computed at
// each sample of each execution they were 15-24 % of its time (docs/performance.md). The
// table holds exactly the numbers Simulate would compute, so a run with it and one without give
// the same bytes.

#include <memory>
#include <vector>

#include "repmon/sim/simulator.hpp"

namespace repmon::sim {

/// The controller's feedforward torque at `point` under `setup`: zero when it has none.
Vector2 SetupFeedforward(const SimulationSetup& setup, const ReferencePoint& point);

/// The most samples a table holds (2^21: 17.5 minutes at 2 kHz, 128 MiB); the executions of a
/// longer task compute each sample as they go.
inline constexpr Eigen::Index kMaxTabulatedSamples = Eigen::Index{1} << 21;

class ReferenceSamples {
 public:
  /// Samples `reference` at t_k = k / sample_rate for the ControllerSampleCount samples of
  /// `setup`; the feedforward is zero when the setup's controller has none. Throws InputError
  /// for an invalid setup or more than kMaxTabulatedSamples samples.
  ReferenceSamples(const SimulationSetup& setup, const Reference& reference);

  Eigen::Index size() const { return static_cast<Eigen::Index>(points_.size()); }
  const ReferencePoint& Point(Eigen::Index k) const { return points_[static_cast<std::size_t>(k)]; }
  const Vector2& Feedforward(Eigen::Index k) const {
    return feedforward_[static_cast<std::size_t>(k)];
  }

 private:
  std::vector<ReferencePoint> points_;
  std::vector<Vector2> feedforward_;
};

/// The table for `reference` under `setup`, or none when the task is too long to tabulate.
std::unique_ptr<const ReferenceSamples> TabulateReference(const SimulationSetup& setup,
                                                          const Reference& reference);

}  // namespace repmon::sim
