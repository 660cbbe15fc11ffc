// One closed-loop execution of each shipped task with every disturbance on: wall time, and
// CVODE's work as counters (steps, right-hand sides, Jacobians).

#include <benchmark/benchmark.h>

#include "repmon/experiments/sim_config.hpp"
#include "repmon/sim/simulator.hpp"

namespace {

using namespace repmon;

void BM_Execution(benchmark::State& state, const std::string& name) {
  const sim::Task task =
      experiments::LoadTask(std::string(REPMON_SOURCE_DIR) + "/configs/tasks/" + name + ".json");
  const sim::Reference reference(task);
  const sim::SimulationSetup setup;
  sim::Execution last;
  for (auto _ : state) {
    last = sim::Simulate(setup, task, reference, {45.0, sim::Vector2(10.0, 0.0), 1});
    benchmark::DoNotOptimize(last.tau.data());
  }
  state.counters["simulated_s"] = reference.Duration();
  state.counters["realtime_x"] = benchmark::Counter(
      reference.Duration() * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["steps"] = static_cast<double>(last.solver.steps);
  state.counters["rhs"] = static_cast<double>(last.solver.rhs_evaluations);
  state.counters["jac"] = static_cast<double>(last.solver.jacobian_evaluations);
}
BENCHMARK_CAPTURE(BM_Execution, pick_and_place, std::string("pick-and-place"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Execution, stop_and_go, std::string("stop-and-go"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Execution, continuous, std::string("continuous"))->Unit(benchmark::kMillisecond);

}  // namespace
