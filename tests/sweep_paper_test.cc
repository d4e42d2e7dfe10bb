// The paper's studies (diagrams/sweeps/*.yaml) against single runs: a few runs of each, shortened
// to 2 s, give in the sweep the metrics that a separate `wiresim run --set ...` of the same
// values gives when the metrics are computed from its Scope CSV, to the last digit.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "engine/expression.h"
#include "engine/sweep_metrics.h"
#include "engine/sweep_runner.h"
#include "test_util.h"

namespace wiresim {
namespace {

using testing::ReadAll;

std::string Quoted(const std::string& s) { return "'" + s + "'"; }

// The `wiresim run` arguments that repeat run `i`: the sweep's settings and its values.
std::string RunArguments(const SweepFile& sweep, long i) {
  std::string args;
  for (size_t k = 0; sweep.simulation && k < sweep.simulation->size(); ++k)
    args += " --" + std::regex_replace(sweep.simulation->keys()[k].scalar(), std::regex("_"), "-") +
            " " + sweep.simulation->items()[k].scalar();
  const RunPoint point = MakeRunPoint(sweep, i);
  for (const SweepSet& s : sweep.sets)
    args += " --set " + Quoted(s.name + "=" + ValueText(*s.value));
  for (size_t k = 0; k < sweep.grid.size(); ++k)
    args += " --set " + Quoted(sweep.grid[k].name + "=" + ValueText(*point.grid_values[k]));
  for (size_t k = 0; k < sweep.draws.size(); ++k)
    args += " --set " + Quoted(sweep.draws[k].name + "=" + FormatDouble(point.drawn[k]));
  return args;
}

// The run's numeric `set` and grid values by name, for metric arguments such as x_step.
Workspace RunNames(const SweepFile& sweep, long i) {
  Workspace ws;
  auto define = [&ws](const std::string& name, const YNode& value) {
    if (value.is_scalar() && name.find('.') == std::string::npos) {
      try {
        ws.Define(name, Value(std::stod(value.scalar())), value.loc());
      } catch (const std::invalid_argument&) {
      }
    }
  };
  const RunPoint point = MakeRunPoint(sweep, i);
  for (const SweepSet& s : sweep.sets) define(s.name, *s.value);
  for (size_t k = 0; k < sweep.grid.size(); ++k) define(sweep.grid[k].name, *point.grid_values[k]);
  return ws;
}

class PaperStudyAgainstSingleRuns : public ::testing::TestWithParam<std::string> {};

TEST_P(PaperStudyAgainstSingleRuns, MetricsEqualThoseOfTheSingleRunsCsv) {
  const std::string path = testing::SourceDir() + "/diagrams/sweeps/" + GetParam() + ".yaml";
  const std::string text =
      std::regex_replace(ReadAll(path), std::regex("stop_time: 20"), "stop_time: 2");
  const SweepFile sweep = ParseSweepText(text, path);
  SweepRunner runner(sweep);
  runner.Validate();
  const std::string dir = testing::TempDir();
  // The second run, and the last (another value of every grid name).
  for (long i : {1L, sweep.total_runs() - 1}) {
    const RunResult r = runner.Run(i);
    ASSERT_TRUE(r.status == RunStatus::kOk || r.status == RunStatus::kStopped) << r.message;
    const std::string out = dir + "/run" + std::to_string(i);
    auto cli = testing::RunCli("run " + Quoted(sweep.diagram) + " -q -o " + Quoted(out) +
                               RunArguments(sweep, i));
    ASSERT_EQ(cli.exit_status, 0) << cli.err;
    for (size_t k = 0; k < sweep.metrics.size(); ++k) {
      const SweepMetric& m = sweep.metrics[k];
      const testing::ScopeData csv = testing::ReadCsv(out + "/" + m.scope + ".csv");
      std::vector<double> args;
      for (const YNode& a : m.args)
        args.push_back(EvaluateValue(a, RunNames(sweep, i), m.name).scalar());
      const std::optional<double> single =
          ComputeMetric(m.function, csv.Column("time"), csv.Column(m.column), args);
      ASSERT_EQ(single.has_value(), r.metrics[k].has_value()) << "run " << i << " " << m.name;
      if (single) {
        EXPECT_EQ(FormatDouble(*single), FormatDouble(*r.metrics[k])) << m.name;
      }
    }
    EXPECT_EQ(FormatDouble(testing::ReadCsv(out + "/scope.csv").Column("time").back()),
              FormatDouble(r.end_time));
  }
}

INSTANTIATE_TEST_SUITE_P(Sweeps, PaperStudyAgainstSingleRuns,
                         ::testing::Values("delay_pid_step", "delay_pid_regulation",
                                           "delay_smc_step", "delay_smc_regulation", "mass_pid",
                                           "mass_smc", "noise_pid", "noise_smc"));

}  // namespace
}  // namespace wiresim
