// Free vibration of the undamped, frictionless arm at a pose: the frequencies seen in a simulated
// run match the eigenfrequencies of the model linearised there.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "repmon/sim/cvode_integrator.hpp"
#include "repmon/sim/plant.hpp"
#include "repmon/sim/simulator.hpp"

namespace repmon::sim {
namespace {

TEST(Vibration, SimulatedFrequenciesMatchTheLinearisedModel) {
  const PlantModel model = PlantModel::Default();
  PlantSwitches off;
  off.friction = false;
  off.gear_damping = false;
  off.torque_ripple = false;
  const RippleParameters ripple;
  // Equilibrium at the pose: the held motor torque balances the spring that holds gravity.
  const State rest = RestState(model, Vector2(0.3, -0.5));
  PlantInputs inputs;
  for (int i = 0; i < kJoints; ++i) {
    inputs.motor_torque(i) = SpringTorque(model.gear[i], rest(i) - model.gear[i].ratio * rest(4 + i));
  }
  ASSERT_LT(PlantDerivative(model, ripple, off, inputs, rest).cwiseAbs().maxCoeff(), 1e-9);

  // Predicted: the two largest imaginary parts of the Jacobian's eigenvalues (the gear modes).
  const Eigen::EigenSolver<StateJacobian> solver(PlantJacobian(model, ripple, off, inputs, rest));
  std::vector<double> predicted;
  for (const auto& lambda : solver.eigenvalues()) {
    if (lambda.imag() > 0.0) predicted.push_back(lambda.imag() / (2.0 * std::numbers::pi));
  }
  std::sort(predicted.rbegin(), predicted.rend());
  ASSERT_GE(predicted.size(), 2u);
  predicted.resize(2);
  ASSERT_GT(predicted[1], 5.0);

  // Simulated: a small deflection of both gears, 8 s at 1 kHz, the gear-1 deflection rate.
  IntegratorOptions options;
  options.method = IntegrationMethod::kAdams;
  options.fixed_point_iteration = false;
  options.relative_tolerance = 1e-10;
  options.angle_tolerance = 1e-12;
  options.speed_tolerance = 1e-12;
  options.max_steps = 1000000;
  CvodeIntegrator integrator(
      [&](double, const State& x, State& dx) { dx = PlantDerivative(model, ripple, off, inputs, x); },
      [&](double, const State& x, StateJacobian& j) { j = PlantJacobian(model, ripple, off, inputs, x); },
      options);
  State x = rest;
  x(0) += 2e-3;
  x(1) -= 1e-3;
  integrator.Reset(0.0, x);
  const int samples = 8000;
  const double dt = 1e-3;
  std::vector<double> signal;
  for (int k = 1; k <= samples; ++k) {
    ASSERT_TRUE(integrator.Advance(k * dt, x)) << integrator.message();
    signal.push_back((x(2) - model.gear[0].ratio * x(6)) + (x(3) - model.gear[1].ratio * x(7)));
  }
  // Hann-windowed DFT magnitude on a 0.01 Hz grid from 5 to 100 Hz; the two largest local maxima.
  std::vector<std::pair<double, double>> spectrum;
  for (double f = 5.0; f <= 100.0; f += 0.01) {
    std::complex<double> sum = 0.0;
    for (int k = 0; k < samples; ++k) {
      const double window = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * k / (samples - 1));
      sum += window * signal[static_cast<std::size_t>(k)] *
             std::polar(1.0, -2.0 * std::numbers::pi * f * k * dt);
    }
    spectrum.emplace_back(f, std::abs(sum));
  }
  std::vector<std::pair<double, double>> peaks;  // (magnitude, frequency)
  for (std::size_t i = 1; i + 1 < spectrum.size(); ++i) {
    if (spectrum[i].second > spectrum[i - 1].second && spectrum[i].second >= spectrum[i + 1].second) {
      peaks.emplace_back(spectrum[i].second, spectrum[i].first);
    }
  }
  std::sort(peaks.rbegin(), peaks.rend());
  ASSERT_GE(peaks.size(), 2u);
  std::vector<double> measured = {peaks[0].second, peaks[1].second};
  std::sort(measured.rbegin(), measured.rend());
  for (int m = 0; m < 2; ++m) {
    RecordProperty("mode" + std::to_string(m) + "_simulated_hz", std::to_string(measured[m]));
    RecordProperty("mode" + std::to_string(m) + "_linearised_hz", std::to_string(predicted[m]));
    EXPECT_NEAR(measured[m] / predicted[m], 1.0, 0.02)
        << "mode " << m << ": simulated " << measured[m] << " Hz, linearised " << predicted[m] << " Hz";
  }
}

}  // namespace
}  // namespace repmon::sim
