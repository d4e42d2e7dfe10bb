// events.csv: every located zero crossing, time event of a source and the Stop that ended the
// run, in order, against the closed-form instants.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/compiler.h"
#include "engine/event_log.h"
#include "engine/simulator.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

const double kPi = std::acos(-1.0);

struct Row {
  double time;
  std::string block, event, detail;
};

// Runs `yaml` with events on; returns the rows of DIR/events.csv (the header checked).
std::vector<Row> RunWithEvents(const std::string& yaml, int* exit_status) {
  std::string dir = testing::TempDir();
  std::ofstream(dir + "/d.yaml") << yaml;
  auto cd = CompileDiagramFile(dir + "/d.yaml");
  RunOptions options;
  options.output_dir = dir + "/out";
  options.events = true;
  *exit_status = 0;
  try {
    Simulator(*cd, options).Run();
  } catch (const SimulationError&) {
    *exit_status = 1;
  }
  std::ifstream in(dir + "/out/events.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time,block,event,detail");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    cells.resize(4);
    rows.push_back({std::strtod(cells[0].c_str(), nullptr), cells[1], cells[2], cells[3]});
  }
  return rows;
}

TEST(EventLogTest, SignCrossingsStepEdgeAndStopAtTheirClosedFormInstants) {
  // sin(3t + 0.5) changes sign at t_k = (k pi - 0.5) / 3, falling for odd k, rising for even;
  // the Step's edge at 2 is a time event; the Stop fires when the clock passes 9.5.
  int status = 0;
  std::vector<Row> rows = RunWithEvents(R"(wiresim: 1
simulation: {stop_time: 10}
blocks:
  w: {type: Sine, frequency: 3, phase: 0.5}
  sgn: {type: Sign}
  x: {type: Integrator}
  edge: {type: Step, time: 2}
  clock: {type: Clock}
  late: {type: Constant, value: 9.5}
  over: {type: Sum, signs: "+-"}
  stop: {type: Stop}
  scope: {type: Scope, inputs: [x, e]}
connections:
  - w -> sgn
  - sgn -> x
  - x -> scope.x
  - edge -> scope.e
  - clock -> over.in1
  - late -> over.in2
  - over -> stop
)",
                                        &status);
  EXPECT_EQ(status, 0);
  std::vector<Row> expected;
  for (int k = 1; (k * kPi - 0.5) / 3 < 9.5; ++k)
    expected.push_back(
        {(k * kPi - 0.5) / 3, "sgn", "zero_crossing", k % 2 ? "falling 1" : "rising 1"});
  expected.push_back({2, "edge", "time_event", ""});
  expected.push_back({9.5, "stop", "zero_crossing", "rising 1"});
  expected.push_back({9.5, "stop", "stop", ""});
  std::stable_sort(expected.begin(), expected.end(),
                   [](const Row& a, const Row& b) { return a.time < b.time; });
  ASSERT_EQ(rows.size(), expected.size());
  double previous = -1;
  for (size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_NEAR(rows[i].time, expected[i].time, 1e-9);
    EXPECT_GE(rows[i].time, previous);  // in the order they happened
    previous = rows[i].time;
    EXPECT_EQ(rows[i].block, expected[i].block);
    EXPECT_EQ(rows[i].event, expected[i].event);
    if (expected[i].event != "stop") {
      EXPECT_EQ(rows[i].detail, expected[i].detail);
    }
  }
  EXPECT_NE(rows.back().detail.find("stop"), std::string::npos);
  EXPECT_EQ(rows[2].time, 2);  // a time event is landed on exactly
}

TEST(EventLogTest, NoFileWithoutTheOption) {
  std::string dir = testing::TempDir();
  std::ofstream(dir + "/d.yaml") << "wiresim: 1\nblocks:\n  c: {type: Constant, value: 1}\n"
                                    "  scope: {type: Scope, inputs: [c]}\nconnections:\n"
                                    "  - c -> scope.c\n";
  auto cd = CompileDiagramFile(dir + "/d.yaml");
  RunOptions options;
  options.output_dir = dir + "/out";
  Simulator(*cd, options).Run();
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/events.csv"));
}

TEST(EventLogTest, FieldsWithCommasAreQuoted) {
  EXPECT_EQ(QuoteCsvField("plain"), "plain");
  EXPECT_EQ(QuoteCsvField("a, b"), "\"a, b\"");
  EXPECT_EQ(QuoteCsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
}

}  // namespace
}  // namespace wiresim
