// Tests of blocks/lookup.cc: Lookup1D and Lookup2D against interpolation computed by hand.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/block_harness.h"
#include "tests/switching_util.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using namespace testing;  // the block-test helpers: harness, runs, switching references
using V = std::vector<double>;

// Breakpoints [0, 1, 3], table [0, 2, 3]: slope 2 on [0, 1], 1/2 on [1, 3].
const char* kTable1D = "breakpoints: [0, 1, 3], table: [0, 2, 3]";

TEST(Lookup1DTest, InterpolationAndExtrapolationByHand) {
  const V u = {-1, 0, 0.25, 1, 2, 3, 5};
  struct Case {
    std::string extra;
    V expected;
  };
  for (const Case& c : {
           // linear: below, the first segment continued (slope 2); above, the last (slope 1/2)
           Case{"", {-2, 0, 0.5, 2, 2.5, 3, 4}},
           Case{"extrapolation: clip", {0, 0, 0.5, 2, 2.5, 3, 3}},
           // nearest: 0.25 is nearer 0; 2 is halfway between 1 and 3 and takes the upper one
           Case{"method: nearest", {0, 0, 0, 2, 3, 3, 3}},
       }) {
    SCOPED_TRACE(c.extra);
    BlockHarness h("Lookup1D", std::string(kTable1D) + (c.extra.empty() ? "" : ", " + c.extra));
    h.SetInputWidths({static_cast<int>(u.size())});
    h.SetInput(0, u);
    h.Start(0);
    EXPECT_EQ(h.Output(), c.expected);
  }
}

TEST(Lookup1DTest, InADiagramOnARamp) {
  // u = t - 1 from a Ramp: the table's value at every output time, computed by hand above.
  RunResult r = RunYaml(Diagram(std::string(R"(  ramp: {type: Ramp, initial: -1}
  tab: {type: Lookup1D, )") + kTable1D +
                                    R"(}
  scope: {type: Scope, inputs: [y]}
)",
                                "  - ramp -> tab\n  - tab -> scope.y\n",
                                "stop_time: 6, output_interval: 0.25"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  for (const auto& row : Scope(r).rows) {
    double u = row[0] - 1;
    double y = u < 1 ? 2 * u : 2 + 0.5 * (u - 1);
    EXPECT_NEAR(row[1], y, 1e-14) << "u=" << u;
  }
}

TEST(Lookup1DTest, BadTablesAreLocatedErrors) {
  std::string err =
      BlockHarness::BuildError("Lookup1D", "breakpoints: [0, 2, 1], table: [1, 2, 3]");
  EXPECT_TRUE(Contains(err, "test.yaml:3:")) << err;
  EXPECT_TRUE(Contains(err, "parameter 'breakpoints': must be strictly increasing")) << err;
  err = BlockHarness::BuildError("Lookup1D", "breakpoints: [0, 1, 1], table: [1, 2, 3]");
  EXPECT_TRUE(Contains(err, "strictly increasing")) << err;
  err = BlockHarness::BuildError("Lookup1D", "breakpoints: [0, 1], table: [1, 2, 3]");
  EXPECT_TRUE(Contains(err, "parameter 'table': has 3 values but breakpoints has 2")) << err;
  err = BlockHarness::BuildError("Lookup1D", "breakpoints: [0], table: [1]");
  EXPECT_TRUE(Contains(err, "at least 2")) << err;
  err = BlockHarness::BuildError("Lookup1D", "table: [1, 2]");
  EXPECT_TRUE(Contains(err, "missing required parameter 'breakpoints'")) << err;
  err = BlockHarness::BuildError("Lookup1D", "breakpoints: [0, 1], table: [1, 2], method: cubic");
  EXPECT_TRUE(Contains(err, "'cubic' is not one of 'linear', 'nearest'")) << err;
}

// Rows [0, 1], columns [0, 2, 4]; table(r, c) = 10 r + c at the nodes, which bilinear
// interpolation (and its linear extrapolation) reproduces everywhere.
const char* kTable2D =
    "row_breakpoints: [0, 1], column_breakpoints: [0, 2, 4], table: [[0, 2, 4], [10, 12, 14]]";

TEST(Lookup2DTest, BilinearByHand) {
  BlockHarness h("Lookup2D", kTable2D);
  h.SetInputWidths({4, 4});
  h.SetInput("row", {0.5, 0.25, 2, -1});
  h.SetInput("column", {1, 3, 5, -2});
  h.Start(0);
  EXPECT_EQ(h.Output(), (V{6, 5.5, 25, -12}));
  BlockHarness clip("Lookup2D", std::string(kTable2D) + ", extrapolation: clip");
  clip.SetInputWidths({4, 1});
  clip.SetInput("row", {0.5, 0.25, 2, -1});
  clip.SetInput("column", {5});
  clip.Start(0);
  EXPECT_EQ(clip.Output(), (V{9, 6.5, 14, 4}));
}

TEST(Lookup2DTest, ANonPlanarCellByHand) {
  // One cell with corners 0, 1 (row 0) and 2, 7 (row 1): f(r, c) = c + 2 r + 4 r c, the
  // bilinear interpolant, at (0.5, 0.5): 0.5 + 1 + 1 = 2.5; at (0.25, 0.75): 0.75 + 0.5 + 0.75.
  BlockHarness h("Lookup2D",
                 "row_breakpoints: [0, 1], column_breakpoints: [0, 1], table: [[0, 1], [2, 7]]");
  h.SetInputWidths({2, 2});
  h.SetInput("row", {0.5, 0.25});
  h.SetInput("column", {0.5, 0.75});
  h.Start(0);
  EXPECT_EQ(h.Output(), (V{2.5, 2.0}));
}

TEST(Lookup2DTest, BadShapesAreLocatedErrors) {
  std::string err = BlockHarness::BuildError(
      "Lookup2D",
      "row_breakpoints: [0, 1], column_breakpoints: [0, 1, 2], table: [[1, 2], [3, 4]]");
  EXPECT_TRUE(Contains(err, "parameter 'table': is 2x2 but must be 2x3")) << err;
  err = BlockHarness::BuildError(
      "Lookup2D", "row_breakpoints: [1, 0], column_breakpoints: [0, 1], table: [[1, 2], [3, 4]]");
  EXPECT_TRUE(Contains(err, "parameter 'row_breakpoints': must be strictly increasing")) << err;
}

}  // namespace
}  // namespace wiresim
