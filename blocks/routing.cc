// The routing blocks of "Signal routing and logic" (blocks.md version 2): Switch and MinMax,
// which pass one of their inputs on, chosen by the inputs' values.
#include <span>
#include <string>
#include <vector>

#include "blocks/kit.h"

namespace wiresim {
namespace {

// ---------------------------------------------------------------------------------------------
// Switch: in1 where the criterion on in2 holds, else in3, elementwise (width-1 inputs broadcast).
//
//   in1 --> |
//   in2 --> |[Switch] --> out
//   in3 --> |
//
// Each element has a mode (pass in1 or in3). ZC on in2 - threshold ("u2 != 0": on in2): the
// mode is frozen while the solver integrates and changes at the located crossing; where in2
// sits exactly on the threshold at a crossing, the direction decides, and an in2 that stays
// there is decided by the criterion at equality (as Simulink's Switch).
class Switch : public kit::ModalBlock {
 public:
  enum class Criterion { kGreaterEqual, kGreater, kNonZero };

  explicit Switch(const BlockParams& p)
      : ModalBlock(p.Bool("zero_crossing"), 1, 1),
        criterion_(static_cast<Criterion>(kit::Choice(p, "criteria", Criteria()))),
        threshold_(kit::Finite(p, "threshold")) {
    DeclareInput("in1");
    DeclareInput("in2");
    DeclareInput("in3");
    DeclareOutput("out");
  }

  static const std::vector<std::string>& Criteria() {
    static const std::vector<std::string> c = {"u2 >= threshold", "u2 > threshold", "u2 != 0"};
    return c;
  }

  // One mode per output element; a control of width 1 switches every element.
  bool UpdateModes(Context& ctx) const override {
    kit::ElementModes& modes = Modes(ctx);
    if (!zero_crossing()) return false;
    bool changed = false;
    for (size_t i = 0; i < modes.size(); ++i) {
      double g = Distance(kit::Element(ctx.input(1), i));
      changed |= modes.Follow(i, Passes(g), g == 0, ctx.time());
    }
    return changed;
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) const override {
    for (size_t i = 0; i < g.size(); ++i) g[i] = Distance(kit::Element(ctx.input(1), i));
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) const override {
    kit::ElementModes& modes = Modes(ctx);
    for (size_t i = 0; i < modes.size(); ++i) {
      if (directions[i] == 0) continue;
      double g = Distance(kit::Element(ctx.input(1), i));
      // Exactly on the threshold: the criterion as it holds just after the crossing.
      modes.Cross(i, Passes(g != 0 ? g : directions[i]), ctx.time());
    }
  }

  void CalcOutputs(Context& ctx) const override {
    kit::ElementModes& modes = Modes(ctx);
    std::span<double> y = ctx.output(0);
    for (size_t i = 0; i < y.size(); ++i) {
      bool first =
          zero_crossing() ? modes[i] != 0 : Passes(Distance(kit::Element(ctx.input(1), i)));
      y[i] = kit::Element(ctx.input(first ? 0 : 2), i);
    }
  }

 private:
  // The ZC function: in2 - threshold, or in2 for "u2 != 0".
  double Distance(double u2) const {
    return criterion_ == Criterion::kNonZero ? u2 : u2 - threshold_;
  }
  int Passes(double g) const {
    switch (criterion_) {
      case Criterion::kGreaterEqual:
        return g >= 0;
      case Criterion::kGreater:
        return g > 0;
      case Criterion::kNonZero:
        return g != 0;
    }
    return 0;
  }

  const Criterion criterion_;
  const double threshold_;
  // the modes: per element, 1 passes in1, 0 passes in3
};

BlockTypeInfo SwitchInfo() {
  return kit::Describe<Switch>({
      .name = "Switch",
      .family = "Signal routing and logic",
      .description =
          "Passes in1 while the criterion on the control in2 holds, else in3, elementwise (a "
          "width-1 input applies to every element). ZC on in2 - threshold (on in2 for "
          "\"u2 != 0\"): the choice changes at the located crossing; a control that stays "
          "exactly on the threshold is decided by the criterion at equality (\"u2 >= "
          "threshold\" passes in1, \"u2 > threshold\" in3), as Simulink's Switch does. `threshold` "
          "is not used by \"u2 != 0\".",
      .params = {kit::ChoiceParam("criteria", Switch::Criteria(), "when in1 is passed"),
                 {.name = "threshold", .default_value = "0", .description = "compared with in2"},
                 kit::ZeroCrossingParam()},
      .inputs = {{.name = "in1",
                  .width = "inherited",
                  .feedthrough = "yes",
                  .description = "passed while the criterion holds"},
                 {.name = "in2",
                  .width = "inherited",
                  .feedthrough = "yes",
                  .description = "the control"},
                 {.name = "in3",
                  .width = "inherited",
                  .feedthrough = "yes",
                  .description = "passed otherwise"}},
      .outputs = {{.name = "out",
                   .width = "common width of the inputs",
                   .description = "in1 or in3"}},
  });
}
WIRESIM_REGISTER_BLOCK(SwitchInfo);

// ---------------------------------------------------------------------------------------------
// MinMax: the smallest or largest value.
//
//   one input:  in1 (width n) --> [MinMax] --> out (width 1): over the elements of in1
//   several:    in1..inN      --> [MinMax] --> out (common width): across the inputs,
//               elementwise (width-1 inputs broadcast)
//
// Each output element has a mode: which candidate (input, or element) it passes. ZC: one
// function per candidate, the selected value minus the candidate's (for max; the other way for
// min), which falls through zero where that candidate overtakes. At a tie the selection is kept
// (every tied candidate gives the same output); at a major step an overtaken selection goes to
// the first extreme candidate.
class MinMax : public Block {
 public:
  explicit MinMax(const BlockParams& p)
      : max_(kit::Choice(p, "function", {"min", "max"}) == 1),
        zero_crossing_(p.Bool("zero_crossing")) {
    for (const std::string& name : kit::NumberedNames("in", kit::Count(p, "inputs")))
      DeclareInput(name);
    DeclareOutput("out");
  }

