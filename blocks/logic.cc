// The logic blocks of "Signal routing and logic" (blocks.md version 2): Relay,
// RelationalOperator, LogicalOperator. Outputs that are truth values are 1 or 0; inputs that
// are truth values are true where nonzero.
#include <span>
#include <string>
#include <vector>

#include "blocks/kit.h"

namespace wiresim {
namespace {

// ---------------------------------------------------------------------------------------------
// Relay: on/off with hysteresis, elementwise.
//
//   in --> [Relay] --> out   (inherited width)
//
// Each element has a state, on or off, that is kept between the two points: it turns on when
// u >= on_point and off when u <= off_point; where both hold (u = on_point = off_point) it keeps
// its state. The state is a mode: frozen while the solver integrates, changed at major steps
// and, with zero_crossing, at the located crossings of u - on_point (rising, while off) and
// u - off_point (falling, while on). Without zero_crossing the state is still kept, and changes
// at major steps only.
class Relay : public Block {
 public:
  explicit Relay(const BlockParams& p)
      : zero_crossing_(p.Bool("zero_crossing")),
        on_point_(kit::Finite(p, "on_point")),
        off_point_(kit::Finite(p, "off_point")),
        on_value_(kit::Finite(p, "on_value")),
        off_value_(kit::Finite(p, "off_value")),
        initially_on_(kit::Choice(p, "initial", {"off", "on"}) == 1) {
    if (on_point_ < off_point_)
      throw ParamError("on_point", "must not be below off_point (" + FormatDouble(off_point_) +
                                       "), got " + FormatDouble(on_point_) +
                                       ": the relay would turn on and off at once");
    DeclareInput("in");
    DeclareOutput("out");
  }

  void Setup() override {
    width_ = kit::ResolvedWidth(*this);
    if (zero_crossing_) DeclareZeroCrossings(2 * width_);
  }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override { ctx.data<Run>().on.assign(width_, initially_on_); }

  bool UpdateModes(Context& ctx) const override {
    std::vector<bool>& on = ctx.data<Run>().on;
    std::span<const double> u = ctx.input(0);
    bool changed = false;
    for (size_t i = 0; i < on.size(); ++i) {
      const bool next = Next(on[i], kit::Element(u, i));
      changed |= next != on[i];
      on[i] = next;
    }
    return changed;
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) const override {
    std::span<const double> u = ctx.input(0);
    for (int i = 0; i < width_; ++i) {
      g[2 * i] = kit::Element(u, i) - on_point_;
      g[2 * i + 1] = kit::Element(u, i) - off_point_;
    }
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) const override {
    std::vector<bool>& on = ctx.data<Run>().on;
    for (size_t i = 0; i < on.size(); ++i) {
      if (!on[i] && directions[2 * i] > 0)
        on[i] = true;
      else if (on[i] && directions[2 * i + 1] < 0)
        on[i] = false;
    }
  }

  void CalcOutputs(Context& ctx) const override {
    const std::vector<bool>& on = ctx.data<Run>().on;
    std::span<double> y = ctx.output(0);
    for (size_t i = 0; i < y.size(); ++i) y[i] = on[i] ? on_value_ : off_value_;
  }

 private:
  struct Run : BlockRunData {
    std::vector<bool> on;  // per element
  };

  bool Next(bool on, double u) const {
    const bool turn_on = u >= on_point_, turn_off = u <= off_point_;
    if (turn_on && turn_off) return on;
    return turn_on || (on && !turn_off);
  }

