// Bad input that used to be read forever, echoed, or answered wrongly with exit status 0
// (issue 9, items 9, 11, 12 and 14): each is now a located error. docs/reliability.md lists them.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::CompileError;
using testing::RunCli;
using testing::TempDir;
using testing::Write;

// A diagram whose only block is a Subsystem of `file`.
std::string SubsystemOf(const std::string& file) {
  return "wiresim: 1\nblocks:\n  sub: {type: Subsystem, file: '" + file + "'}\n";
}

// ---- bounded inputs ----

TEST(BoundedInput, DevicesFifosAndDirectoriesAreLocatedErrorsAtTheSubsystem) {
  std::string dir = TempDir();
  ASSERT_EQ(::mkfifo((dir + "/fifo").c_str(), 0644), 0);
  std::filesystem::create_directories(dir + "/folder");
  const std::pair<const char*, const char*> cases[] = {
      {"/dev/zero", "not a regular file"},
      {"/dev/urandom", "not a regular file"},
      {"fifo", "not a regular file"},
      {"folder", "it is a directory"},
  };
  for (const auto& [file, why] : cases) {
    std::string path = Write(dir, "top.yaml", SubsystemOf(file));
    // Before, /dev/zero was read until memory ran out and a FIFO blocked forever.
    auto r = RunCli("check '" + path + "'");
    EXPECT_EQ(r.exit_status, 2) << file;
    EXPECT_EQ(r.err.rfind(path + ":3:32: error: cannot read file '", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
  }
  auto top = RunCli("check /dev/zero");
  EXPECT_EQ(top.exit_status, 2);
  EXPECT_NE(top.err.find("not a regular file"), std::string::npos) << top.err;
}

TEST(BoundedInput, AFileOverTheSizeCapIsRefusedBeforeItIsRead) {
  std::string dir = TempDir();
  std::string big = dir + "/big.yaml";
  Write(dir, "big.yaml", "wiresim: 1\n");
  ASSERT_EQ(::truncate(big.c_str(), (64 << 20) + 1), 0);  // sparse: no disk used
  std::string path = Write(dir, "top.yaml", SubsystemOf("big.yaml"));
  auto r = RunCli("check '" + path + "'");
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_EQ(r.err.rfind(path + ":3:32: error: cannot read file", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("67108865 bytes; a diagram file may have at most 67108864"),
            std::string::npos)
      << r.err;
}

TEST(BoundedInput, ASymlinkLoopSaysWhy) {
  std::string dir = TempDir();
  std::filesystem::create_symlink(dir + "/b.yaml", dir + "/a.yaml");
  std::filesystem::create_symlink(dir + "/a.yaml", dir + "/b.yaml");
  std::string path = Write(dir, "top.yaml", SubsystemOf("a.yaml"));
  auto r = RunCli("check '" + path + "'");
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find(":3:32: error: cannot open file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Too many levels of symbolic links"), std::string::npos) << r.err;
}

// ---- yaml-cpp's messages in wiresim's words ----

TEST(YamlMessages, TabNulAndMergeKeys) {
  EXPECT_EQ(CompileError("wiresim: 1\nblocks:\n\tk: {type: Gain}\n"),
            "test.yaml:3:1: error: a tab in the indentation: YAML indents with spaces only");
  EXPECT_EQ(CompileError(std::string("wiresim: 1\nblocks:\n  k: {type: Gain, gain: \"1") + '\0' +
                         "2\"}\n"),
            "test.yaml:3:27: error: the file holds a NUL byte: not a text file (a binary file, "
            "or UTF-16?)");
  EXPECT_EQ(CompileError("wiresim: 1\nblocks:\n  k: {<<: {type: Gain}, gain: 2}\n"),
            "test.yaml:3:7: error: merge keys ('<<') are not supported: write the keys out in "
            "full");
}

// ---- wrong or unclear answers ----

std::string GainOf(const std::string& gain) {
  return "wiresim: 1\nblocks:\n  c: {type: Constant, value: 1}\n  k: {type: Gain, gain: " + gain +
         "}\n  t: {type: Terminator}\nconnections: [c -> k, k -> t]\n";
}

TEST(WrongAnswers, CommaSeparatedExpressionsAreAnError) {
  // muparser read "1, 2" as two expressions and gave the last, 2.
  std::string err = CompileError(GainOf("\"1, 2\""));
  EXPECT_NE(err.find("test.yaml:4:27: error: block 'k': parameter 'gain': '1, 2' is 2 expressions "
                     "separated by commas"),
            std::string::npos)
      << err;
  EXPECT_EQ(CompileError(GainOf("\"max(1, 2)\"")), "");  // commas of a call are fine
  std::string fcn = CompileError(
      "wiresim: 1\nblocks:\n  c: {type: Constant, value: 1}\n  f: {type: Fcn, expr: \"u, 2*u\"}\n"
      "  t: {type: Terminator}\nconnections: [c -> f, f -> t]\n");
  EXPECT_NE(fcn.find("separated by commas"), std::string::npos) << fcn;
}

TEST(WrongAnswers, OnlyPiAndEAreConstants) {
  // muparser's _pi was 3.141592653589.
  for (const char* name : {"_pi", "_e"}) {
    std::string err = CompileError(GainOf(name));
    EXPECT_NE(err.find(std::string("undefined name '") + name + "'"), std::string::npos) << err;
    EXPECT_NE(err.find("the constants are pi and e"), std::string::npos) << err;
  }
  EXPECT_EQ(CompileError(GainOf("pi")), "");
  EXPECT_EQ(CompileError(GainOf("e")), "");
}

TEST(WrongAnswers, AScopeInputNamedTimeIsAnError) {
  std::string err = CompileError(
      "wiresim: 1\nblocks:\n  c: {type: Constant, value: 1}\n  scope: {type: Scope, inputs: "
      "[time]}\nconnections: [c -> scope.time]\n");
  EXPECT_NE(err.find("'time' is the name of the CSV's first column"), std::string::npos) << err;
}

TEST(WrongAnswers, AnEmptyNumeratorIsAnError) {
  std::string err = CompileError(
      "wiresim: 1\nblocks:\n  c: {type: Constant, value: 1}\n  g: {type: TransferFcn, num: [], "
      "den: [1, 1]}\n  t: {type: Terminator}\nconnections: [c -> g, g -> t]\n");
  EXPECT_NE(err.find("the numerator has no coefficients"), std::string::npos) << err;
}

TEST(WrongAnswers, UniformNoiseWhoseRangeOverflowsIsAnError) {
  std::string err = CompileError(
      "wiresim: 1\nblocks:\n  n: {type: UniformNoise, minimum: -1e308, maximum: 1e308}\n"
      "  t: {type: Terminator}\nconnections: [n -> t]\n");
  EXPECT_NE(err.find("overflows a double"), std::string::npos) << err;
}

TEST(WrongAnswers, ScopeNamesEqualUpToCaseAreAnError) {
  testing::RunResult r = testing::RunYaml(
      "wiresim: 1\nsimulation: {stop_time: 0.1}\nblocks:\n  c: {type: Constant, value: 1}\n"
      "  Scope: {type: Scope, inputs: [c]}\n  scope: {type: Scope, inputs: [c]}\n"
      "connections:\n  - c -> Scope.c, scope.c\n");
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.error.find("differ only in case"), std::string::npos) << r.error;
  // `check` refuses them too (it used to pass a diagram that `run` refused).
  std::string dir = TempDir();
  std::string path = Write(dir, "case.yaml",
                           "wiresim: 1\nblocks:\n  c: {type: Constant, value: 1}\n"
                           "  Scope: {type: Scope, inputs: [c]}\n  scope: {type: Scope, inputs: "
                           "[c]}\nconnections:\n  - c -> Scope.c, scope.c\n");
  auto c = RunCli("check '" + path + "'");
  EXPECT_EQ(c.exit_status, 2) << c.out;
  EXPECT_NE(c.err.find(path + ":5:3: error: Scopes 'Scope' and 'scope'"), std::string::npos)
      << c.err;
}

TEST(WrongAnswers, CommandLineSettingsAreCheckedLikeTheFiles) {
  std::string dir = TempDir();
  std::string path = Write(dir, "d.yaml", GainOf("2"));
  const std::pair<const char*, const char*> cases[] = {
      {"--stop-time inf", "infinity is written .inf"},
      {"--stop-time .inf", "infinite"},
      {"--rel-tol .inf", "infinite"},
      {"--abs-tol 1e-320", "must be at least 2.2e-308"},
      {"--stop-time ''", "--stop-time needs a value"},
      {"--output-interval 0", "must be positive"},
      {"--max-step -1", "must be positive"},
      {"--start-time 20", "must be after start_time"},
  };
  for (const auto& [args, message] : cases) {
    auto r = RunCli("run -q '" + path + "' -o '" + dir + "/out' " + args);
    EXPECT_EQ(r.exit_status, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
  }
}

TEST(WrongAnswers, NewRunOptionsTakeEffect) {
  std::string dir = TempDir();
  std::string path = Write(dir, "ramp.yaml", R"(wiresim: 1
blocks:
  c: {type: Constant, value: 1}
  x: {type: Integrator}
  scope: {type: Scope, inputs: [x]}
connections: [c -> x, x -> scope.x]
)");
  auto r = RunCli("run -q '" + path + "' -o '" + dir +
                  "/out' --start-time 1 --stop-time 2 --output-interval 0.25 --max-step .inf");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  testing::ScopeData d = testing::ReadCsv(dir + "/out/scope.csv");
  ASSERT_EQ(d.rows.size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(d.rows[i][0], 1 + 0.25 * i);
    EXPECT_NEAR(d.rows[i][1], 0.25 * i, 1e-9);  // x(1) = 0: the integral starts at start_time
  }
}

// ---- non-finite block outputs (issue 9, item 10) ----

// sqrt(1 - t) is NaN from t = 1 on; a Gain passes it on to the Scope. Rows every 0.01 s.
constexpr const char* kSqrtOfNegative = R"(wiresim: 1
simulation: {stop_time: 2}
blocks:
  r: {type: Ramp}
  f: {type: Fcn, expr: 'sqrt(1 - u)'}
  g: {type: Gain, gain: 2}
  scope: {type: Scope, inputs: [y]}
connections:
  - r -> f
  - f -> g
  - g -> scope.y
)";

TEST(NonFiniteOutputs, NaNFailsTheRunNamingTheBlockPortAndTimeAndKeepsTheRows) {
  std::string dir = TempDir();
  std::string path = Write(dir, "nan.yaml", kSqrtOfNegative);
  auto r = RunCli("run -q '" + path + "' -o '" + dir + "/out'");
  EXPECT_EQ(r.exit_status, 1) << r.err;
  // The first output time past t = 1 (the ramp is exactly 1 - 0 at t = 1: sqrt(0) = 0).
  EXPECT_NE(r.err.find("simulation failed at t = 1.01"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("block 'f' (Fcn): output 'out' is NaN"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("it reaches 'scope.y' through 'g'"), std::string::npos) << r.err;
  testing::ScopeData d = testing::ReadCsv(dir + "/out/scope.csv");
  ASSERT_EQ(d.rows.size(), 101u);  // t = 0, 0.01, ..., 1, all finite
  EXPECT_DOUBLE_EQ(d.rows.back()[0], 1.0);
  for (const auto& row : d.rows) EXPECT_TRUE(std::isfinite(row[1])) << row[0];
  EXPECT_NEAR(d.rows[50][1], 2 * std::sqrt(0.5), 1e-12);
}

TEST(NonFiniteOutputs, DivisionByZeroInAProductFailsTheRunAtTheStep) {
  std::string dir = TempDir();
  std::string path = Write(dir, "div.yaml", R"(wiresim: 1
simulation: {stop_time: 1}
blocks:
  one: {type: Constant, value: 1}
  d: {type: Step, time: 0.5, before: 1, after: 0}
  q: {type: Product, ops: '*/'}
  scope: {type: Scope, inputs: [q]}
connections:
  - one -> q.in1
  - d -> q.in2
  - q -> scope.q
)");
  auto r = RunCli("run -q '" + path + "' -o '" + dir + "/out'");
  EXPECT_EQ(r.exit_status, 1) << r.err;
  EXPECT_NE(r.err.find("simulation failed at t = 0.5:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("block 'q' (Product): output 'out' is +inf (it reaches 'scope.q')"),
            std::string::npos)
      << r.err;
  testing::ScopeData d = testing::ReadCsv(dir + "/out/scope.csv");
  ASSERT_EQ(d.rows.size(), 50u);  // t = 0 ... 0.49
  EXPECT_EQ(d.rows.back()[1], 1.0);
}

// ---- linearize limits (issue 9, item 9) ----

std::string IntegratorOfStates(int n) {
  std::string init;
  for (int i = 0; i < n; ++i) init += (i ? ", 0" : "0");
  return "wiresim: 1\nblocks:\n  u: {type: Inport}\n  x: {type: Integrator, initial: [" + init +
         "]}\n  y: {type: Outport}\nconnections:\n  - u -> x\n  - x -> y\n";
}

TEST(LinearizeLimits, TooManyStatesAreRefusedBeforeAllocating) {
  std::string dir = TempDir();
  std::string path = Write(dir, "big.yaml", IntegratorOfStates(2001));
  auto r = RunCli("linearize '" + path + "'");
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("cannot linearize: 2001 states are too many (at most 2000"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(LinearizeLimits, TransferFunctionsOfManyStatesAreRefused) {
  std::string dir = TempDir();
  std::string path = Write(dir, "tf.yaml", IntegratorOfStates(61));
  auto r = RunCli("linearize --tf '" + path + "'");
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("--tf takes at most 60 states"), std::string::npos) << r.err;
  // Without --tf the same diagram linearizes.
  r = RunCli("linearize '" + path + "'");
  EXPECT_EQ(r.exit_status, 0) << r.err;
}

TEST(LinearizeLimits, ANonDifferentiableOperatingPointNamesTheState) {
  // x' = sqrt(x) at x = 0: the central difference takes sqrt(-h), NaN.
  std::string dir = TempDir();
  std::string path = Write(dir, "sqrt.yaml", R"(wiresim: 1
blocks:
  x: {type: Integrator}
  f: {type: Fcn, expr: 'sqrt(u)'}
  y: {type: Outport}
connections:
  - x -> f, y
  - f -> x
)");
  auto r = RunCli("linearize '" + path + "'");
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("A(1, 1) is not finite: the diagram is not differentiable in state 'x.x'"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace wiresim
