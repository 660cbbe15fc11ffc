// Cost of the method's hot paths at the sizes of one robot execution: 20,000 torque samples on a
// 1,024-point grid; in 2-D, 20,000 (torque, speed) pairs on a 256 x 256 grid.

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "repmon/monitor/density.hpp"
#include "repmon/monitor/density2d.hpp"
#include "repmon/monitor/distance.hpp"

namespace {

using namespace repmon::monitor;

constexpr Eigen::Index kSamples = 20000;
constexpr Eigen::Index kGrid = 1024;

Eigen::VectorXd Samples() {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd x(kSamples);
  for (Eigen::Index i = 0; i < kSamples; ++i) x(i) = normal(rng) + (i % 3 == 0 ? 3.0 : 0.0);
  return x;
}

Grid CommonGrid(const Eigen::VectorXd& x) {
  const double h = SelectBandwidth(x, {});
  return CoveringGrid(x.minCoeff(), x.maxCoeff(), 4.0 * h, kGrid);
}

void BM_LinearBinningPass(benchmark::State& state) {
  const Eigen::VectorXd x = Samples();
  const Grid grid = CommonGrid(x);
  for (auto _ : state) {
    benchmark::DoNotOptimize(LinearBinning(x, grid.lower, grid.Step(), grid.size));
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_LinearBinningPass);

void BM_DensityBinned(benchmark::State& state) {
  const Eigen::VectorXd x = Samples();
  const Grid grid = CommonGrid(x);
  for (auto _ : state) benchmark::DoNotOptimize(EstimateDensity(x, grid));
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_DensityBinned);

void BM_DensityExact(benchmark::State& state) {
  const Eigen::VectorXd x = Samples();
  const Grid grid = CommonGrid(x);
  DensityOptions options;
  options.method = DensityMethod::kExact;
  for (auto _ : state) benchmark::DoNotOptimize(EstimateDensity(x, grid, options));
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_DensityExact)->Unit(benchmark::kMillisecond);

void BM_Hellinger(benchmark::State& state) {
  const Eigen::VectorXd x = Samples();
  const Grid grid = CommonGrid(x);
  const DensityEstimate p = EstimateDensity(x, grid);
  const DensityEstimate q = EstimateDensity(x.array() + 0.1, grid);
  for (auto _ : state) benchmark::DoNotOptimize(Distance(p, q));
}
BENCHMARK(BM_Hellinger);

// Pairs like (torque, speed): speed uniform, torque a friction-like function of it plus noise.
struct Pairs {
  Eigen::VectorXd x, y;
};

Pairs SamplePairs() {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(-100.0, 100.0);
  Pairs p{Eigen::VectorXd(kSamples), Eigen::VectorXd(kSamples)};
  for (Eigen::Index i = 0; i < kSamples; ++i) {
    p.y(i) = uniform(rng);
    p.x(i) = std::tanh(p.y(i) / 10.0) + 0.002 * p.y(i) + 0.1 * normal(rng);
  }
  return p;
}

void Density2D(benchmark::State& state, DensityMethod method) {
  const Pairs p = SamplePairs();
  Density2DOptions options;
  options.bandwidth = ScottBandwidth2D(p.x, p.y);
  options.method = method;
  const Grid2D grid = CoveringGrid2D(p.x, p.y, *options.bandwidth, 256);
  for (auto _ : state) benchmark::DoNotOptimize(EstimateDensity2D(p.x, p.y, grid, options));
  state.SetItemsProcessed(state.iterations() * kSamples);
}

void BM_Density2DBinned(benchmark::State& state) {
  Density2D(state, DensityMethod::kBinned);
}
BENCHMARK(BM_Density2DBinned)->Unit(benchmark::kMicrosecond);

void BM_Density2DExact(benchmark::State& state) {
  Density2D(state, DensityMethod::kExact);
}
BENCHMARK(BM_Density2DExact)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
