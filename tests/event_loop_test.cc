// The event loop cannot spin, stays responsive, and says what went wrong: time events closer
// than the time tolerance, instants the time axis cannot resolve, a step spanning millions of
// rows, a fast multirate diagram, non-finite derivatives. Each run that could hang runs in a
// child process under a watchdog, so that a regression fails the test instead of hanging it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstring>
#include <string>
#include <thread>

#include "engine/compiler.h"
#include "engine/evaluator.h"
#include "engine/simulator.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunResult;
using testing::RunYaml;
using testing::Scope;

constexpr int kWatchdogSeconds = 20;

struct Watched {
  bool hung = false;
  RunResult result;
};

// RunYaml in a child process killed after kWatchdogSeconds; the child reports its exit
// status, error and the last row of the scope "scope" through a pipe.
Watched RunWatched(const std::string& yaml) {
  int fds[2];
  EXPECT_EQ(pipe(fds), 0);
  pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    alarm(kWatchdogSeconds);
    RunResult r = RunYaml(yaml);
    std::string report = std::to_string(r.exit_status) + "\n" + r.error + "\n";
    auto it = r.scopes.find("scope");
    if (it != r.scopes.end() && !it->second.rows.empty())
      for (double v : it->second.rows.back()) report += std::to_string(v) + " ";
    if (write(fds[1], report.data(), report.size()) < 0) _exit(3);
    _exit(0);
  }
  close(fds[1]);
  std::string report;
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) report.append(buf, n);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  Watched w;
  w.hung = !WIFEXITED(status);
  if (w.hung) return w;
  size_t first = report.find('\n'), second = report.find('\n', first + 1);
  w.result.exit_status = std::stoi(report.substr(0, first));
  w.result.error = report.substr(first + 1, second - first - 1);
  w.result.scopes["scope"].columns = {report.substr(second + 1)};  // the last row, as text
  return w;
}

std::string TwoSources(const std::string& a, const std::string& b) {
  return "wiresim: 1\nsimulation: {stop_time: 1}\nblocks:\n  a: " + a + "\n  b: " + b +
         "\n  s: {type: Sum, signs: '++'}\n  x: {type: Integrator}\n"
         "  scope: {type: Scope, inputs: [s, x]}\n"
         "connections:\n  - a -> s.in1\n  - b -> s.in2\n  - s -> x, scope.s\n  - x -> scope.x\n";
}

// issue 9, item 1: 0.3 and 0.1*3 differ by one ulp; both Steps switch, the run ends.
TEST(EventLoop, TwoStepsOneUlpApartAreOneEvent) {
  Watched w = RunWatched(TwoSources("{type: Step, time: 0.3}", "{type: Step, time: 0.1*3}"));
  ASSERT_FALSE(w.hung) << "the run hung";
  ASSERT_EQ(w.result.exit_status, 0) << w.result.error;
  // Last row at t = 1: s = 2, x = 2 * 0.7.
  EXPECT_EQ(w.result.scopes["scope"].columns[0].substr(0, 25), "1.000000 2.000000 1.40000");
}

TEST(EventLoop, AStepAtOneFemtosecondAndARampOneUlpFromAStepRun) {
  Watched w = RunWatched(TwoSources("{type: Step, time: 1e-15}", "{type: Constant, value: 0}"));
  ASSERT_FALSE(w.hung) << "the run hung";
  ASSERT_EQ(w.result.exit_status, 0) << w.result.error;
  EXPECT_EQ(w.result.scopes["scope"].columns[0].substr(0, 25), "1.000000 1.000000 1.00000");
  w = RunWatched(TwoSources("{type: Ramp, start: 0.5}", "{type: Step, time: 0.50000000000000011}"));
  ASSERT_FALSE(w.hung) << "the run hung";
  ASSERT_EQ(w.result.exit_status, 0) << w.result.error;
  // t = 1: ramp 0.5 + step 1; x = 0.125 + 0.5.
  EXPECT_EQ(w.result.scopes["scope"].columns[0].substr(0, 25), "1.000000 1.500000 0.62500");
}

TEST(EventLoop, SampleTimeBelowTheTimeResolutionIsALocatedError) {
  for (const char* solver : {"bdf", "rk4"}) {
    Watched w = RunWatched(std::string("wiresim: 1\nsimulation: {solver: ") + solver +
                           "}\nblocks:\n  c: {type: Clock}\n"
                           "  z: {type: ZeroOrderHold, sample_time: 1e-300}\n"
                           "  scope: {type: Scope, inputs: [z]}\n"
                           "connections:\n  - c -> z\n  - z -> scope.z\n");
    ASSERT_FALSE(w.hung) << solver << ": the run hung";
    EXPECT_EQ(w.result.exit_status, 2) << solver;
    EXPECT_NE(w.result.error.find("test.yaml:5:"), std::string::npos) << w.result.error;
    EXPECT_NE(w.result.error.find("below the time resolution"), std::string::npos)
        << w.result.error;
  }
}

// A TransportDelay of 1e-15 bounds the step below the time resolution: a located error, not
// a creep of 1e-15 s steps.
TEST(EventLoop, ABlockTimeScaleBelowTheTimeResolutionIsALocatedError) {
  Watched w = RunWatched(
      "wiresim: 1\nblocks:\n  s: {type: Sine}\n  d: {type: TransportDelay, delay: 1e-15}\n"
      "  scope: {type: Scope, inputs: [y]}\nconnections:\n  - s -> d\n  - d -> scope.y\n");
  ASSERT_FALSE(w.hung) << "the run hung";
  EXPECT_EQ(w.result.exit_status, 2);
  EXPECT_NE(w.result.error.find("test.yaml:4:"), std::string::npos) << w.result.error;
  EXPECT_NE(w.result.error.find("below the time resolution"), std::string::npos) << w.result.error;
}

