// Tests of the discrete blocks of blocks.md version 2 (blocks/discrete_linear.cc,
// blocks/discrete_control.cc, Memory in blocks/discrete.cc), against recursions computed here
// and, for the sampled-data loops, against the exact discretisation of the continuous plant
// (matrix exponential): what a ZeroOrderHold and a continuous plant give at the sample
// instants is what the discrete blocks must give.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "engine/value.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunResult;
using testing::RunYaml;
using testing::ScopeData;

std::string Yaml(const Eigen::MatrixXd& m) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    s += (i ? ", [" : "[");
    for (Eigen::Index j = 0; j < m.cols(); ++j) s += (j ? ", " : "") + FormatDouble(m(i, j));
    s += "]";
  }
  return s + "]";
}

// Values of `column` at the grid rows that are sample hits k*T (T a multiple of the grid).
std::vector<double> AtHits(const ScopeData& s, const std::string& column, int rows_per_hit) {
  std::vector<double> all = s.Column(column), hits;
  for (size_t i = 0; i < all.size(); i += rows_per_hit) hits.push_back(all[i]);
  return hits;
}

TEST(DiscreteV2Test, DiscreteStateSpaceIsTheExactDiscretisationOfAZohPlant) {
  // x' = A x + B u, u = sin(1.3 t) held every T = 0.1: x(k+1) = Ad x(k) + Bd u(kT), with
  // [Ad Bd; 0 1] = expm([A B; 0 0] T).
  const double T = 0.1;
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, -2, -0.5;
  B << 0, 1;
  C << 1, 0;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(3, 3);
  M.topLeftCorner(2, 2) = A * T;
  M.topRightCorner(2, 1) = B * T;
  const Eigen::MatrixXd E = M.exp();
  const Eigen::MatrixXd Ad = E.topLeftCorner(2, 2), Bd = E.topRightCorner(2, 1);
  // The continuous plant is the solver's: within 2e-5 (its global error) at the default
  // tolerances, within 1e-8 at rel_tol 1e-10. The discrete block is exact in both.
  const std::vector<std::pair<std::string, double>> cases = {
      {"", 2e-5}, {", rel_tol: 1e-10, abs_tol: 1e-12", 1e-8}};
  for (const auto& [settings, plant_tol] : cases) {
    RunResult r = RunYaml("wiresim: 1\nsimulation: {stop_time: 5" + settings +
                          "}\nblocks:\n"
                          "  u: {type: Sine, frequency: 1.3}\n"
                          "  zoh: {type: ZeroOrderHold, sample_time: 0.1}\n"
                          "  plant: {type: StateSpace, A: " +
                          Yaml(A) + ", B: " + Yaml(B) + ", C: " + Yaml(C) +
                          ", D: 0}\n"
                          "  dss: {type: DiscreteStateSpace, A: " +
                          Yaml(Ad) + ", B: " + Yaml(Bd) + ", C: " + Yaml(C) +
                          ", D: 0, sample_time: 0.1}\n"
                          "  scope: {type: Scope, inputs: [plant, dss]}\n"
                          "connections:\n  - u -> zoh, dss\n  - zoh -> plant\n"
                          "  - plant -> scope.plant\n  - dss -> scope.dss\n");
    ASSERT_EQ(r.exit_status, 0) << r.error;
    const ScopeData& s = testing::Scope(r);
    std::vector<double> plant = AtHits(s, "plant", 10), dss = AtHits(s, "dss", 10);
    ASSERT_EQ(dss.size(), 51u);
    Eigen::Vector2d x = Eigen::Vector2d::Zero();
    for (size_t k = 0; k < dss.size(); ++k) {
      const double y = (C * x)(0);
      EXPECT_NEAR(dss[k], y, 1e-12) << "k = " << k;        // the same recursion
      EXPECT_NEAR(plant[k], y, plant_tol) << "k = " << k;  // the continuous plant
      x = Ad * x + Bd * std::sin(1.3 * k * T);
    }
    // Between hits the output is held.
    std::vector<double> all = s.Column("dss");
    for (size_t i = 0; i + 1 < all.size(); ++i) {
      if (i % 10 != 9) {
        EXPECT_EQ(all[i + 1], all[i - i % 10]) << "row " << i + 1;
      }
    }
  }
}

