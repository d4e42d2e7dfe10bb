// Tests of the paper's plant and control law (blocks/twbmr.cc) and of the diagrams that
// reproduce the paper (diagrams/, mapped in diagrams/README.md).
//
// The TWBMR block is checked against an RK4 integration of the coupled pair written here from
// twbmr-model.md (solved by LU, not by the block's Cramer formulas), and its linearisation
// against the A and B printed in twbmr-model.md. The elementary-block plant of Figure 1 is
// checked against the block in open and closed loop. Every diagram must run, and the ones that
// carry a claim (the aggregated SMC settles, the paper's summed SMC and Table 1's PID fall) are
// checked for it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "engine/value.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::CompileError;
using testing::ReadCsv;
using testing::RunCli;
using testing::RunResult;
using testing::RunYaml;
using testing::ScopeData;
using testing::SourceDir;
using testing::TempDir;

constexpr double kPi = 3.14159265358979323846;

using testing::Contains;

// ---- an independent model: the coupled pair of twbmr-model.md ----

struct Params {
  double Mp = 1.13, Mw = 0.03, Ip = 0.0041, Iw = 0.000039, l = 0.07, r = 0.051, km = 0.006123,
         ke = 0.006087, R = 3, g = 9.8, Z = 0;
};

using State = std::array<double, 4>;  // x, xdot, theta, thetadot

// The pair as twbmr-model.md prints it, as a 2x2 linear system in (xdd, thdd) solved by LU.
State Rhs(const Params& p, const State& s, double Va, double F) {
  const double beta = 2 * p.Mw + 2 * p.Iw / (p.r * p.r) + p.Mp;
  const double c = std::cos(s[2]), sn = std::sin(s[2]);
  Eigen::Matrix2d M;
  M << beta, -p.Mp * p.l * c, -p.Mp * p.l * c, p.Ip + p.Mp * p.l * p.l;
  Eigen::Vector2d rhs;
  rhs << -(2 * p.ke * p.km / (p.R * p.r * p.r)) * s[1] + (2 * p.km / (p.R * p.r)) * Va -
             p.Mp * p.l * s[3] * s[3] * sn - F,
      (2 * p.ke * p.km / (p.R * p.r)) * s[1] - (2 * p.km / p.R) * Va + p.Mp * p.g * p.l * sn +
          F * p.Z * c;
  Eigen::Vector2d acc = M.fullPivLu().solve(rhs);
  return {s[1], acc[0], s[3], acc[1]};
}

// Open-loop TWBMR with Va = 2 sin(5t + 0.2), F = 0.4 sin(3t), Z = 0.12 and a nonzero initial
// state: the block, and RK4 of Rhs() with a step of 1e-5 s (its error, ~1e-16, is far below
// the comparison's 1e-8).
TEST(TwbmrTest, BlockMatchesRk4OfTheCoupledPair) {
  const State s0 = {0.1, -0.2, 0.08, 0.5};
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 0.5, rel_tol: 1e-12, abs_tol: 1e-14, output_interval: 0.01}
blocks:
  Va: {type: Sine, amplitude: 2, frequency: 5, phase: 0.2}
  F: {type: Sine, amplitude: 0.4, frequency: 3}
  robot: {type: TWBMR, Z: 0.12, initial: [0.1, -0.2, 0.08, 0.5]}
  scope: {type: Scope, inputs: [x, xdot, theta, thetadot]}
