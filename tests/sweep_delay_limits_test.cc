// The largest tolerated delay from a delay sweep's summary (docs/sweeps.md, "The largest
// tolerated delay"): the reading of summary.csv (status ok, x_settled and theta_settled at most
// 18 s) says of every delay what the single `wiresim run` of that delay says by the old
// criterion (the run reaches 20 s and, over its last 2 s, |x - x_d| < 5 cm and |theta| < 0.05
// rad, read from its Scope CSV), and tools/sweeps/delay_limits.py prints the limit that both
// give. The SMC with the Pade delay and the 1 m step, three delays around its limit (the
// bisection of the former delay script bracketed it in [23.1, 23.8] ms).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <regex>
#include <sstream>

#include "test_util.h"

namespace wiresim {
namespace {

using testing::ReadAll;
using testing::RunCli;
using testing::SourceDir;

// The old criterion, on the Scope CSV of a single 20 s run.
bool ToleratesByCsv(const testing::ScopeData& s) {
  auto t = s.Column("time"), x = s.Column("x"), xd = s.Column("x_d"), th = s.Column("theta");
  if (t.empty() || t.back() < 20 - 1e-9) return false;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t.back() - 2 && (std::abs(x[i] - xd[i]) >= 0.05 || std::abs(th[i]) >= 0.05))
      return false;
  return true;
}

// The documented reading of a summary row (run,feedback.file,fb_delay,status,end_time,steps,
// x_settled,theta_settled,...).
bool ToleratesBySummary(const std::vector<std::string>& cells) {
  auto settled = [](const std::string& c) { return !c.empty() && std::stod(c) <= 18; };
  return cells[3] == "ok" && settled(cells[6]) && settled(cells[7]);
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string c;
  while (std::getline(in, c, ',')) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

std::string Output(const std::string& command) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) return out;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  pclose(p);
  return out;
}

TEST(SweepDelayLimits, SummaryReadingAgreesWithSingleRunsAtTheLimit) {
  const std::string src = SourceDir(), dir = testing::TempDir();
  std::string text = ReadAll(src + "/diagrams/sweeps/delay_smc_step.yaml");
  text =
      std::regex_replace(text, std::regex(R"(diagram: \.\./)"), "diagram: " + src + "/diagrams/");
  text = std::regex_replace(text, std::regex(R"(feedback\.file: \[.*\])"),
                            "feedback.file: [feedback_path.yaml]");
  text = std::regex_replace(text, std::regex(R"(fb_delay: \{.*\})"),
                            "fb_delay: {from: 0.023, to: 0.024, count: 3}");
  const std::string sweep = testing::Write(dir, "delay.yaml", text);
  auto r = RunCli("sweep '" + sweep + "' -q --jobs 2 -o '" + dir + "/out'");
  ASSERT_EQ(r.exit_status, 0) << r.err;

  std::stringstream summary(ReadAll(dir + "/out/summary.csv"));
  std::string line;
  std::getline(summary, line);
  int rows = 0;
  while (std::getline(summary, line)) {
    const std::vector<std::string> cells = Split(line);
    ASSERT_GE(cells.size(), 8u) << line;
    const std::string run = dir + "/run" + cells[0];
    auto single = RunCli("run '" + src + "/diagrams/loop_smc.yaml' -q -o '" + run +
                         "' --stop-time 20 --rel-tol 1e-6 --abs-tol 1e-8 --set x_step=1 "
                         "--set theta0=0 --set fb_delay=" +
                         cells[2]);
    ASSERT_EQ(single.exit_status, 0) << single.err;
    EXPECT_EQ(ToleratesBySummary(cells), ToleratesByCsv(testing::ReadCsv(run + "/scope.csv")))
        << "fb_delay " << cells[2];
    ++rows;
  }
  EXPECT_EQ(rows, 3);

  const std::string table =
      Output("python3 '" + src + "/tools/sweeps/delay_limits.py' '" + dir + "/out/summary.csv'");
  EXPECT_TRUE(testing::Contains(table, "| 23.5 ms | 24.0 ms | 23.5 ms | 24.0 ms | none |"))
      << table;
}

}  // namespace
}  // namespace wiresim
