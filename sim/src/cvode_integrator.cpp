#include "repmon/sim/cvode_integrator.hpp"

#include "repmon/error.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace repmon::sim {

struct CvodeIntegrator::Handles {
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver solver = nullptr;
  SUNNonlinearSolver nonlinear = nullptr;
  void* memory = nullptr;
};

namespace {

std::string FlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);  // allocated by SUNDIALS, freed here
  std::string text = name != nullptr ? name : "CV_UNKNOWN";
  std::free(name);
  return text;
}

void Check(int flag, const char* what) {
  if (flag < 0) throw SolverError(std::string("CVODE: ") + what + " failed: " + FlagName(flag));
}

/// What a user can change for a failure CVODE reports during integration, named by the config
/// keys that set it (sim_config.hpp's integrator section); empty when no setting is to blame.
std::string RemedyFor(int flag) {
  const std::string keys = "/simulation/integrator/";
  switch (flag) {
    case CV_TOO_MUCH_WORK:
      return "raise " + keys + "max_steps, the steps allowed per controller sample";
    case CV_TOO_MUCH_ACC:
      return "the tolerances ask for more than double precision gives: loosen " + keys +
             "relative_tolerance, angle_tolerance or speed_tolerance";
    case CV_ERR_FAILURE:
    case CV_CONV_FAILURE:
      return "loosen the tolerances under " + keys + " or use " + keys + "method \"bdf\"";
    default:
      return "";
  }
}

}  // namespace

// Static trampolines with user_data = the integrator.
struct CvodeCallbacks {
  // CVODE's own error text, kept for the failure message instead of being printed to stderr.
  static void Error(int, const char*, const char* function, char* message, void* user_data) {
    auto* self = static_cast<CvodeIntegrator*>(user_data);
    self->solver_message_ = std::string(function) + ": " + message;
  }

  static int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
    auto* self = static_cast<CvodeIntegrator*>(user_data);
    try {
      Eigen::Map<const State> x(N_VGetArrayPointer(y));
      State dx;
      self->derivative_(t, x, dx);
      if (!dx.allFinite()) return 1;  // recoverable: CVODE retries with a smaller step
      Eigen::Map<State>(N_VGetArrayPointer(ydot)) = dx;
      return 0;
    } catch (...) {
      return -1;  // never let an exception cross the C frames
    }
  }

  static int Jacobian(sunrealtype t, N_Vector y, N_Vector, SUNMatrix jac, void* user_data, N_Vector,
                      N_Vector, N_Vector) {
    auto* self = static_cast<CvodeIntegrator*>(user_data);
    try {
      Eigen::Map<const State> x(N_VGetArrayPointer(y));
      StateJacobian j;
      self->jacobian_(t, x, j);
      if (!j.allFinite()) return 1;
      // SUNDIALS' dense matrix is column-major like Eigen's default.
      Eigen::Map<StateJacobian>(SUNDenseMatrix_Data(jac)) = j;
      return 0;
    } catch (...) {
      return -1;
    }
  }
};

CvodeIntegrator::CvodeIntegrator(Derivative derivative, Jacobian jacobian,
                                 const IntegratorOptions& options, const Vector2& gear_ratios)
    : handles_(new Handles),
      derivative_(std::move(derivative)),
      jacobian_(std::move(jacobian)),
      options_(options) {
  std::string why;
  if (!options.IsValid(&why) || !(gear_ratios.array() > 0.0).all() || !gear_ratios.allFinite()) {
    delete handles_;
    throw InputError(why.empty() ? "integrator: gear ratios must be > 0" : why);
  }
  if (options.method == IntegrationMethod::kErk) {
    delete handles_;
    throw InternalError("CvodeIntegrator: method erk is not a CVODE method");
  }
  for (int i = 0; i < kJoints; ++i) {
    absolute_tolerances_(i) = options.angle_tolerance;
    absolute_tolerances_(2 + i) = options.speed_tolerance;
    absolute_tolerances_(4 + i) = options.angle_tolerance / gear_ratios(i);
    absolute_tolerances_(6 + i) = options.speed_tolerance / gear_ratios(i);
  }
  try {
    Check(SUNContext_Create(nullptr, &handles_->context), "SUNContext_Create");
    handles_->y = N_VNew_Serial(kStateSize, handles_->context);
    handles_->memory = CVodeCreate(options.method == IntegrationMethod::kBdf ? CV_BDF : CV_ADAMS,
                                   handles_->context);
    if (handles_->y == nullptr || handles_->memory == nullptr) {
      throw SolverError("CVODE: allocation failed");
    }
  } catch (...) {
    Release();
    throw;
  }
}

CvodeIntegrator::~CvodeIntegrator() {
  Release();
}

