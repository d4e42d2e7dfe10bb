#include "bench/hand_loops.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>

namespace wiresim::bench {
namespace {

// ---- pid4: the plant x' = A x + B u, y = C x, under u = PID(1 - y) ----
constexpr double kA[4][4] = {{0, 1, 0, 0}, {-2, -0.5, 1, 0}, {0, 0, 0, 1}, {1, 0, -1, -0.3}};
constexpr double kB[4] = {0, 1, 0, 0};
constexpr double kC[4] = {0, 0, 1, 0};
constexpr double kP = 2, kI = 1, kD = 0.5, kN = 100, kRef = 1;

// States: plant x[0..3], PID integrator x[4], derivative filter x[5].
int Pid4Rhs(sunrealtype, N_Vector y, N_Vector ydot, void*) {
  const double* x = N_VGetArrayPointer(y);
  double* dx = N_VGetArrayPointer(ydot);
  const double out = kC[0] * x[0] + kC[1] * x[1] + kC[2] * x[2] + kC[3] * x[3];
  const double e = kRef - out;
  const double u = kP * e + x[4] + kN * (kD * e - x[5]);
  for (int i = 0; i < 4; ++i)
    dx[i] = kA[i][0] * x[0] + kA[i][1] * x[1] + kA[i][2] * x[2] + kA[i][3] * x[3] + kB[i] * u;
  dx[4] = kI * e;
  dx[5] = kN * (kD * e - x[5]);
  return 0;
}

// ---- twbmr: the robot of docs/twbmr-model.md with the block's default parameters ----
constexpr double kMp = 1.13, kMw = 0.03, kIp = 0.0041, kIw = 0.000039, kL = 0.07, kR = 0.051;
constexpr double kKm = 0.006123, kKe = 0.006087, kRes = 3, kG = 9.8;
constexpr double kBeta = 2 * kMw + 2 * kIw / (kR * kR) + kMp;
constexpr double kJ = kIp + kMp * kL * kL;
// The gains of bench/twbmr_pid_loop.yaml; Ki_theta = 0, so the angle PID has no integrator.
constexpr double kKpx = -14.34822879, kKix = -0.1, kKdx = -29.47769969;
constexpr double kKpt = 1599.989985, kKdt = 123.8586368, kNf = 100, kXd = 1;

// Va from the state: x[0..3] = x, xdot, theta, thetadot; x[4] the position integral
// (Kix int e_x), x[5], x[6] the two derivative filters.
double TwbmrVa(const double* x) {
  const double ex = x[0] - kXd, et = x[2];
  const double dx_out = kKpx * ex + x[4] + kNf * (kKdx * ex - x[5]);
  const double da_out = kKpt * et + kNf * (kKdt * et - x[6]);
  return -dx_out - da_out;
}

int TwbmrRhs(sunrealtype, N_Vector y, N_Vector ydot, void*) {
  const double* x = N_VGetArrayPointer(y);
  double* dx = N_VGetArrayPointer(ydot);
  const double va = TwbmrVa(x);
  const double xd = x[1], th = x[2], thd = x[3];
  const double s = std::sin(th), c = std::cos(th), m = kMp * kL * c;
  const double f1 = -(2 * kKe * kKm / (kRes * kR * kR)) * xd + (2 * kKm / (kRes * kR)) * va -
                    kMp * kL * thd * thd * s;
  const double f2 = (2 * kKe * kKm / (kRes * kR)) * xd - (2 * kKm / kRes) * va + kMp * kG * kL * s;
  const double det = kBeta * kJ - m * m;
  dx[0] = xd;
  dx[1] = (kJ * f1 + m * f2) / det;
  dx[2] = thd;
  dx[3] = (kBeta * f2 + m * f1) / det;
  const double ex = x[0] - kXd, et = x[2];
  dx[4] = kKix * ex;
  dx[5] = kNf * (kKdx * ex - x[5]);
  dx[6] = kNf * (kKdt * et - x[6]);
  return 0;
}

// One run: BDF, dense, one step at a time; `at_grid(t, state)` at each point of the grid.
// The step is bounded by (stop - start)/50 as the engine's default `max_step: auto` bounds it,
// so that both sides take the same steps with the same CVODE settings.
template <class AtGrid>
HandRun Run(CVRhsFn rhs, int n, double stop, double interval, AtGrid at_grid) {
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(n, ctx), tmp = N_VNew_Serial(n, ctx);
  N_VConst(0.0, y);
  SUNMatrix a = SUNDenseMatrix(n, n, ctx);
  SUNLinearSolver ls = SUNLinSol_Dense(y, a, ctx);
  void* mem = CVodeCreate(CV_BDF, ctx);
  CVodeInit(mem, rhs, 0.0, y);
  CVodeSStolerances(mem, 1e-6, 1e-8);
  CVodeSetLinearSolver(mem, ls, a);
  CVodeSetMaxNumSteps(mem, 100000);
  CVodeSetMaxStep(mem, stop / 50);
  at_grid(0.0, N_VGetArrayPointer(y));
  const long points = std::lround(stop / interval);
  double t = 0;
  long grid = 1;
  while (t < stop) {
    CVodeSetStopTime(mem, stop);
    if (CVode(mem, stop, y, &t, CV_ONE_STEP) < 0) break;
    for (; grid <= points && grid * interval <= t; ++grid) {
      CVodeGetDky(mem, grid * interval, 0, tmp);
      at_grid(grid * interval, N_VGetArrayPointer(tmp));
    }
  }
  HandRun out;
  long nfe = 0, nfels = 0;
  CVodeGetNumSteps(mem, &out.steps);
  CVodeGetNumRhsEvals(mem, &nfe);
  CVodeGetNumLinRhsEvals(mem, &nfels);
  out.rhs_evaluations = nfe + nfels;
  CVodeFree(&mem);
  SUNLinSolFree(ls);
  SUNMatDestroy(a);
  N_VDestroy(tmp);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return out;
}

}  // namespace

HandRun RunPid4ByHand() {
  double sum = 0;
  HandRun r = Run(Pid4Rhs, 6, 10.0, 0.01, [&](double, const double* x) { sum += kC[2] * x[2]; });
  r.checksum = sum;
  return r;
}

HandRun RunTwbmrPidByHand(std::FILE* csv) {
  double sum = 0;
  if (csv) std::fputs("time,x,theta,Va\n", csv);
  HandRun r = Run(TwbmrRhs, 7, 5.0, 0.01, [&](double t, const double* x) {
    const double va = TwbmrVa(x);
    sum += x[2];
    if (csv) std::fprintf(csv, "%.17g,%.17g,%.17g,%.17g\n", t, x[0], x[2], va);
  });
  r.checksum = sum;
  return r;
}

}  // namespace wiresim::bench
