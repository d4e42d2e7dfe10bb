// The evaluator's flat schedule (engine/evaluator.cc): the right-hand side computes only the
// outputs the derivatives read, and a major pass computes an output again only where a mode
// changed at or before it.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "blocks/kit.h"
#include "engine/compiler.h"
#include "engine/evaluator.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

std::unique_ptr<CompiledDiagram> Compile(const std::string& yaml) {
  const std::string path = testing::TempDir() + "/schedule.yaml";
  std::ofstream(path) << yaml;
  return CompileDiagramFile(path);
}

int BlockIndex(const CompiledDiagram& cd, const std::string& name) {
  for (size_t b = 0; b < cd.flat.blocks.size(); ++b)
    if (cd.flat.blocks[b].name == name) return static_cast<int>(b);
  ADD_FAILURE() << "no block " << name;
  return 0;
}

// x' = sin t, with a side branch 3 sin t that only a Scope reads.
const char kSideBranch[] = R"(wiresim: 1
blocks:
  src: {type: Sine}
  integ: {type: Integrator}
  side: {type: Gain, gain: 3}
  scope: {type: Scope, inputs: 2}
connections:
  - src -> integ, side
  - integ -> scope.in1
  - side -> scope.in2
)";

TEST(EvaluatorSchedule, DerivativesReadTheirInputsAndSkipTheSideBranch) {
  auto cd = Compile(kSideBranch);
  Evaluator ev(*cd);
  std::vector<double> x(cd->num_states, 0.0);
  ev.Start(0, x);
  const int side = BlockIndex(*cd, "side");
  ASSERT_EQ(ev.output(side, 0)[0], 0.0);  // 3 sin 0

  ev.run().time = 1.0;
  ev.run().x = x.data();
  ev.CalcOutputsForDerivatives();
  std::vector<double> xdot(cd->num_states, -1.0);
  ev.CalcDerivatives(xdot.data());
  EXPECT_EQ(xdot[0], std::sin(1.0));      // what the integrator reads is computed
  EXPECT_EQ(ev.output(side, 0)[0], 0.0);  // what only the Scope reads is not

  ev.CalcOutputs();  // a full evaluation computes everything
  EXPECT_EQ(ev.output(side, 0)[0], 3 * std::sin(1.0));
}

// A Sign's mode, frozen between major steps, feeding a Gain: the major pass computes the
// Gain again after the Sign's mode changed, and leaves it alone when no mode changes.
const char kModeChain[] = R"(wiresim: 1
blocks:
  src: {type: Sine, phase: 0.5}
  sgn: {type: Sign}
  g: {type: Gain, gain: 2}
  scope: {type: Scope, inputs: 1}
connections:
  - src -> sgn
  - sgn -> g
  - g -> scope.in1
)";

TEST(EvaluatorSchedule, MajorPassRecomputesWhatFollowsAModeChange) {
  auto cd = Compile(kModeChain);
  Evaluator ev(*cd);
  std::vector<double> x(std::max(cd->num_states, 1), 0.0);
  ev.Start(0, x);
  const int g = BlockIndex(*cd, "g");
  ASSERT_EQ(ev.output(g, 0)[0], 2.0);  // sin 0.5 > 0

  ev.run().time = 1.0;  // still positive: no mode changes
  EXPECT_FALSE(ev.CalcOutputsMajor());
  EXPECT_EQ(ev.output(g, 0)[0], 2.0);

  ev.run().time = 4.0;  // sin 4.5 < 0
  ev.CalcOutputs();
  EXPECT_EQ(ev.output(g, 0)[0], 2.0) << "minor evaluations keep the mode";
  EXPECT_TRUE(ev.CalcOutputsMajor());
  EXPECT_EQ(ev.output(g, 0)[0], -2.0) << "the Gain after the Sign follows its new mode";
  EXPECT_FALSE(ev.CalcOutputsMajor());
  EXPECT_EQ(ev.output(g, 0)[0], -2.0);
}

