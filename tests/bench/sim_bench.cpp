// One closed-loop execution of each shipped task with every disturbance on, per integration
// method: wall time, real-time factor, and the integrator's work (steps, right-hand sides,
// Jacobians). Then the bare RK4 step, hand-written against ARKODE's ERKStep with the same table,
// on the same plant, step and torques. Last, formatting recorded numbers as text.

#include <benchmark/benchmark.h>

#include <charconv>
#include <vector>

#include "../sim/arkode_rk4.hpp"
#include "repmon/experiments/shortest_double.hpp"
#include "repmon/experiments/sim_config.hpp"
#include "repmon/sim/fixed_step.hpp"
#include "repmon/sim/reference_samples.hpp"
#include "repmon/sim/simulator.hpp"
#include "test_paths.hpp"

namespace {

using namespace repmon;

// `tabulated`: the reference table made once, before the timing, as the studies and `repmon
// simulate` make it once per task for all its executions; without it each execution computes
// the reference and the feedforward at every sample, as a lone execution must.
void BM_Execution(benchmark::State& state, const std::string& name, sim::IntegrationMethod method,
                  bool tabulated) {
  const sim::Task task = experiments::LoadTask(std::string(repmon::testing::kSourceDir) +
                                               "/configs/tasks/" + name + ".json");
  const sim::Reference reference(task);
  sim::SimulationSetup setup;
  setup.integrator.method = method;
  const auto table = tabulated ? sim::TabulateReference(setup, reference) : nullptr;
  sim::Execution last;
  for (auto _ : state) {
    last = sim::Simulate(setup, task, reference, {45.0, sim::Vector2(10.0, 0.0), 1}, nullptr,
                         table.get());
    benchmark::DoNotOptimize(last.tau.data());
  }
  state.counters["simulated_s"] = reference.Duration();
  state.counters["realtime_x"] = benchmark::Counter(
      reference.Duration() * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["steps"] = static_cast<double>(last.solver.steps);
  state.counters["rhs"] = static_cast<double>(last.solver.rhs_evaluations);
  state.counters["jac"] = static_cast<double>(last.solver.jacobian_evaluations);
}

BENCHMARK_CAPTURE(BM_Execution, pick_and_place_erk, std::string("pick-and-place"),
                  sim::IntegrationMethod::kErk, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Execution, pick_and_place_adams, std::string("pick-and-place"),
                  sim::IntegrationMethod::kAdams, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Execution, pick_and_place_bdf, std::string("pick-and-place"),
                  sim::IntegrationMethod::kBdf, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Execution, stop_and_go_erk, std::string("stop-and-go"),
                  sim::IntegrationMethod::kErk, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Execution, stop_and_go_adams, std::string("stop-and-go"),
                  sim::IntegrationMethod::kAdams, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Execution, stop_and_go_bdf, std::string("stop-and-go"),
                  sim::IntegrationMethod::kBdf, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Execution, continuous_erk, std::string("continuous"),
                  sim::IntegrationMethod::kErk, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Execution, continuous_adams, std::string("continuous"),
                  sim::IntegrationMethod::kAdams, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Execution, continuous_bdf, std::string("continuous"),
                  sim::IntegrationMethod::kBdf, false)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(BM_Execution, pick_and_place_erk_tabulated, std::string("pick-and-place"),
                  sim::IntegrationMethod::kErk, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Execution, stop_and_go_erk_tabulated, std::string("stop-and-go"),
                  sim::IntegrationMethod::kErk, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Execution, continuous_erk_tabulated, std::string("continuous"),
                  sim::IntegrationMethod::kErk, true)
    ->Unit(benchmark::kMillisecond);

// Throughput: `lanes` executions of one task (the table made once), at the temperatures and wear
// of a study's spread, through SimulateBatch, which advances kBatchLanes of them at a time.
// realtime_x counts every execution's simulated seconds.
void BM_Batch(benchmark::State& state, const std::string& name) {
  const sim::Task task = experiments::LoadTask(std::string(repmon::testing::kSourceDir) +
                                               "/configs/tasks/" + name + ".json");
  const sim::Reference reference(task);
  const sim::SimulationSetup setup;
  const auto table = sim::TabulateReference(setup, reference);
  std::vector<sim::ExecutionConditions> conditions;
  for (int k = 0; k < static_cast<int>(state.range(0)); ++k) {
    conditions.push_back({30.0 + 2.5 * k, sim::Vector2(1.0 * k, 0.0), static_cast<unsigned>(k)});
  }
  for (auto _ : state) {
    const auto runs = sim::SimulateBatch(setup, task, reference, conditions, nullptr, table.get());
    benchmark::DoNotOptimize(runs.back().tau.data());
  }
  state.counters["realtime_x"] =
      benchmark::Counter(reference.Duration() * static_cast<double>(conditions.size()) *
                             static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_Batch, pick_and_place, std::string("pick-and-place"))
    ->Arg(1)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Batch, stop_and_go, std::string("stop-and-go"))
    ->Arg(1)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Batch, continuous, std::string("continuous"))
    ->Arg(1)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond);

