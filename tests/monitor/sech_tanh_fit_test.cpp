#include "repmon/monitor/sech_tanh_fit.hpp"
#include "repmon/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace repmon::monitor {
namespace {

constexpr double kAlpha = 1.45e-2;
constexpr double kBeta = 4.55e-2;

TEST(SechTanhFit, RecoversParametersFromNoiseFreeSamples) {
  const Eigen::VectorXd speed = Eigen::VectorXd::LinSpaced(121, -300.0, 300.0);
  const SechTanhWeighting truth{kAlpha, kBeta, 1.0};
  for (bool fit_amplitude : {false, true}) {
    SechTanhFitOptions options;
    options.fit_amplitude = fit_amplitude;
    const SechTanhFitSummary fit = FitSechTanh(speed, truth(speed), options);
    EXPECT_TRUE(fit.converged) << fit.message;
    EXPECT_NEAR(fit.weighting.alpha / kAlpha, 1.0, 1e-6) << fit.BriefReport();
    EXPECT_NEAR(fit.weighting.beta / kBeta, 1.0, 1e-6) << fit.BriefReport();
    EXPECT_NEAR(fit.weighting.amplitude, 1.0, 1e-6);
    EXPECT_LT(fit.final_cost, 1e-20);
    EXPECT_LT(fit.final_cost, fit.initial_cost);
  }
}

// With Gaussian noise of sd 0.01 on 121 points, Ceres' covariance predicts the scatter of the
// estimates. Tolerance: each estimate within 4 of its reported standard errors, and the reported
// standard errors within 25 % of the scatter seen over 300 independent noisy fits (the sd of a
// sample sd of 300 values is about 4 %).
TEST(SechTanhFit, NoisySamplesGiveEstimatesWithinTheirStandardErrors) {
  const Eigen::VectorXd speed = Eigen::VectorXd::LinSpaced(121, -300.0, 300.0);
  const SechTanhWeighting truth{kAlpha, kBeta, 1.0};
  std::mt19937_64 rng(21);
  std::normal_distribution<double> noise(0.0, 0.01);
  const int fits = 300;
  Eigen::VectorXd alphas(fits), betas(fits);
  double mean_alpha_stderr = 0.0, mean_beta_stderr = 0.0;
  for (int k = 0; k < fits; ++k) {
    Eigen::VectorXd w = truth(speed);
    for (auto& v : w) v += noise(rng);
    SechTanhFitOptions options;
    options.fit_amplitude = false;  // with a free amplitude alpha is barely identifiable
    const SechTanhFitSummary fit = FitSechTanh(speed, w, options);
    ASSERT_TRUE(fit.converged) << fit.message;
    EXPECT_LT(std::abs(fit.weighting.alpha - kAlpha), 4.0 * fit.alpha_stderr);
    EXPECT_LT(std::abs(fit.weighting.beta - kBeta), 4.0 * fit.beta_stderr);
    alphas(k) = fit.weighting.alpha;
    betas(k) = fit.weighting.beta;
    mean_alpha_stderr += fit.alpha_stderr / fits;
    mean_beta_stderr += fit.beta_stderr / fits;
  }
  auto sd = [](const Eigen::VectorXd& x) {
    return std::sqrt((x.array() - x.mean()).square().sum() / static_cast<double>(x.size() - 1));
  };
  EXPECT_NEAR(mean_alpha_stderr / sd(alphas), 1.0, 0.25);
  EXPECT_NEAR(mean_beta_stderr / sd(betas), 1.0, 0.25);
}

TEST(SechTanhFit, SkipsNonFinitePointsAndNeedsEnoughOfThem) {
  Eigen::VectorXd speed(4), w(4);
  speed << 10, 20, std::numeric_limits<double>::quiet_NaN(), 30;
  w << 0.1, 0.2, 0.3, std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(FitSechTanh(speed, w), repmon::InputError);
  EXPECT_THROW(FitSechTanh(speed, Eigen::VectorXd::Ones(3)), repmon::InputError);
}

}  // namespace
}  // namespace repmon::monitor
