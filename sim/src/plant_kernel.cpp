#include "repmon/sim/plant_kernel.hpp"

#include <algorithm>
#include <cmath>

#include "repmon/sim/portable_math.hpp"

namespace repmon::sim {

SimdLevel DetectSimdLevel() {
#if defined(__x86_64__)
  return __builtin_cpu_supports("avx2") ? SimdLevel::kAvx2 : SimdLevel::kBaseline;
#else
  return SimdLevel::kBaseline;
#endif
}

template <int Lanes>
PlantKernelBatch<Lanes>::PlantKernelBatch(const PlantModel& m, const RippleParameters& ripple,
                                          const PlantSwitches& switches, double temperature,
                                          const Vector2& wear, SimdLevel level)
    : level_(std::min(level, DetectSimdLevel())),
      friction_(switches.friction),
      ripple_(switches.torque_ripple),
      ripple_doubles_(ripple.order2 == 2.0 * ripple.order1),
      ripple1_(ripple.amplitude1),
      order1_(ripple.order1),
      ripple2_(ripple.amplitude2),
      order2_(ripple.order2),
      phase2_(ripple.phase2),
      phase2_sin_(std::sin(ripple.phase2)),
      phase2_cos_(std::cos(ripple.phase2)) {
  JointTerms& t = terms_;
  for (int i = 0; i < kJoints; ++i) {
    const GearParameters& g = m.gear[i];
    const FrictionParameters& f = m.friction[i];
    friction_model_[i] = f;
    for (int p = i * Lanes; p < (i + 1) * Lanes; ++p) {
      t.ratio[p] = g.ratio;
      t.inverse_inertia[p] = 1.0 / m.motor[i].inertia;
      t.stiffness_high[p] = g.stiffness_high;
      t.soft_term[p] = (g.stiffness_high - g.stiffness_low) * g.soft_zone;
      t.inverse_soft_zone[p] = 1.0 / g.soft_zone;
      t.damping[p] = switches.gear_damping ? g.damping : 0.0;
      t.inverse_smoothing_speed[p] = 1.0 / f.smoothing_speed;
      t.load_smoothing_squared[p] = f.load_smoothing * f.load_smoothing;
      t.load_scale[p] = g.ratio / g.nominal_load_torque;
      t.stribeck[p] = f.stribeck;
      t.inverse_stribeck_speed[p] = 1.0 / f.stribeck_speed;
      t.inverse_wear_speed[p] = 1.0 / f.wear_speed;
    }
  }
  for (int l = 0; l < Lanes; ++l) SetConditions(l, temperature, wear);
  const ArmParameters& a = m.arm;
  const double moment2 = a.mass[1] * a.center_of_mass[1] + a.payload * a.length[1];
  const double moment1 = a.mass[0] * a.center_of_mass[0] + (a.mass[1] + a.payload) * a.length[0];
  i2_ = a.inertia[1] + a.mass[1] * a.center_of_mass[1] * a.center_of_mass[1] +
        a.payload * a.length[1] * a.length[1];
  m11_ = a.inertia[0] + a.mass[0] * a.center_of_mass[0] * a.center_of_mass[0] +
         (a.mass[1] + a.payload) * a.length[0] * a.length[0] + i2_;
  coupling_ = a.length[0] * moment2;
  gravity1_ = a.gravity * moment1;
  gravity2_ = a.gravity * moment2;
}

template <int Lanes>
void PlantKernelBatch<Lanes>::SetConditions(int lane, double temperature, const Vector2& wear) {
  for (int i = 0; i < kJoints; ++i) {
    const FrictionParameters& f = friction_model_[i];
    const int p = i * Lanes + lane;
    const double dt = temperature - f.reference_temperature;
    terms_.coulomb[p] = f.coulomb * std::exp(-f.coulomb_temperature_rate * dt);
    terms_.coulomb_per_load[p] = terms_.coulomb[p] * f.load_coefficient;
    terms_.viscous[p] = f.viscous * std::exp(-f.viscous_temperature_rate * dt);
    terms_.wear_scale[p] = f.wear_gain * wear(i) / f.critical_wear;
  }
}

namespace {

// tanh(a) from e = exp(-2 |a|): absolute error of a few ulp, which is all the spring and the
// friction sign need (both multiply it by a bounded torque).
[[gnu::always_inline]] inline double TanhFrom(double a, double e) {
  return std::copysign((1.0 - e) / (1.0 + e), a);
}

// sin and cos of n angles: the portable reduction on all of them (a loop the compiler may
// vectorise), then libm for an angle beyond its limit.
template <int N>
[[gnu::always_inline]] inline void SinCosOf(const double* angle, double* sin, double* cos) {
  for (int k = 0; k < N; ++k) {
    const SinCosValue v = ReducedSinCos(angle[k]);
    sin[k] = v.sin;
    cos[k] = v.cos;
  }
  int beyond = 0;  // counted first, in a loop that vectorises: nearly always none
  for (int k = 0; k < N; ++k) beyond += std::abs(angle[k]) <= kPortableAngleLimit ? 0 : 1;
  if (beyond == 0) return;
  for (int k = 0; k < N; ++k) {
    if (!(std::abs(angle[k]) <= kPortableAngleLimit)) {
      sin[k] = std::sin(angle[k]);
      cos[k] = std::cos(angle[k]);
    }
  }
}

// x + fraction k. (A function, not a lambda: clang would not inline a lambda into the AVX2
// version, and it would then run the baseline's code.)
template <std::size_t N>
[[gnu::always_inline]] inline void RungeKuttaStage(const std::array<double, N>& x,
                                                   const std::array<double, N>& k, double fraction,
                                                   std::array<double, N>& stage) {
  for (std::size_t e = 0; e < N; ++e) stage[e] = x[e] + fraction * k[e];
}

}  // namespace

template <int Lanes>
inline void PlantKernelBatch<Lanes>::AddRipple(const BatchState<Lanes>& x, const double* s,
                                               const double* c, Pairs& drive) const {
  if (ripple_doubles_) {
    // sin(2 theta + phase) from sin and cos of theta.
    for (int p = 0; p < kPairs; ++p) {
      drive[p] += ripple1_ * s[p] + ripple2_ * (2.0 * s[p] * c[p] * phase2_cos_ +
                                                (c[p] * c[p] - s[p] * s[p]) * phase2_sin_);
    }
    return;
  }
  Pairs angle, second, unused;
  for (int p = 0; p < kPairs; ++p) angle[p] = order2_ * x[p] + phase2_;  // x[p]: motor angles
  SinCosOf<kPairs>(angle.data(), second.data(), unused.data());
  for (int p = 0; p < kPairs; ++p) drive[p] += ripple1_ * s[p] + ripple2_ * second[p];
}

template <int Lanes>
inline void PlantKernelBatch<Lanes>::JointDrives(const BatchState<Lanes>& x,
                                                 const BatchTorque<Lanes>& torque,
                                                 const Angles& angles, Pairs& spring,
                                                 BatchState<Lanes>& dx) const {
  // Pair p's motor angle, motor speed, arm angle and arm speed.
  const double* phi = x.data();
  const double* dphi = phi + kPairs;
  const double* q = dphi + kPairs;
  const double* dq = q + kPairs;
  const JointTerms& t = terms_;
  Pairs drive, sign, stribeck, hump;
  for (int p = 0; p < kPairs; ++p) {
    const double deflection = phi[p] - t.ratio[p] * q[p];
    const double v = dphi[p];
    const double soft = PortableExp(-2.0 * std::abs(deflection * t.inverse_soft_zone[p]));
    spring[p] = t.stiffness_high[p] * deflection - t.soft_term[p] * TanhFrom(deflection, soft) +
                t.damping[p] * (v - t.ratio[p] * dq[p]);
    drive[p] = torque[p] - spring[p];
    sign[p] = TanhFrom(v, PortableExp(-2.0 * std::abs(v * t.inverse_smoothing_speed[p])));
    const double u = v * t.inverse_stribeck_speed[p];
    stribeck[p] = PortableExp(-u * u);
    hump[p] = PortableExp(1.0 - v * t.inverse_wear_speed[p] * sign[p]);
  }
  if (ripple_) AddRipple(x, angles.sin.data(), angles.cos.data(), drive);
  if (friction_) {
    for (int p = 0; p < kPairs; ++p) {
      const double v = dphi[p];
      const double load = spring[p] * t.load_scale[p];
      const double abs_load = std::sqrt(load * load + t.load_smoothing_squared[p]);
      const double level =
          t.coulomb[p] + t.coulomb_per_load[p] * abs_load + t.stribeck[p] * stribeck[p];
      drive[p] -= level * sign[p] + t.viscous[p] * v +
                  t.wear_scale[p] * v * t.inverse_wear_speed[p] * hump[p];
    }
  }
  for (int p = 0; p < kPairs; ++p) {
    dx[p] = dphi[p];
    dx[kPairs + p] = drive[p] * t.inverse_inertia[p];
  }
}

template <int Lanes>
inline void PlantKernelBatch<Lanes>::Evaluate(const BatchState<Lanes>& x,
                                              const BatchTorque<Lanes>& torque,
                                              BatchState<Lanes>& dx) const {
  // Every sin and cos the right-hand side needs, in one loop: the ripple's first harmonic of each
  // motor angle, then the arm angles.
  Angles angles;
  const double* q = x.data() + 2 * kPairs;
  for (int p = 0; p < kPairs; ++p) {
    angles.angle[p] = order1_ * x[p];
    angles.angle[kPairs + p] = q[p];
  }
  SinCosOf<2 * kPairs>(angles.angle.data(), angles.sin.data(), angles.cos.data());
  Pairs spring;
  JointDrives(x, torque, angles, spring, dx);
  ArmAcceleration(x, angles.sin.data() + kPairs, angles.cos.data() + kPairs, spring, dx);
}

template <int Lanes>
inline void PlantKernelBatch<Lanes>::ArmAcceleration(const BatchState<Lanes>& x, const double* s,
                                                     const double* c, const Pairs& spring,
                                                     BatchState<Lanes>& dx) const {
  const double* dq = x.data() + 3 * kPairs;  // the arm speeds, joint 1's lanes then joint 2's
  const double ratio1 = terms_.ratio[0], ratio2 = terms_.ratio[Lanes];
  for (int l = 0; l < Lanes; ++l) {
    const double s1 = s[l], c1 = c[l], s2 = s[Lanes + l], c2 = c[Lanes + l];
    const double arm_torque1 = ratio1 * spring[l];
    const double arm_torque2 = ratio2 * spring[Lanes + l];
    const double qd1 = dq[l], qd2 = dq[Lanes + l];
    const double h = coupling_ * s2;
    const double g12 = gravity2_ * (c1 * c2 - s1 * s2);
    const double r1 = arm_torque1 + h * (2.0 * qd1 * qd2 + qd2 * qd2) - gravity1_ * c1 - g12;
    const double r2 = arm_torque2 - h * qd1 * qd1 - g12;
    const double m12 = i2_ + coupling_ * c2;
    const double m11 = m11_ + 2.0 * coupling_ * c2;
    const double inverse_det = 1.0 / (m11 * i2_ - m12 * m12);
    dx[2 * kPairs + l] = qd1;
    dx[2 * kPairs + Lanes + l] = qd2;
    dx[3 * kPairs + l] = (i2_ * r1 - m12 * r2) * inverse_det;
    dx[3 * kPairs + Lanes + l] = (m11 * r2 - m12 * r1) * inverse_det;
  }
}

template <int Lanes>
inline void PlantKernelBatch<Lanes>::Rk4(const BatchTorque<Lanes>& torque, double h,
                                         BatchState<Lanes>& x) const {
  BatchState<Lanes> k1, k2, k3, k4, stage;
  Evaluate(x, torque, k1);
  RungeKuttaStage(x, k1, 0.5 * h, stage);
  Evaluate(stage, torque, k2);
  RungeKuttaStage(x, k2, 0.5 * h, stage);
  Evaluate(stage, torque, k3);
  RungeKuttaStage(x, k3, h, stage);
  Evaluate(stage, torque, k4);
  const double sixth = h / 6.0;
  for (std::size_t e = 0; e < x.size(); ++e) {
    x[e] += sixth * (((k1[e] + 2.0 * k2[e]) + 2.0 * k3[e]) + k4[e]);
  }
}

// The right-hand side and the RK4 step, compiled once per SimdLevel. Named functions, not
// target_clones: a test can run each, and nothing compiled for AVX2 is an inline function that
// the linker could pick for a caller without it.
template <int Lanes>
struct PlantKernelBatch<Lanes>::Versions {
  static void Derivative(const PlantKernelBatch& kernel, const BatchState<Lanes>& x,
                         const BatchTorque<Lanes>& torque, BatchState<Lanes>& dx) {
    kernel.Evaluate(x, torque, dx);
  }
  static void Rk4Step(const PlantKernelBatch& kernel, const BatchTorque<Lanes>& torque, double h,
                      BatchState<Lanes>& x) {
    kernel.Rk4(torque, h, x);
  }
#if defined(__x86_64__)
  // AVX2 alone: FMA is a feature of its own, and fused multiply-adds would change the bits.
  [[gnu::target("avx2")]] static void DerivativeAvx2(const PlantKernelBatch& kernel,
                                                     const BatchState<Lanes>& x,
                                                     const BatchTorque<Lanes>& torque,
                                                     BatchState<Lanes>& dx) {
    kernel.Evaluate(x, torque, dx);
  }
  [[gnu::target("avx2")]] static void Rk4StepAvx2(const PlantKernelBatch& kernel,
                                                  const BatchTorque<Lanes>& torque, double h,
                                                  BatchState<Lanes>& x) {
    kernel.Rk4(torque, h, x);
  }
#endif
};

template <int Lanes>
void PlantKernelBatch<Lanes>::Derivative(const BatchState<Lanes>& x,
                                         const BatchTorque<Lanes>& torque,
                                         BatchState<Lanes>& dx) const {
#if defined(__x86_64__)
  if (level_ == SimdLevel::kAvx2) return Versions::DerivativeAvx2(*this, x, torque, dx);
#endif
  Versions::Derivative(*this, x, torque, dx);
}

template <int Lanes>
void PlantKernelBatch<Lanes>::Rk4Step(const BatchTorque<Lanes>& torque, double h,
                                      BatchState<Lanes>& x) const {
#if defined(__x86_64__)
  if (level_ == SimdLevel::kAvx2) return Versions::Rk4StepAvx2(*this, torque, h, x);
#endif
  Versions::Rk4Step(*this, torque, h, x);
}

template class PlantKernelBatch<1>;
template class PlantKernelBatch<kBatchLanes>;

PlantKernel::PlantKernel(const PlantModel& model, const RippleParameters& ripple,
                         const PlantSwitches& switches, double temperature, const Vector2& wear)
    : batch_(model, ripple, switches, temperature, wear) {}

void PlantKernel::Derivative(const State& x, const Vector2& torque, State& dx) const {
  BatchState<1> xb, dxb;
  for (int c = 0; c < kStateSize; ++c) xb[c] = x(c);
  const BatchTorque<1> u = {torque(0), torque(1)};
  batch_.Derivative(xb, u, dxb);
  for (int c = 0; c < kStateSize; ++c) dx(c) = dxb[c];
}

}  // namespace repmon::sim