// 2,000 samples of 0.5 ms (one second) from a moving arm, the torque changing at every sample.
struct StepFixture {
  sim::PlantModel model = sim::PlantModel::Default();
  sim::PlantKernel kernel{model, sim::RippleParameters{}, sim::PlantSwitches{}, 45.0,
                          sim::Vector2(10.0, 0.0)};
  sim::State start = [this] {
    sim::State x = sim::RestState(model, sim::Vector2(0.3, -0.5));
    x(6) = 0.5, x(7) = -0.8, x(2) = 210.0 * 0.5, x(3) = 60.0 * -0.8;
    return x;
  }();
  static sim::Vector2 Torque(int k) { return {std::sin(0.01 * k), -1.0 + std::cos(0.013 * k)}; }
  static constexpr int kSamples = 2000;
  static constexpr double kStep = 5e-4;
};

void BM_Rk4Samples_Hand(benchmark::State& state) {
  const StepFixture f;
  for (auto _ : state) {
    sim::State x = f.start;
    for (int k = 0; k < StepFixture::kSamples; ++k) sim::Rk4Step(f.kernel, f.Torque(k), f.kStep, x);
    benchmark::DoNotOptimize(x.data());
  }
  state.SetItemsProcessed(state.iterations() * StepFixture::kSamples);
}
BENCHMARK(BM_Rk4Samples_Hand)->Unit(benchmark::kMicrosecond);

void BM_Rk4Samples_ArkodeErkStep(benchmark::State& state) {
  const StepFixture f;
  sim::testing::ArkodeRk4 arkode(f.kernel, StepFixture::kStep, f.start);
  for (auto _ : state) {
    sim::State x = f.start;
    for (int k = 0; k < StepFixture::kSamples; ++k) {
      x = arkode.Advance(k * f.kStep, x, (k + 1) * f.kStep, f.Torque(k));
    }
    benchmark::DoNotOptimize(x.data());
  }
  state.SetItemsProcessed(state.iterations() * StepFixture::kSamples);
}
BENCHMARK(BM_Rk4Samples_ArkodeErkStep)->Unit(benchmark::kMicrosecond);

void BM_PlantKernelDerivative(benchmark::State& state) {
  const StepFixture f;
  sim::State dx;
  for (auto _ : state) {
    f.kernel.Derivative(f.start, f.Torque(3), dx);
    benchmark::DoNotOptimize(dx.data());
  }
}
BENCHMARK(BM_PlantKernelDerivative);

void BM_PlantDerivative(benchmark::State& state) {
  const StepFixture f;
  sim::PlantInputs in;
  in.temperature = 45.0;
  in.wear = sim::Vector2(10.0, 0.0);
  in.motor_torque = f.Torque(3);
  for (auto _ : state) {
    sim::State dx =
        sim::PlantDerivative(f.model, sim::RippleParameters{}, sim::PlantSwitches{}, in, f.start);
    benchmark::DoNotOptimize(dx.data());
  }
}
BENCHMARK(BM_PlantDerivative);

// Formatting a recorded execution's numbers as `repmon simulate` writes them: the same values
// (every recorded series of one stop-and-go execution, 11 numbers a row at 1 kHz), written one
// after another with a separator by std::to_chars (what WriteShortestDouble is).
std::vector<double> RecordedNumbers() {
  const sim::Task task = experiments::LoadTask(std::string(repmon::testing::kSourceDir) +
                                               "/configs/tasks/stop-and-go.json");
  const sim::Reference reference(task);
  const sim::Execution e =
      sim::Simulate(sim::SimulationSetup{}, task, reference, {45.0, sim::Vector2(10.0, 0.0), 1});
  std::vector<double> numbers;
  for (Eigen::Index r = 0; r < e.time.size(); ++r) {
    numbers.push_back(e.time(r));
    for (const sim::JointSeries* s : e.Series()) {
      numbers.push_back((*s)(r, 0));
      numbers.push_back((*s)(r, 1));
    }
  }
  return numbers;
}

template <typename Write>
void FormatNumbers(benchmark::State& state, Write write) {
  const std::vector<double> numbers = RecordedNumbers();
  std::vector<char> text(numbers.size() * (experiments::kShortestDoubleChars + 1) +
                         experiments::kShortestDoubleRoom);
  for (auto _ : state) {
    char* p = text.data();
    for (double x : numbers) {
      p = write(p, x);
      *p++ = ',';
    }
    benchmark::DoNotOptimize(p);
  }
  state.counters["ns_per_number"] = benchmark::Counter(
      static_cast<double>(numbers.size()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["numbers"] = static_cast<double>(numbers.size());
}

void BM_FormatToChars(benchmark::State& state) {
  FormatNumbers(state, [](char* p, double x) {
    return std::to_chars(p, p + experiments::kShortestDoubleChars, x).ptr;
  });
}
BENCHMARK(BM_FormatToChars)->Unit(benchmark::kMillisecond);

}  // namespace
