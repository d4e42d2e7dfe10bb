// Helpers for the test suites: run a diagram written inline, or the wiresim command line, and
// read back what the Scopes wrote.
#pragma once

#include <map>
#include <string>
#include <vector>

// WIRESIM_TEST_UNDER_ASAN / WIRESIM_TEST_UNDER_TSAN: this test binary is built with that
// sanitizer (GCC says __SANITIZE_ADDRESS__, clang, as in tools/test.sh, says __has_feature).
#if defined(__SANITIZE_ADDRESS__)
#define WIRESIM_TEST_UNDER_ASAN 1
#endif
#if defined(__SANITIZE_THREAD__)
#define WIRESIM_TEST_UNDER_TSAN 1
#endif
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define WIRESIM_TEST_UNDER_ASAN 1
#endif
#if __has_feature(thread_sanitizer)
#define WIRESIM_TEST_UNDER_TSAN 1
#endif
#endif

namespace wiresim::testing {

// Does `text` contain `part`? (error messages in EXPECT_TRUE, with the text streamed after).
inline bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// One Scope's CSV, read back.
struct ScopeData {
  std::vector<std::string> columns;       // "time", then the inputs
  std::vector<std::vector<double>> rows;  // one per output time
  // The column named `name` ("time", "y", "x[2]"); fails the current test if absent.
  std::vector<double> Column(const std::string& name) const;
  // Value of column `name` at the row whose time is nearest `t`.
  double At(const std::string& name, double t) const;
};

struct RunResult {
  int exit_status = 0;                      // as the command line would return it: 0, 1 or 2
  std::string error;                        // the formatted error, if any
  std::map<std::string, ScopeData> scopes;  // by block name ("scope", "plant.scope")
  long steps = 0, rhs_evaluations = 0, events = 0;
  double final_time = 0;
};

// The CSV of scope `name` in `r`; fails the current test (naming the run's error) if absent.
const ScopeData& Scope(const RunResult& r, const std::string& name = "scope");

// Writes `yaml` to a fresh temporary directory as `file_name`, together with `extra_files`
// (name -> text, for subsystems), compiles and runs it in-process with `sets` applied
// ("NAME=VALUE" or "BLOCK.PARAM=VALUE"), and reads back every Scope's CSV.
RunResult RunYaml(const std::string& yaml, const std::vector<std::string>& sets = {},
                  const std::map<std::string, std::string>& extra_files = {},
                  const std::string& file_name = "test.yaml");

// Compiles only; returns the formatted error ("" when it compiles).
std::string CompileError(const std::string& yaml,
                         const std::map<std::string, std::string>& extra_files = {},
                         const std::string& file_name = "test.yaml");

struct CliResult {
  int exit_status = 0;
  std::string out, err;
};
// Runs the built wiresim binary with `args` (a shell-quoted string), in `working_dir` if given.
CliResult RunCli(const std::string& args, const std::string& working_dir = "");

// A fresh empty temporary directory, removed at program exit.
std::string TempDir();
// The repository's root (for diagrams/ and tests/diagrams/).
std::string SourceDir();
// Reads a CSV written by a Scope.
ScopeData ReadCsv(const std::string& path);
// The whole file, byte for byte ("" when it cannot be read).
std::string ReadAll(const std::string& path);
// Writes `text` byte for byte to DIR/NAME and returns that path.
std::string Write(const std::string& dir, const std::string& name, const std::string& text);
// y' = (k u - y) / tau after a unit step at 0 (y = k (1 - exp(-t / tau))), with workspace
// parameters k = 1 and tau = 1 and one Scope `scope` with input y: the sweep tests' diagram.
std::string LagDiagram(double stop_time);
// x' = x^2, x(0) = 1, whose solution x = 1/(1 - t) blows up at t = 1: one Scope `scope` with
// input x. `simulation` is the text of the simulation mapping, e.g. "{stop_time: 2}".
std::string BlowUpDiagram(const std::string& simulation);

}  // namespace wiresim::testing
