// Compile errors of issue 8: a width conflict names both ends (defect 4), every message names a
// block by its flattened name (defect 5), and a subsystem bomb is a located error (issue 9).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "engine/compiler.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::CompileError;
using testing::RunYaml;

TEST(WidthConflict, ALoopThroughAMatrixGainNamesBothEndsAndBothWidths) {
  // x has width 2 (its initial state); K maps 2 to 3 and feeds x back: 3 into 2.
  std::string err = CompileError(R"(wiresim: 1
blocks:
  x: {type: Integrator, initial: [1, 0]}
  K: {type: Gain, gain: [[1, 2], [3, 4], [5, 6]]}
connections:
  - x -> K
  - K -> x
)");
  // Located at the wire K -> x, naming both of its ends and both widths.
  EXPECT_EQ(err.rfind("test.yaml:7:5: error:", 0), 0u) << err;
  EXPECT_NE(err.find("'K.out' (width 3) -> 'x.in'"), std::string::npos) << err;
  EXPECT_NE(err.find("'x.out' has width 2"), std::string::npos) << err;
}

const char* kGainFile = R"(wiresim: 1
blocks:
  u: {type: Inport}
  gain: {type: Gain, gain: 2}
  y: {type: Outport}
connections:
  - u -> gain
  - gain -> y
)";
const char* kMidFile = R"(wiresim: 1
blocks:
  u: {type: Inport}
  leaf: {type: Subsystem, file: leaf.yaml}
  y: {type: Outport}
connections:
  - u -> leaf
  - leaf -> y
)";
const char* kTopFile = R"(wiresim: 1
blocks:
  c: {type: Constant, value: 1}
  mid: {type: Subsystem, file: mid.yaml}
  scope: {type: Scope, inputs: [y]}
connections:
  - c -> mid
  - mid -> scope.y
)";

TEST(FlattenedNames, ASetOfAMisspelledParameterNamesTheBlockByItsFullName) {
  auto r = RunYaml(kTopFile, {"mid.leaf.gain.gian=1"},
                   {{"mid.yaml", kMidFile}, {"leaf.yaml", kGainFile}});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.error.find("block 'mid.leaf.gain': unknown parameter 'gian'"), std::string::npos)
      << r.error;
}

TEST(FlattenedNames, AnErrorInsideASubsystemNamesTheBlockByItsFullName) {
  std::string bad_leaf = kGainFile;
  bad_leaf.replace(bad_leaf.find("gain: 2"), 7, "gain: undefined_name");
  auto r = RunYaml(kTopFile, {}, {{"mid.yaml", kMidFile}, {"leaf.yaml", bad_leaf}});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.error.find("leaf.yaml:4:"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("block 'mid.leaf.gain'"), std::string::npos) << r.error;
}

// Level k uses level k + 1 twice; the last level is one Gain: 2^levels leaves.
std::string WriteBomb(int levels) {
  const std::filesystem::path dir = testing::TempDir();
  auto file = [](int k) {
    const std::string number = std::to_string(k);
    return "l" + number + ".yaml";
  };
  for (int k = 0; k < levels; ++k)
    std::ofstream(dir / file(k)) << "wiresim: 1\nblocks:\n  a: {type: Subsystem, file: "
                                 << file(k + 1) << "}\n  b: {type: Subsystem, file: " << file(k + 1)
                                 << "}\n";
  std::ofstream(dir / file(levels)) << "wiresim: 1\nblocks:\n  k: {type: Constant, value: 1}\n";
  return (dir / file(0)).string();
}

TEST(FlattenedBlockCap, ASubsystemBombIsALocatedErrorPastTheCap) {
  // 31 files, 2^30 leaves; a cap of 1000 here so that the test is fast (the default is 1e6).
  CompileOptions options;
  options.max_blocks = 1000;
  try {
    CompileDiagramFile(WriteBomb(30), options);
    FAIL() << "a 2^30-leaf diagram compiled";
  } catch (const DiagramError& e) {
    EXPECT_NE(e.loc().line, 0) << e.what();
    EXPECT_NE(std::string(e.what()).find("more than 1000 blocks"), std::string::npos) << e.what();
  }
}

TEST(FlattenedBlockCap, ADiagramAtTheCapCompilesAndOneMoreBlockDoesNot) {
  // 9 levels: 2 + 4 + ... + 512 = 1022 subsystem blocks and 512 leaves, 1534 instantiated.
  std::string bomb = WriteBomb(9);
  CompileOptions options;
  options.max_blocks = 1534;
  auto cd = CompileDiagramFile(bomb, options);
  EXPECT_EQ(cd->flat.blocks.size(), 512u);
  options.max_blocks = 1533;
  EXPECT_THROW(CompileDiagramFile(bomb, options), DiagramError);
}

