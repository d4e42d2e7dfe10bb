// Tests of FromFile (blocks/from_file.cc): interpolation and extrapolation against values
// computed by hand from the table, a run driven by another run's Scope CSV, and every bad input
// located (in the CSV, or at the parameter in the diagram).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunResult;
using testing::RunYaml;
using testing::ScopeData;

// t: 0.5 1 2 2 3 (a jump at 2), a: 1 3 -1 5 4, b: 10 20 30 40 50.
const char* kTable =
    "time,a,b\n"
    "0.5,1,10\n"
    "1,3,20\n"
    "2,-1,30\n"
    "2,5,40\n"
    "3,4,50\n";

// The hand-computed output of column a: interpolation `linear` or zoh, extrapolation hold or
// zero.
double A(double t, bool linear, bool hold) {
  if (t < 0.5) return hold ? 1 : 0;
  if (t > 3) return hold ? 4 : 0;
  if (t < 1) return linear ? 1 + 2 * (t - 0.5) / 0.5 : 1;
  if (t < 2) return linear ? 3 - 4 * (t - 1) : 3;
  if (t < 3) return linear ? 5 - (t - 2) : 5;
  return 4;
}

RunResult RunTable(const std::string& options, const std::string& table = kTable) {
  return RunYaml(
      "wiresim: 1\nsimulation: {stop_time: 4}\nblocks:\n"
      "  f: {type: FromFile, file: data/table.csv" +
          options + "}\n  scope: {type: Scope, inputs: [f]}\nconnections:\n  - f -> scope.f\n",
      {}, {{"data/table.csv", table}});
}

TEST(FromFileTest, InterpolationAndExtrapolation) {
  for (bool linear : {true, false}) {
    for (bool hold : {true, false}) {
      const std::string options = std::string(", columns: [a], interpolation: ") +
                                  (linear ? "linear" : "zoh") +
                                  ", extrapolation: " + (hold ? "hold" : "zero");
      RunResult r = RunTable(options);
      ASSERT_EQ(r.exit_status, 0) << r.error;
      const ScopeData& s = testing::Scope(r);
      std::vector<double> t = s.Column("time"), f = s.Column("f");
      ASSERT_EQ(t.size(), 401u);
      for (size_t i = 0; i < t.size(); ++i) {
        // Rows near a file time are left out where the value jumps there (zoh, the jump at 2,
        // the ends with zero extrapolation): which side a row shows is the grid time's last bit.
        bool near_time = false;
        for (double ft : {0.5, 1.0, 2.0, 3.0}) near_time = near_time || std::abs(t[i] - ft) < 1e-9;
        if (near_time && t[i] != 2 && t[i] != 1 && t[i] != 3 && t[i] != 0.5) continue;
        EXPECT_NEAR(f[i], A(t[i], linear, hold), 1e-12) << options << " t = " << t[i];
      }
    }
  }
}

TEST(FromFileTest, AllColumnsByDefaultAndEveryFileTimeIsAnEvent) {
  // Integrated, the piecewise-linear b gives a piecewise-quadratic integral that is right to
  // the tolerances only if the solver landed on each file time.
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 3}
blocks:
  f: {type: FromFile, file: table.csv}
  d: {type: Demux}
  int: {type: Integrator}
  scope: {type: Scope, inputs: [a, b, ib]}
connections:
  - f -> d
  - d.out1 -> scope.a
  - d.out2 -> int, scope.b
  - int -> scope.ib
)",
                        {}, {{"table.csv", kTable}});
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = testing::Scope(r);
  // int of b: 10 t until 0.5, then the trapezoids 7.5 (0.5..1) and 25 (1..2), then from 2 the
  // segment 40 + 10 (t - 2).
  auto integral_b = [](double t) {
    if (t <= 0.5) return 10 * t;
    if (t <= 1) return 5 + (10 + (10 + 20 * (t - 0.5))) / 2 * (t - 0.5);
    if (t <= 2) return 12.5 + (20 + (20 + 10 * (t - 1))) / 2 * (t - 1);
    return 37.5 + (40 + (40 + 10 * (t - 2))) / 2 * (t - 2);
  };
  std::vector<double> t = s.Column("time"), ib = s.Column("ib");
  for (size_t i = 0; i < t.size(); ++i)
    // The solver's global error at rel_tol 1e-6 (about 1.5e-6 relative here); the jump at
    // t = 2 stepped across instead of landed on would leave up to 10 x (a step) in the integral.
    EXPECT_NEAR(ib[i], integral_b(t[i]), 1e-5 * (1 + integral_b(t[i]))) << "t = " << t[i];
  EXPECT_EQ(s.At("b", 2), 40);  // the second row of the jump holds from its instant
  EXPECT_EQ(s.At("a", 2), 5);
}

