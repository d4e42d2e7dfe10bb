// The "Sinks and control of the run" family of blocks.md: blocks with inputs only.
//
//   Scope, Terminator, Stop
//
// Their inputs are declared with direct feedthrough (they have no outputs, so this creates no
// loop) so that the sorted order computes what feeds them first.
#include <memory>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "blocks/kit.h"
#include "engine/block.h"
#include "engine/block_registry.h"
#include "engine/params.h"
#include "engine/value.h"

namespace wiresim {
namespace {

// Scope: records its inputs on the output grid, every `decimation`-th point.
//
//   name1 --> |
//   ...       |[Scope]      (one input per name, each of inherited width)
//   nameN --> |
//
// The engine writes the CSV from the inputs (DeclareRecording); the block computes nothing.
class Scope : public Block {
 public:
  explicit Scope(const BlockParams& params) {
    const std::vector<std::string>& names = params.Names("inputs");
    if (names.empty())
      throw ParamError("inputs", "needs at least one name (or a count n for in1..inn)");
    std::set<std::string> seen;
    for (const std::string& name : names) {
      if (!seen.insert(name).second)
        throw ParamError("inputs", "names '" + name + "' twice; input names must be unique");
      // The CSV's first column is `time`: an input of that name would give two.
      if (name == "time")
        throw ParamError("inputs",
                         "'time' is the name of the CSV's first column; name the input "
                         "otherwise (t, clock, ...)");
      DeclareInput(name);
    }
    int decimation = params.Integer("decimation");
    if (decimation < 1)
      throw ParamError("decimation",
                       "must be a positive whole number (1 records every output "
                       "point), got " +
                           std::to_string(decimation));
    DeclareRecording(decimation);
  }

  // Each input keeps the width of what feeds it; nothing ties them together.
  void PropagateWidths(WidthContext& /*ctx*/) override {}
  void CalcOutputs(Context& /*ctx*/) const override {}
};

BlockTypeInfo ScopeInfo() {
  return kit::Describe<Scope>(
      {.name = "Scope",
       .family = "Sinks and control of the run",
       .description =
           "Records its inputs on the output grid (every `decimation`-th point of it) and writes "
           "them to one CSV file, DIR/<block name>.csv: a column `time`, then one column per "
           "input named after it (`name[1]`...`name[n]` for an input of width n).",
       .params = {{.name = "inputs",
                   .kind = ParamKind::kNamesOrCount,
                   .default_value = "1",
                   .description = "a list of input names, or a count n meaning in1..inn"},
                  {.name = "decimation",
                   .kind = ParamKind::kInteger,
                   .default_value = "1",
                   .description = "record every n-th point of the output grid"}},
       .inputs = {{.name = "one per name",
                   .width = "inherited",
                   .feedthrough = "yes",
                   .description = "the recorded signals"}}});
}
WIRESIM_REGISTER_BLOCK(ScopeInfo);

// Terminator: swallows a signal.
//
//   in --> [Terminator]   (inherited width)
class Terminator : public Block {
 public:
  explicit Terminator(const BlockParams& /*params*/) { DeclareInput("in"); }

  void PropagateWidths(WidthContext& /*ctx*/) override {}
  void CalcOutputs(Context& /*ctx*/) const override {}
};

BlockTypeInfo TerminatorInfo() {
  return kit::Describe<Terminator>(
      {.name = "Terminator",
       .family = "Sinks and control of the run",
       .description = "Swallows a signal: connect an output nothing else uses.",
       .inputs = {
           {.name = "in", .width = "inherited", .feedthrough = "yes", .description = "ignored"}}});
}
WIRESIM_REGISTER_BLOCK(TerminatorInfo);

// Stop: ends the run at the instant its input first becomes positive.
//
//   in --> [Stop]   (inherited width: any element)
//
// ZC: one function per element, g = u; a rising crossing located by the solver stops the run
// there. At every major step an input already positive stops it too (positive at the start,
// or `zero_crossing: false`, which then stops at the first step after the crossing).
class Stop : public Block {
 public:
  explicit Stop(const BlockParams& params)
      : fail_(params.Bool("fail")),
        zero_crossing_(params.Bool("zero_crossing")),
        name_(params.block_name()) {
    DeclareInput("in");
  }

  void PropagateWidths(WidthContext& /*ctx*/) override {}

  void Setup() override {
    if (zero_crossing_) DeclareZeroCrossings(inputs().at(0).width);
  }

  void CalcOutputs(Context& /*ctx*/) const override {}

  bool UpdateModes(Context& ctx) const override {
    std::span<const double> u = ctx.input(0);
    for (size_t i = 0; i < u.size(); ++i)
      if (u[i] > 0) {
        RequestStop(ctx, i);
        break;
      }
    return false;
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) const override {
    std::span<const double> u = ctx.input(0);
    for (size_t i = 0; i < g.size(); ++i) g[i] = u[i];
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) const override {
    for (size_t i = 0; i < directions.size(); ++i)
      if (directions[i] > 0) {
        RequestStop(ctx, i);
        break;
      }
  }

 private:
  void RequestStop(Context& ctx, size_t element) const {
    std::string which = ctx.input(0).size() > 1 ? " element " + std::to_string(element + 1) : "";
    ctx.RequestStop(fail_, kit::BlockLabel(name_, "Stop") + ":" + which +
                               " input became positive at t=" + FormatDouble(ctx.time()));
  }

  const bool fail_;
  const bool zero_crossing_;
  const std::string name_;
};

BlockTypeInfo StopInfo() {
  return kit::Describe<Stop>(
      {.name = "Stop",
       .family = "Sinks and control of the run",
       .description =
           "Ends the run at the instant its input (any element of it) first becomes positive; "
           "the solver locates that instant (ZC). With `fail: true` that ending is a failure: "
           "the exit status is 1. Example: `abs(theta) - pi/2` stops the run when the robot "
           "falls. An input that is exactly 0 at the start and rises becomes positive at the "
           "start itself (blocks.md's rule: the start counts as a crossing in the direction the "
           "input leaves the threshold), so the run ends at the start; to stop at a later "
           "instant, give the input a start below 0 (a threshold above its initial value). With "
           "zero_crossing: false there is no located instant: the first major step at which the "
           "input is positive ends the run.",
       .params = {{.name = "fail",
                   .kind = ParamKind::kBool,
                   .default_value = "false",
                   .description = "the stop is a failure (exit status 1)"},
                  ZeroCrossingParam()},
       .inputs = {{.name = "in",
                   .width = "inherited",
                   .feedthrough = "yes",
                   .description = "stops the run when positive"}}});
}
WIRESIM_REGISTER_BLOCK(StopInfo);

}  // namespace
}  // namespace wiresim
