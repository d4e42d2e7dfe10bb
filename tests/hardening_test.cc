// Hardening (issue 5): solver failures, signals, unwritable outputs and write errors keep every
// complete row and exit with a clear message; hostile input stays bounded in time and memory;
// runs are deterministic. docs/reliability.md lists each case with its test here.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "engine/compiler.h"
#include "tests/spawn_wiresim.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::ReadAll;

using testing::CompileError;
using testing::RunCli;
using testing::SpawnWiresim;
using testing::TempDir;
using testing::Write;

// Every line of a CSV is complete: it ends with a newline and has the header's field count.
// Returns the number of data rows.
size_t ExpectCompleteRows(const std::string& path) {
  std::string text = ReadAll(path);
  EXPECT_FALSE(text.empty()) << path;
  if (text.empty()) return 0;
  EXPECT_EQ(text.back(), '\n') << "half-written last line in " << path;
  std::stringstream in(text);
  std::string line;
  std::getline(in, line);
  const auto fields = std::count(line.begin(), line.end(), ',');
  size_t rows = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), fields) << "row " << rows << ": " << line;
    ++rows;
  }
  return rows;
}

double LastTime(const std::string& path) {
  testing::ScopeData d = testing::ReadCsv(path);
  return d.rows.empty() ? -1 : d.rows.back()[0];
}

// Runs a shell command line (for ulimit and trap) with the wiresim binary as $W.
testing::CliResult Shell(const std::string& script) {
  std::string dir = TempDir();
  std::string cmd = "W='" + std::string(WIRESIM_BINARY) + "'; export W; sh -c '" + script + "' >" +
                    dir + "/out 2>" + dir + "/err </dev/null";
  int status = std::system(cmd.c_str());
  testing::CliResult r;
  r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = ReadAll(dir + "/out");
  r.err = ReadAll(dir + "/err");
  return r;
}

// The blow-up diagram (x = 1/(1 - t)) under `solver`.
std::string WithSolver(const std::string& solver) {
  return testing::BlowUpDiagram("{stop_time: 2, output_interval: 0.01, solver: " + solver + "}");
}

// A long run: stop_time 1e6 with an output point every 1e-3 would take hours.
constexpr const char* kLong = R"(wiresim: 1
simulation: {stop_time: 1e6, output_interval: 1e-3, solver: rk4, step: 1e-3}
blocks:
  s: {type: Sine, frequency: 3}
  x: {type: Integrator}
  scope: {type: Scope, inputs: [s, x]}
connections:
  - s -> x, scope.s
  - x -> scope.x
)";

// ---- solver failures ----

class BlowUp : public ::testing::TestWithParam<std::string> {};

