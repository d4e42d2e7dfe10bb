// The width solver's work stays linear in the diagram (engine/compiler_widths.cc), counted
// rather than timed: a chain of self-fed stages (each Sum reading its own Integrator back)
// leaves strict propagation stuck at every stage, and each bolder pass resolves one stage.
// Visiting every block in every round made that quadratic: about stages x blocks visits
// (1.9 s of `wiresim check` for 8,000 blocks).
#include <gtest/gtest.h>

#include <string>

#include "engine/compiler.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

// bench/chain_diagram.py selffed: src -> e0 = src - x0, x0' = e0, e1 = x0 - x1, ...
std::string SelfFedChain(int stages, const std::string& source) {
  // Appended piece by piece: GCC 12 warns (-Wrestrict) on "literal" + std::string here.
  std::string s = "wiresim: 1\nblocks:\n  src: ";
  s.append(source).append("\n");
  for (int k = 0; k < stages; ++k) {
    const std::string i = std::to_string(k);
    s.append("  e").append(i).append(": {type: Sum, signs: \"+-\"}\n");
    s.append("  x").append(i).append(": {type: Integrator}\n");
  }
  s.append("  scope: {type: Scope, inputs: 1}\nconnections:\n  - src -> e0.in1\n");
  for (int k = 0; k < stages; ++k) {
    const std::string i = std::to_string(k);
    s.append("  - e").append(i).append(" -> x").append(i).append("\n");
    s.append("  - x").append(i).append(" -> e").append(i).append(".in2, ");
    if (k + 1 < stages)
      s.append("e").append(std::to_string(k + 1)).append(".in1\n");
    else
      s.append("scope.in1\n");
  }
  return s;
}

struct Solved {
  std::unique_ptr<CompiledDiagram> cd;
  CompileStats stats;
};

Solved Compile(int stages, const std::string& source) {
  const std::string path =
      testing::Write(testing::TempDir(), "selffed.yaml", SelfFedChain(stages, source));
  Solved s;
  s.cd = CompileFlat(FlattenDiagram(path, {}), &s.stats);
  return s;
}

TEST(WidthSolver, SelfFedChainTakesARoundPerStageButVisitsEachBlockAFewTimes) {
  for (int stages : {250, 1000, 4000}) {
    Solved s = Compile(stages, "{type: Step, time: 0}");
    const long blocks = static_cast<long>(s.cd->flat.blocks.size());
    ASSERT_EQ(blocks, 2 * stages + 2);
    // Strict propagation stops at every stage's feedback: one round per stage, as before.
    EXPECT_GE(s.stats.widths.rounds, stages) << stages;
    // Each round visits only what it can change: a few visits per block, whatever the length
    // (the rounds over every block made it stages / 2 per block: 2,000 at 4,000 stages).
    EXPECT_LE(s.stats.widths.block_visits, 8 * blocks) << stages;
    EXPECT_LE(s.stats.widths.wire_visits, 24 * blocks) << stages;
    for (const FlatBlock& fb : s.cd->flat.blocks) {
      for (const InputPort& p : fb.block->inputs()) EXPECT_EQ(p.width, 1) << fb.name;
      for (const OutputPort& p : fb.block->outputs()) EXPECT_EQ(p.width, 1) << fb.name;
    }
  }
}

TEST(WidthSolver, SelfFedChainCarriesAVectorWidthToTheEnd) {
  Solved s = Compile(500, "{type: Constant, value: [1, 2, 3]}");
  EXPECT_LE(s.stats.widths.block_visits, 8 * static_cast<long>(s.cd->flat.blocks.size()));
  for (const FlatBlock& fb : s.cd->flat.blocks) {
    if (fb.name == "scope") continue;
    for (const OutputPort& p : fb.block->outputs()) EXPECT_EQ(p.width, 3) << fb.name;
  }
  EXPECT_EQ(s.cd->num_states, 3 * 500);
}

}  // namespace
}  // namespace wiresim
