// Compile errors of issue 8: a width conflict names both ends (defect 4), every message names a
// block by its flattened name (defect 5), and a subsystem bomb is a located error (issue 9).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

}  // namespace
}  // namespace wiresim
