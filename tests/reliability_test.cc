// Reliability (issue 9): output that is never mixed or destroyed, write errors on stdout,
// signals, disclosure and injection, bounded inputs, and bad input that used to give a wrong or
// unclear answer. docs/reliability.md lists each case with its test here.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tests/spawn_wiresim.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::ReadAll;

using testing::CompileError;
using testing::RunCli;
using testing::TempDir;
using testing::Write;

// Runs a shell script with the wiresim binary as $W (for ulimit and redirections).
testing::CliResult Shell(const std::string& script) {
  std::string dir = TempDir();
  Write(dir, "script.sh", script);
  std::string cmd = "W='" + std::string(WIRESIM_BINARY) + "' sh '" + dir + "/script.sh' >" + dir +
                    "/out 2>" + dir + "/err </dev/null";
  int status = std::system(cmd.c_str());
  testing::CliResult r;
  r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = ReadAll(dir + "/out");
  r.err = ReadAll(dir + "/err");
  return r;
}

// A run of several minutes (1e6 s, output every 1e-3 s), to be stopped by the test.
constexpr const char* kLong = R"(wiresim: 1
simulation: {stop_time: 1e6, output_interval: 1e-3, solver: rk4, step: 1e-3}
blocks:
  s: {type: Sine, frequency: 3}
  scope: {type: Scope, inputs: [s]}
connections:
  - s -> scope.s
)";

// y = 1 - t/2 on [0, 2]: a short run of two Scopes.
constexpr const char* kShort = R"(wiresim: 1
simulation: {stop_time: 2, output_interval: 0.5}
blocks:
  c: {type: Constant, value: -0.5}
  x: {type: Integrator, initial: 1}
  scope: {type: Scope, inputs: [x]}
  other: {type: Scope, inputs: [c]}
connections:
  - c -> x, other.c
  - x -> scope.x
)";

// A started wiresim process with stderr in a file.
struct Child {
  pid_t pid = -1;
  std::string err_path;
};

Child Start(const std::vector<std::string>& args) {
  Child c;
  c.err_path = TempDir() + "/stderr";
  c.pid = testing::SpawnWiresim(args, c.err_path);
  return c;
}

// Waits for `c`; returns its raw wait status.
int Wait(const Child& c) {
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  return status;
}

