// The static friction fit: a known curve recovered from its own noise-free samples, and the
// inputs that cannot identify it refused.

#include "repmon/monitor/friction_fit.hpp"

#include <gtest/gtest.h>

#include <random>

#include "repmon/error.hpp"

namespace repmon::monitor {
namespace {

TEST(FrictionFit, RecoversAKnownCurveFromItsSamples) {
  const StaticFrictionCurve truth{0.7, 3.0, 1.2, 15.0, 0.02};
  Eigen::VectorXd speed(400);
  for (Eigen::Index k = 0; k < 200; ++k) {
    speed(k) = 2.0 + 1.2 * static_cast<double>(k);  // 2 to 241 rad/s
    speed(200 + k) = -speed(k);
  }
  Eigen::VectorXd torque(400);
  for (Eigen::Index k = 0; k < 400; ++k) torque(k) = truth(speed(k));
  const StaticFrictionCurve fit = FitStaticFriction(speed, torque);
  EXPECT_NEAR(fit.offset, truth.offset, 1e-6);
  EXPECT_NEAR(fit.coulomb, truth.coulomb, 1e-6);
  EXPECT_NEAR(fit.stribeck, truth.stribeck, 1e-6);
  EXPECT_NEAR(fit.stribeck_speed, truth.stribeck_speed, 1e-5);
  EXPECT_NEAR(fit.viscous, truth.viscous, 1e-9);
  // With noise, the fitted curve stays within a few noise standard errors of the true one.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.05);
  Eigen::VectorXd noisy = torque;
  for (auto& t : noisy) t += noise(rng);
  const StaticFrictionCurve rough = FitStaticFriction(speed, noisy);
  for (const double v : {-200.0, -20.0, -3.0, 3.0, 20.0, 200.0}) {
    EXPECT_NEAR(rough(v), truth(v), 0.03) << v;
  }
}

TEST(FrictionFit, InputsThatCannotIdentifyTheCurveAreRefused) {
  const Eigen::VectorXd positive = Eigen::VectorXd::LinSpaced(50, 1.0, 100.0);
  EXPECT_THROW(FitStaticFriction(positive, positive), InputError);
  EXPECT_THROW(
      FitStaticFriction(Eigen::VectorXd::LinSpaced(5, -1.0, 1.0), Eigen::VectorXd::Zero(5)),
      InputError);
  Eigen::VectorXd both = Eigen::VectorXd::LinSpaced(50, -100.0, 100.0);
  Eigen::VectorXd torque = both;
  torque(3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(FitStaticFriction(both, torque), InputError);
  FrictionFitOptions bad;
  bad.initial_stribeck_share = 0.0;
  EXPECT_THROW(FitStaticFriction(both, both, bad), InputError);
}

}  // namespace
}  // namespace repmon::monitor
