// The cookbook of docs/user-guide.md runs: every YAML block that starts with a `# NAME.yaml`
// line is a whole diagram, run in document order as `wiresim run NAME.yaml -o NAME` in one
// folder (so a later recipe may read what an earlier one wrote, as "Data in and out" does).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using namespace testing;  // the run and CSV helpers of tests/test_util.h

// (NAME, diagram text) of every whole-diagram YAML block of `markdown`, in order.
std::vector<std::pair<std::string, std::string>> WholeDiagrams(const std::string& markdown) {
  std::vector<std::pair<std::string, std::string>> diagrams;
  std::istringstream in(markdown);
  std::string line, name, text;
  bool in_yaml = false;
  while (std::getline(in, line)) {
    if (!in_yaml && line == "```yaml") {
      in_yaml = true;
      name.clear();
      text.clear();
    } else if (in_yaml && line == "```") {
      in_yaml = false;
      if (!name.empty()) diagrams.emplace_back(name, text);
    } else if (in_yaml) {
      const std::string tag = "# ", ext = ".yaml";
      if (text.empty() && line.rfind(tag, 0) == 0 && line.size() > tag.size() + ext.size() &&
          line.compare(line.size() - ext.size(), ext.size(), ext) == 0)
        name = line.substr(tag.size(), line.size() - tag.size() - ext.size());
      text += line + "\n";
    }
  }
  return diagrams;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Cookbook, EveryWholeDiagramRuns) {
  const auto diagrams = WholeDiagrams(ReadFile(SourceDir() + "/docs/user-guide.md"));
  ASSERT_GE(diagrams.size(), 2u) << "the data in and out recipe has two whole diagrams";
  const std::string dir = TempDir();
  for (const auto& [name, text] : diagrams) {
    SCOPED_TRACE(name);
    std::ofstream(dir + "/" + name + ".yaml") << text;
    CliResult r = RunCli("run " + name + ".yaml -q -o " + name, dir);
    EXPECT_EQ(r.exit_status, 0) << r.err;
  }
}

TEST(Cookbook, TheReplayedSignalIsTheRecordedOne) {
  // record.yaml writes sin(3 t) every 0.05 s; replay.yaml reads it back through FromFile: on
  // the replay's grid the input is the recorded one, linearly interpolated (exact at the
  // recorded times, within 0.05^2 * 9 / 8 between them), and the plant 1/(0.2 s + 1) follows.
  const auto diagrams = WholeDiagrams(ReadFile(SourceDir() + "/docs/user-guide.md"));
  const std::string dir = TempDir();
  for (const auto& [name, text] : diagrams) std::ofstream(dir + "/" + name + ".yaml") << text;
  ASSERT_EQ(RunCli("run record.yaml -q -o record", dir).exit_status, 0);
  ASSERT_EQ(RunCli("run replay.yaml -q -o replay", dir).exit_status, 0);
  const ScopeData recorded = ReadCsv(dir + "/record/scope.csv");
  const ScopeData replayed = ReadCsv(dir + "/replay/scope.csv");
  ASSERT_FALSE(replayed.rows.empty());
  for (const auto& row : recorded.rows)
    EXPECT_NEAR(replayed.At("u", row[0]), row[1], 1e-12) << row[0];
  for (const auto& row : replayed.rows)
    EXPECT_NEAR(row[1], std::sin(3 * row[0]), 0.05 * 0.05 * 9 / 8 + 1e-12) << row[0];
}

}  // namespace
}  // namespace wiresim
