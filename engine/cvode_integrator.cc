#include "engine/cvode_integrator.h"

#include <cstdlib>
#include <limits>
#include <stdexcept>

#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include "engine/colored_jacobian.h"
#include "engine/jacobian_structure.h"
#include "engine/sparse_linear_solver.h"

namespace wiresim {

namespace {
void Check(int flag, const char* what) {
  if (flag < 0)
    throw std::runtime_error(std::string("CVODE: ") + what +
                             " failed: " + CvodeIntegrator::FlagName(flag));
}
// What to do instead of a dense Jacobian too large to allocate.
std::string DenseAdvice(const SimulationSettings& s) {
  if (s.linear_solver == LinearSolverKind::kDense)
    return "; choose linear_solver auto (band or sparse from the diagram's structure), or solver "
           "rk4 or euler";
  return std::string("; the diagram's structure gives no narrow band") +
         (HaveSparseSolver() ? " and is too dense for the sparse solver"
                             : " (and this build has no "
                               "KLU sparse solver)") +
         "; choose solver rk4 or euler";
}

}  // namespace

CvodeIntegrator::CvodeIntegrator(int num_states, int num_roots, const SimulationSettings& s,
                                 RhsFunction f, void* f_user, RootFunction g)
    : n_(num_states), nroots_(num_roots), f_(f), f_user_(f_user), g_(std::move(g)) {
  MakeLinearSolver(s);
  mem_ = CVodeCreate(s.solver == SolverKind::kAdams ? CV_ADAMS : CV_BDF, ctx_);
  if (!y_ || !tmp_ || !a_ || !ls_ || !mem_) throw std::runtime_error("CVODE: out of memory");
  N_VConst(0.0, y_);
  Check(CVodeInit(mem_, RhsTrampoline, 0.0, y_), "CVodeInit");
  Check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
  Check(CVodeSetErrHandlerFn(mem_, ErrorHandler, this), "CVodeSetErrHandlerFn");
  Check(CVodeSStolerances(mem_, s.rel_tol, s.abs_tol), "CVodeSStolerances");
  Check(CVodeSetLinearSolver(mem_, ls_, a_), "CVodeSetLinearSolver");
  if (colored_) Check(CVodeSetJacFn(mem_, SparseJacobian), "CVodeSetJacFn");
  Check(CVodeSetMaxNumSteps(mem_, 100000), "CVodeSetMaxNumSteps");
  Check(CVodeSetMaxErrTestFails(mem_, 20), "CVodeSetMaxErrTestFails");
  Check(CVodeSetMaxConvFails(mem_, 50), "CVodeSetMaxConvFails");
  Check(CVodeSetMaxHnilWarns(mem_, -1), "CVodeSetMaxHnilWarns");
  const double max_step = s.MaxStepLimit();
  if (max_step > 0 && max_step < std::numeric_limits<double>::infinity())
    Check(CVodeSetMaxStep(mem_, max_step), "CVodeSetMaxStep");
  if (nroots_ > 0) {
    Check(CVodeRootInit(mem_, nroots_, RootTrampoline), "CVodeRootInit");
    // A root found right after a restart is a real crossing, not noise.
    Check(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
  }
}

// Dense, or band with the bandwidths of the diagram's structure (engine/jacobian_structure.h):
// CVODE's band difference-quotient Jacobian then costs ml + mu + 1 right-hand sides, not n.
// The checks come before anything is allocated: a throwing constructor runs no destructor.
void CvodeIntegrator::MakeLinearSolver(const SimulationSettings& s) {
  linear_solver_ = ResolveLinearSolver(s, n_);
  if (linear_solver_ == LinearSolverKind::kSparse) return MakeSparseLinearSolver(s);
  if (linear_solver_ == LinearSolverKind::kBand) {
    if (s.jacobian_lower < 0 || s.jacobian_upper < 0)
      throw std::runtime_error(
          "linear_solver band needs the Jacobian's structure, and the diagram's is too dense to "
          "derive; use dense");
    MakeContextAndVectors();
    a_ = y_ ? SUNBandMatrix(n_, s.jacobian_upper, s.jacobian_lower, ctx_) : nullptr;
    ls_ = a_ ? SUNLinSol_Band(y_, a_, ctx_) : nullptr;
    return;
  }
  // The Newton iteration's dense n x n matrix: 100,000 states asked for 80 GB, and SUNDIALS
  // crashed when the allocation failed. Beyond 5,000 states (200 MB) the structure must allow
  // a band or sparse solver, or a fixed-step solver is needed.
  if (n_ > kMaxDenseStates)
    throw std::runtime_error(std::to_string(n_) +
                             " states are too many for bdf and adams "
                             "with the dense linear solver (at most " +
                             std::to_string(kMaxDenseStates) + ": the Jacobian would need " +
                             std::to_string(static_cast<long>(8.0 * n_ * n_ / 1e6)) + " MB)" +
                             DenseAdvice(s));
  MakeContextAndVectors();
  a_ = y_ ? SUNDenseMatrix(n_, n_, ctx_) : nullptr;
  ls_ = a_ ? SUNLinSol_Dense(y_, a_, ctx_) : nullptr;
}

// KLU on the pattern of the diagram's structure, its Jacobian by colored differences: a chain
// or a ring costs 2-3 right-hand sides per Jacobian and O(n) memory, wherever the nonzeros are.
void CvodeIntegrator::MakeSparseLinearSolver(const SimulationSettings& s) {
  if (!HaveSparseSolver())
    throw std::runtime_error(
        "linear_solver sparse needs CVODE's KLU solver, which this build "
        "lacks; use band or dense");
  if (!s.jacobian_pattern || s.jacobian_pattern->n != n_)
    throw std::runtime_error(
        "linear_solver sparse needs the Jacobian's structure, and the diagram's is too dense to "
        "derive; use dense");
  colored_ = std::make_unique<ColoredJacobian>(s.jacobian_pattern);
  MakeContextAndVectors();
  if (y_) MakeSparseSolver(*s.jacobian_pattern, y_, ctx_, &a_, &ls_);
}

int CvodeIntegrator::SparseJacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jac,
                                    void* user, N_Vector /*tmp1*/, N_Vector /*tmp2*/,
                                    N_Vector tmp3) {
  auto* self = static_cast<CvodeIntegrator*>(user);
  double* values = SetSparsePattern(self->colored_->pattern(), jac);
  if (CVodeGetErrWeights(self->mem_, tmp3) < 0) return -1;
  sunrealtype h = 0;
  CVodeGetCurrentStep(self->mem_, &h);
  return self->colored_->Compute(self->f_, self->f_user_, t, N_VGetArrayPointer(y),
                                 N_VGetArrayPointer(fy), N_VGetArrayPointer(tmp3), h, values);
}

long CvodeIntegrator::JacobianRhs() const { return colored_ ? colored_->evaluations() : 0; }

int CvodeIntegrator::jacobian_groups() const { return colored_ ? colored_->groups().count() : 0; }

void CvodeIntegrator::MakeContextAndVectors() {
  if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
  y_ = N_VNew_Serial(n_, ctx_);
  tmp_ = N_VNew_Serial(n_, ctx_);
}

CvodeIntegrator::~CvodeIntegrator() {
  if (mem_) CVodeFree(&mem_);
  if (ls_) SUNLinSolFree(ls_);
  if (a_) SUNMatDestroy(a_);
  if (tmp_) N_VDestroy(tmp_);
  if (y_) N_VDestroy(y_);
  if (ctx_) SUNContext_Free(&ctx_);
}

void CvodeIntegrator::Reset(double t, const double* x) {
  if (initialized_) steps_total_ += Steps();
  double* y = N_VGetArrayPointer(y_);
  for (int i = 0; i < n_; ++i) y[i] = x[i];
  Check(CVodeReInit(mem_, t, y_), "CVodeReInit");
  initialized_ = true;
}

int CvodeIntegrator::Step(double tstop, double* tret) {
  // A stop time is cleared once reached, so it is set again before every step.
  int flag = CVodeSetStopTime(mem_, tstop);
  if (flag < 0) return flag;
  return CVode(mem_, tstop, y_, tret, CV_ONE_STEP);
}

const double* CvodeIntegrator::state() const { return N_VGetArrayPointer(y_); }

void CvodeIntegrator::Interpolate(double t, double* out) {
  Check(CVodeGetDky(mem_, t, 0, tmp_), "CVodeGetDky");
  const double* v = N_VGetArrayPointer(tmp_);
  for (int i = 0; i < n_; ++i) out[i] = v[i];
}

void CvodeIntegrator::RootDirections(int* dirs) {
  Check(CVodeGetRootInfo(mem_, dirs), "CVodeGetRootInfo");
}

std::string CvodeIntegrator::FlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : "unknown";
  std::free(name);  // CVODE returns memory the caller frees
  return s;
}