// ---- up to 20 independent errors in one pass (issue 8), as compilers report them ----

// The lines of `text` that start with "FILE:LINE:COL: error:".
std::vector<std::string> ErrorLines(const std::string& text, const std::string& file) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(file + ":", 0) == 0 && line.find(": error: ") != std::string::npos)
      lines.push_back(line);
  return lines;
}

std::string WriteDiagram(const std::string& text) {
  std::string path = testing::TempDir() + "/d.yaml";
  std::ofstream(path) << text;
  return path;
}

TEST(ManyErrors, ThreeIndependentErrorsAreReportedInOnePass) {
  // An unknown type, an unknown parameter and a wire to a port that does not exist; the wires
  // of the two broken blocks (and the inputs they leave unconnected) say nothing more.
  std::string path = WriteDiagram(R"(wiresim: 1
blocks:
  src: {type: Sine}
  bad: {type: Gian, gain: 2}
  k: {type: Gain, gian: 2}
  ok: {type: Gain, gain: 3}
  scope: {type: Scope, inputs: [a, b, c]}
connections:
  - src -> bad, k, ok
  - bad -> scope.a
  - k -> scope.b
  - ok -> scope.z
)");
  auto r = testing::RunCli("check '" + path + "'");
  EXPECT_EQ(r.exit_status, 2) << r.err;
  std::vector<std::string> lines = ErrorLines(r.err, path);
  ASSERT_EQ(lines.size(), 3u) << r.err;
  EXPECT_EQ(lines[0].rfind(path + ":4:15: error: block 'bad': unknown block type 'Gian'", 0), 0u)
      << lines[0];
  EXPECT_EQ(lines[1].rfind(path + ":5:19: error: block 'k': unknown parameter 'gian'", 0), 0u)
      << lines[1];
  EXPECT_EQ(lines[2].rfind(path + ":12:5: error: block 'scope' (Scope) has no input 'z'", 0), 0u)
      << lines[2];
  EXPECT_NE(r.err.find("\n3 errors\n"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("not connected"), std::string::npos) << r.err;
  // The exception itself: located at the first, listing all.
  try {
    CompileDiagramFile(path);
    FAIL() << "compiled";
  } catch (const DiagramErrors& e) {
    EXPECT_EQ(e.errors().size(), 3u);
    EXPECT_EQ(e.loc().line, 4);
  }
}

TEST(ManyErrors, TwentyFiveErrorsStopAtTwenty) {
  std::string text = "wiresim: 1\nblocks:\n";
  for (int i = 0; i < 25; ++i)
    text += "  g" + std::to_string(i) + ": {type: Gain, gian: " + std::to_string(i) + "}\n";
  std::string path = WriteDiagram(text);
  auto r = testing::RunCli("check '" + path + "'");
  EXPECT_EQ(r.exit_status, 2) << r.err;
  std::vector<std::string> lines = ErrorLines(r.err, path);
  ASSERT_EQ(lines.size(), 20u) << r.err;
  for (int i = 0; i < 20; ++i)
    EXPECT_EQ(lines[i].rfind(path + ":" + std::to_string(i + 3) + ":", 0), 0u) << lines[i];
  EXPECT_NE(r.err.find("more than 20 errors; the first 20 are shown"), std::string::npos) << r.err;
}

TEST(ManyErrors, IndependentWidthConflictsAreEachReported) {
  std::string path = WriteDiagram(R"(wiresim: 1
blocks:
  a: {type: Constant, value: [1, 2]}
  b: {type: Constant, value: [1, 2, 3]}
  s: {type: Sum, signs: '++'}
  x: {type: Integrator, initial: [1, 0]}
  K: {type: Gain, gain: [[1, 2], [3, 4], [5, 6]]}
connections:
  - a -> s.in1
  - b -> s.in2
  - x -> K
  - K -> x
)");
  auto r = testing::RunCli("check '" + path + "'");
  EXPECT_EQ(r.exit_status, 2) << r.err;
  std::vector<std::string> lines = ErrorLines(r.err, path);
  ASSERT_EQ(lines.size(), 2u) << r.err;
  EXPECT_NE(r.err.find("block 's' (Sum)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'K.out' (width 3) -> 'x.in'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\n2 errors\n"), std::string::npos) << r.err;
}

TEST(ManyErrors, OneErrorReadsAsBefore) {
  std::string path = WriteDiagram("wiresim: 1\nblocks:\n  g: {type: Gain, gian: 1}\n");
  auto r = testing::RunCli("check '" + path + "'");
  EXPECT_EQ(r.exit_status, 2) << r.err;
  EXPECT_EQ(ErrorLines(r.err, path).size(), 1u) << r.err;
  EXPECT_EQ(r.err.find("errors"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace wiresim