// issue 9, item 13: at t = 1e15 the time resolution is about 14 s: rows 1 s apart would
// carry one instant.
TEST(EventLoop, OutputIntervalBelowTheTimeResolutionAtTheStopTimeIsALocatedError) {
  RunResult r = RunYaml(
      "wiresim: 1\nsimulation: {start_time: 1e15, stop_time: 1.00000000000001e15, "
      "output_interval: 1}\nblocks:\n  c: {type: Clock}\n  scope: {type: Scope, inputs: [c]}\n"
      "connections:\n  - c -> scope.c\n");
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.error.find("test.yaml:2:"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("output_interval 1 is below the time resolution"), std::string::npos)
      << r.error;
}

// issue 9, item 13: 100,000 sample hits (and restarts) between two output rows under bdf.
// The work limit counts steps between restarts and rows, as CVODE would in normal mode.
TEST(EventLoop, HundredKilohertzHoldWithRowsEverySecondRuns) {
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 1.02, output_interval: 1}
blocks:
  c: {type: Clock}
  z: {type: ZeroOrderHold, sample_time: 1e-5}
  x: {type: Integrator}
  scope: {type: Scope, inputs: [x]}
connections:
  - c -> z
  - z -> x
  - x -> scope.x
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  // x(1) = sum of k h * h over k < 1/h: (1 - h) / 2 for h = 1e-5, to the sum's rounding.
  EXPECT_NEAR(Scope(r).At("x", 1), 0.5 * (1 - 1e-5), 1e-9);
}

// A sink that counts rows and raises the interrupt flag after a while.
class CountingSink : public RecordSink {
 public:
  explicit CountingSink(volatile std::sig_atomic_t* flag) : flag_(flag) {}
  void Record(const Evaluator&, double, long, bool) override {
    if (++rows_ == 100000) *flag_ = SIGINT;
  }
  long rows() const { return rows_; }

 private:
  volatile std::sig_atomic_t* flag_;
  long rows_ = 0;
};

// issue 9, item 6: one step of a stateless diagram spans 2e7 output rows (max_step auto 20,
// rows every 1e-6 s); an interrupt is honoured within a few thousand rows, not at the step's
// end. The run is in a child process under the watchdog.
TEST(EventLoop, InterruptIsHonouredInsideAStepSpanningMillionsOfRows) {
  pid_t pid = fork();
  if (pid == 0) {
    alarm(kWatchdogSeconds);
    std::string dir = testing::TempDir();
    std::string path = dir + "/long.yaml";
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(
        "wiresim: 1\nsimulation: {stop_time: 1000, output_interval: 1e-6}\nblocks:\n"
        "  c: {type: Constant, value: 1}\n  scope: {type: Scope, inputs: [c]}\n"
        "connections:\n  - c -> scope.c\n",
        f);
    std::fclose(f);
    auto cd = CompileDiagramFile(path);
    static volatile std::sig_atomic_t flag = 0;
    CountingSink sink(&flag);
    RunOptions options;
    options.record = false;
    options.interrupt = &flag;
    options.extra_sinks = {&sink};
    Simulator sim(*cd, options);
    try {
      sim.Run();
    } catch (const InterruptedError& e) {
      // Honoured within one check interval of the raised flag.
      _exit(sink.rows() < 100000 + 5000 ? 0 : 4);
    }
    _exit(5);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "the run hung";
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

// issue 9, item 10: a non-finite derivative names the block and the state; CVODE's own
// banner does not reach stderr.
TEST(EventLoop, NonFiniteDerivativeNamesTheBlockAndTheState) {
  std::string dir = testing::TempDir();
  const std::string path = testing::Write(dir, "nan.yaml", R"yaml(wiresim: 1
blocks:
  t: {type: Clock}
  f: {type: Fcn, expr: "sqrt(1 - u)"}
  plant: {type: Integrator}
  scope: {type: Scope, inputs: [x]}
connections:
  - t -> f
  - f -> plant
  - plant -> scope.x
)yaml");
  for (const char* solver : {"bdf", "rk4"}) {
    auto r = testing::RunCli("run '" + path + "' -o '" + dir + "/out' --solver " + solver);
    EXPECT_EQ(r.exit_status, 1) << solver;
    EXPECT_NE(r.err.find("block 'plant': state 'x': its derivative is nan"), std::string::npos)
        << solver << ": " << r.err;
    EXPECT_EQ(r.err.find("CVODE ERROR"), std::string::npos) << r.err;
  }
}

// The test of the derivatives is one sum (v * 0 is NaN exactly for a non-finite v): an
// infinite derivative of a state that is not the first is still found and named.
TEST(EventLoop, InfiniteDerivativeOfALaterStateIsNamed) {
  std::string dir = testing::TempDir();
  const std::string path = testing::Write(dir, "inf.yaml", R"yaml(wiresim: 1
blocks:
  t: {type: Clock}
  one: {type: Constant, value: 1}
  a: {type: Integrator}
  f: {type: Fcn, expr: "exp(1000 * u)"}
  plant: {type: Integrator}
  scope: {type: Scope, inputs: [x, y]}
connections:
  - one -> a
  - t -> f
  - f -> plant
  - plant -> scope.x
  - a -> scope.y
)yaml");
  auto r = testing::RunCli("run '" + path + "' -o '" + dir + "/out'");
  EXPECT_EQ(r.exit_status, 1);
  // exp(1000 t) overflows at t = ln(DBL_MAX) / 1000 = 0.7097...
  EXPECT_NE(r.err.find("failed at t = 0.709"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("block 'plant': state 'x': its derivative is inf"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace wiresim