  const bool zero_crossing_;
  const double on_point_, off_point_, on_value_, off_value_;
  const bool initially_on_;
  int width_ = 0;
};

BlockTypeInfo RelayInfo() {
  return kit::Describe<Relay>({
      .name = "Relay",
      .family = "Signal routing and logic",
      .description =
          "An on/off switch with hysteresis, elementwise: each element turns on (outputs "
          "`on_value`) when u >= on_point and off (outputs `off_value`) when u <= off_point, and "
          "keeps its state in between; where both hold (u = on_point = off_point) it keeps its "
          "state. on_point < off_point is an error. It starts in the state `initial`, then "
          "follows its input from the start time on (as Simulink's Relay). ZC at both points: "
          "the state changes at the located crossing; with zero_crossing: false it still keeps "
          "its state, and switches at solver steps.",
      .params = {{.name = "on_point", .default_value = "0", .description = "turns on at u >= this"},
                 {.name = "off_point",
                  .default_value = "0",
                  .description = "turns off at u <= this; not above on_point"},
                 {.name = "on_value", .default_value = "1", .description = "output when on"},
                 {.name = "off_value", .default_value = "0", .description = "output when off"},
                 kit::ChoiceParam("initial", {"off", "on"}, "the state at the start"),
                 kit::ZeroCrossingParam()},
      .inputs = {{.name = "in", .width = "inherited", .feedthrough = "yes", .description = "u"}},
      .outputs = {{.name = "out", .width = "width of in", .description = "on_value or off_value"}},
  });
}
WIRESIM_REGISTER_BLOCK(RelayInfo);

// ---------------------------------------------------------------------------------------------
// RelationalOperator: 1 where in1 <op> in2 holds, else 0, elementwise (width-1 inputs broadcast).
//
//   in1 --> |
//           |[RelationalOperator] --> out
//   in2 --> |
//
// For the four orderings each element has a mode (the result), ZC on in1 - in2: frozen while
// the solver integrates, set at the located crossing (where in1 = in2 exactly, the direction
// decides), and following the inputs at major steps (an input pair that stays equal gives the
// relation's value at equality). == and != have no crossing to locate: evaluated directly.
class RelationalOperator : public kit::ModalBlock {
 public:
  enum class Op { kLess, kLessEqual, kGreater, kGreaterEqual, kEqual, kNotEqual };

  explicit RelationalOperator(const BlockParams& p)
      : RelationalOperator(p, static_cast<Op>(kit::Choice(p, "operator", Operators()))) {}

  static const std::vector<std::string>& Operators() {
    static const std::vector<std::string> ops = {"<", "<=", ">", ">=", "==", "!="};
    return ops;
  }

  bool UpdateModes(Context& ctx) const override {
    kit::ElementModes& modes = Modes(ctx);
    if (!zero_crossing()) return false;
    bool changed = false;
    for (size_t i = 0; i < modes.size(); ++i) {
      double a = kit::Element(ctx.input(0), i), b = kit::Element(ctx.input(1), i);
      changed |= modes.Follow(i, Holds(a, b), a == b, ctx.time());
    }
    return changed;
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) const override {
    for (size_t i = 0; i < g.size(); ++i)
      g[i] = kit::Element(ctx.input(0), i) - kit::Element(ctx.input(1), i);
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) const override {
    kit::ElementModes& modes = Modes(ctx);
    for (size_t i = 0; i < modes.size(); ++i) {
      if (directions[i] == 0) continue;
      double a = kit::Element(ctx.input(0), i), b = kit::Element(ctx.input(1), i);
      // Exactly equal at the crossing: the relation as it holds just after it.
      int after = a != b ? Holds(a, b) : Holds(directions[i], 0);
      modes.Cross(i, after, ctx.time());
    }
  }

  void CalcOutputs(Context& ctx) const override {
    kit::ElementModes& modes = Modes(ctx);
    std::span<double> y = ctx.output(0);
    for (size_t i = 0; i < y.size(); ++i)
      y[i] = zero_crossing() ? modes[i]
                             : Holds(kit::Element(ctx.input(0), i), kit::Element(ctx.input(1), i));
  }

 private:
  int Holds(double a, double b) const {
    switch (op_) {
      case Op::kLess:
        return a < b;
      case Op::kLessEqual:
        return a <= b;
      case Op::kGreater:
        return a > b;
      case Op::kGreaterEqual:
        return a >= b;
      case Op::kEqual:
        return a == b;
      case Op::kNotEqual:
        return a != b;
    }
    return 0;
  }

  // == and != have no crossing to locate.
  RelationalOperator(const BlockParams& p, Op op)
      : ModalBlock(p.Bool("zero_crossing") && op != Op::kEqual && op != Op::kNotEqual, 1, 0),
        op_(op) {
    DeclareInput("in1");
    DeclareInput("in2");
    DeclareOutput("out");
  }

