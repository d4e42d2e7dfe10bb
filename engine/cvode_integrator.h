// A thin RAII owner of one CVODE integrator: context, vector, dense, band or sparse matrix,
// linear solver and the integrator memory are created together and freed together.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "engine/settings.h"

namespace wiresim {

class ColoredJacobian;

class CvodeIntegrator {
 public:
  // f(user, t, x, xdot) and g(t, x, gout) return 0 on success, >0 on a recoverable failure
  // (CVODE retries with a smaller step), <0 on an unrecoverable one. The right-hand side is a
  // plain function pointer: CVODE calls it in its innermost loop.
  using RhsFunction = int (*)(void* user, double t, const double* x, double* xdot);
  using RootFunction = std::function<int(double, const double*, double*)>;

  CvodeIntegrator(int num_states, int num_roots, const SimulationSettings& s, RhsFunction f,
                  void* f_user, RootFunction g);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  // (Re)starts the integration at t from x: after every discontinuity.
  void Reset(double t, const double* x);
  // One internal step towards `tstop`, never past it. Returns CVODE's flag (CV_SUCCESS,
  // CV_TSTOP_RETURN, CV_ROOT_RETURN, or a negative failure).
  int Step(double tstop, double* tret);
  const double* state() const;
  // The interpolated state at t within the last step.
  void Interpolate(double t, double* out);
  void RootDirections(int* dirs);
  static std::string FlagName(int flag);
  double CurrentStepSize() const;
  int num_states() const { return n_; }
  // CVODE's own words about its last failure (" (CVODE: ...)"), or "", and forgets them. Its
  // error handler is routed here, so nothing of its raw banner reaches stderr.
  std::string TakeLastMessage();

  // Totals over every Reset (CVodeReInit resets CVODE's own counters). The right-hand sides
  // are counted as they are called, not from CVODE's counters: CVodeReInit zeroes its count of
  // f but not the linear solver's count of difference-quotient columns (zeroed only at the next
  // CVode call), so a sum of the two over Resets counted those columns twice after a final one.
  long steps() const { return steps_total_ + Steps(); }
  long rhs_evaluations() const { return rhs_calls_ + JacobianRhs(); }
  // The linear solver in use (auto resolved), and for sparse the number of right-hand sides
  // per Jacobian (its column groups); 0 for dense and band.
  LinearSolverKind linear_solver() const { return linear_solver_; }
  int jacobian_groups() const;

 private:
  void MakeLinearSolver(const SimulationSettings& s);
  void MakeSparseLinearSolver(const SimulationSettings& s);
  long JacobianRhs() const;
  static int SparseJacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jac, void* user,
                            N_Vector tmp1, N_Vector tmp2, N_Vector tmp3);
  void MakeContextAndVectors();
  long Steps() const;
  static int RhsTrampoline(sunrealtype t, N_Vector y, N_Vector ydot, void* user);
  static int RootTrampoline(sunrealtype t, N_Vector y, sunrealtype* gout, void* user);
  static void ErrorHandler(int error_code, const char* module, const char* function, char* msg,
                           void* user);

  int n_, nroots_;
  RhsFunction f_;
  void* f_user_;
  RootFunction g_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  N_Vector tmp_ = nullptr;
  SUNMatrix a_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  LinearSolverKind linear_solver_ = LinearSolverKind::kDense;
  std::unique_ptr<ColoredJacobian> colored_;  // sparse only: fills the KLU matrix
  void* mem_ = nullptr;
  bool initialized_ = false;
  long steps_total_ = 0;
  long rhs_calls_ = 0;  // calls of RhsTrampoline (CVODE's f, the Jacobian's columns too)
  std::string last_message_;
};

}  // namespace wiresim
