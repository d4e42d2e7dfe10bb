// The sparse linear solver (KLU) and its Jacobian by colored finite differences
// (engine/jacobian_pattern.cc, engine/colored_jacobian.cc): the pattern against the linearized
// diagram, the coloring's validity, the colored differences against column-by-column ones and
// the analytic Jacobian, whole runs against closed forms (a chain of lags, a ring through a
// matrix exponential, scrambled independent loops), and what `auto` chooses. Default settings.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "engine/colored_jacobian.h"
#include "engine/compiler.h"
#include "engine/jacobian_structure.h"
#include "tests/lag_chain.h"
#include "tests/test_util.h"
#include "tools/analysis/linearize.h"

namespace wiresim {
namespace {

// x0' = 1 - x0 - (ring ? x_{n-1} : 0), x_k' = x_{k-1} - x_k: a Sum and an Integrator per stage,
// declared in order, so the states run along the chain. The Scope records stages 1, n/2 and n.
std::string LagChain(int n, bool ring, const std::string& linear_solver) {
  std::ostringstream s;
  s << "wiresim: 1\nsimulation: {stop_time: 5";
  if (!linear_solver.empty()) s << ", linear_solver: " << linear_solver;
  s << "}\nblocks:\n  one: {type: Constant, value: 1}\n";
  s << "  s1: {type: Sum, signs: \"" << (ring ? "+--" : "+-") << "\"}\n  x1: {type: Integrator}\n";
  for (int k = 2; k <= n; ++k)
    s << "  s" << k << ": {type: Sum, signs: \"+-\"}\n  x" << k << ": {type: Integrator}\n";
  s << "  scope: {type: Scope, inputs: [a, b, c]}\nconnections:\n  - one -> s1.in1\n";
  for (int k = 1; k <= n; ++k) {
    s << "  - s" << k << " -> x" << k << "\n  - x" << k << " -> s" << k << ".in2";
    if (k < n) s << ", s" << k + 1 << ".in1";
    if (k == n && ring) s << ", s1.in3";
    if (k == 1) s << ", scope.a";
    if (k == n / 2) s << ", scope.b";
    if (k == n) s << ", scope.c";
    s << "\n";
  }
  return s.str();
}

// K independent loops a' = 1 - a - b, b' = a - b (two Integrators, two Sums each), their blocks
// declared in a scrambled order, so the states of one loop lie far apart: a Jacobian with 4
// nonzeros per loop and no band. The Scope records a and b of loop 0 and of loop K - 1.
std::string ScrambledLoops(int k, const std::string& linear_solver) {
  std::vector<std::string> blocks;
  for (int i = 0; i < k; ++i) {
    const std::string n = std::to_string(i);
    blocks.push_back("  sa" + n + ": {type: Sum, signs: \"+--\"}");
    blocks.push_back("  a" + n + ": {type: Integrator}");
    blocks.push_back("  sb" + n + ": {type: Sum, signs: \"+-\"}");
    blocks.push_back("  b" + n + ": {type: Integrator}");
  }
  uint64_t seed = 12345;  // Fisher-Yates with a fixed LCG: the same order on every platform
  for (size_t i = blocks.size() - 1; i > 0; --i) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    std::swap(blocks[i], blocks[(seed >> 33) % (i + 1)]);
  }
  std::ostringstream s;
  s << "wiresim: 1\nsimulation: {stop_time: 5";
  if (!linear_solver.empty()) s << ", linear_solver: " << linear_solver;
  s << "}\nblocks:\n  one: {type: Constant, value: 1}\n";
  for (const std::string& b : blocks) s << b << "\n";
  s << "  scope: {type: Scope, inputs: [a, b, c, d]}\nconnections:\n";
  for (int i = 0; i < k; ++i) {
    const std::string n = std::to_string(i);
    s << "  - one -> sa" << n << ".in1\n  - sa" << n << " -> a" << n << "\n  - a" << n << " -> sa"
      << n << ".in2, sb" << n << ".in1"
      << (i == 0       ? ", scope.a"
          : i == k - 1 ? ", scope.c"
                       : "")
      << "\n  - sb" << n << " -> b" << n << "\n  - b" << n << " -> sa" << n << ".in3, sb" << n
      << ".in2"
      << (i == 0       ? ", scope.b"
          : i == k - 1 ? ", scope.d"
                       : "")
      << "\n";
  }
  return s.str();
}

std::unique_ptr<CompiledDiagram> Compile(const std::string& yaml) {
  const std::string path = testing::TempDir() + "/diagram.yaml";
  FILE* f = std::fopen(path.c_str(), "w");
  EXPECT_NE(f, nullptr);
  std::fputs(yaml.c_str(), f);
  std::fclose(f);
  return CompileDiagramFile(path);
}

bool InPattern(const JacobianPattern& p, int i, int j) {
  for (int k = p.col_start[j]; k < p.col_start[j + 1]; ++k)
    if (p.rows[k] == i) return true;
  return false;
}

// No two columns of one group share a row, and every column is in exactly one group.
void ExpectValidColoring(const JacobianPattern& p, const ColumnGroups& g) {
  std::vector<int> group_of_column(p.n, -1), row_owner(p.n, -1);
  for (int c = 0; c < g.count(); ++c)
    for (int q = g.start[c]; q < g.start[c + 1]; ++q) {
      const int j = g.columns[q];
      ASSERT_EQ(group_of_column[j], -1) << "column " << j << " in two groups";
      group_of_column[j] = c;
    }
  for (int j = 0; j < p.n; ++j) ASSERT_GE(group_of_column[j], 0) << "column " << j;
  for (int c = 0; c < g.count(); ++c) {
    std::fill(row_owner.begin(), row_owner.end(), -1);
    for (int q = g.start[c]; q < g.start[c + 1]; ++q) {
      const int j = g.columns[q];
      for (int k = p.col_start[j]; k < p.col_start[j + 1]; ++k) {
        EXPECT_EQ(row_owner[p.rows[k]], -1)
            << "columns " << row_owner[p.rows[k]] << " and " << j << " share row " << p.rows[k];
        row_owner[p.rows[k]] = j;
      }
    }
  }
}

// Every nonzero of the linearized diagram's A (central differences, tools/analysis) lies in
// the pattern; for these linear diagrams the pattern is exactly A's nonzeros.
void ExpectPatternIsLinearizedA(const std::string& yaml) {
  auto cd = Compile(yaml);
  auto p = ComputeJacobianPattern(*cd);
  ASSERT_NE(p, nullptr);
  const analysis::Linearization lin = analysis::LinearizeDiagram(*cd);
  ASSERT_EQ(lin.A.rows(), p->n);
  for (int j = 0; j < p->n; ++j)
    for (int i = 0; i < p->n; ++i)
      EXPECT_EQ(InPattern(*p, i, j), lin.A(i, j) != 0) << i << "," << j << ": " << lin.A(i, j);
}

TEST(SparseJacobian, PatternIsTheLinearizedDiagramsNonzeros) {
  ExpectPatternIsLinearizedA(LagChain(12, false, ""));
  ExpectPatternIsLinearizedA(LagChain(12, true, ""));
  ExpectPatternIsLinearizedA(ScrambledLoops(7, ""));
}

// The pattern through an algebraic loop (y = u - y / 2 solved by Newton) is a superset of A's.
TEST(SparseJacobian, PatternCoversAnAlgebraicLoop) {
  auto cd = Compile(R"(wiresim: 1
blocks:
  one: {type: Constant, value: 1}
  x1: {type: Integrator}
  x2: {type: Integrator}
  s: {type: Sum, signs: "+-"}
  g: {type: Gain, gain: 0.5}
  t: {type: Terminator}
connections:
  - one -> x1
  - x1 -> s.in1
  - s -> g, x2
  - g -> s.in2
  - x2 -> t
)");
  ASSERT_FALSE(cd->loops.empty());
  auto p = ComputeJacobianPattern(*cd);
  ASSERT_NE(p, nullptr);
  const analysis::Linearization lin = analysis::LinearizeDiagram(*cd);
  EXPECT_NEAR(lin.A(1, 0), 2.0 / 3.0, 1e-6);  // x2' = x1 / (1 + 1/2)
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
      if (lin.A(i, j) != 0) {
        EXPECT_TRUE(InPattern(*p, i, j)) << i << "," << j;
      }
}

TEST(SparseJacobian, ColoringIsValidAndSmall) {
  for (const auto& [yaml, most] :
       std::vector<std::pair<std::string, int>>{{LagChain(301, false, ""), 2},
                                                {LagChain(301, true, ""), 3},
                                                {ScrambledLoops(150, ""), 4}}) {
    auto cd = Compile(yaml);
    auto p = ComputeJacobianPattern(*cd);
    ASSERT_NE(p, nullptr);
    const ColumnGroups g = GroupColumns(*p);
    ExpectValidColoring(*p, g);
    EXPECT_LE(g.count(), most) << p->n << " states";
  }
}

// A synthetic f with a random sparse structure (each row reads itself and three random columns,
// nonlinearly): the colored differences equal the column-by-column ones bit for bit (the same
// increments; f_i never reads a column outside its row's pattern) and the analytic Jacobian
// within 1e-6 relative.
struct RandomSparseSystem {
  int n = 400;
  std::vector<std::vector<int>> reads;  // per row: the columns it reads (itself first)
  static int F(void* self, double /*t*/, const double* x, double* f) {
    const auto* s = static_cast<const RandomSparseSystem*>(self);
    for (int i = 0; i < s->n; ++i) {
      double v = -x[i];
      for (size_t q = 1; q < s->reads[i].size(); ++q) v += std::sin(x[s->reads[i][q]] * (q + 1));
      f[i] = v;
    }
    return 0;
  }
  double Dfdx(const double* x, int i, int j) const {
    double d = i == j ? -1 : 0;
    for (size_t q = 1; q < reads[i].size(); ++q)
      if (reads[i][q] == j) d += (q + 1) * std::cos(x[j] * (q + 1));
    return d;
  }
};

TEST(SparseJacobian, ColoredDifferencesMatchDenseDifferencesAndTheAnalyticJacobian) {
  RandomSparseSystem sys;
  uint64_t seed = 7;
  auto next = [&](int m) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<int>((seed >> 33) % static_cast<uint64_t>(m));
  };
  sys.reads.resize(sys.n);
  for (int i = 0; i < sys.n; ++i) {
    sys.reads[i] = {i};
    for (int q = 0; q < 3; ++q) {
      const int j = next(sys.n);
      if (std::find(sys.reads[i].begin(), sys.reads[i].end(), j) == sys.reads[i].end())
        sys.reads[i].push_back(j);
    }
  }
  auto p = std::make_shared<JacobianPattern>();
  p->n = sys.n;
  p->col_start.assign(sys.n + 1, 0);
  for (int j = 0; j < sys.n; ++j) {
    for (int i = 0; i < sys.n; ++i)
      if (std::find(sys.reads[i].begin(), sys.reads[i].end(), j) != sys.reads[i].end())
        p->rows.push_back(i);
    p->col_start[j + 1] = static_cast<int>(p->rows.size());
  }
  ColoredJacobian colored(p);
  ExpectValidColoring(*p, colored.groups());
  EXPECT_LT(colored.groups().count(), 30);  // about 4 x 4 neighbours per column, not 400