connections:
  - Va -> robot.Va
  - F -> robot.F
  - robot.x -> scope.x
  - robot.xdot -> scope.xdot
  - robot.theta -> scope.theta
  - robot.thetadot -> scope.thetadot
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& sc = r.scopes.at("scope");
  Params p;
  p.Z = 0.12;
  auto inputs = [](double t) {
    return std::array<double, 2>{2 * std::sin(5 * t + 0.2), 0.4 * std::sin(3 * t)};
  };
  auto f = [&](double t, const State& s) {
    auto u = inputs(t);
    return Rhs(p, s, u[0], u[1]);
  };
  State s = s0;
  double t = 0;
  const double h = 1e-5;
  const char* names[] = {"x", "xdot", "theta", "thetadot"};
  size_t row = 0;
  std::vector<double> times = sc.Column("time");
  ASSERT_EQ(times.size(), 51u);
  double worst = 0;
  for (int step = 0; step <= 50000; ++step) {
    if (row < times.size() && std::abs(t - times[row]) < h / 2) {
      for (int i = 0; i < 4; ++i) {
        double got = sc.rows[row][static_cast<size_t>(i) + 1];
        EXPECT_NEAR(got, s[static_cast<size_t>(i)], 1e-8 * (1 + std::abs(s[i])))
            << names[i] << " at t = " << t;
        worst = std::max(worst, std::abs(got - s[static_cast<size_t>(i)]));
      }
      ++row;
    }
    auto add = [](const State& a, const State& b, double k) {
      State c;
      for (size_t i = 0; i < 4; ++i) c[i] = a[i] + k * b[i];
      return c;
    };
    State k1 = f(t, s), k2 = f(t + h / 2, add(s, k1, h / 2)), k3 = f(t + h / 2, add(s, k2, h / 2)),
          k4 = f(t + h, add(s, k3, h));
    for (size_t i = 0; i < 4; ++i) s[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    t = (step + 1) * h;
  }
  EXPECT_EQ(row, times.size());
  // The run must actually leave the linear range, or the test would not check the nonlinearity.
  EXPECT_GT(std::abs(sc.At("theta", 0.5)), 0.3);
}

// One RK4 step of length h from x0 with constant Va: (x(h) - x0)/h = f(x0) + (h/2) J f + ...,
// with h = 1e-7 the derivative at x0 to about 1e-5 relative.
State DerivativeByShortRun(const State& x0, double Va) {
  const double h = 1e-7;
  // Built with a stream: GCC 12's -Wrestrict misfires on long chains of string operator+.
  std::ostringstream yaml;
  yaml << "wiresim: 1\n"
       << "simulation: {solver: rk4, step: 1e-7, stop_time: 1e-7, output_interval: 1e-7}\n"
       << "blocks:\n"
       << "  Va: {type: Constant, value: " << FormatDouble(Va) << "}\n"
       << "  robot: {type: TWBMR, initial: [" << FormatDouble(x0[0]) << ", " << FormatDouble(x0[1])
       << ", " << FormatDouble(x0[2]) << ", " << FormatDouble(x0[3]) << "]}\n"
       << "  scope: {type: Scope, inputs: [x, xdot, theta, thetadot]}\n"
       << "connections:\n"
       << "  - Va -> robot.Va\n"
       << "  - robot.x -> scope.x\n"
       << "  - robot.xdot -> scope.xdot\n"
       << "  - robot.theta -> scope.theta\n"
       << "  - robot.thetadot -> scope.thetadot\n";
  RunResult r = RunYaml(yaml.str());
  EXPECT_EQ(r.exit_status, 0) << r.error;
  State d{};
  const ScopeData& sc = r.scopes.at("scope");
  EXPECT_EQ(sc.rows.size(), 2u);
  if (sc.rows.size() < 2) return d;
  for (size_t i = 0; i < 4; ++i) d[i] = (sc.rows[1][i + 1] - x0[i]) / h;
  return d;
}

// The linear model of twbmr-model.md (equation (3) with A(4,2) corrected), to 4 significant
// digits, by finite differences of the block's dynamics about the upright equilibrium: column
// j of A from a perturbation of state j by 1e-6 (the nonlinear terms are then ~1e-12
// relative), B from Va = 1 at the equilibrium (exactly linear in Va there).
TEST(TwbmrTest, LinearisationMatchesEquation3) {
  const double A[4][4] = {
      {0, 1, 0, 0}, {0, -0.00973125, 11.148054, 0}, {0, 0, 0, 1}, {0, -0.02931862, 171.94055, 0}};
  const double B[4] = {0, 0.08153343, 0, 0.24564642};
  const double eps = 1e-6;
  for (size_t j = 0; j < 4; ++j) {
    State x0{};
    x0[j] = eps;
    State d = DerivativeByShortRun(x0, 0);
    for (size_t i = 0; i < 4; ++i) {
      double got = d[i] / eps;
      // 4 significant digits, and near zero an absolute 1e-4 (the (h/2) J f term of the
      // short run is ~1e-5 there).
      EXPECT_NEAR(got, A[i][j], std::max(1e-4 * std::abs(A[i][j]), 1e-4))
          << "A(" << i + 1 << "," << j + 1 << ")";
    }
  }
  State d = DerivativeByShortRun({0, 0, 0, 0}, 1);
  for (size_t i = 0; i < 4; ++i)
    EXPECT_NEAR(d[i], B[i], std::max(1e-4 * std::abs(B[i]), 1e-7)) << "B(" << i + 1 << ")";
}

