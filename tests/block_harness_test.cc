// Tests of the block harness itself (tests/block_harness.h), on blocks with known answers, and
// of the kit's shared helpers (blocks/kit.h).
#include "tests/block_harness.h"

#include <gtest/gtest.h>

#include <vector>

#include "blocks/kit.h"

namespace wiresim {
namespace {

using testing::BlockHarness;
using V = std::vector<double>;

TEST(BlockHarnessTest, SaturationOutputsModesAndCrossings) {
  BlockHarness h("Saturation", "upper: 1, lower: -1");
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(h.SetInputWidths({3}), "");
  ASSERT_EQ(h.block().num_zero_crossings(), 6);
  h.SetInput(0, {0.5, 2, -3});
  h.Start(0);
  EXPECT_EQ(h.Output(), (V{0.5, 1, -1}));
  EXPECT_EQ(h.ZeroCrossings(), (V{-0.5, 1.5, 1, 3, -4, -2}));
  // Modes are frozen between major steps: a minor evaluation beyond the limit is not clamped.
  h.SetInput(0, {1.5, 2, -3});
  h.Minor();
  EXPECT_EQ(h.Output()[0], 1.5);
  EXPECT_TRUE(h.Major());
  EXPECT_EQ(h.Output()[0], 1);
}

TEST(BlockHarnessTest, IntegratorDerivativesAndStates) {
  BlockHarness h("Integrator", "initial: [1, 2]");
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(h.SetInputWidths({kInheritedWidth}), "");
  EXPECT_EQ(h.block().outputs()[0].width, 2);
  h.Start(0);
  EXPECT_EQ(h.state(), (V{1, 2}));
  h.SetInput(0, {3, -4});
  EXPECT_EQ(h.Derivatives(), (V{3, -4}));
  h.SetState({5, 6});
  h.Minor();
  EXPECT_EQ(h.Output(), (V{5, 6}));
}

TEST(BlockHarnessTest, WidthConflictsAndBuildErrorsAreReported) {
  BlockHarness gain("Gain", "gain: [[1, 2], [3, 4]]");
  EXPECT_NE(gain.SetInputWidths({3}, /*expect_error=*/true), "");
  std::string err = BlockHarness::BuildError("Saturation", "upper: -1, lower: 1");
  EXPECT_NE(err.find("test.yaml:3:"), std::string::npos) << err;
  EXPECT_NE(err.find("block 'b' (Saturation): parameter 'lower'"), std::string::npos) << err;
  EXPECT_EQ(BlockHarness::BuildError("Saturation", "upper: 1"), "");
}

TEST(BlockHarnessTest, SampleHitsOfADiscreteBlock) {
  BlockHarness h("UnitDelay", "sample_time: 0.1, initial: 7");
  ASSERT_TRUE(h.ok());
  h.SetInputWidths({1});
  h.Start(0);
  h.SetInput(0, {1});
  h.SampleHit();
  EXPECT_EQ(h.OutputScalar(), 7);
  h.SetInput(0, {2});
  h.SetTime(0.1);
  h.SampleHit();
  EXPECT_EQ(h.OutputScalar(), 1);
}

// ---- the kit ----

TEST(KitTest, ElementModesKeepACrossingsDirectionOnTheThreshold) {
  kit::ElementModes m;
  m.Resize(1, 0);
  m.Cross(0, 1, 2.0);  // a crossing located at t = 2, rising
  EXPECT_FALSE(m.Follow(0, 0, /*on_threshold=*/true, 2.0));
  EXPECT_EQ(m[0], 1);
  EXPECT_TRUE(m.Follow(0, 0, /*on_threshold=*/true, 2.5));  // still there later: threshold mode
  EXPECT_EQ(m[0], 0);
  m.Reset();
  EXPECT_EQ(m[0], 0);
}

TEST(KitTest, SignModesOfSignAndAbs) {
  kit::SignModes sign, abs(/*keep_at_zero=*/true);
  sign.Resize(2);
  abs.Resize(2);
  V u{0, -2};
  EXPECT_TRUE(sign.Follow(u, 0));
  EXPECT_EQ(sign[0], 0);
  EXPECT_EQ(sign[1], -1);
  EXPECT_TRUE(abs.Follow(u, 0));
  EXPECT_EQ(abs[0], 1);  // |0| is 0 in either mode: keeps its own
  EXPECT_EQ(abs[1], -1);
  std::vector<int> directions{-1, 0};
  sign.Cross(u, directions, 1);
  EXPECT_EQ(sign[0], -1);
}

TEST(KitTest, ChoiceParamListsItsOptions) {
  ParamSpec p = kit::ChoiceParam("method", {"linear", "nearest", "cubic"}, "interpolation");
  EXPECT_EQ(p.default_value, "\"linear\"");
  EXPECT_EQ(p.description, "interpolation: \"linear\", \"nearest\" or \"cubic\"");
  EXPECT_EQ(p.choices, (std::vector<std::string>{"linear", "nearest", "cubic"}));
  EXPECT_EQ(kit::BlockLabel("plant.k", "Gain"), "block 'plant.k' (Gain)");
}

TEST(KitTest, CheckInfoRejectsBadDescriptions) {
  BlockTypeInfo info{.name = "X", .family = "F", .description = "d"};
  info.params = {{.name = "a", .default_value = "[1, 2"}};
  EXPECT_THROW(kit::CheckInfo(info), std::logic_error);
  info.params = {{.name = "a", .default_value = "1", .required = true}};
  EXPECT_THROW(kit::CheckInfo(info), std::logic_error);
  info.params = {{.name = "a"}, {.name = "a"}};
  EXPECT_THROW(kit::CheckInfo(info), std::logic_error);
  info.params = {{.name = "a", .default_value = "1"}};
  EXPECT_NO_THROW(kit::CheckInfo(info));
}

}  // namespace
}  // namespace wiresim