  std::vector<double> x(sys.n), fx(sys.n), ewt(sys.n), values(p->nnz());
  for (int i = 0; i < sys.n; ++i) x[i] = 0.1 * next(20) - 0.95;                 // never 0
  for (int i = 0; i < sys.n; ++i) ewt[i] = 1 / (1e-6 * std::abs(x[i]) + 1e-8);  // CVODE's
  RandomSparseSystem::F(&sys, 0, x.data(), fx.data());
  const double h = 1e-3;
  ASSERT_EQ(colored.Compute(&RandomSparseSystem::F, &sys, 0, x.data(), fx.data(), ewt.data(), h,
                            values.data()),
            0);
  EXPECT_EQ(colored.evaluations(), colored.groups().count());

  // One column at a time: a pattern whose every column is its own group.
  ColumnGroups single;
  for (int j = 0; j <= sys.n; ++j) single.start.push_back(j);
  for (int j = 0; j < sys.n; ++j) single.columns.push_back(j);
  std::vector<double> y(x), fy(sys.n);
  const double u = std::numeric_limits<double>::epsilon();
  double sum = 0;
  for (int i = 0; i < sys.n; ++i) sum += (fx[i] * ewt[i]) * (fx[i] * ewt[i]);
  const double min_inc = 1000 * h * u * sys.n * std::sqrt(sum / sys.n);
  for (int j = 0; j < sys.n; ++j) {
    const double inc = std::max(std::sqrt(u) * std::abs(x[j]), min_inc / ewt[j]);
    y[j] = x[j] + inc;
    const double step = y[j] - x[j];
    RandomSparseSystem::F(&sys, 0, y.data(), fy.data());
    y[j] = x[j];
    for (int k = p->col_start[j]; k < p->col_start[j + 1]; ++k) {
      const int i = p->rows[k];
      EXPECT_EQ(values[k], (fy[i] - fx[i]) * (1 / step)) << i << "," << j;
      const double exact = sys.Dfdx(x.data(), i, j);
      EXPECT_NEAR(values[k], exact, 1e-6 * (1 + std::abs(exact))) << i << "," << j;
    }
  }
}