TEST(TwbmrTest, BadParameters) {
  auto diagram = [](const std::string& params) {
    return "wiresim: 1\nblocks:\n  robot: {type: TWBMR" + params +
           "}\n  va: {type: Constant, value: 0}\nconnections:\n  - va -> robot.Va\n";
  };
  EXPECT_EQ(CompileError(diagram("")), "");  // F may be left unconnected
  EXPECT_TRUE(Contains(CompileError(diagram(", initial: [0, 0, 0]")), "initial"));
  EXPECT_TRUE(Contains(CompileError(diagram(", r: 0")), "must be positive"));
  EXPECT_TRUE(Contains(CompileError(diagram(", Mp: -1")), "Mp"));
  EXPECT_TRUE(Contains(CompileError(diagram(", Ip: 0, Mw: 0, Iw: 0")), "singular"));
  // Va has no default: leaving it unconnected is an error.
  EXPECT_NE(CompileError("wiresim: 1\nblocks:\n  robot: {type: TWBMR}\n"), "");
}

// ---- SlidingMode ----

// u = ueq - gain*sgn(s) with s = sin(t), ueq = t, gain 2: at every output time away from the
// switching instants (k*pi) the law holds exactly; at t = 0, s is exactly 0 and sgn(0) = 0.
// The Integrator is there only to give the diagram a continuous state: see
// EngineBugModesFrozenWithoutStates below.
TEST(SlidingModeTest, DiscontinuousLaw) {
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 7, output_interval: 0.01}
blocks:
  s: {type: Sine}
  ueq: {type: Clock}
  smc: {type: SlidingMode, gain: 2}
  dummy: {type: Integrator}
  scope: {type: Scope, inputs: [u, dummy]}
connections:
  - s -> smc.s, dummy
  - ueq -> smc.ueq
  - smc -> scope.u
  - dummy -> scope.dummy
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& sc = r.scopes.at("scope");
  EXPECT_EQ(sc.At("u", 0), 0);
  for (const auto& row : sc.rows) {
    double t = row[0];
    if (t == 0 || std::abs(std::sin(t)) < 1e-6) continue;
    double want = t - 2 * (std::sin(t) > 0 ? 1 : -1);
    EXPECT_NEAR(row[1], want, 1e-12) << "t = " << t;
  }
}

// Engine problem (reported, not fixed here: engine/ is not this file's to change). In a
// diagram without continuous states, ZC modes never follow their inputs: the same law without
// the Integrator keeps sgn(sin t) = +1 after t = pi (u = t - 2 at t = 3.5 instead of t + 2),
// and the Sign block of blocks/math.cc does exactly the same (sg stays 1):
//   blocks: {s: {type: Sine}, sg: {type: Sign}, scope: {type: Scope, inputs: [sg]}}
//   connections: [s -> sg, sg -> scope.sg]          # stop_time 7: sg is 1 at t = 3.5
// With any continuous state in the diagram both switch at the located crossings. Fixed in the
// engine: a stateless diagram's dummy state now has its step bounded by the output interval.
TEST(SlidingModeTest, ModesSwitchInADiagramWithoutStates) {
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 7, output_interval: 0.5}
blocks:
  s: {type: Sine}
  ueq: {type: Clock}
  smc: {type: SlidingMode, gain: 2}
  sg: {type: Sign}
  scope: {type: Scope, inputs: [u, sg]}
connections:
  - s -> smc.s, sg
  - ueq -> smc.ueq
  - smc -> scope.u
  - sg -> scope.sg
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_EQ(r.scopes.at("scope").At("sg", 3.5), -1);
  EXPECT_EQ(r.scopes.at("scope").At("u", 3.5), 3.5 + 2);
}