TEST(FromFileTest, OneRunDrivesAnother) {
  // A Scope's CSV read back: at the recorded times the values are the recorded ones exactly.
  const std::string dir = testing::TempDir();
  const std::string first =
      "wiresim: 1\nsimulation: {stop_time: 2, output_interval: 0.05}\n"
      "blocks:\n  s: {type: Sine, frequency: 3}\n"
      "  scope: {type: Scope, inputs: [y]}\nconnections:\n  - s -> scope.y\n";
  RunResult a = RunYaml(first);
  ASSERT_EQ(a.exit_status, 0) << a.error;
  std::string csv = "time,y\n";
  for (const auto& row : testing::Scope(a).rows)
    csv += std::to_string(row[0]) + "," + std::to_string(row[1]) + "\n";
  RunResult b = RunYaml(R"(wiresim: 1
simulation: {stop_time: 2, output_interval: 0.05}
blocks:
  f: {type: FromFile, file: scope.csv, columns: [y]}
  scope: {type: Scope, inputs: [y]}
connections:
  - f -> scope.y
)",
                        {}, {{"scope.csv", csv}});
  ASSERT_EQ(b.exit_status, 0) << b.error;
  const ScopeData& sa = testing::Scope(a);
  const ScopeData& sb = testing::Scope(b);
  ASSERT_EQ(sa.rows.size(), sb.rows.size());
  for (size_t i = 0; i < sa.rows.size(); ++i)
    EXPECT_NEAR(sb.rows[i][1], std::stod(std::to_string(sa.rows[i][1])), 1e-12) << "row " << i;
}

TEST(FromFileTest, BadInputIsLocated) {
  struct Case {
    std::string table, options, expected;
  };
  const std::vector<Case> cases = {
      {"time,a\n0,1\n1,x\n", "", "table.csv:3:2: error:"},
      {"time,a\n0,1\n2,3\n1,4\n", "", "table.csv:4:1: error: time goes back"},
      {"time,a\n0,1\n1,2\n1,3\n1,4\n", "", "table.csv:5:1: error: three rows at time 1"},
      {"time,a\n0,1\n1\n", "", "table.csv:3:"},
      {"time,a\n0,1\n", ", columns: [b]",
       "test.yaml:3:54: error: block 'f' (FromFile): parameter 'columns'"},
      {"t,a\n0,1\n", "", "no column 'time'"},
  };
  for (const Case& c : cases) {
    std::string err = testing::CompileError(
        "wiresim: 1\nblocks:\n  f: {type: FromFile, file: data/table.csv" + c.options +
            "}\n  scope: {type: Scope, inputs: [f]}\nconnections:\n  - f -> scope.f\n",
        {{"data/table.csv", c.table}});
    EXPECT_NE(err.find(c.expected), std::string::npos)
        << "expected '" << c.expected << "' in: " << err;
  }
  std::string missing = testing::CompileError(
      "wiresim: 1\nblocks:\n  f: {type: FromFile, file: nowhere.csv}\n"
      "  scope: {type: Scope, inputs: [f]}\nconnections:\n  - f -> scope.f\n");
  EXPECT_NE(missing.find("nowhere.csv"), std::string::npos) << missing;
}

TEST(FromFileTest, ExampleDiagramRunsFromTheCommandLine) {
  const std::string dir = testing::TempDir();
  testing::CliResult cli = testing::RunCli("run " + testing::SourceDir() +
                                           "/diagrams/examples/from_file.yaml -q -o " + dir);
  ASSERT_EQ(cli.exit_status, 0) << cli.err;
  const ScopeData s = testing::ReadCsv(dir + "/scope.csv");
  EXPECT_EQ(s.At("u", 0.5), 2);  // the second row of the jump at 0.5 s holds from its instant
  EXPECT_NEAR(s.At("u", 1.25), 2.2, 1e-12);
  EXPECT_EQ(s.At("u", 6), 0);
  // From 5 s the input is 0: the lag decays as exp(-(t - 5) / 0.4).
  EXPECT_NEAR(s.At("y", 8), s.At("y", 5) * std::exp(-3 / 0.4), 1e-6);
}

}  // namespace
}  // namespace wiresim