double Stage(int k, double t) { return testing::LagChainStage(k, t); }

TEST(SparseJacobian, SparseChainMatchesClosedFormAndDense) {
  if (!HaveSparseSolver()) GTEST_SKIP() << "no KLU in this build";
  const int n = 300;
  const testing::RunResult sparse = testing::RunYaml(LagChain(n, false, "sparse"));
  const testing::RunResult dense = testing::RunYaml(LagChain(n, false, "dense"));
  ASSERT_EQ(sparse.exit_status, 0) << sparse.error;
  ASSERT_EQ(dense.exit_status, 0) << dense.error;
  const testing::ScopeData& s = testing::Scope(sparse);
  const testing::ScopeData& d = testing::Scope(dense);
  for (double t : {0.5, 1.0, 2.0, 5.0}) {
    EXPECT_NEAR(s.At("a", t), Stage(1, t), 1e-5) << t;
    EXPECT_NEAR(s.At("b", t), Stage(n / 2, t), 1e-5) << t;
    EXPECT_NEAR(s.At("c", t), Stage(n, t), 1e-5) << t;
    for (const char* c : {"a", "b", "c"}) EXPECT_NEAR(s.At(c, t), d.At(c, t), 1e-6) << c << t;
  }
  EXPECT_LT(sparse.rhs_evaluations * 5, dense.rhs_evaluations);
}