// The switching instant is located: integrating u = -sgn(sin(t + 0.5)) over [0, 4], with one
// switch at t = pi - 0.5, gives -((pi - 0.5) - (4 - (pi - 0.5))) = 5 - 2*pi to the solver's
// tolerance (rel_tol 1e-10; a switch caught only at the next step would be off by twice the
// step length). The phase keeps s(0) away from zero, where sgn(0) = 0 would hold for the whole
// first step (blocks.md). zero_crossing: false evaluates sgn directly.
TEST(SlidingModeTest, SwitchIsLocatedAndZeroCrossingCanBeOff) {
  for (const char* zc : {"true", "false"}) {
    RunResult r = RunYaml(std::string(R"(wiresim: 1
simulation: {stop_time: 4, output_interval: 0.5, rel_tol: 1e-10, abs_tol: 1e-12, max_step: 0.1}
blocks:
  s: {type: Sine, phase: 0.5}
  zero: {type: Constant, value: 0}
  smc: {type: SlidingMode, gain: 1, zero_crossing: )") +
                          zc + R"(}
  int: {type: Integrator}
  scope: {type: Scope, inputs: [y]}
connections:
  - s -> smc.s
  - zero -> smc.ueq
  - smc -> int
  - int -> scope.y
)");
    ASSERT_EQ(r.exit_status, 0) << r.error;
    // Without ZC the solver steps across the switch; its error control keeps it small but the
    // tolerance is looser (1e-4).
    double tol = std::string(zc) == "true" ? 1e-8 : 1e-4;
    EXPECT_NEAR(r.scopes.at("scope").At("y", 4), 5 - 2 * kPi, tol) << "zero_crossing " << zc;
  }
}

// With a boundary layer the law is u = ueq - gain*sat(s/boundary): linear inside |s| < b.
TEST(SlidingModeTest, BoundaryLayer) {
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 7, output_interval: 0.01}
blocks:
  s: {type: Sine}
  ueq: {type: Constant, value: 0.5}
  smc: {type: SlidingMode, gain: 3, boundary: 0.4}
  scope: {type: Scope, inputs: [u]}
connections:
  - s -> smc.s
  - ueq -> smc.ueq
  - smc -> scope.u
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  for (const auto& row : r.scopes.at("scope").rows) {
    double t = row[0];
    double want = 0.5 - 3 * std::clamp(std::sin(t) / 0.4, -1.0, 1.0);
    EXPECT_NEAR(row[1], want, 1e-12) << "t = " << t;
  }
}

// A real sliding motion on sgn, x' = -sgn(x) from x = 1: x reaches 0 at t = 1 and then can
// only chatter. The engine's rule (blocks.md) ends the run as a failure naming the block,
// rather than hanging.
TEST(SlidingModeTest, ChatteringOnSgnFailsCleanly) {
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 3}
blocks:
  zero: {type: Constant, value: 0}
  smc: {type: SlidingMode, gain: 1}
  x: {type: Integrator, initial: 1}
connections:
  - x -> smc.s
  - zero -> smc.ueq
  - smc -> x
)");
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_TRUE(Contains(r.error, "smc")) << r.error;
  EXPECT_NEAR(r.final_time, 1, 1e-6);
  // The same with a boundary layer slides smoothly: x decays inside the layer.
  RunResult b = RunYaml(R"(wiresim: 1
simulation: {stop_time: 3}
blocks:
  zero: {type: Constant, value: 0}
  smc: {type: SlidingMode, gain: 1, boundary: 0.01}
  x: {type: Integrator, initial: 1}
  scope: {type: Scope, inputs: [x]}
connections:
  - x -> smc.s, scope.x
  - zero -> smc.ueq
  - smc -> x
)");
  ASSERT_EQ(b.exit_status, 0) << b.error;
  EXPECT_LT(std::abs(b.scopes.at("scope").At("x", 3)), 1e-6);
}

// SlidingMode fed by itself, u = ueq - gain*sgn(u): with |ueq| < gain no value of sgn is
// consistent (+1 gives u < 0, -1 gives u > 0), and the only solution is Filippov's u = 0 on the
// sliding surface. The block cannot compute that equivalent value from inside the loop: the run
// fails at the start with a message that says why (before, it ran to the end with exit 0 and a
// u that flipped between ueq - gain and ueq + gain at every step). |ueq| > gain has a
// consistent sign and runs; the boundary layer (u = 0.3 - sat(u/0.1)) has the solution
// u = 0.3/11.
std::string SelfFedSlidingMode(double ueq, const std::string& extra) {
  return R"(wiresim: 1
simulation: {stop_time: 1}
blocks:
  ueq: {type: Constant, value: )" +
         std::to_string(ueq) + R"(}
  sm: {type: SlidingMode, gain: 1)" +
         extra + R"(}
  scope: {type: Scope, inputs: [u]}
connections:
  - ueq -> sm.ueq
  - sm -> sm.s, scope.u
)";
}

