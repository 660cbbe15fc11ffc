#include "fixed_step_lanes.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "repmon/sim/fixed_step.hpp"

namespace repmon::sim {
namespace {

template <int Lanes>
class FixedStepLanes {
 public:
  // conditions[0 .. count) are the lanes' executions; lanes from count on are padding, which run
  // lane 0's plant and are not returned.
  FixedStepLanes(const SimulationSetup& setup, const Task& task, const Reference& reference,
                 const ExecutionPlan& plan, const ExecutionConditions* conditions, int count,
                 const ReferenceSamples* table)
      : setup_(setup),
        plan_(plan),
        count_(count),
        kernel_(setup.model, setup.disturbances.ripple, setup.SwitchesInEffect(),
                conditions[0].temperature, conditions[0].wear) {
    const State rest = RestState(setup.model, reference.At(0.0).q);
    for (int l = 0; l < Lanes; ++l) {
      for (int c = 0; c < kStateSize; ++c) x_[c * Lanes + l] = rest(c);
    }
    for (int l = 0; l < count; ++l) {
      loops_[l] =
          std::make_unique<ExecutionLoop>(setup, task, reference, conditions[l], plan, table);
      kernel_.SetConditions(l, conditions[l].temperature, conditions[l].wear);
      // Wear and temperature steepen the friction, so the step is checked at each lane's
      // conditions; an unstable step would diverge, which is what a failed status reports.
      const std::string unstable =
          FixedStepInstability(setup.model, conditions[l].temperature, conditions[l].wear, plan.dt,
                               setup.integrator.steps_per_sample);
      if (!unstable.empty()) loops_[l]->Refuse("integrator: " + unstable);
    }
  }

  void Run(const RunControl& control) {
    const int steps = setup_.integrator.steps_per_sample;
    const double h = plan_.dt / steps;
    BatchTorque<Lanes> held{};
    for (Eigen::Index k = 0; k < plan_.samples && !AllFailed(); ++k) {
      CheckStop(control, k, plan_.dt, count_);
      SampleLanes(k, held);
      // Padding lanes follow lane 0, so that they stay as tame as a real execution.
      for (int l = count_; l < Lanes; ++l) {
        for (int i = 0; i < kJoints; ++i) held[i * Lanes + l] = held[i * Lanes];
      }
      if (k + 1 == plan_.samples) break;
      for (int s = 0; s < steps; ++s) kernel_.Rk4Step(held, h, x_);
      for (int l = 0; l < count_; ++l) advanced_[l] += loops_[l]->failed() ? 0 : 1;
      FailDivergedLanes(k);
    }
  }

  // Moves the finished executions to `out`.
  void Collect(std::vector<Execution>& out) {
    for (int l = 0; l < count_; ++l) {
      Execution& run = loops_[l]->run();
      run.solver.steps = advanced_[l] * setup_.integrator.steps_per_sample;
      run.solver.rhs_evaluations = 4 * run.solver.steps;
      out.push_back(std::move(run));
    }
  }

 private:
  bool AllFailed() const {
    for (int l = 0; l < count_; ++l) {
      if (!loops_[l]->failed()) return false;
    }
    return true;
  }

  // Every running lane's controller sample k, half by half (ExecutionLoop::Measure).
  void SampleLanes(Eigen::Index k, BatchTorque<Lanes>& held) {
    std::array<State, Lanes> state;
    std::array<Vector2, Lanes> measured;
    for (int l = 0; l < count_; ++l) {
      if (loops_[l]->failed()) continue;
      state[l] = LaneState(l);
      measured[l] = loops_[l]->Measure(state[l]);
    }
    for (int l = 0; l < count_; ++l) {
      if (loops_[l]->failed()) continue;
      const Vector2 torque = loops_[l]->Respond(k, state[l], measured[l]);
      for (int i = 0; i < kJoints; ++i) held[i * Lanes + l] = torque(i);
    }
  }

  State LaneState(int l) const {
    State x;
    for (int c = 0; c < kStateSize; ++c) x(c) = x_[c * Lanes + l];
    return x;
  }

  void FailDivergedLanes(Eigen::Index k) {
    if (AllFinite(x_)) return;  // nearly always: no per-lane look
    for (int l = 0; l < count_; ++l) {
      if (loops_[l]->failed() || LaneState(l).allFinite()) continue;
      loops_[l]->Fail("the state is no longer finite at t = " +
                      std::to_string(static_cast<double>(k) * plan_.dt) + " s");
    }
  }

  const SimulationSetup& setup_;
  const ExecutionPlan& plan_;
  int count_;
  PlantKernelBatch<Lanes> kernel_;
  BatchState<Lanes> x_{};
  std::array<std::unique_ptr<ExecutionLoop>, Lanes> loops_;
  std::array<long, Lanes> advanced_{};  // samples each lane was advanced over, until it failed
};

template <int Lanes>
void RunBatch(const SimulationSetup& setup, const Task& task, const Reference& reference,
              const ExecutionPlan& plan, const ExecutionConditions* conditions, int count,
              const RunControl& control, const ReferenceSamples* table,
              std::vector<Execution>& out) {
  FixedStepLanes<Lanes> lanes(setup, task, reference, plan, conditions, count, table);
  lanes.Run(control);
  lanes.Collect(out);
}

}  // namespace

std::vector<Execution> SimulateFixedStep(const SimulationSetup& setup, const Task& task,
                                         const Reference& reference, const ExecutionPlan& plan,
                                         int width,
                                         const std::vector<ExecutionConditions>& conditions,
                                         const RunControl& control, const ReferenceSamples* table) {
  std::vector<Execution> out;
  out.reserve(conditions.size());
  const auto lanes = static_cast<std::size_t>(width == 1 ? 1 : kBatchLanes);
  for (std::size_t first = 0; first < conditions.size(); first += lanes) {
    const int count = static_cast<int>(std::min(lanes, conditions.size() - first));
    // One execution alone needs no padding lanes; its numbers are the same either way.
    if (count == 1) {
      RunBatch<1>(setup, task, reference, plan, &conditions[first], 1, control, table, out);
    } else {
      RunBatch<kBatchLanes>(setup, task, reference, plan, &conditions[first], count, control, table,
                            out);
    }
  }
  return out;
}

}  // namespace repmon::sim