// x' = A x + e0 from 0: x(t) = [I 0] exp([[A, e0], [0, 0]] t) [0; 1], by Eigen's matrix
// exponential, an independent computation.
Eigen::VectorXd RingResponse(int n, double t) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 1, n + 1);
  for (int k = 0; k < n; ++k) m(k, k) = -1;
  for (int k = 1; k < n; ++k) m(k, k - 1) = 1;
  m(0, n - 1) = -1;
  m(0, n) = 1;
  const Eigen::MatrixXd e = (m * t).exp();
  return e.col(n).head(n);
}

TEST(SparseJacobian, SparseRingMatchesTheMatrixExponentialAndDense) {
  if (!HaveSparseSolver()) GTEST_SKIP() << "no KLU in this build";
  const int n = 40;  // small: auto would take dense; sparse is asked for
  const testing::RunResult sparse = testing::RunYaml(LagChain(n, true, "sparse"));
  const testing::RunResult dense = testing::RunYaml(LagChain(n, true, "dense"));
  ASSERT_EQ(sparse.exit_status, 0) << sparse.error;
  ASSERT_EQ(dense.exit_status, 0) << dense.error;
  const testing::ScopeData& s = testing::Scope(sparse);
  const testing::ScopeData& d = testing::Scope(dense);
  for (double t : {0.5, 1.0, 2.5, 5.0}) {
    const Eigen::VectorXd x = RingResponse(n, t);
    EXPECT_NEAR(s.At("a", t), x(0), 1e-5) << t;
    EXPECT_NEAR(s.At("b", t), x(n / 2 - 1), 1e-5) << t;
    EXPECT_NEAR(s.At("c", t), x(n - 1), 1e-5) << t;
    for (const char* c : {"a", "b", "c"}) EXPECT_NEAR(s.At(c, t), d.At(c, t), 1e-6) << c << t;
  }
  // 108 vs 184 measured (264 was counted before the count of f became its calls: CVodeReInit
  // left the dense Jacobian's columns of the last segment in CVODE's counter, counted twice).
  EXPECT_LT(sparse.rhs_evaluations * 3, dense.rhs_evaluations * 2);
}