TEST(SlidingModeTest, FedByItselfWithoutAConsistentSignIsAClearError) {
  RunResult r = RunYaml(SelfFedSlidingMode(0.3, ""));
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_TRUE(Contains(r.error, "block 'sm' (SlidingMode)")) << r.error;
  EXPECT_TRUE(Contains(r.error, "sgn(s) has no consistent value")) << r.error;
  EXPECT_EQ(r.final_time, 0);
  RunResult strong = RunYaml(SelfFedSlidingMode(1.5, ""));  // u = 1.5 - 1 = 0.5 > 0
  ASSERT_EQ(strong.exit_status, 0) << strong.error;
  for (const auto& row : strong.scopes.at("scope").rows) EXPECT_EQ(row[1], 0.5) << row[0];
  RunResult layer = RunYaml(SelfFedSlidingMode(0.3, ", boundary: 0.1"));
  ASSERT_EQ(layer.exit_status, 0) << layer.error;
  for (const auto& row : layer.scopes.at("scope").rows)
    EXPECT_NEAR(row[1], 0.3 / 11, 1e-9) << row[0];
}

TEST(SlidingModeTest, BadParameters) {
  auto diagram = [](const std::string& params) {
    return "wiresim: 1\nblocks:\n  smc: {type: SlidingMode" + params +
           "}\n  c: {type: Constant, value: 0}\nconnections:\n  - c -> smc.s, smc.ueq\n";
  };
  EXPECT_EQ(CompileError(diagram(", gain: 1")), "");
  EXPECT_NE(CompileError(diagram("")), "");  // gain is required
  EXPECT_TRUE(Contains(CompileError(diagram(", gain: 1, boundary: -0.1")), "boundary"));
}

// ---- Figure 1 against the block ----

// Runs tests/diagrams/NAME.yaml with the CLI and returns its scope, whose columns are the
// block's signals (suffix _b) and Figure 1's (suffix _f).
ScopeData RunTestDiagram(const std::string& name) {
  std::string dir = TempDir();
  auto res =
      RunCli("run '" + SourceDir() + "/tests/diagrams/" + name + ".yaml' -o '" + dir + "' --quiet");
  EXPECT_EQ(res.exit_status, 0) << res.err;
  return ReadCsv(dir + "/scope.csv");
}

void ExpectPlantsAgree(const ScopeData& sc, const std::vector<std::string>& signals) {
  ASSERT_GT(sc.rows.size(), 10u);
  for (const std::string& s : signals) {
    std::vector<double> b = sc.Column(s + "_b"), f = sc.Column(s + "_f");
    double worst = 0;
    for (size_t k = 0; k < b.size(); ++k)
      worst = std::max(worst, std::abs(b[k] - f[k]) / (1 + std::abs(b[k])));
    // 1e-8 relative (plus absolute near zero): the two differ only by the solver's error at
    // rel_tol 1e-12 and by Newton's convergence on the algebraic loop.
    EXPECT_LT(worst, 1e-8) << s;
  }
}

// Open loop, with Va and F both nonzero and Z != 0, from a tilt: theta grows past 1.5 rad, so
// the comparison covers the nonlinear terms.
TEST(TwbmrTest, Figure1PlantMatchesBlockOpenLoop) {
  ScopeData sc = RunTestDiagram("twbmr_fig1_open_loop");
  ExpectPlantsAgree(sc, {"x", "xdot", "theta", "thetadot"});
  EXPECT_GT(std::abs(sc.At("theta_b", 0.4)), 1.5);
}

// Closed loop under the PID-LQR, with a step of x_d and a disturbance pulse.
TEST(TwbmrTest, Figure1PlantMatchesBlockClosedLoop) {
  ScopeData sc = RunTestDiagram("twbmr_fig1_closed_loop");
  ExpectPlantsAgree(sc, {"x", "xdot", "theta", "thetadot", "Va"});
  EXPECT_LT(std::abs(sc.At("theta_b", 6)), 0.01);  // it is a closed loop that holds
}

// ---- the paper's diagrams ----

struct DiagramRun {
  int exit_status = 0;
  std::string err;
  std::string dir;
};

