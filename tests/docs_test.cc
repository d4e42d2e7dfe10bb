// Reference documentation that cannot drift: docs/blocks.md is `wiresim blocks --markdown`;
// no tracked file names a path outside the repository; every relative Markdown link resolves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "tests/test_util.h"

namespace wiresim {
namespace {

TEST(DocsTest, BlockReferenceIsTheRegistrysOwnOutput) {
  auto r = testing::RunCli("blocks --markdown");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::ifstream in(testing::SourceDir() + "/docs/blocks.md");
  std::stringstream committed;
  committed << in.rdbuf();
  EXPECT_EQ(committed.str(), r.out)
      << "docs/blocks.md is stale: regenerate it with `build/wiresim blocks --markdown > "
         "docs/blocks.md`";
}

TEST(DocsTest, EveryCatalogueTypeOfTheSpecIsRegistered) {
  auto r = testing::RunCli("blocks");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  for (const char* type :
       {"Constant",   "Step",      "Ramp",           "Sine",          "Clock",       "UniformNoise",
        "Gain",       "Sum",       "Product",        "Fcn",           "Abs",         "Sign",
        "Saturation", "Mux",       "Demux",          "Integrator",    "TransferFcn", "StateSpace",
        "PID",        "PadeDelay", "TransportDelay", "ZeroOrderHold", "UnitDelay",   "Scope",
        "Terminator", "Stop",      "Subsystem",      "Inport",        "Outport",     "TWBMR",
        "SlidingMode"})
    EXPECT_NE(r.out.find(std::string("  ") + type + " "), std::string::npos) << type;
  auto one = testing::RunCli("blocks PID");
  EXPECT_EQ(one.exit_status, 0);
  EXPECT_NE(one.out.find("anti-windup"), std::string::npos) << one.out;
  auto unknown = testing::RunCli("blocks Gian");
  EXPECT_EQ(unknown.exit_status, 2);
  EXPECT_NE(unknown.err.find("did you mean 'Gain'"), std::string::npos) << unknown.err;
}

// The files git tracks, relative to the source root; empty when git or the checkout is missing.
std::vector<std::string> TrackedFiles() {
  std::vector<std::string> files;
  std::string command = "git -C '" + testing::SourceDir() + "' ls-files 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return files;
  char line[4096];
  while (std::fgets(line, sizeof line, pipe) != nullptr) {
    std::string name(line);
    if (!name.empty() && name.back() == '\n') name.pop_back();
    files.push_back(name);
  }
  pclose(pipe);
  return files;
}

std::string ReadText(const std::string& relative) {
  std::ifstream in(testing::SourceDir() + "/" + relative, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DocsTest, NoTrackedFileNamesAPathOutsideTheRepository) {
  std::vector<std::string> files = TrackedFiles();
  if (files.empty()) GTEST_SKIP() << "not a git checkout";
  // Assembled from pieces so that this file does not match itself. A clone has none of these:
  // the development machine's tree, the specification folder beside the repository, the
  // temporary folders and the ad-hoc build folders of that machine.
  const std::vector<std::string> outside = {
      std::string("/wo") + "rk/", std::string("../sha") + "red", std::string("shared") + "/spec",
      std::string("/tmp/") + "wiresim", std::string("build") + "-h"};
  for (const std::string& file : files) {
    std::string text = ReadText(file);
    if (text.find('\0') != std::string::npos) continue;  // binary (a PNG)
    for (const std::string& pattern : outside) {
      size_t at = text.find(pattern);
      if (at == std::string::npos) continue;
      int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
      ADD_FAILURE() << file << ":" << line << ": names a path outside the repository ('" << pattern
                    << "'); cite the repository's own copy instead";
    }
  }
}

TEST(DocsTest, EveryRelativeMarkdownLinkResolves) {
  std::vector<std::string> files = TrackedFiles();
  if (files.empty()) GTEST_SKIP() << "not a git checkout";
  const std::regex link(R"(\]\(([^)#\s]+)(#[^)]*)?\))");
  int checked = 0;
  for (const std::string& file : files) {
    if (std::filesystem::path(file).extension() != ".md") continue;
    std::string text = ReadText(file);
    for (auto it = std::sregex_iterator(text.begin(), text.end(), link);
         it != std::sregex_iterator(); ++it) {
      std::string target = (*it)[1];
      if (target.find("://") != std::string::npos || target.rfind("mailto:", 0) == 0) continue;
      std::filesystem::path resolved = std::filesystem::path(testing::SourceDir()) / file;
      resolved = resolved.parent_path() / target;
      EXPECT_TRUE(std::filesystem::exists(resolved))
          << file << ": link to '" << target << "', which is not in the repository";
      ++checked;
    }
  }
  EXPECT_GT(checked, 5) << "README and docs/ link each other";
}

}  // namespace
}  // namespace wiresim