// 150 scrambled loops, 300 states: auto takes sparse (no band); a and b of every loop follow
// a = 1/2 + e^-t (sin t - cos t) / 2, b = 1/2 - e^-t (sin t + cos t) / 2.
TEST(SparseJacobian, ScrambledLoopsUnderAutoMatchClosedFormAndDense) {
  const testing::RunResult autos = testing::RunYaml(ScrambledLoops(150, ""));
  const testing::RunResult dense = testing::RunYaml(ScrambledLoops(150, "dense"));
  ASSERT_EQ(autos.exit_status, 0) << autos.error;
  ASSERT_EQ(dense.exit_status, 0) << dense.error;
  const testing::ScopeData& s = testing::Scope(autos);
  const testing::ScopeData& d = testing::Scope(dense);
  for (double t : {0.5, 1.0, 2.5, 5.0}) {
    const double a = 0.5 + std::exp(-t) * (std::sin(t) - std::cos(t)) / 2;
    const double b = 0.5 - std::exp(-t) * (std::sin(t) + std::cos(t)) / 2;
    EXPECT_NEAR(s.At("a", t), a, 1e-5) << t;
    EXPECT_NEAR(s.At("b", t), b, 1e-5) << t;
    EXPECT_NEAR(s.At("c", t), a, 1e-5) << t;
    EXPECT_NEAR(s.At("d", t), b, 1e-5) << t;
    for (const char* c : {"a", "b", "c", "d"}) EXPECT_NEAR(s.At(c, t), d.At(c, t), 1e-6) << c << t;
  }
  if (HaveSparseSolver()) {
    EXPECT_LT(autos.rhs_evaluations * 5, dense.rhs_evaluations);
  }
}

LinearSolverKind AutoChoice(const std::string& yaml) {
  auto cd = Compile(yaml);
  return ResolveLinearSolver(WithJacobianStructure(cd->settings(), *cd), cd->num_states);
}

TEST(SparseJacobian, AutoChoosesByTheStructure) {
  const LinearSolverKind no_band =
      HaveSparseSolver() ? LinearSolverKind::kSparse : LinearSolverKind::kDense;
  EXPECT_EQ(AutoChoice(LagChain(150, false, "")), LinearSolverKind::kDense);  // <= 200 states
  EXPECT_EQ(AutoChoice(LagChain(150, true, "")), LinearSolverKind::kDense);
  EXPECT_EQ(AutoChoice(LagChain(300, false, "")), LinearSolverKind::kBand);  // band 2
  EXPECT_EQ(AutoChoice(LagChain(300, true, "")), no_band);                   // band 300
  EXPECT_EQ(AutoChoice(ScrambledLoops(150, "")), no_band);
  // An explicit choice stands.
  EXPECT_EQ(AutoChoice(LagChain(300, true, "band")), LinearSolverKind::kBand);
  EXPECT_EQ(AutoChoice(LagChain(300, false, "dense")), LinearSolverKind::kDense);
}

TEST(SparseJacobian, SparseWithoutKluIsALocatedError) {
  const std::string e = testing::CompileError(LagChain(3, false, "sparse"));
  if (HaveSparseSolver()) {
    EXPECT_EQ(e, "");
    return;
  }
  EXPECT_NE(e.find("test.yaml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("linear_solver 'sparse' needs CVODE's KLU solver"), std::string::npos) << e;
}

}  // namespace
}  // namespace wiresim