TEST(DiscreteV2Test, DiscreteTransferFcnWithAndWithoutFeedthrough) {
  // H1 = (0.5 z^2 + 0.2 z + 0.1) / (z^2 - 1.2 z + 0.5): feedthrough; H2 = 1 / (z - 0.8): a
  // delay. Input sin(t) sampled every 0.2 s (every 20th row of the 0.01 s grid is a hit).
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 8}
blocks:
  u: {type: Sine}
  h1: {type: DiscreteTransferFcn, num: [0.5, 0.2, 0.1], den: [1, -1.2, 0.5], sample_time: 0.2}
  h2: {type: DiscreteTransferFcn, num: [2], den: [2, -1.6], sample_time: 0.2}
  scope: {type: Scope, inputs: [h1, h2]}
connections:
  - u -> h1, h2
  - h1 -> scope.h1
  - h2 -> scope.h2
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = testing::Scope(r);
  std::vector<double> h1 = AtHits(s, "h1", 20), h2 = AtHits(s, "h2", 20);
  ASSERT_EQ(h1.size(), 41u);
  double y1 = 0, y2 = 0, y1m = 0, y1mm = 0, u1 = 0, u2 = 0, y2m = 0, um = 0;
  for (size_t k = 0; k < h1.size(); ++k) {
    const double u = std::sin(0.2 * k);
    y1 = 1.2 * y1m - 0.5 * y1mm + 0.5 * u + 0.2 * u1 + 0.1 * u2;
    y2 = 0.8 * y2m + um;
    EXPECT_NEAR(h1[k], y1, 1e-12) << "k = " << k;
    EXPECT_NEAR(h2[k], y2, 1e-12) << "k = " << k;
    y1mm = y1m;
    y1m = y1;
    u2 = u1;
    u1 = u;
    y2m = y2;
    um = u;
  }
}

// The three methods of the Discrete-Time Integrator on u = sin(t) every T = 0.2, K = 2,
// initial 1, clamped to [-0.5, 1.6].
TEST(DiscreteV2Test, DiscreteIntegratorMethodsAndLimits) {
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 8}
blocks:
  u: {type: Sine}
  fe: {type: DiscreteIntegrator, gain: 2, initial: 1, upper: 1.6, lower: -0.5, sample_time: 0.2}
  be: {type: DiscreteIntegrator, method: backward_euler, gain: 2, initial: 1, upper: 1.6, lower: -0.5, sample_time: 0.2}
  tr: {type: DiscreteIntegrator, method: trapezoidal, gain: 2, initial: 1, upper: 1.6, lower: -0.5, sample_time: 0.2}
  scope: {type: Scope, inputs: [fe, be, tr]}
connections:
  - u -> fe, be, tr
  - fe -> scope.fe
  - be -> scope.be
  - tr -> scope.tr
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = testing::Scope(r);
  std::vector<double> fe = AtHits(s, "fe", 20), be = AtHits(s, "be", 20), tr = AtHits(s, "tr", 20);
  const double kt = 2 * 0.2;
  auto clamp = [](double y) { return std::min(1.6, std::max(-0.5, y)); };
  double yf = 1, yb = 1, yt = 1;
  bool saw_upper = false, saw_lower = false;
  for (size_t k = 0; k < fe.size(); ++k) {
    const double u = std::sin(0.2 * k), u_prev = std::sin(0.2 * (k - 1.0));
    if (k > 0) {
      yf = clamp(yf + kt * u_prev);
      yb = clamp(yb + kt * u);
      yt = clamp(yt + kt * (u + u_prev) / 2);
    }
    EXPECT_NEAR(fe[k], yf, 1e-12) << "k = " << k;
    EXPECT_NEAR(be[k], yb, 1e-12) << "k = " << k;
    EXPECT_NEAR(tr[k], yt, 1e-12) << "k = " << k;
    saw_upper = saw_upper || yf == 1.6;
    saw_lower = saw_lower || yf == -0.5;
  }
  EXPECT_TRUE(saw_upper && saw_lower) << "the test should exercise both limits";
}