// Waits (up to 20 s) until `path` holds more than `min_bytes` bytes.
bool WaitForFile(const std::string& path, std::uintmax_t min_bytes = 0) {
  for (int i = 0; i < 2000; ++i) {
    std::error_code ec;
    if (std::filesystem::exists(path, ec) && std::filesystem::file_size(path, ec) > min_bytes)
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// ---- output never mixed or destroyed ----

TEST(OutputFolder, SecondRunIntoTheSameFolderExits2NamingTheHolder) {
  std::string dir = TempDir();
  std::string out = dir + "/out";
  Child first = Start({"run", "-q", Write(dir, "long.yaml", kLong), "-o", out});
  ASSERT_TRUE(WaitForFile(out + "/.wiresim.lock"));
  auto second = RunCli("run -q '" + Write(dir, "short.yaml", kShort) + "' -o '" + out + "'");
  ::kill(first.pid, SIGTERM);
  Wait(first);
  EXPECT_EQ(second.exit_status, 2) << second.err;
  EXPECT_NE(
      second.err.find("is in use by another wiresim run (pid " + std::to_string(first.pid) + ")"),
      std::string::npos)
      << second.err;
  // The first run's rows are whole and its own: one column, time going forward.
  testing::ScopeData d = testing::ReadCsv(out + "/scope.csv");
  ASSERT_EQ(d.columns, (std::vector<std::string>{"time", "s"}));
  for (size_t i = 1; i < d.rows.size(); ++i) ASSERT_GT(d.rows[i][0], d.rows[i - 1][0]);
  EXPECT_FALSE(std::filesystem::exists(out + "/other.csv"));
}

TEST(OutputFolder, ErrorBeforeTheRunLeavesThePreviousResults) {
  std::string dir = TempDir();
  std::string out = dir + "/out";
  ASSERT_EQ(
      RunCli("run -q '" + Write(dir, "short.yaml", kShort) + "' -o '" + out + "'").exit_status, 0);
  const std::string scope = ReadAll(out + "/scope.csv"), other = ReadAll(out + "/other.csv");
  ASSERT_EQ(scope.rfind("time,x\n0,1\n", 0), 0u) << scope;
  // A third Scope whose CSV path is a directory: found before the run, after the first two
  // files were opened.
  std::string third = kShort;
  third.replace(third.find("connections:"), 0, "  zlast: {type: Scope, inputs: [c]}\n");
  third += "  - c -> zlast.c\n";
  std::filesystem::create_directories(out + "/zlast.csv");
  auto r = RunCli("run -q '" + Write(dir, "third.yaml", third) + "' -o '" + out + "'");
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("zlast.csv': Is a directory"), std::string::npos) << r.err;
  EXPECT_EQ(ReadAll(out + "/scope.csv"), scope);
  EXPECT_EQ(ReadAll(out + "/other.csv"), other);
  EXPECT_FALSE(std::filesystem::exists(out + "/.scope.csv.partial"));
}

TEST(OutputFolder, KilledRunLeavesThePreviousResultsAndItsRowsAside) {
  std::string dir = TempDir();
  std::string out = dir + "/out";
  std::string longer = kLong;
  longer.replace(longer.find("inputs: [s]"), 11, "inputs: [x]");
  longer.replace(longer.find("s -> scope.s"), 12, "s -> scope.x");
  ASSERT_EQ(
      RunCli("run -q '" + Write(dir, "short.yaml", kShort) + "' -o '" + out + "'").exit_status, 0);
  const std::string before = ReadAll(out + "/scope.csv");
  Child run = Start({"run", "-q", Write(dir, "long.yaml", longer), "-o", out});
  ASSERT_TRUE(WaitForFile(out + "/.scope.csv.partial"));
  std::this_thread::sleep_for(std::chrono::milliseconds(1300));  // at least one flush
  ::kill(run.pid, SIGKILL);
  Wait(run);
  EXPECT_EQ(ReadAll(out + "/scope.csv"), before);
  testing::ScopeData partial = testing::ReadCsv(out + "/.scope.csv.partial");
  EXPECT_EQ(partial.columns, (std::vector<std::string>{"time", "x"}));
  EXPECT_GT(partial.rows.size(), 100u);
  // The next run into the folder takes the lock the dead one held, and replaces the file.
  EXPECT_EQ(RunCli("run -q '" + dir + "/short.yaml' -o '" + out + "'").exit_status, 0);
  EXPECT_EQ(ReadAll(out + "/scope.csv"), before);
  EXPECT_FALSE(std::filesystem::exists(out + "/.scope.csv.partial"));
}

std::string ManyScopes(int n) {
  std::string s =
      "wiresim: 1\nsimulation: {stop_time: 0.02}\nblocks:\n  c: {type: Constant, value: 1}\n";
  for (int i = 0; i < n; ++i) s += "  s" + std::to_string(i) + ": {type: Scope, inputs: [c]}\n";
  s += "connections:\n  - c -> ";
  for (int i = 0; i < n; ++i) s += (i ? ", s" : "s") + std::to_string(i) + ".c";
  return s + "\n";
}

TEST(OutputFolder, MoreScopesThanTheSoftDescriptorLimit) {
  std::string dir = TempDir();
  std::string path = Write(dir, "many.yaml", ManyScopes(100));
  // The soft limit is raised to the hard one: 100 Scopes under a soft limit of 40 run.
  auto r =
      Shell("ulimit -Hn 4096; ulimit -Sn 40; exec \"$W\" run -q " + path + " -o " + dir + "/out");
  EXPECT_EQ(r.exit_status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/s99.csv"));
  // Under a hard limit of 40, the run is refused before it starts and nothing is left behind.
  auto hard = Shell("ulimit -n 40; exec \"$W\" run -q " + path + " -o " + dir + "/out2");
  EXPECT_EQ(hard.exit_status, 2) << hard.err;
  EXPECT_NE(hard.err.find("too many files open at once"), std::string::npos) << hard.err;
  size_t left = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/out2"))
    left += e.path().filename() != ".wiresim.lock";
  EXPECT_EQ(left, 0u);
}

TEST(OutputFolder, ClosedStderrNeverWritesMessagesIntoACsv) {
  std::string dir = TempDir();
  std::string path = Write(dir, "short.yaml", kShort);
  auto r = Shell("exec \"$W\" run " + path + " -o " + dir + "/out 2>&-");
  EXPECT_EQ(r.exit_status, 0);
  for (const char* name : {"/out/scope.csv", "/out/other.csv"}) {
    std::string csv = ReadAll(dir + name);
    EXPECT_EQ(csv.find("wiresim"), std::string::npos) << csv;
    EXPECT_EQ(csv.rfind("time,", 0), 0u) << csv;
  }
}

// ---- stdout, exceptions, signals ----

TEST(Stdout, WriteErrorsAreReportedByEverySubcommand) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  std::string dir = TempDir();
  std::string path = Write(dir, "short.yaml", kShort);
  for (std::string args : {"graph " + path, "check " + path, "linearize " + path,
                           std::string("blocks"), std::string("lqr"), std::string("--version")}) {
    auto r = Shell("exec \"$W\" " + args + " >/dev/full");
    EXPECT_NE(r.exit_status, 0) << args;
    EXPECT_NE(r.err.find("cannot write to standard output"), std::string::npos) << args << r.err;
  }
}

TEST(Stdout, VersionIsTheProjectVersion) {
  auto r = RunCli("--version");
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_EQ(r.out.rfind("wiresim ", 0), 0u) << r.out;
  std::string cmake = ReadAll(testing::SourceDir() + "/CMakeLists.txt");
  size_t at = cmake.find("project(wiresim VERSION ");
  ASSERT_NE(at, std::string::npos);
  std::string version = cmake.substr(at + 24, cmake.find(' ', at + 24) - at - 24);
  EXPECT_EQ(r.out, "wiresim " + version + "\n");
}

#if !defined(WIRESIM_TEST_UNDER_ASAN)
TEST(Exceptions, OutOfMemoryInCheckIsAMessageNotAnAbort) {
  // A 300,000-number table under a 40 MB address-space limit: a std::bad_alloc somewhere in
  // the loader. Before, check, graph and linearize aborted (SIGABRT, exit 134).
  std::string dir = TempDir();
  std::string text =
      "wiresim: 1\nblocks:\n  t: {type: Terminator}\n  c:\n    type: Constant\n    value: [";
  for (int i = 0; i < 300000; ++i) text += i ? ",1" : "1";
  text += "]\nconnections: [c -> t]\n";
  std::string path = Write(dir, "big.yaml", text);
  for (const char* command : {"check", "graph", "linearize"}) {
    auto r = Shell(std::string("ulimit -v 40000; exec \"$W\" ") + command + " " + path);
    EXPECT_TRUE(r.exit_status == 0 || r.exit_status == 2) << command << " " << r.exit_status;
    if (r.exit_status == 2) {
      EXPECT_NE(r.err.find("out of memory"), std::string::npos) << r.err;
    }
  }
}
#endif

TEST(Signals, ASecondSignalEndsTheRunAtOnce) {
  std::string dir = TempDir();
  std::string out = dir + "/out";
  Child run = Start({"run", "-q", Write(dir, "long.yaml", kLong), "-o", out});
  ASSERT_TRUE(WaitForFile(out + "/.scope.csv.partial"));
  // Stopped, the process receives both signals before it runs again: the second one finds the
  // first one's request pending.
  ::kill(run.pid, SIGSTOP);
  ::kill(run.pid, SIGHUP);
  ::kill(run.pid, SIGINT);
  ::kill(run.pid, SIGCONT);
  int status = Wait(run);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exited with " << WEXITSTATUS(status);
  EXPECT_TRUE(WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGHUP) << WTERMSIG(status);
  EXPECT_NE(ReadAll(run.err_path).find("stopped at once"), std::string::npos)
      << ReadAll(run.err_path);
  EXPECT_FALSE(std::filesystem::exists(out + "/scope.csv"));
  EXPECT_TRUE(std::filesystem::exists(out + "/.scope.csv.partial"));
}

// ---- disclosure and injection ----

TEST(Disclosure, ASubsystemFileThatIsNotADiagramIsNotEchoed) {
  std::string dir = TempDir();
  Write(dir, "secret.txt", "root:x:0:0:SECRET-PASSWORD-HASH:/root:/bin/bash\nline two\n");
  std::string path =
      Write(dir, "top.yaml", "wiresim: 1\nblocks:\n  s: {type: Subsystem, file: secret.txt}\n");
  auto r = RunCli("check '" + path + "'");
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_EQ(r.err.find("SECRET"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not a wiresim diagram"), std::string::npos) << r.err;
}

TEST(Disclosure, HugeValuesAreQuotedShort) {
  // A 1 MB scalar (a 10 MB one gave a 10 MB message; this one takes 1 s to read in ASan).
  std::string big(1 << 20, 'a');
  std::string err = CompileError("wiresim: 1\nblocks:\n  k:\n    type: Gain\n    gain: " + big +
                                 "\n  c: {type: Constant, value: 1}\n  t: {type: Terminator}\n"
                                 "connections: [c -> k, k -> t]\n");
  EXPECT_NE(err.find("test.yaml:5:11: error: block 'k': parameter 'gain': "), std::string::npos)
      << err.substr(0, 300);
  EXPECT_NE(err.find("'aaaaaaaaaa"), std::string::npos) << err.substr(0, 300);
  EXPECT_NE(err.find("... (1048576 characters)"), std::string::npos) << err.substr(0, 300);
  EXPECT_LT(err.size(), 300u);
}

TEST(Injection, GraphEscapesEveryNameAndLabel) {
  std::string dir = TempDir();
  std::string path =
      Write(dir, "inj.yaml",
            "wiresim: 1\nname: \"x\\\" { evil [image=\\\"/etc/passwd\\\"] } \\\"\\\\N\"\n"
            "blocks:\n  c: {type: Constant, value: 1}\n  t: {type: Terminator}\n"
            "connections: [c -> t]\n");
  auto r = RunCli("graph '" + path + "'");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')),
            "digraph \"x\\\" { evil [image=\\\"/etc/passwd\\\"] } \\\"\\\\N\" {");
  // Every statement line is one of the four kinds the command writes; nothing else got in.
  std::stringstream lines(r.out);
  int statements = 0;
  for (std::string line; std::getline(lines, line);)
    statements += line.find(" [label=") != std::string::npos;
  EXPECT_EQ(statements, 3);  // two blocks, one wire
}

// ---- the record of a failed or interrupted run ----

// The value of `key:` in run.yaml's text (a top-level or nested scalar), or "".
std::string RecordValue(const std::string& yaml, const std::string& key) {
  const std::string needle = key + ": ";
  size_t at = yaml.find("\n" + needle);
  if (at == std::string::npos) at = yaml.find(" " + needle);
  if (at == std::string::npos) return "";
  at = yaml.find(needle, at) + needle.size();
  return yaml.substr(at, yaml.find('\n', at) - at);
}

TEST(RunRecordOfFailures, AnInterruptedRunWritesItsRecordWithItsStatistics) {
  std::string dir = TempDir();
  std::string out = dir + "/out";
  Child run = Start({"run", "-q", Write(dir, "long.yaml", kLong), "-o", out});
  // Rows past the header: the run has taken steps (the header alone is written before the
  // first step, and a signal then found steps = 0 on a loaded machine).
  ASSERT_TRUE(WaitForFile(out + "/.scope.csv.partial", 64));
  ::kill(run.pid, SIGINT);
  int status = Wait(run);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << ReadAll(run.err_path);
  std::string record = ReadAll(out + "/run.yaml");
  ASSERT_FALSE(record.empty()) << "no run.yaml for an interrupted run";
  EXPECT_EQ(RecordValue(record, "status"), "interrupted") << record;
  EXPECT_EQ(RecordValue(record, "exit_status"), "130") << record;
  EXPECT_NE(RecordValue(record, "failure").find("interrupted by signal 2 at t = "),
            std::string::npos)
      << record;
  EXPECT_GT(std::stol(RecordValue(record, "steps")), 0) << record;
  EXPECT_GT(std::stod(RecordValue(record, "final_time")), 0) << record;
}

TEST(RunRecordOfFailures, AFailedRunRecordsTheStatisticsUpToTheFailure) {
  // x' = x^2, x(0) = 1 blows up at t = 1.
  std::string dir = TempDir();
  std::string path = Write(dir, "blowup.yaml", testing::BlowUpDiagram("{stop_time: 2}"));
  auto r = RunCli("run -q '" + path + "' -o '" + dir + "/out'");
  ASSERT_EQ(r.exit_status, 1) << r.err;
  std::string record = ReadAll(dir + "/out/run.yaml");
  EXPECT_EQ(RecordValue(record, "status"), "failed") << record;
  EXPECT_GT(std::stol(RecordValue(record, "steps")), 10) << record;
  EXPECT_GT(std::stol(RecordValue(record, "rhs_evaluations")), 10) << record;
  const double final_time = std::stod(RecordValue(record, "final_time"));
  EXPECT_GT(final_time, 0.9) << record;
  EXPECT_LT(final_time, 1.0) << record;
}

}  // namespace
}  // namespace wiresim