// The optional hooks (Block::hooks()): kit::Describe<B> finds at compile time which of them B
// or a class between B and Block overrides; the evaluator calls only those.
struct NoHooks : Block {
  void CalcOutputs(Context&) const override {}
};
struct Modal : Block {
  void CalcOutputs(Context&) const override {}
  bool UpdateModes(Context&) const override { return false; }
};
struct ModalChild : Modal {};  // inherits Modal's override
struct Completing : Block {
  void CalcOutputs(Context&) const override {}
  void CompleteMajorStep(Context&) const override {}
  double NextTimeEvent(const Context&) const override { return kInfinity; }
};

TEST(EvaluatorSchedule, DescribeFindsTheHooksAClassOverrides) {
  EXPECT_EQ(kit::OverriddenHooks<NoHooks>(), 0u);
  EXPECT_EQ(kit::OverriddenHooks<Modal>(), unsigned{Block::kUpdateModesHook});
  EXPECT_EQ(kit::OverriddenHooks<ModalChild>(), unsigned{Block::kUpdateModesHook});
  EXPECT_EQ(kit::OverriddenHooks<Completing>(),
            unsigned{Block::kCompleteMajorStepHook | Block::kNextTimeEventHook});
  EXPECT_EQ(NoHooks().hooks(), unsigned{Block::kAllHooks});  // made without Describe: all
}

// A registered block keeps the mask of its class: Sum has no hooks, Step modes and a time
// event, and the run still lands on the Step's edge and switches its mode there.
const char kStepIntoIntegrator[] = R"(wiresim: 1
simulation: {stop_time: 2}
blocks:
  step: {type: Step, time: 0.5}
  sum: {type: Sum, signs: "+"}
  integ: {type: Integrator}
connections:
  - step -> sum.in1
  - sum -> integ
)";

TEST(EvaluatorSchedule, RegisteredBlocksCarryTheirHooks) {
  auto cd = Compile(kStepIntoIntegrator);
  const Block& sum = *cd->flat.blocks[BlockIndex(*cd, "sum")].block;
  const Block& step = *cd->flat.blocks[BlockIndex(*cd, "step")].block;
  EXPECT_EQ(sum.hooks(), 0u);
  EXPECT_EQ(step.hooks(), unsigned{Block::kUpdateModesHook | Block::kNextTimeEventHook});
  Evaluator ev(*cd);
  std::vector<double> x(cd->num_states, 0.0);
  ev.Start(0, x);
  int asking = -1;
  EXPECT_EQ(ev.NextTimeEvent(&asking), 0.5);
  EXPECT_EQ(asking, BlockIndex(*cd, "step"));
  ev.run().time = 0.5;
  EXPECT_TRUE(ev.CalcOutputsMajor());  // the Step's mode switches at its edge
  EXPECT_EQ(ev.output(BlockIndex(*cd, "sum"), 0)[0], 1.0);
}

// At a step's end without a grid point, modes that read no input (the Step's) are updated
// alone; where one changes, the outputs that follow are computed as a full major pass would.
TEST(EvaluatorSchedule, ModesAloneUpdateWithoutOutputsUntilOneChanges) {
  auto cd = Compile(kStepIntoIntegrator);
  Evaluator ev(*cd);
  std::vector<double> x(cd->num_states, 0.0);
  ev.Start(0, x);
  const int sum = BlockIndex(*cd, "sum");
  ev.run().time = 0.25;
  EXPECT_FALSE(ev.UpdateModesMajor());
  EXPECT_EQ(ev.output(sum, 0)[0], 0.0);
  ev.run().time = 0.5;
  EXPECT_TRUE(ev.UpdateModesMajor());
  EXPECT_EQ(ev.output(sum, 0)[0], 1.0);
  ev.run().time = 0.75;
  EXPECT_FALSE(ev.UpdateModesMajor());
  EXPECT_EQ(ev.output(sum, 0)[0], 1.0);
}

}  // namespace
}  // namespace wiresim