  const Op op_;  // the modes: per element, the result, 1 or 0
};

BlockTypeInfo RelationalOperatorInfo() {
  return kit::Describe<RelationalOperator>({
      .name = "RelationalOperator",
      .family = "Signal routing and logic",
      .description =
          "1 where `in1 operator in2` holds, else 0, elementwise (a width-1 input applies to "
          "every element). For <, <=, > and >= ZC on in1 - in2: the result changes at the "
          "located crossing, and inputs that stay equal give the relation's value at equality; "
          "== and != are evaluated directly (there is no crossing to locate).",
      .params = {kit::ChoiceParam("operator", RelationalOperator::Operators(), "the relation"),
                 kit::ZeroCrossingParam()},
      .inputs = {{.name = "in1", .width = "inherited", .feedthrough = "yes", .description = "a"},
                 {.name = "in2", .width = "inherited", .feedthrough = "yes", .description = "b"}},
      .outputs = {{.name = "out",
                   .width = "common width of the inputs",
                   .description = "1 where a operator b, else 0"}},
  });
}
WIRESIM_REGISTER_BLOCK(RelationalOperatorInfo);

// ---------------------------------------------------------------------------------------------
// LogicalOperator: AND, OR, NAND, NOR, XOR or NOT of its inputs, elementwise; nonzero is true.
//
//   in1 --> |
//   ...     |[LogicalOperator] --> out      (1 or 0)
//   inN --> |
//
// With one input and an operator other than NOT, the operator applies across the elements of
// that input and the output has width 1 (as Simulink's Logical Operator with one input).
class LogicalOperator : public Block {
 public:
  enum class Op { kAnd, kOr, kNand, kNor, kXor, kNot };

  explicit LogicalOperator(const BlockParams& p)
      : op_(static_cast<Op>(kit::Choice(p, "operator", Operators()))) {
    int n = p.IsSet("inputs") ? kit::Count(p, "inputs") : (op_ == Op::kNot ? 1 : 2);
    if (op_ == Op::kNot && n != 1)
      throw ParamError("inputs", "NOT takes one input, got " + std::to_string(n));
    for (const std::string& name : kit::NumberedNames("in", n)) DeclareInput(name);
    DeclareOutput("out");
  }

  static const std::vector<std::string>& Operators() {
    static const std::vector<std::string> ops = {"AND", "OR", "NAND", "NOR", "XOR", "NOT"};
    return ops;
  }

  void PropagateWidths(WidthContext& ctx) override {
    if (ctx.num_inputs() == 1 && op_ != Op::kNot) {
      ctx.SetOutputWidth(0, 1);
    } else {
      PropagateElementwise(ctx);
    }
  }

  void CalcOutputs(Context& ctx) const override {
    std::span<double> y = ctx.output(0);
    const int n = static_cast<int>(inputs().size());
    if (n == 1 && op_ != Op::kNot) {
      std::span<const double> u = ctx.input(0);
      int count = 0;
      for (double x : u) count += x != 0;
      y[0] = Apply(count, static_cast<int>(u.size()));
      return;
    }
    for (size_t i = 0; i < y.size(); ++i) {
      int count = 0;
      for (int j = 0; j < n; ++j) count += kit::Element(ctx.input(j), i) != 0;
      y[i] = Apply(count, n);
    }
  }

 private:
  // The operator on `count` true inputs out of `n`.
  double Apply(int count, int n) const {
    switch (op_) {
      case Op::kAnd:
        return count == n;
      case Op::kOr:
        return count > 0;
      case Op::kNand:
        return count != n;
      case Op::kNor:
        return count == 0;
      case Op::kXor:
        return count % 2 == 1;
      case Op::kNot:
        return count == 0;
    }
    return 0;
  }

  const Op op_;
};

BlockTypeInfo LogicalOperatorInfo() {
  return kit::Describe<LogicalOperator>({
      .name = "LogicalOperator",
      .family = "Signal routing and logic",
      .description =
          "The logical operator of its inputs in1..inN, elementwise: nonzero is true, the output "
          "is 1 or 0; XOR is true for an odd number of true inputs; NOT takes one input. With "
          "one input and another operator, the operator applies across that input's elements "
          "and the output has width 1 (as Simulink's Logical Operator). No zero crossings: "
          "feed it from blocks that locate their own (RelationalOperator, Relay).",
      .params = {kit::ChoiceParam("operator", LogicalOperator::Operators(), "the operator"),
                 {.name = "inputs",
                  .kind = ParamKind::kInteger,
                  .description = "number of inputs N (2; NOT: 1, its only allowed value)"}},
      .inputs = {{.name = "in1..inN",
                  .width = "inherited",
                  .feedthrough = "yes",
                  .description = "truth values, nonzero is true"}},
      .outputs = {{.name = "out",
                   .width = "common width of the inputs (1 for one input, except NOT)",
                   .description = "1 or 0"}},
  });
}
WIRESIM_REGISTER_BLOCK(LogicalOperatorInfo);

}  // namespace
}  // namespace wiresim