double CvodeIntegrator::CurrentStepSize() const {
  sunrealtype h = 0;
  CVodeGetCurrentStep(mem_, &h);
  return h;
}

long CvodeIntegrator::Steps() const {
  long n = 0;
  CVodeGetNumSteps(mem_, &n);
  return n;
}

std::string CvodeIntegrator::TakeLastMessage() {
  std::string m = last_message_.empty() ? "" : " (CVODE: " + last_message_ + ")";
  last_message_.clear();
  return m;
}

void CvodeIntegrator::ErrorHandler(int error_code, const char* /*module*/, const char* /*function*/,
                                   char* msg, void* user) {
  // Warnings (error_code > 0) are dropped, as CVodeSetMaxHnilWarns(-1) drops its own.
  if (error_code >= 0 || msg == nullptr) return;
  static_cast<CvodeIntegrator*>(user)->last_message_ = msg;
}

int CvodeIntegrator::RhsTrampoline(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* self = static_cast<CvodeIntegrator*>(user);
  ++self->rhs_calls_;
  return self->f_(self->f_user_, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
}

int CvodeIntegrator::RootTrampoline(sunrealtype t, N_Vector y, sunrealtype* gout, void* user) {
  auto* self = static_cast<CvodeIntegrator*>(user);
  return self->g_(t, N_VGetArrayPointer(y), gout);
}

}  // namespace wiresim
