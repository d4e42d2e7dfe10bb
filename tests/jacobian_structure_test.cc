// The Jacobian's band from the diagram's structure (engine/jacobian_structure.cc) and the band
// linear solver it enables: a chain of first-order lags against its closed form and against the
// dense solver, with the default tolerances.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "engine/compiler.h"
#include "engine/jacobian_structure.h"
#include "tests/lag_chain.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

// x1' = 1 - x1, x_k' = x_{k-1} - x_k, x(0) = 0: one Sum and one Integrator per stage, in
// declaration order, so the states are ordered along the chain. `linear_solver` goes into the
// settings; the Scope records the first, the tenth and the last stage.
std::string Chain(int n, const std::string& linear_solver) {
  std::ostringstream s;
  s << "wiresim: 1\nsimulation: {stop_time: 5";
  if (!linear_solver.empty()) s << ", linear_solver: " << linear_solver;
  s << "}\nblocks:\n  one: {type: Constant, value: 1}\n";
  for (int k = 1; k <= n; ++k)
    s << "  s" << k << ": {type: Sum, signs: \"+-\"}\n  x" << k << ": {type: Integrator}\n";
  s << "  scope: {type: Scope, inputs: [a, b, c]}\nconnections:\n  - one -> s1.in1\n";
  for (int k = 1; k <= n; ++k) {
    s << "  - s" << k << " -> x" << k << "\n  - x" << k << " -> s" << k << ".in2";
    if (k < n) s << ", s" << k + 1 << ".in1";
    if (k == 1) s << ", scope.a";
    if (k == 10) s << ", scope.b";
    if (k == n) s << ", scope.c";
    s << "\n";
  }
  return s.str();
}

double Stage(int k, double t) { return testing::LagChainStage(k, t); }

TEST(JacobianStructure, ChainIsLowerBidiagonal) {
  const std::string dir = testing::TempDir();
  const std::string path = dir + "/chain.yaml";
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs(Chain(50, "").c_str(), f);
  std::fclose(f);
  auto cd = CompileDiagramFile(path);
  const JacobianBand band = ComputeJacobianBand(*cd);
  ASSERT_TRUE(band.known);
  EXPECT_EQ(band.lower, 1);
  EXPECT_EQ(band.upper, 0);
}

// 300 stages: auto picks the band solver (300 > 200 states, band 2); its solution matches the
// closed form to 1e-5 (rel_tol 1e-6, abs_tol 1e-8 by default) and the dense solver's to 1e-6,
// with a Jacobian of 2 right-hand sides instead of 300, so far fewer evaluations in all.
TEST(JacobianStructure, BandSolverMatchesDenseAndClosedForm) {
  const int n = 300;
  const testing::RunResult band = testing::RunYaml(Chain(n, ""));
  const testing::RunResult dense = testing::RunYaml(Chain(n, "dense"));
  ASSERT_EQ(band.exit_status, 0) << band.error;
  ASSERT_EQ(dense.exit_status, 0) << dense.error;
  const testing::ScopeData& b = testing::Scope(band);
  const testing::ScopeData& d = testing::Scope(dense);
  for (double t : {0.5, 1.0, 2.0, 5.0}) {
    EXPECT_NEAR(b.At("a", t), Stage(1, t), 1e-5) << t;
    EXPECT_NEAR(b.At("b", t), Stage(10, t), 1e-5) << t;
    EXPECT_NEAR(b.At("c", t), Stage(n, t), 1e-5) << t;
    for (const char* c : {"a", "b", "c"}) EXPECT_NEAR(b.At(c, t), d.At(c, t), 1e-6) << c << t;
  }
  EXPECT_LT(band.rhs_evaluations * 5, dense.rhs_evaluations);
}

TEST(JacobianStructure, BadLinearSolverIsALocatedError) {
  const std::string e = testing::CompileError(Chain(2, "sparse-ish"));
  EXPECT_NE(e.find("linear_solver must be 'auto', 'dense', 'band' or 'sparse'"), std::string::npos)
      << e;
  EXPECT_NE(e.find("test.yaml:2:"), std::string::npos) << e;
}

}  // namespace
}  // namespace wiresim
