#pragma once
// The plant's right-hand side for one execution, evaluated fast: everything that is fixed over the
// execution (temperature and wear terms, the arm's mass constants, reciprocals) is computed once,
// the state stays in registers, the exponentials (tanh included) are evaluated in vectorised
// batches, and the second ripple harmonic comes from the first by the double angle. It is
// the same function as PlantDerivative (tests/sim/plant_kernel_test.cpp compares them) and is what
// the fixed-step integrator evaluates four times per step.

#include <array>

#include "repmon/sim/plant.hpp"

namespace repmon::sim {

class PlantKernel {
 public:
  PlantKernel(const PlantModel& model, const RippleParameters& ripple,
              const PlantSwitches& switches, double temperature, const Vector2& wear);

  /// dx/dt at state x with `torque` (motor command plus disturbance) applied at the motors.
  void Derivative(const State& x, const Vector2& torque, State& dx) const;

 private:
  struct Joint {
    double ratio, inverse_inertia;
    double stiffness_high, soft_term, inverse_soft_zone;  // spring: k_hi d - soft_term tanh(d/d_s)
    double damping;
    double inverse_smoothing_speed, load_smoothing_squared, load_scale;  // load_scale = n / tau_nom
    double coulomb, coulomb_per_load, stribeck, inverse_stribeck_speed, viscous;
    double wear_scale, inverse_wear_speed;
    double ripple1, order1, ripple2, order2, phase2, phase2_sin, phase2_cos;
  };
  double RippleOf(const Joint& j, double phi) const;
  void ArmAcceleration(const State& x, const double* spring, State& dx) const;

  std::array<Joint, kJoints> joints_{};
  bool friction_ = true;
  bool ripple_ = true;
  bool ripple_doubles_ = false;  // order2 == 2 order1: the second harmonic by the double angle
  // Arm: M = [[m11 + 2 c cos q2, i2 + c cos q2], [i2 + c cos q2, i2]], c = coupling_.
  double m11_ = 0.0, i2_ = 0.0, coupling_ = 0.0, gravity1_ = 0.0, gravity2_ = 0.0;
};

}  // namespace repmon::sim