DiagramRun RunDiagram(const std::string& file, const std::string& extra = "") {
  DiagramRun d;
  d.dir = TempDir();
  auto res =
      RunCli("run '" + SourceDir() + "/diagrams/" + file + "' -o '" + d.dir + "' --quiet " + extra);
  d.exit_status = res.exit_status;
  d.err = res.err;
  return d;
}

// Every file in diagrams/ runs from the command line with exit status 0, including the
// subsystem files on their own (their Inports read 0) and the ones meant to show a fall
// (a Stop without `fail` ends the run normally).
TEST(TwbmrDiagramsTest, EveryDiagramRuns) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(SourceDir() + "/diagrams")) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    DiagramRun d = RunDiagram(entry.path().filename().string());
    EXPECT_EQ(d.exit_status, 0) << entry.path() << ": " << d.err;
  }
  EXPECT_GE(count, 18);
}

// The last row's time of a CSV: where the run ended.
double FinalTime(const ScopeData& s) { return s.rows.empty() ? -1 : s.rows.back()[0]; }

// Figure 2: the nonlinear plant passes the horizontal and the linear one grows exponentially.
TEST(TwbmrDiagramsTest, Figure2BothModelsFall) {
  DiagramRun d = RunDiagram("fig2_open_loop.yaml");
  ASSERT_EQ(d.exit_status, 0) << d.err;
  ScopeData s = ReadCsv(d.dir + "/scope.csv");
  EXPECT_GT(std::abs(s.At("theta_nonlinear", 0.5)), kPi / 2);
  EXPECT_GT(std::abs(s.At("theta_linear", 0.5)), 10);
  // Early on, in the linear range, the two agree (1 % at 0.1 s, where theta is ~0.1 rad).
  EXPECT_NEAR(s.At("theta_linear", 0.1), s.At("theta_nonlinear", 0.1),
              0.01 * std::abs(s.At("theta_nonlinear", 0.1)));
  EXPECT_NEAR(s.At("theta_fig1", 0.5), s.At("theta_nonlinear", 0.5), 1e-8);
}

// The aggregated-surface SMC: a 1 m step of x_d settles within 10 s: |x - 1| < 0.05 and
// |theta| < 0.01 rad at the end (it ends at 1.0007 m and 5.5e-4 rad).
TEST(TwbmrDiagramsTest, AggregatedSmcSettles) {
  DiagramRun d = RunDiagram("smc_aggregated.yaml");
  ASSERT_EQ(d.exit_status, 0) << d.err;
  ScopeData s = ReadCsv(d.dir + "/scope.csv");
  EXPECT_DOUBLE_EQ(FinalTime(s), 10);
  EXPECT_LT(std::abs(s.At("x", 10) - 1), 0.05);
  EXPECT_LT(std::abs(s.At("theta", 10)), 0.01);
  // S reaches the boundary layer and stays in it (the reaching phase takes about 1.3 s).
  EXPECT_LT(std::abs(s.At("S", 2)), 0.01);
}

// The paper's two laws, summed: diverges from theta(0) = 0.05 and a Stop ends the run long
// before stop_time (at 0.36 s, where the tilt law's input gain is near zero).
TEST(TwbmrDiagramsTest, PaperSurfacesSmcDiverges) {
  DiagramRun d = RunDiagram("smc_paper_surfaces.yaml");
  ASSERT_EQ(d.exit_status, 0) << d.err;
  ScopeData s = ReadCsv(d.dir + "/scope.csv");
  EXPECT_LT(FinalTime(s), 2);
  EXPECT_GT(std::abs(s.rows.back()[4]), 0.5);  // theta, from 0.05
}

// Table 1's PID gains do not stabilize the robot: both ways of running them end at the Stop
// on |theta| > pi/2 well before stop_time (at 1.17 s, 0.17 s after the step of x_d).
TEST(TwbmrDiagramsTest, Table1PidFalls) {
  DiagramRun file = RunDiagram("fig4_pid_lqr_table1.yaml");
  ASSERT_EQ(file.exit_status, 0) << file.err;
  ScopeData s1 = ReadCsv(file.dir + "/loop.scope.csv");
  EXPECT_LT(FinalTime(s1), 2);
  EXPECT_NEAR(std::abs(s1.rows.back()[4]), kPi / 2, 1e-6);

  DiagramRun set = RunDiagram("fig4_pid_lqr.yaml",
                              "--set Kpx=300 --set Kix=50 --set Kdx=20 --set Kp_theta=85.1 "
                              "--set Ki_theta=30.25 --set Kd_theta=10.17");
  ASSERT_EQ(set.exit_status, 0) << set.err;
  ScopeData s2 = ReadCsv(set.dir + "/scope.csv");
  EXPECT_DOUBLE_EQ(FinalTime(s2), FinalTime(s1));
}

