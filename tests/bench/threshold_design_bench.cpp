// Cost of the resampled threshold design at the alarms study's commissioning: 60 executions,
// each 2,000 samples of a skewed torque-like law, estimated on one shared 1,024-point grid;
// Hellinger distances between every two; drift nu = mu + 1 sd of the 59 consecutive increments
// (the study's kappa). One thread. Conditions and figures: docs/performance.md.

#include <benchmark/benchmark.h>

#include <random>

#include "repmon/monitor/distance.hpp"
#include "repmon/monitor/shared_grid.hpp"
#include "repmon/monitor/threshold_design.hpp"

namespace {

using namespace repmon::monitor;

constexpr int kExecutions = 60;
constexpr double kKappa = 1.0;

Eigen::MatrixXd CommissioningDistances() {
  std::mt19937_64 random(60);
  std::gamma_distribution<double> gamma(6.0, 0.5);
  std::vector<Eigen::VectorXd> executions;
  for (int j = 0; j < kExecutions; ++j) {
    Eigen::VectorXd x(2000);
    for (auto& v : x) v = gamma(random);
    executions.push_back(std::move(x));
  }
  const std::vector<DensityEstimate> estimates = EstimateOnSharedGrid(executions, {}, {});
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(kExecutions, kExecutions);
  for (int k = 0; k < kExecutions; ++k) {
    for (int i = 0; i < kExecutions; ++i) {
      if (i != k) d(i, k) = Distance(estimates[i], estimates[k], Metric::kHellinger);
    }
  }
  return d;
}

void BM_ResampledDesign(benchmark::State& state) {
  const Eigen::MatrixXd d = CommissioningDistances();
  const ConsecutiveDistanceModel model({{d, ConsecutiveDrift(d, kKappa)}}, {});
  const double target = static_cast<double>(state.range(0));
  SimulatedDesign design;
  for (auto _ : state) {
    design = DesignBySimulation(model, target);
    // The whole struct: DoNotOptimize on its double member alone left that member garbled
    // (GCC 12, this Google Benchmark: its "+r" constraint on a double), which the counter showed.
    benchmark::DoNotOptimize(design);
  }
  state.counters["threshold"] = design.threshold;
  state.counters["paths"] = static_cast<double>(design.paths);
}
BENCHMARK(BM_ResampledDesign)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_GuaranteedDesign(benchmark::State& state) {
  const Eigen::MatrixXd d = CommissioningDistances();
  GuaranteeOptions options;
  options.kappa = kKappa;
  const double target = static_cast<double>(state.range(0));
  GuaranteedDesign design;
  for (auto _ : state) {
    design = DesignGuaranteedThreshold({{d}}, {}, target, options);
    benchmark::DoNotOptimize(design);
  }
  state.counters["threshold"] = design.threshold;
  state.counters["unadjusted"] = design.unadjusted.threshold;
  state.counters["carl_q10"] = design.carl_q10;
  state.counters["carl_q50"] = design.carl_q50;
}
BENCHMARK(BM_GuaranteedDesign)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
