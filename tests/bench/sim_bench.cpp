// One closed-loop execution of a pick-and-place task with every disturbance on: wall time per
// simulated second, and CVODE's work (reported as counters).

#include <benchmark/benchmark.h>

#include "repmon/sim/simulator.hpp"

namespace {

using namespace repmon::sim;

Task BenchTask() {
  Task task;
  task.name = "bench-pick-and-place";
  task.start = Vector2(0.2, -0.3);
  task.moves = {{Vector2(1.0, -1.2), 0.4}, {Vector2(0.3, 0.2), 0.4}, {Vector2(0.9, -0.5), 0.3},
                {Vector2(0.2, -0.3), 0.5}};
  return task;
}

void BM_Execution(benchmark::State& state) {
  const Task task = BenchTask();
  const Reference reference(task);
  SimulationSetup setup;
  setup.integrator.method =
      state.range(0) == 0 ? LinearMultistepMethod::kAdams : LinearMultistepMethod::kBdf;
  Execution last;
  for (auto _ : state) {
    last = Simulate(setup, task, reference, {45.0, Vector2(10.0, 0.0), 1});
    benchmark::DoNotOptimize(last.tau.data());
  }
  state.counters["simulated_s"] = reference.Duration();
  state.counters["steps"] = static_cast<double>(last.solver.steps);
  state.counters["rhs"] = static_cast<double>(last.solver.rhs_evaluations);
  state.counters["jac"] = static_cast<double>(last.solver.jacobian_evaluations);
}
BENCHMARK(BM_Execution)->Arg(0)->Arg(1)->ArgName("bdf")->Unit(benchmark::kMillisecond);

}  // namespace