void CvodeIntegrator::Release() {
  if (handles_ == nullptr) return;
  // Reverse order of creation; the context goes last.
  if (handles_->memory != nullptr) CVodeFree(&handles_->memory);
  if (handles_->nonlinear != nullptr) SUNNonlinSolFree(handles_->nonlinear);
  if (handles_->solver != nullptr) SUNLinSolFree(handles_->solver);
  if (handles_->matrix != nullptr) SUNMatDestroy(handles_->matrix);
  if (handles_->y != nullptr) N_VDestroy(handles_->y);
  if (handles_->context != nullptr) SUNContext_Free(&handles_->context);
  delete handles_;
  handles_ = nullptr;
}

void CvodeIntegrator::Reset(double t, const State& x) {
  Eigen::Map<State>(N_VGetArrayPointer(handles_->y)) = x;
  restarted_ = true;
  restart_time_ = t;
  if (!initialised_) {
    void* mem = handles_->memory;
    Check(CVodeInit(mem, &CvodeCallbacks::Rhs, t, handles_->y), "CVodeInit");
    {
      // CVODE copies the vector of tolerances; this one only lives for the call.
      N_Vector tolerances = N_VNew_Serial(kStateSize, handles_->context);
      if (tolerances == nullptr) throw SolverError("CVODE: allocation failed");
      Eigen::Map<State>(N_VGetArrayPointer(tolerances)) = absolute_tolerances_;
      const int flag = CVodeSVtolerances(mem, options_.relative_tolerance, tolerances);
      N_VDestroy(tolerances);
      Check(flag, "CVodeSVtolerances");
    }
    Check(CVodeSetUserData(mem, this), "CVodeSetUserData");
    Check(CVodeSetErrHandlerFn(mem, &CvodeCallbacks::Error, this), "CVodeSetErrHandlerFn");
    if (options_.fixed_point_iteration) {
      handles_->nonlinear = SUNNonlinSol_FixedPoint(handles_->y, 0, handles_->context);
      if (handles_->nonlinear == nullptr) throw SolverError("CVODE: allocation failed");
      Check(CVodeSetNonlinearSolver(mem, handles_->nonlinear), "CVodeSetNonlinearSolver");
    } else {
      handles_->matrix = SUNDenseMatrix(kStateSize, kStateSize, handles_->context);
      handles_->solver = SUNLinSol_Dense(handles_->y, handles_->matrix, handles_->context);
      Check(CVodeSetLinearSolver(mem, handles_->solver, handles_->matrix), "CVodeSetLinearSolver");
      Check(CVodeSetJacFn(mem, &CvodeCallbacks::Jacobian), "CVodeSetJacFn");
    }
    Check(CVodeSetMaxNumSteps(mem, options_.max_steps), "CVodeSetMaxNumSteps");
    Check(CVodeSetMaxOrd(mem, options_.max_order), "CVodeSetMaxOrd");
    initialised_ = true;
  } else {
    AccumulateStatistics();
    Check(CVodeReInit(handles_->memory, t, handles_->y), "CVodeReInit");
  }
}

bool CvodeIntegrator::Advance(double t_stop, State& x) {
  if (!initialised_) throw InternalError("CvodeIntegrator::Advance before Reset");
  CVodeSetStopTime(handles_->memory, t_stop);
  if (restarted_) {
    // Offer the whole interval as the first step: CVODE's own probe starts far smaller, and the
    // error test still cuts the step if the interval is too long.
    CVodeSetInitStep(handles_->memory, t_stop - restart_time_);
    restarted_ = false;
  }
  double t_reached = 0.0;
  const int flag = CVode(handles_->memory, t_stop, handles_->y, &t_reached, CV_NORMAL);
  if (flag < 0) {
    message_ = FlagName(flag) + " at t = " + std::to_string(t_reached) + " s";
    if (!solver_message_.empty()) message_ += " (" + solver_message_ + ")";
    const std::string remedy = RemedyFor(flag);
    if (!remedy.empty()) message_ += "; " + remedy;
    return false;
  }
  x = Eigen::Map<State>(N_VGetArrayPointer(handles_->y));
  return true;
}

namespace {

// Adds CVODE's counters since its last (re)initialisation to `into`.
void AddCounters(void* memory, IntegratorStatistics& into) {
  long value = 0;
  CVodeGetNumSteps(memory, &value);
  into.steps += value;
  CVodeGetNumRhsEvals(memory, &value);
  into.rhs_evaluations += value;
  value = 0;  // stays 0 without a linear solver (fixed-point iteration)
  CVodeGetNumJacEvals(memory, &value);
  into.jacobian_evaluations += value;
  CVodeGetNumErrTestFails(memory, &value);
  into.error_test_failures += value;
  CVodeGetNumNonlinSolvIters(memory, &value);
  into.nonlinear_iterations += value;
}

}  // namespace

void CvodeIntegrator::AccumulateStatistics() {
  AddCounters(handles_->memory, totals_);
}

IntegratorStatistics CvodeIntegrator::statistics() const {
  IntegratorStatistics s = totals_;
  if (initialised_) AddCounters(handles_->memory, s);
  return s;
}

}  // namespace repmon::sim