TEST_P(BlowUp, ExitsOneWithTimeAndReasonAndKeepsTheRows) {
  std::string dir = TempDir();
  std::string path = Write(dir, "blowup.yaml", WithSolver(GetParam()));
  auto r = RunCli("run -q '" + path + "' -o '" + dir + "/out'");
  EXPECT_EQ(r.exit_status, 1) << r.err;
  // The variable-step solvers stop short of the singularity at t = 1; the fixed-step ones, whose
  // solution lags the true one, a little past it.
  const bool fixed = GetParam() == "rk4" || GetParam() == "euler";
  EXPECT_NE(r.err.find(fixed ? "simulation failed at t = 1.0" : "simulation failed at t = 0.99"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(r.err.find("blow-up") != std::string::npos ||
              r.err.find("no longer finite") != std::string::npos ||
              r.err.find("too many steps") != std::string::npos)
      << r.err;
  size_t rows = ExpectCompleteRows(dir + "/out/scope.csv");
  EXPECT_GE(rows, 99u);  // t = 0, 0.01, ..., 0.98 at least
  double last = LastTime(dir + "/out/scope.csv");
  EXPECT_GT(last, 0.97);
  EXPECT_LT(last, fixed ? 1.1 : 1.0);
}

INSTANTIATE_TEST_SUITE_P(Solvers, BlowUp, ::testing::Values("bdf", "adams", "rk4", "euler"));

// ---- signals ----

struct Spawned {
  int status = 0;
  std::string err;
  double cpu_after_signal = 0;  // CPU seconds the child used between the signal and its exit
};

// User plus system CPU seconds of a rusage.
double CpuSecondsOf(const struct rusage& ru) {
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

// The CPU seconds process `pid` has used so far (utime + stime of /proc/PID/stat), or -1.
double CpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line) || line.rfind(')') == std::string::npos) return -1;
  std::istringstream fields(line.substr(line.rfind(')') + 2));
  std::string field;
  for (int i = 3; i <= 13; ++i) fields >> field;  // state ... cmajflt: fields 3 to 13
  long utime = 0, stime = 0;
  fields >> utime >> stime;
  return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

// Starts `wiresim args...`, sends `sig` once the child has used `cpu` of CPU time (so that it is
// well into its run however loaded the machine, and however slow a sanitizer makes its start),
// and waits for it.
Spawned RunAndSignal(const std::vector<std::string>& args, int sig, std::chrono::milliseconds cpu) {
  std::string dir = TempDir();
  std::string err_path = dir + "/stderr";
  pid_t pid = SpawnWiresim(args, err_path);
  const double wanted = std::chrono::duration<double>(cpu).count();
  for (int i = 0; i < 6000 && CpuSeconds(pid) < wanted; ++i)  // at most 60 s of waiting
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const double cpu_at_signal = CpuSeconds(pid);
  ::kill(pid, sig);
  Spawned s;
  int status = 0;
  struct rusage usage {};
  ::wait4(pid, &status, 0, &usage);
  s.cpu_after_signal = CpuSecondsOf(usage) - cpu_at_signal;
  s.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  s.err = ReadAll(err_path);
  return s;
}

class Interrupt : public ::testing::TestWithParam<int> {};

TEST_P(Interrupt, LongRunStopsWithCompleteRowsAndExit128PlusSignal) {
  const int sig = GetParam();
  std::string dir = TempDir();
  std::string path = Write(dir, "long.yaml", kLong);
  Spawned s =
      RunAndSignal({"run", "-q", path, "-o", dir + "/out"}, sig, std::chrono::milliseconds(500));
  EXPECT_EQ(s.status, 128 + sig) << s.err;
  EXPECT_NE(s.err.find("interrupted at t = "), std::string::npos) << s.err;
  // Work, not seconds: the run would go on for minutes; stopping takes a few milliseconds of CPU.
  EXPECT_LT(s.cpu_after_signal, 2.0) << "the run did not stop promptly";
  size_t rows = ExpectCompleteRows(dir + "/out/scope.csv");
  EXPECT_GT(rows, 10u);  // it had run for a while
  EXPECT_LT(LastTime(dir + "/out/scope.csv"), 1e6);
}

// SIGHUP (a closed terminal or ssh session) is handled as SIGTERM: it used to kill the run
// outright, losing the buffered rows.
INSTANTIATE_TEST_SUITE_P(Signals, Interrupt, ::testing::Values(SIGINT, SIGTERM, SIGHUP));

// ---- output that cannot be written ----

TEST(OutputErrors, DirectoryThatCannotBeCreatedIsReportedBeforeTheRun) {
  std::string dir = TempDir();
  // A blow-up diagram: had it run, the exit status would be 1.
  std::string path = Write(dir, "blowup.yaml", WithSolver("bdf"));
  Write(dir, "a_file", "not a directory\n");
  auto r = RunCli("run '" + path + "' -o '" + dir + "/a_file/out'");
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("cannot create output directory"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("simulat"), std::string::npos) << r.err;  // no summary, no failure
}

TEST(OutputErrors, ScopeFileThatIsADirectoryIsReportedBeforeTheRun) {
  std::string dir = TempDir();
  std::string path = Write(dir, "blowup.yaml", WithSolver("bdf"));
  std::filesystem::create_directories(dir + "/out/scope.csv");
  auto r = RunCli("run '" + path + "' -o '" + dir + "/out'");
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
}

TEST(OutputErrors, HeaderThatCannotBeWrittenIsReportedBeforeTheRun) {
  // A file size limit of one 512-byte block (SIGXFSZ ignored, so write() fails with EFBIG) and a
  // header of 300 columns, about 2 KB: the staged CSV's header cannot be written, the message
  // can. (A symlink to /dev/full no longer tests this: the CSV is written under a temporary
  // name and renamed over whatever DIR/scope.csv was.)
  std::string dir = TempDir();
  std::string path = Write(dir, "wide.yaml", R"(wiresim: 1
blocks:
  c: {type: UniformNoise, width: 300}
  scope: {type: Scope, inputs: [c]}
connections:
  - c -> scope.c
)");
  auto r = Shell("trap \"\" XFSZ; ulimit -f 1; exec \"$W\" run " + path + " -o " + dir + "/out");
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/scope.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/.scope.csv.partial"));
}

TEST(OutputErrors, WriteErrorMidRunExitsOneAndKeepsWholeRows) {
  // A file size limit (ulimit -f, with SIGXFSZ ignored so that write() fails with EFBIG).
  std::string dir = TempDir();
  std::string path = Write(dir, "long.yaml", kLong);
  auto r =
      Shell("trap \"\" XFSZ; ulimit -f 200; exec \"$W\" run -q " + path + " -o " + dir + "/out");
  EXPECT_EQ(r.exit_status, 1) << r.err;
  EXPECT_NE(r.err.find("cannot write '" + dir + "/out/scope.csv': File too large"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("at t = 0:"), std::string::npos) << "the time reached is reported" << r.err;
  size_t rows = ExpectCompleteRows(dir + "/out/scope.csv");
  EXPECT_GT(rows, 1000u);
}

// ---- hostile input ----
//
// No wall-clock limits here: a test that asserts seconds fails on a loaded machine and under
// AddressSanitizer, and passes a slow algorithm on a fast one. Each size test instead measures
// the work of one size and of four times that size, in CPU time of the same test (a child
// process's rusage, or this thread's clock), and bounds the ratio: linear work gives about 4,
// the quadratic algorithms these tests were written against give about 16. The sizes are small
// enough that the pair costs well under a second in Release.

// A sanitized build: memory per element is several times larger (shadow memory, redzones).
#if defined(WIRESIM_TEST_UNDER_ASAN)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

// n times 4 costs at most this many times n: between linear (4) and quadratic (16), with room
// for the noise of CPU time on a loaded machine.
constexpr double kLinearRatioBound = 8;

struct ChildUsage {
  int exit_status = -1;
  double cpu_seconds = 0;  // user + system
  long peak_kb = 0;        // peak resident set size
  std::string err;
};

// Runs `wiresim args...` in a child process and returns its own rusage (wait4, not
// RUSAGE_CHILDREN, which would mix in every earlier child).
ChildUsage RunMeasured(const std::vector<std::string>& args) {
  std::string dir = TempDir();
  std::string err_path = dir + "/stderr";
  pid_t pid = SpawnWiresim(args, err_path);
  ChildUsage u;
  int status = 0;
  struct rusage ru {};
  ::wait4(pid, &status, 0, &ru);
  u.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  u.cpu_seconds = CpuSecondsOf(ru);
  u.peak_kb = ru.ru_maxrss;
  u.err = ReadAll(err_path);
  return u;
}

// Runs a diagram text with `wiresim run -q` in a child process, its CSVs into `out_dir`.
ChildUsage RunTextMeasured(const std::string& yaml, const std::string& out_dir = "") {
  std::string dir = TempDir();
  std::string path = Write(dir, "d.yaml", yaml);
  return RunMeasured({"run", "-q", path, "-o", out_dir.empty() ? dir + "/out" : out_dir});
}

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

std::string GainChain(int n) {
  std::string s =
      "wiresim: 1\nsimulation: {stop_time: 0.01, output_interval: 0.01}\nblocks:\n"
      "  src: {type: Sine}\n";
  for (int i = 0; i < n; ++i) s += "  g" + std::to_string(i) + ": {type: Gain, gain: 1}\n";
  s += "  scope: {type: Scope, inputs: 1}\nconnections:\n";
  // Wires listed backwards: each pass of a naive propagation moves one width one block.
  s += "  - g" + std::to_string(n - 1) + " -> scope.in1\n";
  for (int i = n - 1; i > 0; --i)
    s += "  - g" + std::to_string(i - 1) + " -> g" + std::to_string(i) + "\n";
  s += "  - src -> g0\n";
  return s;
}

// Was: 100,000 blocks in over 120 s (a duplicate-key scan per key, a whole propagation pass per
// block of a backwards-listed chain, a "cannot resolve the width" past 100,000 passes).
TEST(Hostile, LongGainChainCostGrowsLinearly) {
  const int n = 4000;
  std::string out = TempDir() + "/out";
  ChildUsage small = RunTextMeasured(GainChain(n));
  ChildUsage large = RunTextMeasured(GainChain(4 * n), out);
  ASSERT_EQ(small.exit_status, 0) << small.err;
  ASSERT_EQ(large.exit_status, 0) << large.err;
  const double ratio = large.cpu_seconds / std::max(small.cpu_seconds, 1e-3);
  std::cout << "gain chain: " << small.cpu_seconds << " s CPU at " << n << " blocks, "
            << large.cpu_seconds << " s at " << 4 * n << " (ratio " << ratio << ")\n";
  EXPECT_LT(ratio, kLinearRatioBound) << n << " blocks: " << small.cpu_seconds << " s CPU; "
                                      << 4 * n << " blocks: " << large.cpu_seconds << " s CPU";
  // The width of the far end was resolved and the run went through: one row per output time.
  testing::ScopeData d = testing::ReadCsv(out + "/scope.csv");
  EXPECT_EQ(d.rows.size(), 2u);
}

std::string LoopThroughGains(int n, const std::string& policy) {
  std::string s = "wiresim: 1\nsimulation: {algebraic_loops: " + policy +
                  "}\nblocks:\n  s: {type: Sum, signs: '++'}\n  c: {type: Constant, value: 1}\n";
  for (int i = 0; i < n; ++i) s += "  g" + std::to_string(i) + ": {type: Gain, gain: 0.5}\n";
  s += "connections:\n  - c -> s.in1\n  - s -> g0\n";
  for (int i = 0; i + 1 < n; ++i)
    s += "  - g" + std::to_string(i) + " -> g" + std::to_string(i + 1) + "\n";
  s += "  - g" + std::to_string(n - 1) + " -> s.in2\n";
  return s;
}

// Was: a loop through 100,001 blocks took over 120 s to describe (every edge scanned at every
// step of the walk around the cycle), and the message listed all 100,001 of them.
TEST(Hostile, LongAlgebraicLoopIsDescribedInLinearTimeAndFewWords) {
  const int n = 4000;
  std::string small_text = LoopThroughGains(n, "error");
  std::string large_text = LoopThroughGains(4 * n, "error");
  double t0 = ThreadCpuSeconds();
  std::string small = CompileError(small_text);
  double t1 = ThreadCpuSeconds();
  std::string large = CompileError(large_text);
  double t2 = ThreadCpuSeconds();
  EXPECT_NE(large.find("algebraic loop through 16001 blocks: s.out -> g0.in -> g0.out -> g1.in"),
            std::string::npos)
      << large.substr(0, 300);
  EXPECT_NE(small.find("algebraic loop through 4001 blocks"), std::string::npos)
      << small.substr(0, 300);
  const double ratio = (t2 - t1) / std::max(t1 - t0, 1e-3);
  std::cout << "loop: " << t1 - t0 << " s CPU at " << n << " blocks, " << t2 - t1 << " s at "
            << 4 * n << " (ratio " << ratio << ")\n";
  EXPECT_LT(ratio, kLinearRatioBound)
      << n << " blocks: " << t1 - t0 << " s CPU; " << 4 * n << " blocks: " << t2 - t1 << " s CPU";
  // The message names the start of the cycle and how much it left out, not every block.
  EXPECT_LT(large.size(), 2000u) << large.substr(0, 3000);
  EXPECT_NE(large.find("more"), std::string::npos) << large.substr(0, 3000);
  // With 'solve', a loop past the limit is refused rather than planned for hours.
  std::string err = CompileError(LoopThroughGains(10001, "solve"));
  EXPECT_NE(err.find("algebraic loop through 10002 blocks (at most 10000 are solved"),
            std::string::npos)
      << err.substr(0, 300);
}

std::string LongNumericList(int count) {
  std::string s =
      "wiresim: 1\nsimulation: {stop_time: 0.01, output_interval: 0.01}\nblocks:\n"
      "  c: {type: Constant, value: [";
  for (int i = 0; i < count; ++i) s += (i ? ", " : "") + std::to_string(i % 1000) + ".5";
  s += "]}\n  k: {type: Gain, gain: 2}\n  t: {type: Terminator}\nconnections:\n  - c -> k\n"
       "  - k -> t\n";
  return s;
}

// Was Hostile.TenMegabyteFile, a 60 s limit on 1.6 million numbers (2.9 s and 567 MB alone,
// over 60 s under load). The same diagram at 50,000 and 200,000 numbers: CPU linear in the
// count, and memory per number bounded.
TEST(Hostile, LongNumericListCostGrowsLinearly) {
  const int n = 50000;
  ChildUsage small = RunTextMeasured(LongNumericList(n));
  ChildUsage large = RunTextMeasured(LongNumericList(4 * n));
  ASSERT_EQ(small.exit_status, 0) << small.err;
  ASSERT_EQ(large.exit_status, 0) << large.err;
  const double ratio = large.cpu_seconds / std::max(small.cpu_seconds, 1e-3);
  std::cout << "numeric list: " << small.cpu_seconds << " s CPU at " << n << " numbers, "
            << large.cpu_seconds << " s at " << 4 * n << " (ratio " << ratio << ")\n";
  EXPECT_LT(ratio, kLinearRatioBound) << n << " numbers: " << small.cpu_seconds << " s CPU; "
                                      << 4 * n << " numbers: " << large.cpu_seconds << " s CPU";
  const double bytes_per_number = (large.peak_kb - small.peak_kb) * 1024.0 / (3.0 * n);
  std::cout << "numeric list: " << bytes_per_number << " bytes per number (" << small.peak_kb
            << " KB at " << n << ", " << large.peak_kb << " KB at " << 4 * n << ")\n";
  // The bound catches a copy too many; CompactNumericListTakesUnder64BytesPerNumber holds the
  // compact list to its size. docs/reliability.md has the numbers.
  if (!kSanitized) {
    EXPECT_LT(bytes_per_number, 1000) << large.peak_kb << " KB";
  }
}

// Issue 9, item 9: a 12 MB numeric table did not compile in 1.5 GB, because the YAML tree held
// a node per number (352 bytes each). A list of plain scalars is now stored as its texts and
// positions (engine/yaml_tree.h, ScalarList). (Not under ASan, whose shadow memory inflates every
// allocation.)
TEST(Hostile, CompactNumericListTakesUnder64BytesPerNumber) {
  if (kSanitized) GTEST_SKIP() << "peak memory is not comparable under AddressSanitizer";
  const int n = 50000;
  ChildUsage small = RunTextMeasured(LongNumericList(n));
  ChildUsage large = RunTextMeasured(LongNumericList(4 * n));
  ASSERT_EQ(small.exit_status, 0) << small.err;
  ASSERT_EQ(large.exit_status, 0) << large.err;
  const double bytes_per_number = (large.peak_kb - small.peak_kb) * 1024.0 / (3.0 * n);
  std::cout << "compact numeric list: " << bytes_per_number << " bytes per number\n";
  EXPECT_LT(bytes_per_number, 64) << small.peak_kb << " KB and " << large.peak_kb << " KB";
}

TEST(Hostile, NestingTenThousandDeepIsAnError) {
  std::string seq = "wiresim: 1\nblocks:\n  c: {type: Constant, value: " + std::string(10000, '[') +
                    "1" + std::string(10000, ']') + "}\n";
  EXPECT_NE(CompileError(seq).find("YAML nested too deeply"), std::string::npos);
  std::string map = "wiresim: 1\nblocks:\n  c: ";
  for (int i = 0; i < 10000; ++i) map += "{a: ";
  map += "1" + std::string(10000, '}') + "\n";
  EXPECT_NE(CompileError(map).find("YAML nested too deeply"), std::string::npos);
}

TEST(Hostile, AliasBombIsAnError) {
  std::string s = "wiresim: 1\nparameters:\n  a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i < 10; ++i) {
    s += "  a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) s += (k ? ", *a" : "*a") + std::to_string(i - 1);
    s += "]\n";
  }
  s += "blocks:\n  t: {type: Terminator}\n";
  // 10^10 nodes if expanded; the copy stops at the 1,000,000-node limit.
  EXPECT_NE(CompileError(s).find("YAML aliases expand to more than 1000000 nodes"),
            std::string::npos);
}

TEST(Hostile, AliasChainDeeperThanTheParserAllowsIsAnError) {
  std::string s = "wiresim: 1\nparameters:\n  a0: &a0 [1]\n";
  for (int i = 1; i < 5000; ++i)
    s += "  a" + std::to_string(i) + ": &a" + std::to_string(i) + " [*a" + std::to_string(i - 1) +
         "]\n";
  s += "blocks:\n  t: {type: Terminator}\n";
  EXPECT_NE(CompileError(s).find("YAML nested too deeply through aliases"), std::string::npos);
}

TEST(Hostile, SubsystemsNestedThousandDeep) {
  std::string dir = TempDir();
  const int depth = 1000;
  for (int i = 0; i < depth; ++i) {
    std::string inner =
        i + 1 < depth ? "  k: {type: Subsystem, file: sub" + std::to_string(i + 1) + ".yaml}\n"
                      : std::string("  k: {type: Gain, gain: 2}\n");
    Write(dir, "sub" + std::to_string(i) + ".yaml",
          "wiresim: 1\nblocks:\n  in: {type: Inport}\n" + inner +
              "  out: {type: Outport}\nconnections:\n  - in -> k\n  - k -> out\n");
  }
  std::string top = Write(dir, "top.yaml",
                          "wiresim: 1\nsimulation: {stop_time: 1, output_interval: 0.5}\nblocks:\n"
                          "  c: {type: Constant, value: 1}\n  s: {type: Subsystem, file: "
                          "sub0.yaml}\n  scope: {type: Scope, inputs: 1}\nconnections:\n"
                          "  - c -> s\n  - s -> scope.in1\n");
  // Flattening recurses once per level: 2,000 levels fit the default 8 MB stack of a Release
  // build, but AddressSanitizer's redzones make each frame several times larger, so the stack
  // is raised to 64 MB for the sanitized build of this test (build-asan).
  auto r = Shell("ulimit -s 65536 2>/dev/null; exec \"$W\" run -q " + top + " -o " + dir + "/out");
  EXPECT_EQ(r.exit_status, 0) << r.err;
  testing::ScopeData d = testing::ReadCsv(dir + "/out/scope.csv");
  ASSERT_EQ(d.rows.size(), 3u);
  EXPECT_EQ(d.rows[2][1], 2.0);
}

TEST(Hostile, MillionCharacterExpressionsAreShortErrors) {
  std::string expr = "1" + std::string();
  for (int i = 0; i < 499999; ++i) expr += "+1";
  std::string err = CompileError("wiresim: 1\nparameters:\n  k: '" + expr +
                                 "'\nblocks:\n  c: {type: Constant, value: k}\n"
                                 "  t: {type: Terminator}\nconnections:\n  - c -> t\n");
  EXPECT_NE(err.find("cannot parse expression"), std::string::npos) << err.substr(0, 300);
  EXPECT_NE(err.find("(999999 characters)"), std::string::npos) << err.substr(0, 300);
  EXPECT_LT(err.size(), 1000u);
  std::string fcn = "u";
  for (int i = 0; i < 499999; ++i) fcn += "+u";
  err = CompileError(
      "wiresim: 1\nblocks:\n  c: {type: Constant, value: 1}\n  f: {type: Fcn, "
      "expr: '" +
      fcn +
      "'}\n  t: {type: Terminator}\nconnections:\n  - c -> f\n"
      "  - f -> t\n");
  EXPECT_NE(err.find("cannot parse"), std::string::npos) << err.substr(0, 300);
  EXPECT_LT(err.size(), 1000u);
}

TEST(Hostile, NonFiniteParametersWhereTheyMakeNoSense) {
  auto expect = [](const std::string& blocks, const std::string& needle,
                   const std::string& sim = "") {
    std::string err = CompileError("wiresim: 1\n" + sim + "blocks:\n" + blocks);
    EXPECT_NE(err.find(needle), std::string::npos) << blocks << "\n" << err;
  };
  const std::string t = "  t: {type: Terminator}\nconnections:\n  - x -> t\n";
  expect("  x: {type: Constant, value: .nan}\n" + t, "not a number (NaN)");
  expect("  x: {type: Constant, value: .inf}\n" + t, "infinite");
  expect("  x: {type: Constant, value: [1, -.inf]}\n" + t, "infinite");
  expect("  x: {type: Sine, frequency: '1/0'}\n" + t, "infinite");
  expect("  x: {type: Sine, amplitude: 'sqrt(-1)'}\n" + t, "NaN");
  expect("  x: {type: Step, time: .nan}\n" + t, "NaN");
  expect("  x: {type: Constant, value: 1}\n" + t, "stop_time", "simulation: {stop_time: .inf}\n");
  expect("  x: {type: Constant, value: 1}\n" + t, "output_interval",
         "simulation: {output_interval: .nan}\n");
  expect("  x: {type: Constant, value: 1}\n" + t, "step", "simulation: {solver: rk4, step: 0}\n");
  expect("  x: {type: UniformNoise, sample_time: .inf}\n" + t, "sample_time");
}

// Peak resident memory of this process so far, in KB.
long PeakKb() {
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;
}

TEST(Hostile, WidthsAndCountsOfTenToTheNine) {
  // Each used to allocate gigabytes (or overflow) before it was refused: the peak memory of the
  // test process must not grow by more than 100 MB over all of them.
  const long peak_before = PeakKb();
  auto expect = [](const std::string& yaml, const std::string& needle) {
    std::string err = CompileError("wiresim: 1\nblocks:\n" + yaml);
    EXPECT_NE(err.find(needle), std::string::npos) << yaml << "\n" << err;
  };
  const std::string t = "  t: {type: Terminator}\nconnections:\n  - x -> t\n";
  expect("  x: {type: Inport, width: 1e9}\n" + t, "between 1 and 1e8");
  expect("  x: {type: UniformNoise, width: 1e9}\n" + t, "from 1 to 1e8");
  expect("  x: {type: Scope, inputs: 1e9}\n", "count from 1 to 10000");
  expect("  x: {type: Mux, inputs: 1e9}\n" + t, "from 1 to 10000");
  expect("  x: {type: Sum, signs: '++', inputs: 1e9}\n" + t, "unknown parameter");
  expect("  x: {type: Fcn, expr: u1, inputs: 1e9}\n" + t, "from 1 to 10000");
  expect("  x: {type: Demux, outputs: 1e9}\n", "from 1 to 10000");
  // Thirty inputs of width 1e8: a total past 2^31.
  std::string mux = "  m: {type: Mux, inputs: 30}\n  t: {type: Terminator}\n";
  for (int i = 0; i < 30; ++i) mux += "  i" + std::to_string(i) + ": {type: Inport, width: 1e8}\n";
  mux += "connections:\n  - m -> t\n";
  for (int i = 0; i < 30; ++i)
    mux += "  - i" + std::to_string(i) + " -> m.in" + std::to_string(i + 1) + "\n";
  expect(mux, "elements together (widths go from 1 to 1e8)");
  // Ten signals of width 1e8: 8 GB in all.
  std::string many;
  for (int i = 0; i < 10; ++i)
    many += "  i" + std::to_string(i) + ": {type: Inport, width: 1e8}\n  t" + std::to_string(i) +
            ": {type: Terminator}\n";
  many += "connections:\n";
  for (int i = 0; i < 10; ++i)
    many += "  - i" + std::to_string(i) + " -> t" + std::to_string(i) + "\n";
  expect(many, "more than 1e8 elements");
  EXPECT_LT(PeakKb() - peak_before, 100 * 1024) << "KB of peak memory";
}

TEST(Hostile, TooManyStatesForTheDenseSolversIsAClearFailure) {
  std::string init;
  for (int i = 0; i < 100000; ++i) init += (i ? ", 0" : "0");
  std::string yaml =
      "wiresim: 1\nsimulation: {stop_time: 1}\nblocks:\n"
      "  c: {type: Constant, value: 1}\n  x: {type: Integrator, initial: [" +
      init + "]}\n  t: {type: Terminator}\nconnections:\n  - c -> x\n  - x -> t\n";
  std::string dir = TempDir();
  std::string path = Write(dir, "states.yaml", yaml);
  auto r = RunCli("run -q '" + path + "' -o '" + dir + "/out'");
  EXPECT_EQ(r.exit_status, 1) << r.err;
  EXPECT_NE(r.err.find("100000 states are too many for bdf and adams"), std::string::npos) << r.err;
  // A fixed-step solver takes them.
  r = RunCli("run -q '" + path + "' --solver rk4 --stop-time 0.01 -o '" + dir + "/out'");
  EXPECT_EQ(r.exit_status, 0) << r.err;
}

// ---- determinism ----

TEST(Determinism, SameDiagramAndSeedsGiveByteIdenticalCsv) {
  std::string dir = TempDir();
  std::string path = Write(dir, "noise.yaml", R"(wiresim: 1
simulation: {stop_time: 5, output_interval: 0.01}
blocks:
  n: {type: UniformNoise, minimum: -1, maximum: 1, sample_time: 0.05, seed: 42}
  plant: {type: TransferFcn, num: [1], den: [1, 0.7, 2]}
  sat: {type: Saturation, upper: 0.3, lower: -0.3}
  scope: {type: Scope, inputs: [n, y, s]}
connections:
  - n -> plant, scope.n
  - plant -> sat, scope.y
  - sat -> scope.s
)");
  std::string first;
  for (int run = 0; run < 3; ++run) {
    std::string out = dir + "/out" + std::to_string(run);
    auto r = RunCli("run -q '" + path + "' -o '" + out + "'");
    ASSERT_EQ(r.exit_status, 0) << r.err;
    std::string csv = ReadAll(out + "/scope.csv");
    ASSERT_GT(csv.size(), 1000u);
    if (run == 0) {
      first = csv;
    } else {
      EXPECT_EQ(csv, first) << "run " << run << " differs";
    }
  }
  // A paper diagram with noise, twice.
  std::string paper = testing::SourceDir() + "/diagrams/fig8_noise_pid.yaml";
  std::string a, b;
  for (int run = 0; run < 2; ++run) {
    std::string out = dir + "/paper" + std::to_string(run);
    auto r = RunCli("run -q '" + paper + "' -o '" + out + "'");
    ASSERT_EQ(r.exit_status, 0) << r.err;
    std::string all;
    for (const auto& e : std::filesystem::directory_iterator(out))
      all += e.path().filename().string() + "\n" + ReadAll(e.path().string());
    (run == 0 ? a : b) = all;
  }
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace wiresim
