// Physics of the plant against independent checks: energy conservation, inverse against forward
// dynamics, the analytic Jacobian against finite differences, the friction calibration, and the
// temperature profile against its closed form.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "repmon/sim/cvode_integrator.hpp"
#include "repmon/sim/friction.hpp"
#include "repmon/sim/plant.hpp"
#include "repmon/sim/temperature_profile.hpp"

namespace repmon::sim {
namespace {

State SomeState() {
  State x;
  x << 45.0, -30.0, 120.0, -80.0, 0.2, -0.5, 0.5, -1.2;
  return x;
}

TEST(ArmDynamics, InverseAndForwardDynamicsAgree) {
  const PlantModel model = PlantModel::Default();
  for (double a : {-1.0, 0.0, 0.4, 2.0}) {
    const Vector2 q(a, -0.7 * a + 0.3);
    const Vector2 qd(0.3 * a - 1.0, 2.0);
    const Vector2 qdd(5.0, -3.0 * a);
    const Vector2 tau = InverseDynamics(model.arm, q, qd, qdd);
    EXPECT_LT((ForwardDynamics(model.arm, q, qd, tau) - qdd).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(ArmDynamics, GravityIsTheGradientOfThePotential) {
  const PlantModel model = PlantModel::Default();
  const Vector2 q(0.3, -0.8);
  const double h = 1e-6;
  for (int i = 0; i < 2; ++i) {
    Vector2 e = Vector2::Zero();
    e(i) = h;
    const double numeric =
        (GravityEnergy(model.arm, q + e) - GravityEnergy(model.arm, q - e)) / (2 * h);
    EXPECT_NEAR(GravityTorque(model.arm, q)(i), numeric, 1e-6);
  }
}

TEST(Plant, AnalyticJacobianMatchesFiniteDifferences) {
  const PlantModel model = PlantModel::Default();
  PlantInputs inputs;
  inputs.motor_torque = Vector2(2.0, -1.0);
  inputs.temperature = 55.0;
  inputs.wear = Vector2(20.0, 5.0);
  const RippleParameters ripple;
  const PlantSwitches on;
  for (const State& x : {SomeState(), State(SomeState().array() * 0.01)}) {
    const StateJacobian analytic = PlantJacobian(model, ripple, on, inputs, x);
    for (int j = 0; j < kStateSize; ++j) {
      const double h = 1e-8 * std::max(1.0, std::abs(x(j)));
      State plus = x, minus = x;
      plus(j) += h;
      minus(j) -= h;
      const State column = (PlantDerivative(model, ripple, on, inputs, plus) -
                            PlantDerivative(model, ripple, on, inputs, minus)) /
                           (2 * h);
      for (int i = 0; i < kStateSize; ++i) {
        EXPECT_NEAR(analytic(i, j), column(i), 1e-5 * std::max(1.0, std::abs(column(i))))
            << "d f" << i << " / d x" << j;
      }
    }
  }
}

TEST(Plant, EnergyIsConservedWithoutFrictionDampingAndControl) {
  const PlantModel model = PlantModel::Default();
  PlantSwitches off;
  off.friction = false;
  off.gear_damping = false;
  off.torque_ripple = false;
  const PlantInputs inputs;  // zero torque
  const RippleParameters ripple;
  IntegratorOptions options;
  options.method = IntegrationMethod::kAdams;
  options.relative_tolerance = 1e-11;
  options.angle_tolerance = 1e-12;
  options.speed_tolerance = 1e-12;
  options.max_steps = 1000000;
  CvodeIntegrator integrator(
      [&](double, const State& x, State& dx) {
        dx = PlantDerivative(model, ripple, off, inputs, x);
      },
      [&](double, const State& x, StateJacobian& j) {
        j = PlantJacobian(model, ripple, off, inputs, x);
      },
      options);
  State x = State::Zero();
  x << 210.0 * 0.3 + 0.5, 60.0 * -0.4 - 0.3, 20.0, -10.0, 0.3, -0.4, 0.2, 0.5;
  const double initial = MechanicalEnergy(model, x);
  integrator.Reset(0.0, x);
  double worst = 0.0;
  for (int k = 1; k <= 50; ++k) {
    ASSERT_TRUE(integrator.Advance(0.1 * k, x)) << integrator.message();
    worst = std::max(worst, std::abs(MechanicalEnergy(model, x) - initial));
  }
  EXPECT_LT(worst / std::abs(initial), 1e-6);
  EXPECT_GT((x.segment<2>(4) - Vector2(0.3, -0.4)).norm(), 0.1) << "the arm did move";
}

TEST(Gear, SpringIsSmoothWithASoftZone) {
  const GearParameters g = PlantModel::Default().gear[0];
  EXPECT_NEAR(SpringStiffness(g, 0.0), g.stiffness_low, 1e-12);
  EXPECT_NEAR(SpringStiffness(g, 20 * g.soft_zone), g.stiffness_high, 1e-9);
  for (double d : {-0.3, -0.01, 0.0, 0.02, 0.4}) {
    const double h = 1e-7;
    EXPECT_NEAR((SpringTorque(g, d + h) - SpringTorque(g, d - h)) / (2 * h), SpringStiffness(g, d),
                1e-6);
    EXPECT_NEAR((SpringEnergy(g, d + h) - SpringEnergy(g, d - h)) / (2 * h), SpringTorque(g, d),
                1e-6);
  }
}

// DESIGN.md section 3: what the friction must satisfy at its defaults.
class FrictionCalibration : public ::testing::Test {
 protected:
  FrictionParameters p;
  double F(double v, double load, double temperature, double wear) const {
    return Friction(p, v, load, temperature, wear);
  }
};

TEST_F(FrictionCalibration, WearRaisesFrictionMostAtLowAndMediumSpeed) {
  for (double load : {0.01, 0.3, 0.7}) {
    for (double temperature : {30.0, 50.0, 70.0}) {
      const double low_increase = F(25, load, temperature, 35) - F(25, load, temperature, 0);
      const double relative = low_increase / F(25, load, temperature, 0);
      EXPECT_GE(relative, 0.15) << load << " " << temperature;
      EXPECT_LE(relative, 0.40) << load << " " << temperature;
      const double high_increase = F(200, load, temperature, 35) - F(200, load, temperature, 0);
      EXPECT_LT(high_increase, low_increase / 3.0);
    }
  }
}

TEST_F(FrictionCalibration, TemperatureActsMostlyThroughTheViscousPart) {
  double largest_wear_effect = 0.0;
  for (double v = 0.5; v <= 300.0; v += 0.5) {
    largest_wear_effect = std::max(largest_wear_effect, F(v, 0.3, 30, 35) - F(v, 0.3, 30, 0));
  }
  const double drop_200 = F(200, 0.3, 30, 0) - F(200, 0.3, 70, 0);
  EXPECT_GT(drop_200, largest_wear_effect);
  const double drop_25 = F(25, 0.3, 30, 0) - F(25, 0.3, 70, 0);
  EXPECT_GT(drop_25, 0.0);
  EXPECT_LT(drop_25, F(25, 0.3, 30, 35) - F(25, 0.3, 30, 0));
}

TEST_F(FrictionCalibration, LoadRaisesLowSpeedFriction) {
  for (double temperature : {30.0, 70.0}) {
    const double relative = F(10, 0.7, temperature, 0) / F(10, 0.01, temperature, 0) - 1.0;
    EXPECT_GE(relative, 0.20);
    EXPECT_LE(relative, 0.60);
    EXPECT_NEAR(F(10, -0.7, temperature, 0), F(10, 0.7, temperature, 0), 1e-15);
  }
}

TEST_F(FrictionCalibration, OddAndSmoothThroughZero) {
  for (double v : {0.0, 0.01, 0.3, 5.0, 25.0, 150.0}) {
    EXPECT_DOUBLE_EQ(F(-v, 0.4, 45, 20), -F(v, 0.4, 45, 20));
  }
  // Smooth: the analytic slope matches central differences, including at zero speed.
  for (double v : {-3.0, -0.05, 0.0, 0.05, 22.0, 80.0}) {
    const double h = 1e-6;
    const double numeric = (F(v + h, 0.4, 45, 20) - F(v - h, 0.4, 45, 20)) / (2 * h);
    EXPECT_NEAR(EvaluateFriction(p, v, 0.4, 45, 20).d_speed, numeric,
                1e-6 * std::max(1.0, std::abs(numeric)));
    const double numeric_load = (F(v, 0.4 + h, 45, 20) - F(v, 0.4 - h, 45, 20)) / (2 * h);
    EXPECT_NEAR(EvaluateFriction(p, v, 0.4, 45, 20).d_load, numeric_load, 1e-6);
  }
}

TEST(TemperatureProfile, WarmUpIsFirstOrderAndTheDayASinusoid) {
  TemperatureProfile p;
  p.daily_amplitude = 0.0;
  EXPECT_DOUBLE_EQ(p.AtTime(0.0), p.ambient);
  EXPECT_NEAR(p.AtTime(p.warmup_time_constant), p.ambient + p.warmup_rise * (1.0 - std::exp(-1.0)),
              1e-12);
  EXPECT_NEAR(p.AtTime(1e9), p.ambient + p.warmup_rise, 1e-12);
  // The slope at the start is rise / tau (central difference).
  const double h = 1e-3;
  EXPECT_NEAR((p.AtTime(h) - p.AtTime(-h)) / (2 * h), p.warmup_rise / p.warmup_time_constant, 1e-9);

  TemperatureProfile day;
  day.warmup_rise = 0.0;
  day.start_time = day.peak_time;
  EXPECT_NEAR(day.AtTime(0.0), day.ambient + day.daily_amplitude, 1e-12);
  EXPECT_NEAR(day.AtTime(day.daily_period / 2), day.ambient - day.daily_amplitude, 1e-12);
  EXPECT_NEAR(day.AtTime(day.daily_period / 4), day.ambient, 1e-12);
  EXPECT_NEAR(day.AtTime(1234.5), day.AtTime(1234.5 + day.daily_period), 1e-9);
  // Executions are sampled every cycle_time seconds.
  EXPECT_DOUBLE_EQ(day(7.0), day.AtTime(7.0 * day.cycle_time));
}

TEST(TemperatureProfile, RefusesWhatHasNoMeaning) {
  std::string why;
  EXPECT_TRUE(TemperatureProfile{}.IsValid(&why));
  for (auto field : {&TemperatureProfile::warmup_time_constant, &TemperatureProfile::daily_period,
                     &TemperatureProfile::cycle_time}) {
    TemperatureProfile p;
    p.*field = 0.0;
    EXPECT_FALSE(p.IsValid(&why));
    EXPECT_FALSE(why.empty());
  }
  TemperatureProfile p;
  p.ambient = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(p.IsValid(&why));
}

}  // namespace
}  // namespace repmon::sim
