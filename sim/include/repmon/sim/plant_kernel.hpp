#pragma once
// The plant's right-hand side evaluated fast, for a batch of executions at once: everything that
// is fixed over an execution (temperature and wear terms, the arm's mass constants, reciprocals)
// is computed once, the exponentials and angles come from portable_math.hpp, and the second
// ripple harmonic comes from the first by the double angle. It is the same function as
// PlantDerivative (tests/sim/fixed_step_test.cpp compares them) and is what the fixed-step
// integrator evaluates four times per step.
//
// A batch holds `Lanes` executions of one setup (one model, ripple and set of switches) at their
// own temperatures and wear. Every operation is elementwise over the lanes, with + - * / sqrt and
// bit operations only and no fused multiply-add (the build says -ffp-contract=off), so a lane's
// numbers do not depend on its batch-mates, on the batch width, or on whether the compiler
// vectorises the loops: one execution alone (Lanes = 1) gets the same bits as in a batch of four.
// What batching buys is work for the core while one execution's chain of exp, divide and sqrt
// waits on itself, and, on a CPU with AVX2, four pairs per instruction instead of two: the kernel
// is compiled twice, for the x86-64 baseline (SSE2) and for AVX2 without FMA, and picks the
// widest this CPU runs. The two give the same bits, since a vector instruction rounds each
// element as its scalar one does (tests/sim/plant_kernel_simd_test.cpp compares them).

#include <array>

#include "repmon/sim/plant.hpp"

namespace repmon::sim {

/// Instruction sets the kernel has a version for, narrowest first.
enum class SimdLevel { kBaseline, kAvx2 };

/// The widest level this CPU runs (kBaseline off x86-64).
SimdLevel DetectSimdLevel();

/// The widest batch the fixed-step simulator uses (eight measured no faster: docs/performance.md).
inline constexpr int kBatchLanes = 4;

/// States of a batch: component c (State's order) of lane l is x[c * Lanes + l], so that the two
/// joints' entries of one quantity are adjacent and one loop covers every (joint, lane) pair.
template <int Lanes>
using BatchState = std::array<double, kStateSize * Lanes>;
/// Torques of a batch: joint i's torque in lane l is u[i * Lanes + l].
template <int Lanes>
using BatchTorque = std::array<double, kJoints * Lanes>;

template <int Lanes>
class PlantKernelBatch {
 public:
  /// Every lane at `temperature` and `wear` until SetConditions says otherwise. `level` picks the
  /// compiled version (capped at what this CPU runs); every level gives the same numbers.
  PlantKernelBatch(const PlantModel& model, const RippleParameters& ripple,
                   const PlantSwitches& switches, double temperature, const Vector2& wear,
                   SimdLevel level = DetectSimdLevel());

  /// Sets lane l's temperature and wear.
  void SetConditions(int lane, double temperature, const Vector2& wear);

  /// dx/dt for every lane at states x with `torque` (motor command plus disturbance).
  void Derivative(const BatchState<Lanes>& x, const BatchTorque<Lanes>& torque,
                  BatchState<Lanes>& dx) const;

  /// One classical fourth-order Runge-Kutta step of length h for every lane, the torques held.
  /// Elementwise over the lanes, like Derivative, so a lane's step does not depend on its
  /// batch-mates. (Here rather than in the integrator so that it is compiled with the
  /// right-hand side for each SimdLevel.)
  void Rk4Step(const BatchTorque<Lanes>& torque, double h, BatchState<Lanes>& x) const;

 private:
  static constexpr int kPairs = kJoints * Lanes;  // (joint, lane) pairs, joint-major
  using Pairs = std::array<double, kPairs>;
  // Each joint's constants, repeated for its lanes so that one loop runs over all pairs (and a
  // single execution's two joints fill a vector register).
  struct JointTerms {
    Pairs ratio, inverse_inertia;
    Pairs stiffness_high, soft_term, inverse_soft_zone;  // spring: k_hi d - soft_term tanh(d/d_s)
    Pairs damping;
    Pairs inverse_smoothing_speed, load_smoothing_squared, load_scale;  // load_scale = n / tau_nom
    Pairs stribeck, inverse_stribeck_speed, inverse_wear_speed;
    Pairs coulomb, coulomb_per_load, viscous, wear_scale;  // what temperature and wear set
  };
  // Angles and their sin and cos: the ripple's first-harmonic angle of each pair, then each
  // pair's arm angle.
  struct Angles {
    std::array<double, 2 * kPairs> angle, sin, cos;
  };
  struct Versions;  // the right-hand side compiled for each SimdLevel (plant_kernel.cpp)
  // The parts of the right-hand side, always inlined into each version so that all of it is
  // compiled for that version's instruction set.
  [[gnu::always_inline]] void Evaluate(const BatchState<Lanes>& x, const BatchTorque<Lanes>& torque,
                                       BatchState<Lanes>& dx) const;
  [[gnu::always_inline]] void Rk4(const BatchTorque<Lanes>& torque, double h,
                                  BatchState<Lanes>& x) const;
  [[gnu::always_inline]] void JointDrives(const BatchState<Lanes>& x,
                                          const BatchTorque<Lanes>& torque, const Angles& angles,
                                          Pairs& spring, BatchState<Lanes>& dx) const;
  [[gnu::always_inline]] void AddRipple(const BatchState<Lanes>& x, const double* sin,
                                        const double* cos, Pairs& drive) const;
  [[gnu::always_inline]] void ArmAcceleration(const BatchState<Lanes>& x, const double* sin,
                                              const double* cos, const Pairs& spring,
                                              BatchState<Lanes>& dx) const;

  SimdLevel level_ = SimdLevel::kBaseline;
  std::array<FrictionParameters, kJoints> friction_model_{};  // what SetConditions scales
  JointTerms terms_{};
  bool friction_ = true;
  bool ripple_ = true;
  bool ripple_doubles_ = false;  // order2 == 2 order1: the second harmonic by the double angle
  double ripple1_ = 0.0, order1_ = 0.0, ripple2_ = 0.0, order2_ = 0.0, phase2_ = 0.0;
  double phase2_sin_ = 0.0, phase2_cos_ = 0.0;
  // Arm: M = [[m11 + 2 c cos q2, i2 + c cos q2], [i2 + c cos q2, i2]], c = coupling_.
  double m11_ = 0.0, i2_ = 0.0, coupling_ = 0.0, gravity1_ = 0.0, gravity2_ = 0.0;
};

extern template class PlantKernelBatch<1>;
extern template class PlantKernelBatch<kBatchLanes>;

/// One execution's right-hand side on the plant's State: the batch of one.
class PlantKernel {
 public:
  PlantKernel(const PlantModel& model, const RippleParameters& ripple,
              const PlantSwitches& switches, double temperature, const Vector2& wear);

  /// dx/dt at state x with `torque` (motor command plus disturbance) applied at the motors.
  void Derivative(const State& x, const Vector2& torque, State& dx) const;

  const PlantKernelBatch<1>& batch() const { return batch_; }

 private:
  PlantKernelBatch<1> batch_;
};

}  // namespace repmon::sim
