#include "repmon/sim/simulator.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include "repmon/sim/plant_kernel.hpp"

#include "execution_loop.hpp"
#include "fixed_step_lanes.hpp"
#include "propagators.hpp"

namespace repmon::sim {

bool SimulationSetup::IsValid(std::string* why) const {
  if (!model.IsValid(why) || !nominal.IsValid(why) || !controller.IsValid(why) ||
      !disturbances.IsValid(why) || !integrator.IsValid(why)) {
    return false;
  }
  if (output_decimation < 1) {
    if (why != nullptr) *why = "output_decimation must be >= 1";
    return false;
  }
  return true;
}

State RestState(const PlantModel& m, const Vector2& q_ref) {
  State x = State::Zero();
  Vector2 q = q_ref;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Vector2 gravity = GravityTorque(m.arm, q);
    Vector2 next;
    for (int i = 0; i < kJoints; ++i) {
      const auto& g = m.gear[i];
      // Solve tau_s(d) = gravity_i / n by Newton (tau_s is monotone).
      const double target = gravity(i) / g.ratio;
      double d = target / g.stiffness_high;
      for (int k = 0; k < 50; ++k) d -= (SpringTorque(g, d) - target) / SpringStiffness(g, d);
      next(i) = q_ref(i) - d / g.ratio;
      x(i) = g.ratio * q_ref(i);
    }
    if ((next - q).cwiseAbs().maxCoeff() < 1e-15) break;
    q = next;
  }
  x.segment<2>(4) = q;
  return x;
}

PlantSwitches SimulationSetup::SwitchesInEffect() const {
  PlantSwitches in_effect = switches;
  in_effect.torque_ripple = switches.torque_ripple && disturbances.ripple_on;
  return in_effect;
}

double ControllerSampleCount(const SimulationSetup& setup, const Reference& reference) {
  const double dt = 1.0 / setup.controller.sample_rate;
  return std::floor(reference.Duration() / dt + 1e-9) + 1.0;
}

std::string WhyTooManyControllerSamples(const SimulationSetup& setup, const std::string& task_name,
                                        const Reference& reference) {
  if (ControllerSampleCount(setup, reference) <= kMaxControllerSamples) return "";
  std::ostringstream message;
  message << std::setprecision(6) << "task '" << task_name << "' lasts " << reference.Duration()
          << " s: at " << setup.controller.sample_rate << " Hz that is more than the "
          << kMaxControllerSamples
          << " controller samples one execution may have (kMaxControllerSamples, docs/limits.md)";
  return message.str();
}

double RecordedSampleCount(const SimulationSetup& setup, const Reference& reference) {
  return std::floor((ControllerSampleCount(setup, reference) - 1.0) / setup.output_decimation) +
         1.0;
}

Execution Simulate(const SimulationSetup& setup, const Task& task, const Reference& reference,
                   const ExecutionConditions& conditions, RunControl control,
                   const ReferenceSamples* table) {
  const ExecutionPlan plan = PlanExecution(setup, task, reference, table);
  if (setup.integrator.method == IntegrationMethod::kErk) {
    return std::move(
        SimulateFixedStep(setup, task, reference, plan, 1, {conditions}, control, table)[0]);
  }
  ExecutionLoop loop(setup, task, reference, conditions, plan, table);
  const std::unique_ptr<SamplePropagator> propagator = MakePropagator(setup, reference, conditions);
  State x = RestState(setup.model, reference.At(0.0).q);
  for (Eigen::Index k = 0; k < plan.samples; ++k) {
    CheckStop(control, k, plan.dt);
    const Vector2 held = loop.Sample(k, x);
    if (k + 1 == plan.samples) break;
    if (!propagator->Advance(static_cast<double>(k) * plan.dt, held, x)) {
      loop.Fail(propagator->message());
      break;
    }
  }
  loop.run().solver = propagator->statistics();
  return std::move(loop.run());
}

int BatchWidth(const SimulationSetup& setup, const Reference& reference) {
  if (setup.integrator.method != IntegrationMethod::kErk) return 1;
  const double recorded = RecordedSampleCount(setup, reference);
  return recorded * kBytesPerRecordedSample * kBatchLanes <= kMaxBatchBytes ? kBatchLanes : 1;
}

std::vector<Execution> SimulateBatch(const SimulationSetup& setup, const Task& task,
                                     const Reference& reference,
                                     const std::vector<ExecutionConditions>& conditions,
                                     RunControl control, const ReferenceSamples* table) {
  if (setup.integrator.method != IntegrationMethod::kErk) {
    std::vector<Execution> runs;
    runs.reserve(conditions.size());
    for (const ExecutionConditions& c : conditions) {
      runs.push_back(Simulate(setup, task, reference, c, control, table));
    }
    return runs;
  }
  const ExecutionPlan plan = PlanExecution(setup, task, reference, table);
  return SimulateFixedStep(setup, task, reference, plan, BatchWidth(setup, reference), conditions,
                           control, table);
}

}  // namespace repmon::sim