// The LQR gains hold: after the step at t = 1 x settles near 1 m (it creeps on a slow
// integral pole, -0.007 rad/s: 0.9958 m at 10 s) with theta back at zero.
TEST(TwbmrDiagramsTest, LqrPidSettles) {
  DiagramRun d = RunDiagram("fig4_pid_lqr.yaml");
  ASSERT_EQ(d.exit_status, 0) << d.err;
  ScopeData s = ReadCsv(d.dir + "/scope.csv");
  EXPECT_DOUBLE_EQ(FinalTime(s), 10);
  EXPECT_LT(std::abs(s.At("x", 10) - 1), 0.02);
  EXPECT_LT(std::abs(s.At("theta", 10)), 0.001);
}

// Figure 5: both controllers in one diagram, both settle.
TEST(TwbmrDiagramsTest, Figure5BothSettle) {
  DiagramRun d = RunDiagram("fig5_nominal.yaml");
  ASSERT_EQ(d.exit_status, 0) << d.err;
  ScopeData s = ReadCsv(d.dir + "/compare.csv");
  EXPECT_DOUBLE_EQ(FinalTime(s), 10);
  for (const char* c : {"smc", "pid"}) {
    EXPECT_LT(std::abs(s.At(std::string("x_") + c, 10) - 1), 0.02) << c;
    EXPECT_LT(std::abs(s.At(std::string("theta_") + c, 10)), 0.01) << c;
  }
}

// Figure 6: V_S = 0.5*S^2 decreases to (numerically) zero; the reaching phase is over by 2 s.
TEST(TwbmrDiagramsTest, Figure6LyapunovDecreases) {
  DiagramRun d = RunDiagram("fig6_lyapunov.yaml");
  ASSERT_EQ(d.exit_status, 0) << d.err;
  ScopeData s = ReadCsv(d.dir + "/lyapunov.csv");
  std::vector<double> v = s.Column("V_S");
  EXPECT_NEAR(v.front(), 0.5 * 8.186 * 8.186, 1e-9);  // S(0) = -a*lambda_s*(0 - 1)
  for (size_t k = 1; k < v.size(); ++k)
    EXPECT_LE(v[k], v[k - 1] + 1e-12) << "at row " << k;  // 1e-12: rounding once S ~ 1e-15
  EXPECT_LT(s.At("V_S", 2), 1e-10);
}

// Figures 7 and 8 with this model: the paper's delay (0.0932 s) and noise (+-0.5 on x and
// theta) make both controllers fall under a 1 m step; a Stop ends every run early. Without the
// step, from a 0.01 rad tilt, the delay is survived by the SMC and not by the PID.
TEST(TwbmrDiagramsTest, Figures7And8FallAndTheRegulationContrast) {
  for (const char* f : {"fig7_delay_smc", "fig7_delay_pid", "fig8_noise_smc", "fig8_noise_pid"}) {
    DiagramRun d = RunDiagram(std::string(f) + ".yaml");
    ASSERT_EQ(d.exit_status, 0) << f << ": " << d.err;
    std::string loop = std::string(f).substr(std::string(f).size() - 3);
    ScopeData s = ReadCsv(d.dir + "/" + loop + ".scope.csv");
    EXPECT_LT(FinalTime(s), 2) << f;
  }
  DiagramRun smc = RunDiagram("fig7_delay_smc.yaml", "--set x_step=0 --set theta0=0.01");
  ASSERT_EQ(smc.exit_status, 0) << smc.err;
  ScopeData ss = ReadCsv(smc.dir + "/smc.scope.csv");
  EXPECT_DOUBLE_EQ(FinalTime(ss), 10);
  EXPECT_LT(std::abs(ss.At("theta", 10)), 1e-3);
  DiagramRun pid = RunDiagram("fig7_delay_pid.yaml", "--set x_step=0 --set theta0=0.01");
  ASSERT_EQ(pid.exit_status, 0) << pid.err;
  EXPECT_LT(FinalTime(ReadCsv(pid.dir + "/pid.scope.csv")), 2);
}

}  // namespace
}  // namespace wiresim
