// A PID carries an integrator state only where it needs one (blocks/continuous.cc): with I = 0
// and `initial` = 0 the integrator would stay 0, so the block has the derivative filter's state
// alone. Checked here: the state counts, a loop against its closed form, and a sweep over I
// that crosses 0 (a change of the number of states, so a compile for that run) giving the rows
// of compiling every run.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "engine/compiler.h"
#include "engine/sweep_runner.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunYaml;
using testing::Scope;
using testing::ScopeData;

// x' = u, u = PID(e = -x) with the gains `gains`, from x = 1; a Scope of x.
std::string Loop(const std::string& gains) {
  return "wiresim: 1\n"
         "simulation: {stop_time: 2, output_interval: 0.01, rel_tol: 1e-10, abs_tol: 1e-12}\n"
         "blocks:\n"
         "  plant: {type: Integrator, initial: 1}\n"
         "  neg: {type: Gain, gain: -1}\n"
         "  c: {type: PID, " +
         gains +
         "}\n"
         "  scope: {type: Scope, inputs: [x]}\n"
         "connections:\n"
         "  - plant -> neg, scope.x\n"
         "  - neg -> c\n"
         "  - c -> plant\n";
}

std::vector<std::string> StateNamesOf(const std::string& yaml) {
  const std::string path = testing::TempDir() + "/d.yaml";
  std::ofstream(path) << yaml;
  return CompileDiagramFile(path)->StateNames();
}

TEST(PidStates, AnIntegratorOnlyWhereIOrInitialNeedsOne) {
  using V = std::vector<std::string>;
  EXPECT_EQ(StateNamesOf(Loop("P: 2, D: 0.5, N: 10")), (V{"plant.x", "c.filter"}));
  EXPECT_EQ(StateNamesOf(Loop("P: 2, I: 0, D: 0.5, N: 10, upper: 3, lower: -3")),
            (V{"plant.x", "c.filter"}));
  EXPECT_EQ(StateNamesOf(Loop("P: 2, I: 1, D: 0.5, N: 10")),
            (V{"plant.x", "c.integrator", "c.filter"}));
  // I = 0 with an initial integrator value: a constant the state still carries.
  EXPECT_EQ(StateNamesOf(Loop("P: 2, I: 0, initial: 0.25")),
            (V{"plant.x", "c.integrator", "c.filter"}));
}

// The PD loop's closed form: with z the filter's state, x' = -P x + N (-D x - z),
// z' = N (-D x - z), from (1, 0): the first component of expm(A t) (1, 0).
double PdLoop(double p, double d, double n, double t) {
  Eigen::Matrix2d a;
  a << -p - n * d, -n, -n * d, -n;
  return ((a * t).exp() * Eigen::Vector2d(1, 0))(0);
}

TEST(PidStates, APdLoopWithoutAnIntegratorFollowsItsClosedForm) {
  const testing::RunResult r = RunYaml(Loop("P: 2, I: 0, D: 0.5, N: 10"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  const std::vector<double> t = s.Column("time"), x = s.Column("x");
  double worst = 0;
  for (size_t k = 0; k < t.size(); ++k)
    worst = std::max(worst, std::abs(x[k] - PdLoop(2, 0.5, 10, t[k])));
  EXPECT_LT(worst, 1e-8);  // the solver's error at rel_tol 1e-10 on x of order 1
  // A constant `initial` with I = 0 adds to the control: x' = -P x + 0.25 settles at 0.125.
  const testing::RunResult c = RunYaml(Loop("P: 2, I: 0, initial: 0.25"));
  ASSERT_EQ(c.exit_status, 0) << c.error;
  EXPECT_NEAR(Scope(c).At("x", 2), 0.125 + 0.875 * std::exp(-4.0), 1e-8);
}

// A sweep over I: 1 -> 0.5 re-binds in place; 0.5 -> 0, 0 -> 2, 2 -> 0 change the number of
// states and compile anew. Every run gives the row compiling it alone gives, byte for byte.
TEST(PidStates, ASweepOverICrossingZeroGivesTheRowsOfCompilingEveryRun) {
  const std::string dir = testing::TempDir();
  std::ofstream(dir + "/loop.yaml") << Loop("P: 2, I: 1, D: 0.5, N: 10");
  const std::string path = dir + "/s.yaml";
  std::ofstream(path) << "wiresim_sweep: 1\ndiagram: loop.yaml\ngrid:\n"
                         "  c.I: [1, 0.5, 0, 2, 0]\n"
                         "metrics:\n  x: final(scope.x)\n";
  const SweepFile sweep = LoadSweepFile(path);
  SweepRunner runner(sweep);
  runner.Validate();
  SweepWorker worker;
  for (long i = 0; i < sweep.total_runs(); ++i) {
    const RunResult rebound = runner.Run(i, nullptr, &worker);
    const RunResult compiled = runner.Run(i);
    ASSERT_EQ(rebound.status, RunStatus::kOk) << rebound.message;
    EXPECT_EQ(SummaryRow(sweep, rebound), SummaryRow(sweep, compiled)) << "run " << i;
  }
  ASSERT_TRUE(worker.diagram);
  EXPECT_EQ(worker.diagram->compiles(), 4);  // the first run and the three crossings of 0
  EXPECT_EQ(worker.diagram->rebinds(), 1);   // 1 -> 0.5
  // The last run (I = 0) is the PD loop of the closed form.
  const RunResult last = runner.Run(4, nullptr, &worker);
  ASSERT_TRUE(last.metrics[0].has_value());
  EXPECT_NEAR(*last.metrics[0], PdLoop(2, 0.5, 10, 2), 1e-8);
}

}  // namespace
}  // namespace wiresim
