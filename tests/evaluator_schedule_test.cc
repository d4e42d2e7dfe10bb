// The evaluator's flat schedule (engine/evaluator.cc): the right-hand side computes only the
// outputs the derivatives read, and a major pass computes an output again only where a mode
// changed at or before it.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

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

}  // namespace
}  // namespace wiresim
