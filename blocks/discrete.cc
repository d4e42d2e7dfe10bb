// The Discrete family: ZeroOrderHold and UnitDelay, each at its own sample time (hits at
// k * sample_time), and Memory, which delays by one major step. All are elementwise on vectors.

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/kit.h"
#include "engine/block.h"
#include "engine/block_registry.h"
#include "engine/params.h"
#include "engine/value.h"

namespace wiresim {
namespace {

// ---- ZeroOrderHold ----
//
//   in (inherited; feedthrough) -> [ sample at k*sample_time, hold ] -> out (same width)
//
// At its sample hits the output is the input; in between, the input of the last hit.
class ZeroOrderHold : public Block {
 public:
  explicit ZeroOrderHold(const BlockParams& p) {
    DeclareSampleTime(SampleTime::Discrete(p.Scalar("sample_time"), 0, "sample_time"));
    DeclareInput("in");
    DeclareOutput("out");
  }

  void Setup() override { width_ = kit::ResolvedWidth(*this); }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override { ctx.data<Run>().held.assign(width_, 0.0); }

  void CalcOutputs(Context& ctx) const override {
    std::span<double> y = ctx.output(0);
    if (ctx.is_sample_hit()) {
      CopyInput(ctx, y.data());
    } else {
      const std::vector<double>& held = ctx.data<Run>().held;
      std::copy(held.begin(), held.end(), y.begin());
    }
  }

  void UpdateDiscrete(Context& ctx) const override { CopyInput(ctx, ctx.data<Run>().held.data()); }

 private:
  struct Run : BlockRunData {
    std::vector<double> held;  // the input of the last hit
  };

  void CopyInput(const Context& ctx, double* to) const {
    std::span<const double> u = ctx.input(0);
    const bool broadcast = u.size() == 1;
    for (int i = 0; i < width_; ++i) to[i] = u[broadcast ? 0 : i];
  }

  int width_ = 0;
};

BlockTypeInfo ZeroOrderHoldInfo() {
  return kit::Describe<ZeroOrderHold>(
      {.name = "ZeroOrderHold",
       .family = "Discrete",
       .description =
           "Samples its input at every hit k*sample_time and holds it until the next hit: at a hit "
           "the output is the input of that instant, in between the input of the last hit (0 "
           "before "
           "the first). Elementwise, inherited width.",
       .params = {kit::SampleTimeParam()},
       .inputs = {{.name = "in", .width = "inherited", .feedthrough = "yes", .description = "u"}},
       .outputs = {{.name = "out", .width = "as in", .description = "u sampled and held"}}});
}

// ---- UnitDelay ----
//
//   in (inherited; not feedthrough) -> [ 1/z ] -> out (width of `initial` if a vector, else
//   inherited; width 1 when nothing else decides)
//
// The output is the input of the previous sample hit: `initial` until the first hit, then at
// each hit the output changes to what the input was at the hit before.
class UnitDelay : public Block {
 public:
  explicit UnitDelay(const BlockParams& p) : initial_(kit::ScalarOrVector(p, "initial")) {
    DeclareSampleTime(SampleTime::Discrete(p.Scalar("sample_time"), 0, "sample_time"));
    DeclareInput("in", kInheritedWidth, /*direct_feedthrough=*/false);
    DeclareOutput("out", initial_.width());
  }

  void PropagateWidths(WidthContext& ctx) override { kit::PropagateElementwiseElseScalar(ctx); }

  void Setup() override { width_ = kit::ResolvedWidth(*this); }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override {
    Run& r = ctx.data<Run>();
    r.shown.resize(width_);
    for (int i = 0; i < width_; ++i) r.shown[i] = initial_.at(i);
    r.next = r.shown;
  }

  // Before the hit's outputs: show the input stored at the previous hit.
  void OnSampleHit(Context& ctx) const override {
    Run& r = ctx.data<Run>();
    r.shown = r.next;
  }

  void CalcOutputs(Context& ctx) const override {
    const std::vector<double>& shown = ctx.data<Run>().shown;
    std::copy(shown.begin(), shown.end(), ctx.output(0).begin());
  }

  // After the hit's outputs: store this hit's input for the next one.
  void UpdateDiscrete(Context& ctx) const override {
    std::span<const double> u = ctx.input(0);
    std::vector<double>& next = ctx.data<Run>().next;
    const bool broadcast = u.size() == 1;
    for (size_t i = 0; i < next.size(); ++i) next[i] = u[broadcast ? 0 : i];
  }

 private:
  struct Run : BlockRunData {
    std::vector<double> shown;  // the output: the input of the previous hit
    std::vector<double> next;   // the input of the last hit, shown from the next one
  };