// A DiscretePID around 1/(s + 1): the PID's held output is a ZOH input to the plant, so at the
// hits x(k+1) = a x(k) + (1 - a) u(k), a = exp(-T): the loop is a recursion computed here.
TEST(DiscreteV2Test, DiscretePidOnAZohPlantWithClamping) {
  // The plant is the solver's: its global error at the default tolerances is about 3e-6, and
  // the PID multiplies it by P + D N = 4 in u; at rel_tol 1e-10 both agree to 1e-8.
  const std::vector<std::pair<std::string, double>> cases = {
      {"", 3e-5}, {", rel_tol: 1e-10, abs_tol: 1e-12", 1e-8}};
  for (const auto& [settings, tol] : cases) {
    RunResult r = RunYaml("wiresim: 1\nsimulation: {stop_time: 6" + settings + R"(}
blocks:
  ref: {type: Constant, value: 1}
  err: {type: Sum, signs: "+-"}
  pid: {type: DiscretePID, P: 2, I: 3, D: 0.1, N: 20, upper: 1.8, lower: -1, sample_time: 0.05}
  plant: {type: TransferFcn, num: [1], den: [1, 1]}
  scope: {type: Scope, inputs: [y, u]}
connections:
  - ref -> err.in1
  - plant -> err.in2, scope.y
  - err -> pid
  - pid -> plant, scope.u
)");
    ASSERT_EQ(r.exit_status, 0) << r.error;
    const ScopeData& s = testing::Scope(r);
    std::vector<double> y = AtHits(s, "y", 5), u = AtHits(s, "u", 5);
    const double T = 0.05, a = std::exp(-T);
    double x = 0, integral = 0, f = 0;
    bool clamped = false;
    for (size_t k = 0; k < y.size(); ++k) {
      const double e = 1 - x;
      const double d = 20 * (e - f);
      const double v = 2 * e + integral + 0.1 * d;
      const double uk = std::min(1.8, std::max(-1.0, v));
      EXPECT_NEAR(y[k], x, tol) << "k = " << k;
      EXPECT_NEAR(u[k], uk, 4 * tol) << "k = " << k;
      const bool push = (v > 1.8 && 3 * e > 0) || (v < -1 && 3 * e < 0);
      clamped = clamped || push;
      if (!push) integral += T * 3 * e;
      f += T * d;
      x = a * x + (1 - a) * uk;
    }
    EXPECT_TRUE(clamped) << "the test should exercise the anti-windup";
  }
}

TEST(DiscreteV2Test, MemoryDelaysByOneMajorStepAndBreaksLoops) {
  // Fixed steps of 0.01 s, so every grid row is a major step: mem(t) = t - 0.01; and
  // y = 1 + 0.5 mem(y) is no algebraic loop: y_k = 1 + 0.5 y_(k-1), y_0 = 1 (mem starts at 0).
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 1, solver: rk4, step: 0.01}
blocks:
  t: {type: Clock}
  mt: {type: Memory, initial: -7}
  one: {type: Constant, value: 1}
  half: {type: Gain, gain: 0.5}
  sum: {type: Sum}
  my: {type: Memory}
  scope: {type: Scope, inputs: [mt, y]}
connections:
  - t -> mt
  - mt -> scope.mt
  - one -> sum.in1
  - my -> half
  - half -> sum.in2
  - sum -> my, scope.y
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = testing::Scope(r);
  std::vector<double> t = s.Column("time"), mt = s.Column("mt"), y = s.Column("y");
  ASSERT_EQ(t.size(), 101u);
  EXPECT_EQ(mt[0], -7);
  double yk = 1;
  for (size_t i = 0; i < t.size(); ++i) {
    if (i > 0) {
      EXPECT_NEAR(mt[i], t[i - 1], 1e-12) << "t = " << t[i];
    }
    EXPECT_NEAR(y[i], yk, 1e-12) << "t = " << t[i];
    yk = 1 + 0.5 * yk;
  }
}

TEST(DiscreteV2Test, RejectsBadParameters) {
  const std::string head = "wiresim: 1\nblocks:\n  c: {type: Constant, value: 1}\n  p: ";
  const std::string tail = "\n  t: {type: Terminator}\nconnections:\n  - c -> p\n  - p -> t\n";
  EXPECT_NE(testing::CompileError(
                head + "{type: DiscreteIntegrator, method: euler, sample_time: 1}" + tail)
                .find("forward_euler"),
            std::string::npos);
  EXPECT_NE(testing::CompileError(
                head + "{type: DiscreteIntegrator, upper: -1, lower: 1, sample_time: 1}" + tail)
                .find("lower"),
            std::string::npos);
  EXPECT_NE(testing::CompileError(head + "{type: DiscretePID, sample_time: 0}" + tail)
                .find("sample_time"),
            std::string::npos);
  EXPECT_NE(
      testing::CompileError(
          head + "{type: DiscreteTransferFcn, num: [1, 2, 3], den: [1, 2], sample_time: 1}" + tail)
          .find("improper"),
      std::string::npos);
}

}  // namespace
}  // namespace wiresim
