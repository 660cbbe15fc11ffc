// The fixed-step path: the fast right-hand side against PlantDerivative, the hand-written RK4
// against SUNDIALS' ERKStep with the same table, its order of convergence, and the stiffness
// estimate against the Jacobian's eigenvalues.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>

#include "arkode_rk4.hpp"
#include "repmon/sim/fixed_step.hpp"
#include "repmon/sim/simulator.hpp"

namespace repmon::sim {
namespace {

// A state the plant can be in: arm anywhere, gear deflections within their range, motor speeds
// up to 400 rad/s.
State RandomState(std::mt19937_64& random, const PlantModel& m) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  State x;
  for (int i = 0; i < kJoints; ++i) {
    const double n = m.gear[i].ratio;
    x(4 + i) = 3.0 * unit(random);
    x(6 + i) = 2.0 * unit(random);
    x(i) = n * x(4 + i) + 0.2 * unit(random);
    x(2 + i) = n * x(6 + i) + 5.0 * unit(random);
  }
  return x;
}

void ExpectKernelMatches(const RippleParameters& ripple, const PlantSwitches& switches) {
  const PlantModel model = PlantModel::Default();
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    PlantInputs in;
    in.temperature = 10.0 + 70.0 * unit(random);
    in.wear = Vector2(60.0 * unit(random), 60.0 * unit(random));
    in.motor_torque = Vector2(30.0 * unit(random) - 15.0, 30.0 * unit(random) - 15.0);
    const State x = RandomState(random, model);
    const PlantKernel kernel(model, ripple, switches, in.temperature, in.wear);
    State fast;
    kernel.Derivative(x, in.motor_torque, fast);
    const State exact = PlantDerivative(model, ripple, switches, in, x);
    for (int k = 0; k < kStateSize; ++k) {
      ASSERT_NEAR(fast(k), exact(k), 1e-11 * (1.0 + std::abs(exact(k))))
          << "component " << k << " of trial " << trial;
    }
  }
}

TEST(PlantKernel, MatchesPlantDerivative) {
  ExpectKernelMatches(RippleParameters{}, PlantSwitches{});
}

TEST(PlantKernel, MatchesWithEachPhenomenonOff) {
  for (int off = 0; off < 3; ++off) {
    PlantSwitches switches;
    if (off == 0) switches.friction = false;
    if (off == 1) switches.gear_damping = false;
    if (off == 2) switches.torque_ripple = false;
    ExpectKernelMatches(RippleParameters{}, switches);
  }
}

TEST(PlantKernel, MatchesWhenTheRippleHarmonicsAreNotDoubles) {
  RippleParameters ripple;
  ripple.order2 = 9.0;  // not twice order1: the general branch
  ExpectKernelMatches(ripple, PlantSwitches{});
}

// AllFinite against std::isfinite: every kind of finite double passes, and one infinity or NaN
// at any place of a batch fails it.
TEST(FixedStep, AllFiniteFindsAnInfinityOrNanAnywhere) {
  const std::array<double, 8> finite = {0.0,
                                        -0.0,
                                        1.0,
                                        -2.5e300,
                                        std::numeric_limits<double>::max(),
                                        -std::numeric_limits<double>::max(),
                                        std::numeric_limits<double>::denorm_min(),
                                        std::numeric_limits<double>::min()};
  EXPECT_TRUE(AllFinite(finite));
  for (const double bad :
       {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN(),
        std::numeric_limits<double>::signaling_NaN()}) {
    for (std::size_t place = 0; place < finite.size(); ++place) {
      std::array<double, 8> x = finite;
      x[place] = bad;
      ASSERT_FALSE(std::isfinite(x[place]));
      EXPECT_FALSE(AllFinite(x)) << bad << " at " << place;
    }
  }
}

// A swing of the arm with a torque that changes at every 0.5 ms sample.
struct Swing {
  PlantModel model = PlantModel::Default();
  PlantKernel kernel{model, RippleParameters{}, PlantSwitches{}, 40.0, Vector2(20.0, 5.0)};
  State start = Moving(RestState(model, Vector2(0.3, -0.5)));
  // Arm speeds of 0.5 and -0.8 rad/s: the motors far from standstill, where the friction sign is
  // steep, so that a 0.5 ms step is in RK4's asymptotic range.
  State Moving(State x) const {
    x(6) = 0.5;
    x(7) = -0.8;
    x(2) = model.gear[0].ratio * x(6);
    x(3) = model.gear[1].ratio * x(7);
    return x;
  }
  static Vector2 Torque(int k) { return {2.0 * std::sin(0.01 * k), -1.0 + std::cos(0.013 * k)}; }
};