  const kit::Broadcast initial_;
  int width_ = 0;
};

BlockTypeInfo UnitDelayInfo() {
  return kit::Describe<UnitDelay>(
      {.name = "UnitDelay",
       .family = "Discrete",
       .description =
           "A delay of one sample: at every hit k*sample_time the output becomes the input of the "
           "previous hit (`initial` until the first hit has passed). The input is not direct "
           "feedthrough, so a UnitDelay breaks an algebraic loop. Elementwise; the width is that "
           "of "
           "`initial` when it is a vector, else inherited, and 1 when nothing else decides.",
       .params = {kit::SampleTimeParam(),
                  {.name = "initial",
                   .kind = ParamKind::kNumeric,
                   .default_value = "0",
                   .description = "output until the first hit has passed: a scalar or a vector"}},
       .inputs = {{.name = "in", .width = "inherited", .feedthrough = "no", .description = "u"}},
       .outputs = {{.name = "out",
                    .width = "width of initial, or inherited",
                    .description = "u of the previous hit"}}});
}

// ---- Memory ----
//
//   in (inherited; not feedthrough) -> [ one major step ] -> out (width of `initial` if a
//   vector, else inherited; width 1 when nothing else decides)
//
// Simulink's Memory block: the output is the input at the previous major step (the previous
// accepted solver step or event), `initial` until the first has passed. Between major steps
// (the solver's trial evaluations) it holds the input of the last one, so within a step the
// right-hand side sees a constant; the output jumps at each major step.
class Memory : public Block {
 public:
  explicit Memory(const BlockParams& p) {
    const Value& v = p.Numeric("initial");
    if (v.is_matrix())
      throw ParamError("initial", "expected a scalar or a vector, got " + v.ShapeName());
    scalar_initial_ = v.is_scalar();
    initial_ = v.vector();
    DeclareInput("in", kInheritedWidth, /*direct_feedthrough=*/false);
    DeclareOutput("out", scalar_initial_ ? kInheritedWidth : static_cast<int>(initial_.size()));
    DeclareSampleTime(SampleTime::Continuous());
  }

  void PropagateWidths(WidthContext& ctx) override {
    PropagateElementwise(ctx);
    if (ctx.stage() == WidthContext::Stage::kDefault && ctx.output_width(0) == kInheritedWidth) {
      ctx.SetOutputWidth(0, 1);
      if (ctx.input_width(0) == kInheritedWidth) ctx.SetInputWidth(0, 1);
    }
  }

  void Setup() override { width_ = kit::ResolvedWidth(*this); }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override {
    std::vector<double>& held = ctx.data<Run>().held;
    held.resize(width_);
    for (size_t i = 0; i < held.size(); ++i)
      held[i] = initial_[scalar_initial_ ? 0 : static_cast<Eigen::Index>(i)];
  }

  void CalcOutputs(Context& ctx) const override {
    const std::vector<double>& held = ctx.data<Run>().held;
    std::copy(held.begin(), held.end(), ctx.output(0).begin());
  }

  // After every major step's outputs: this step's input is the next step's output.
  void CompleteMajorStep(Context& ctx) const override {
    std::span<const double> u = ctx.input(0);
    std::vector<double>& held = ctx.data<Run>().held;
    for (size_t i = 0; i < held.size(); ++i) held[i] = u[u.size() == 1 ? 0 : i];
  }

 private:
  struct Run : BlockRunData {
    std::vector<double> held;  // the input at the last major step
  };

  Eigen::VectorXd initial_;
  bool scalar_initial_ = true;
  int width_ = 0;
};

BlockTypeInfo MemoryInfo() {
  return kit::Describe<Memory>(
      {.name = "Memory",
       .family = "Discrete",
       .description =
           "Simulink's Memory block: the output is the input at the previous major step (the "
           "previous accepted solver step or event), `initial` until the first major step has "
           "passed, and constant between major steps. The input is not direct feedthrough, so a "
           "Memory breaks an algebraic loop. Elementwise; the width is that of `initial` when it "
           "is "
           "a vector, else inherited, and 1 when nothing else decides.",
       .params = {{.name = "initial",
                   .kind = ParamKind::kNumeric,
                   .default_value = "0",
                   .description =
                       "output until the first major step has passed: a scalar or a vector"}},
       .inputs = {{.name = "in", .width = "inherited", .feedthrough = "no", .description = "u"}},
       .outputs = {{.name = "out",
                    .width = "width of initial, or inherited",
                    .description = "u at the previous major step"}}});
}

}  // namespace

WIRESIM_REGISTER_BLOCK(ZeroOrderHoldInfo);
WIRESIM_REGISTER_BLOCK(UnitDelayInfo);
WIRESIM_REGISTER_BLOCK(MemoryInfo);

}  // namespace wiresim