  void PropagateWidths(WidthContext& ctx) override {
    if (ctx.num_inputs() == 1) {
      ctx.SetOutputWidth(0, 1);
    } else {
      PropagateElementwise(ctx);
    }
  }

  void Setup() override {
    width_ = kit::ResolvedWidth(*this);
    candidates_ = inputs().size() == 1 ? inputs()[0].width : static_cast<int>(inputs().size());
    if (zero_crossing_) DeclareZeroCrossings(width_ * candidates_);
  }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override { ctx.data<Run>().selected.assign(width_, 0); }

  bool UpdateModes(Context& ctx) const override {
    std::vector<int>& selected = ctx.data<Run>().selected;
    if (!zero_crossing_) return false;
    bool changed = false;
    for (int i = 0; i < width_; ++i) {
      int& s = selected[static_cast<size_t>(i)];
      int best = Extreme(ctx, i);
      if (Value(ctx, i, best) == Value(ctx, i, s)) continue;  // a tie keeps the selection
      s = best;
      changed = true;
    }
    return changed;
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) const override {
    const std::vector<int>& selected = ctx.data<Run>().selected;
    for (int i = 0; i < width_; ++i) {
      const double value = Value(ctx, i, selected[static_cast<size_t>(i)]);
      for (int k = 0; k < candidates_; ++k) {
        double margin = max_ ? value - Value(ctx, i, k) : Value(ctx, i, k) - value;
        g[static_cast<size_t>(i * candidates_ + k)] =
            k == selected[static_cast<size_t>(i)] ? 1 : margin;
      }
    }
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) const override {
    std::vector<int>& selected = ctx.data<Run>().selected;
    for (int i = 0; i < width_; ++i) {
      // The overtaking candidates (margin falling through zero); the most extreme one wins.
      int s = selected[static_cast<size_t>(i)];
      for (int k = 0; k < candidates_; ++k) {
        if (directions[static_cast<size_t>(i * candidates_ + k)] >= 0) continue;
        if (s == selected[static_cast<size_t>(i)] || Better(Value(ctx, i, k), Value(ctx, i, s)))
          s = k;
      }
      selected[static_cast<size_t>(i)] = s;
    }
  }

  void CalcOutputs(Context& ctx) const override {
    std::vector<int>& selected = ctx.data<Run>().selected;
    std::span<double> y = ctx.output(0);
    for (int i = 0; i < width_; ++i)
      y[static_cast<size_t>(i)] =
          Value(ctx, i, zero_crossing_ ? selected[static_cast<size_t>(i)] : Extreme(ctx, i));
  }

 private:
  struct Run : BlockRunData {
    std::vector<int> selected;  // per output element: the candidate passed on
  };
  // Candidate k of output element i.
  double Value(const Context& ctx, int i, int k) const {
    if (inputs().size() == 1) return ctx.input(0)[static_cast<size_t>(k)];
    return kit::Element(ctx.input(k), static_cast<size_t>(i));
  }
  bool Better(double a, double b) const { return max_ ? a > b : a < b; }
  int Extreme(const Context& ctx, int i) const {
    int best = 0;
    for (int k = 1; k < candidates_; ++k)
      if (Better(Value(ctx, i, k), Value(ctx, i, best))) best = k;
    return best;
  }

  const bool max_;
  const bool zero_crossing_;
  int width_ = 0, candidates_ = 0;
};

BlockTypeInfo MinMaxInfo() {
  return kit::Describe<MinMax>({
      .name = "MinMax",
      .family = "Signal routing and logic",
      .description =
          "The smallest or largest value: with one input, over its elements (the output has "
          "width 1); with several, across the inputs, elementwise (a width-1 input applies to "
          "every element). ZC where the selected input changes: the selection is frozen while "
          "the solver integrates and changes at the located instant where another candidate "
          "overtakes it; ties keep the selection, which gives the same value.",
      .params = {kit::ChoiceParam("function", {"min", "max"}, "which extreme"),
                 {.name = "inputs",
                  .kind = ParamKind::kInteger,
                  .default_value = "1",
                  .description = "number of inputs N"},
                 kit::ZeroCrossingParam()},
      .inputs = {{.name = "in1..inN",
                  .width = "inherited",
                  .feedthrough = "yes",
                  .description = "the candidates"}},
      .outputs = {{.name = "out",
                   .width = "1 for one input, else the common width of the inputs",
                   .description = "the min or max"}},
  });
}
WIRESIM_REGISTER_BLOCK(MinMaxInfo);

}  // namespace
}  // namespace wiresim
