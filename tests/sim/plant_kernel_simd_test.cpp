// The kernel's versions for each instruction set against each other: the same bits for every
// state, lane and switch, so that a study's output does not depend on the CPU it ran on. (The
// golden checksums in tests/golden came from the baseline version; on a CPU with AVX2,
// golden_quick_outputs checks whole studies against them.)

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "repmon/sim/plant_kernel.hpp"
#include "repmon/sim/portable_math.hpp"

namespace repmon::sim {
namespace {

// States of every kind for each lane: arm angles and deflections in and beyond their range,
// motor speeds near standstill and fast, and now and then a motor angle beyond the portable
// sin/cos's limit (the libm branch).
template <int Lanes>
BatchState<Lanes> RandomBatchState(std::mt19937_64& random, const PlantModel& m) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  BatchState<Lanes> x{};
  for (int l = 0; l < Lanes; ++l) {
    for (int i = 0; i < kJoints; ++i) {
      const int p = i * Lanes + l;
      const double n = m.gear[i].ratio;
      const double q = 4.0 * unit(random);
      const double dq = (unit(random) > 0.8 ? 1e-3 : 3.0) * unit(random);
      x[2 * kJoints * Lanes + p] = q;
      x[3 * kJoints * Lanes + p] = dq;
      x[p] = n * q + 0.3 * unit(random);
      if (unit(random) > 0.95) x[p] = 1.5 * kPortableAngleLimit * unit(random);
      x[kJoints * Lanes + p] = n * dq + 2.0 * unit(random);
    }
  }
  return x;
}

template <std::size_t N>
void ExpectSameBits(const std::array<double, N>& a, const std::array<double, N>& b,
                    const char* what, int trial) {
  for (std::size_t e = 0; e < N; ++e) {
    ASSERT_EQ(std::memcmp(&a[e], &b[e], sizeof(double)), 0)
        << what << ", element " << e << " of trial " << trial << ": " << a[e] << " against "
        << b[e];
  }
}

template <int Lanes>
void ExpectVersionsAgree(const RippleParameters& ripple, const PlantSwitches& switches) {
  const PlantModel model = PlantModel::Default();
  std::mt19937_64 random(2012);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const double temperature = 10.0 + 70.0 * unit(random);
    const Vector2 wear(60.0 * unit(random), 60.0 * unit(random));
    PlantKernelBatch<Lanes> baseline(model, ripple, switches, temperature, wear,
                                     SimdLevel::kBaseline);
    PlantKernelBatch<Lanes> avx2(model, ripple, switches, temperature, wear, SimdLevel::kAvx2);
    for (int l = 1; l < Lanes; ++l) {
      const double lane_temperature = 10.0 + 70.0 * unit(random);
      const Vector2 lane_wear(60.0 * unit(random), 60.0 * unit(random));
      baseline.SetConditions(l, lane_temperature, lane_wear);
      avx2.SetConditions(l, lane_temperature, lane_wear);
    }
    const BatchState<Lanes> x = RandomBatchState<Lanes>(random, model);
    BatchTorque<Lanes> torque{};
    for (double& u : torque) u = 30.0 * unit(random) - 15.0;
    BatchState<Lanes> from_baseline{}, from_avx2{};
    baseline.Derivative(x, torque, from_baseline);
    avx2.Derivative(x, torque, from_avx2);
    ExpectSameBits(from_baseline, from_avx2, "derivative", trial);
    // And the RK4 step, compiled with the right-hand side for each level: three steps of 0.5 ms.
    BatchState<Lanes> stepped_baseline = x, stepped_avx2 = x;
    for (int step = 0; step < 3; ++step) {
      baseline.Rk4Step(torque, 0.5e-3, stepped_baseline);
      avx2.Rk4Step(torque, 0.5e-3, stepped_avx2);
    }
    ExpectSameBits(stepped_baseline, stepped_avx2, "RK4 step", trial);
  }
}

TEST(PlantKernelSimd, Avx2GivesTheBaselineBits) {
  if (DetectSimdLevel() != SimdLevel::kAvx2) GTEST_SKIP() << "this CPU has no AVX2";
  ExpectVersionsAgree<1>(RippleParameters{}, PlantSwitches{});
  ExpectVersionsAgree<kBatchLanes>(RippleParameters{}, PlantSwitches{});
}

TEST(PlantKernelSimd, Avx2GivesTheBaselineBitsWithEachPhenomenonOff) {
  if (DetectSimdLevel() != SimdLevel::kAvx2) GTEST_SKIP() << "this CPU has no AVX2";
  for (int off = 0; off < 3; ++off) {
    PlantSwitches switches;
    if (off == 0) switches.friction = false;
    if (off == 1) switches.gear_damping = false;
    if (off == 2) switches.torque_ripple = false;
    ExpectVersionsAgree<kBatchLanes>(RippleParameters{}, switches);
  }
}

TEST(PlantKernelSimd, Avx2GivesTheBaselineBitsWhenTheHarmonicsAreNotDoubles) {
  if (DetectSimdLevel() != SimdLevel::kAvx2) GTEST_SKIP() << "this CPU has no AVX2";
  RippleParameters ripple;
  ripple.order2 = 9.0;  // the general branch: the second harmonic's own sin
  ExpectVersionsAgree<1>(ripple, PlantSwitches{});
  ExpectVersionsAgree<kBatchLanes>(ripple, PlantSwitches{});
}

}  // namespace
}  // namespace repmon::sim
