#pragma once
// ARKODE's ERKStep with the classical RK4 table at a fixed step, on PlantKernel: the SUNDIALS
// implementation of what fixed_step.hpp does by hand, for tests and the benchmark.

#include <cstdio>  // arkode_butcher.h uses FILE without including it

#include <arkode/arkode_butcher.h>
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <stdexcept>

#include "repmon/sim/plant_kernel.hpp"

namespace repmon::sim::testing {

class ArkodeRk4 {
 public:
  ArkodeRk4(const PlantKernel& plant, double step, const State& x0) : plant_(plant) {
    if (SUNContext_Create(nullptr, &context_) != 0) throw std::runtime_error("SUNContext_Create");
    y_ = N_VNew_Serial(kStateSize, context_);
    Eigen::Map<State>(N_VGetArrayPointer(y_)) = x0;
    memory_ = ERKStepCreate(&ArkodeRk4::Rhs, 0.0, y_, context_);
    const double a[16] = {0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 1, 0};
    const double b[4] = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6};
    const double c[4] = {0, 0.5, 0.5, 1};
    table_ = ARKodeButcherTable_Create(4, 4, 0, const_cast<double*>(c), const_cast<double*>(a),
                                       const_cast<double*>(b), nullptr);
    if (memory_ == nullptr || table_ == nullptr || ERKStepSetTable(memory_, table_) != 0 ||
        ERKStepSetFixedStep(memory_, step) != 0 || ERKStepSetUserData(memory_, this) != 0 ||
        ERKStepSetMaxNumSteps(memory_, 1000000) != 0) {
      throw std::runtime_error("ERKStep set-up failed");
    }
  }
  ~ArkodeRk4() {
    ERKStepFree(&memory_);
    ARKodeButcherTable_Free(table_);
    N_VDestroy(y_);
    SUNContext_Free(&context_);
  }
  ArkodeRk4(const ArkodeRk4&) = delete;
  ArkodeRk4& operator=(const ArkodeRk4&) = delete;

  /// Integrates from (t0, x) to `t` (a whole number of steps) with `torque` held. ARKODE is reset
  /// first: the right-hand side changes with the torque, and its stored stages must not be reused.
  State Advance(double t0, const State& x, double t, const Vector2& torque) {
    torque_ = torque;
    double reached = 0.0;
    Eigen::Map<State>(N_VGetArrayPointer(y_)) = x;
    if (ERKStepReset(memory_, t0, y_) != 0) throw std::runtime_error("ERKStepReset failed");
    ERKStepSetStopTime(memory_, t);
    if (ERKStepEvolve(memory_, t, y_, &reached, ARK_NORMAL) < 0) {
      throw std::runtime_error("ERKStepEvolve failed");
    }
    return Eigen::Map<State>(N_VGetArrayPointer(y_));
  }

 private:
  static int Rhs(double, N_Vector y, N_Vector ydot, void* user_data) {
    auto* self = static_cast<ArkodeRk4*>(user_data);
    State dx;
    self->plant_.Derivative(Eigen::Map<const State>(N_VGetArrayPointer(y)), self->torque_, dx);
    Eigen::Map<State>(N_VGetArrayPointer(ydot)) = dx;
    return 0;
  }

  const PlantKernel& plant_;
  Vector2 torque_ = Vector2::Zero();
  SUNContext context_ = nullptr;
  N_Vector y_ = nullptr;
  void* memory_ = nullptr;
  ARKodeButcherTable table_ = nullptr;
};

}  // namespace repmon::sim::testing