TEST(FixedStep, Rk4MatchesArkodeErkStepWithTheSameTable) {
  const Swing swing;
  const double h = 5e-4;
  testing::ArkodeRk4 arkode(swing.kernel, h, swing.start);
  State x = swing.start;
  double worst = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const State reference = arkode.Advance(k * h, x, (k + 1) * h, Swing::Torque(k));
    Rk4Step(swing.kernel, Swing::Torque(k), h, x);
    worst = std::max(worst,
                     ((x - reference).array() / (1.0 + reference.array().abs())).abs().maxCoeff());
  }
  // Both evaluate the same stages; only the order of the sums differs.
  EXPECT_LT(worst, 1e-11);
}

// The global error of RK4 falls 16-fold when the step halves.
TEST(FixedStep, Rk4IsFourthOrder) {
  const Swing swing;
  const auto end_state = [&](int steps) {
    State x = swing.start;
    for (int k = 0; k < steps; ++k) Rk4Step(swing.kernel, Vector2(1.0, -0.5), 0.02 / steps, x);
    return x;
  };
  // Steps of 0.25, 0.125 and 0.0625 ms: asymptotic (at 0.5 ms the ratio is 11).
  const State coarse = end_state(80), middle = end_state(160), fine = end_state(320);
  const double ratio = (coarse - middle).norm() / (middle - fine).norm();
  EXPECT_GT(ratio, 14.0);
  EXPECT_LT(ratio, 18.0);
}

// The estimate bounds the plant's fastest eigenvalues at standstill, where the friction slope is
// steepest, over the elbow angle, and is not far above them.
TEST(FixedStep, StiffnessEstimateBoundsTheJacobianEigenvalues) {
  const PlantModel model = PlantModel::Default();
  const StiffnessEstimate estimate = EstimateStiffness(model, 30.0, Vector2::Zero());
  double largest_imaginary = 0.0, largest_decay = 0.0;
  for (double q2 = -3.0; q2 <= 3.0; q2 += 0.25) {
    PlantInputs in;
    const State x = RestState(model, Vector2(0.4, q2));
    const StateJacobian j = PlantJacobian(model, RippleParameters{}, PlantSwitches{}, in, x);
    const Eigen::VectorXcd eigenvalues = Eigen::EigenSolver<StateJacobian>(j).eigenvalues();
    for (const auto& lambda : eigenvalues) {
      largest_imaginary = std::max(largest_imaginary, std::abs(lambda.imag()));
      if (std::abs(lambda.imag()) < 1e-9) largest_decay = std::max(largest_decay, -lambda.real());
    }
  }
  EXPECT_LE(largest_imaginary, estimate.oscillation);
  EXPECT_GE(largest_imaginary, 0.7 * estimate.oscillation);
  EXPECT_LE(largest_decay, estimate.decay);
  EXPECT_GT(largest_decay, 0.0);
}

TEST(FixedStep, InstabilityNamesTheModeAndAStableStepCount) {
  PlantModel model = PlantModel::Default();
  EXPECT_EQ(FixedStepInstability(model, 30.0, Vector2::Zero(), 5e-4, 1), "");
  model.gear[1].stiffness_high = 58000.0;  // 1000 times stiffer: about 30 times the frequency
  const std::string why = FixedStepInstability(model, 30.0, Vector2::Zero(), 5e-4, 1);
  EXPECT_NE(why.find("joint 2's gear spring"), std::string::npos) << why;
  const auto at = why.find("steps_per_sample >= ");
  ASSERT_NE(at, std::string::npos) << why;
  const int needed = std::stoi(why.substr(at + 20));
  EXPECT_EQ(FixedStepInstability(model, 30.0, Vector2::Zero(), 5e-4, needed), "");
  EXPECT_NE(FixedStepInstability(model, 30.0, Vector2::Zero(), 5e-4, needed - 1), "");

  model = PlantModel::Default();
  model.friction[0].smoothing_speed = 0.001;  // a near-discontinuous sign
  EXPECT_NE(FixedStepInstability(model, 30.0, Vector2::Zero(), 5e-4, 1).find("friction"),
            std::string::npos);
}

}  // namespace
}  // namespace repmon::sim
