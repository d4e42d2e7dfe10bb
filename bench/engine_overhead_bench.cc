// Engine overhead: one closed loop (a 4-state linear plant under PID) run through the engine
// against the same right-hand side written by hand, with identical CVODE settings (BDF, dense
// linear solver, rel_tol 1e-6, abs_tol 1e-8, one-step mode to the stop time, the state
// interpolated at every point of a 0.01 s output grid and the loop's output computed there).
//
//   build/engine_overhead_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
//
// The ratio of the two mean times is the engine's overhead; issue 2 asks for under 1.3x.
#include <benchmark/benchmark.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/compiler.h"
#include "engine/simulator.h"

namespace {

// The plant: two masses on springs with damping, force on the first, position of the second.
constexpr double kA[4][4] = {{0, 1, 0, 0}, {-2, -0.5, 1, 0}, {0, 0, 0, 1}, {1, 0, -1, -0.3}};
constexpr double kB[4] = {0, 1, 0, 0};
constexpr double kC[4] = {0, 0, 1, 0};
constexpr double kP = 2, kI = 1, kD = 0.5, kN = 100, kRef = 1;

const char kDiagram[] = R"(wiresim: 1
simulation: {stop_time: 10, output_interval: 0.01, rel_tol: 1e-6, abs_tol: 1e-8}
blocks:
  ref: {type: Constant, value: 1}
  err: {type: Sum, signs: "+-"}
  pid: {type: PID, P: 2, I: 1, D: 0.5, N: 100}
  plant:
    type: StateSpace
    A: [[0, 1, 0, 0], [-2, -0.5, 1, 0], [0, 0, 0, 1], [1, 0, -1, -0.3]]
    B: [[0], [1], [0], [0]]
    C: [[0, 0, 1, 0]]
    D: [[0]]
  sink: {type: Terminator}
connections:
  - ref -> err.in1
  - plant -> err.in2, sink
  - err -> pid
  - pid -> plant
)";

// The same loop by hand. States: plant x[0..3], PID integrator z_i, derivative filter z_d.
int HandRhs(sunrealtype, N_Vector y, N_Vector ydot, void*) {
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

double RunByHand(long* steps) {
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(6, ctx), tmp = N_VNew_Serial(6, ctx);
  N_VConst(0.0, y);
  SUNMatrix a = SUNDenseMatrix(6, 6, ctx);
  SUNLinearSolver ls = SUNLinSol_Dense(y, a, ctx);
  void* mem = CVodeCreate(CV_BDF, ctx);
  CVodeInit(mem, HandRhs, 0.0, y);
  CVodeSStolerances(mem, 1e-6, 1e-8);
  CVodeSetLinearSolver(mem, ls, a);
  CVodeSetMaxNumSteps(mem, 100000);
  double t = 0, checksum = 0;
  long grid = 1;
  while (t < 10) {
    CVodeSetStopTime(mem, 10.0);
    CVode(mem, 10.0, y, &t, CV_ONE_STEP);
    for (; grid <= 1000 && grid * 0.01 <= t; ++grid) {
      CVodeGetDky(mem, grid * 0.01, 0, tmp);
      const double* x = N_VGetArrayPointer(tmp);
      checksum += kC[2] * x[2];
    }
  }
  CVodeGetNumSteps(mem, steps);
  CVodeFree(&mem);
  SUNLinSolFree(ls);
  SUNMatDestroy(a);
  N_VDestroy(tmp);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return checksum;
}

void BM_HandWritten(benchmark::State& state) {
  long steps = 0;
  for (auto _ : state) benchmark::DoNotOptimize(RunByHand(&steps));
  state.counters["steps"] = static_cast<double>(steps);
}

void BM_Engine(benchmark::State& state) {
  std::string path = (std::filesystem::temp_directory_path() / "wiresim_bench_pid.yaml").string();
  std::ofstream(path) << kDiagram;
  auto cd = wiresim::CompileDiagramFile(path);
  wiresim::RunOptions options;
  options.record = false;
  long steps = 0;
  for (auto _ : state) {
    wiresim::Simulator sim(*cd, options);
    steps = sim.Run().steps;
  }
  state.counters["steps"] = static_cast<double>(steps);
  std::filesystem::remove(path);
}

BENCHMARK(BM_HandWritten)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Engine)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
