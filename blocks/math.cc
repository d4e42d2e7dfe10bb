// The "Math and routing" family of blocks.md: memoryless functions of the inputs, and blocks that
// regroup signals.
//
//   Gain, Sum, Product, Fcn, Abs, Sign, Saturation, Mux, Demux
//
// Elementwise blocks work on every element of an inherited-width signal; a width-1 input or a
// scalar parameter applies to every element. Abs, Sign and Saturation are ZC blocks: with
// `zero_crossing: true` each element has a mode, frozen while the solver integrates, updated
// from the input at every major step and set at the located crossing.
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/kit.h"
#include "engine/block.h"
#include "engine/block_registry.h"
#include "engine/expression.h"
#include "engine/params.h"
#include "engine/value.h"

namespace wiresim {
namespace {

using kit::Element;
using kit::NumberedNames;
using kit::PropagateParamWidth;

// ---------------------------------------------------------------------------------------------

// Gain: a scalar or vector gain multiplies elementwise; a matrix K gives K*u.
//
//   in --> [Gain] --> out
//   scalar: out width = in width; vector of n: out width n (in width n or 1);
//   matrix r x c: in width c, out width r.
class Gain : public Block {
 public:
  explicit Gain(const BlockParams& params) {
    const Value& k = params.Numeric("gain");
    matrix_ = k.is_matrix();
    k_ = matrix_ ? k.matrix() : Eigen::MatrixXd(k.vector());
    if (!k_.allFinite()) throw ParamError("gain", "must be finite, got " + k.ToString());
    if (k_.size() == 0) throw ParamError("gain", "must not be empty");
    DeclareInput("in");
    DeclareOutput("out");
  }

  void PropagateWidths(WidthContext& ctx) override {
    if (matrix_) {
      int cols = static_cast<int>(k_.cols()), rows = static_cast<int>(k_.rows());
      int in = ctx.input_width(0);
      if (in != kInheritedWidth && in != cols)
        throw WidthError("input has width " + std::to_string(in) + " but gain is a " +
                         std::to_string(rows) + "x" + std::to_string(cols) +
                         " matrix (the input must have width " + std::to_string(cols) + ")");
      ctx.SetInputWidth(0, cols);
      ctx.SetOutputWidth(0, rows);
    } else if (k_.size() > 1) {
      PropagateParamWidth(ctx, static_cast<int>(k_.size()), "gain");
    } else {
      PropagateElementwise(ctx);
    }
  }

  void CalcOutputs(Context& ctx) const override {
    std::span<const double> u = ctx.input(0);
    std::span<double> y = ctx.output(0);
    if (matrix_) {
      for (Eigen::Index r = 0; r < k_.rows(); ++r) {
        double sum = 0;
        for (Eigen::Index c = 0; c < k_.cols(); ++c) sum += k_(r, c) * u[static_cast<size_t>(c)];
        y[static_cast<size_t>(r)] = sum;
      }
    } else if (k_.size() == 1) {
      double k = k_(0, 0);
      for (size_t i = 0; i < y.size(); ++i) y[i] = k * u[i];
    } else {
      for (size_t i = 0; i < y.size(); ++i)
        y[i] = k_(static_cast<Eigen::Index>(i), 0) * Element(u, i);
    }
  }

 private:
  bool matrix_ = false;
  Eigen::MatrixXd k_;  // a vector gain is one column
};

BlockTypeInfo GainInfo() {
  return kit::Describe<Gain>(
      {.name = "Gain",
       .family = "Math and routing",
       .description =
           "Multiplies its input by `gain`. A scalar or a vector gain multiplies elementwise (a "
           "vector of n gives an output of width n); a matrix K gives K*u, whose width is the "
           "number of rows of K, and the input must have as many elements as K has columns.",
       .params = {{.name = "gain",
                   .kind = ParamKind::kNumeric,
                   .required = true,
                   .description = "scalar, vector or matrix"}},
       .inputs = {{.name = "in",
                   .width = "inherited (cols of a matrix gain)",
                   .feedthrough = "yes",
                   .description = "u"}},
       .outputs = {{.name = "out",
                    .width = "inherited (rows of a matrix gain)",
                    .description = "gain*u, or K*u"}}});
}
WIRESIM_REGISTER_BLOCK(GainInfo);

// ---------------------------------------------------------------------------------------------

// Sum and Product: a signed sum or a product/quotient of N inputs, elementwise, one character
// of their text parameter per input.
//
//   in1 --> |
//   ...     |[Sum] --> out      (width: the common width; width-1 inputs broadcast)
//   inN --> |
std::vector<bool> ParseOps(const BlockParams& params, const std::string& param, char plain,
                           char inverted) {
  const std::string& text = params.Text(param);
  std::string accepted = std::string("'") + plain + "' or '" + inverted + "'";
  if (text.empty())
    throw ParamError(param, "needs one character per input, " + accepted + ", got nothing");
  std::vector<bool> inverse;
  for (size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (c != plain && c != inverted)
      throw ParamError(param, "character " + std::to_string(i + 1) + " of '" + text + "' is '" +
                                  std::string(1, c) + "'; each character must be " + accepted);
    inverse.push_back(c == inverted);
  }
  return inverse;
}

class Sum : public Block {
 public:
  explicit Sum(const BlockParams& params) {
    for (bool minus : ParseOps(params, "signs", '+', '-')) sign_.push_back(minus ? -1.0 : 1.0);
    for (const std::string& name : NumberedNames("in", static_cast<int>(sign_.size())))
      DeclareInput(name);
    DeclareOutput("out");
  }

  void CalcOutputs(Context& ctx) const override {
    std::span<double> y = ctx.output(0);
    if (y.size() != 1) return SumVectors(ctx, y);
    // Scalars: the same sums, without a broadcast test per element. The vector loop is out of
    // line so that this path saves no registers (callgrind, o1-style loop: 50 -> ~20
    // instructions a call).
    double sum = 0;
    for (size_t j = 0; j < sign_.size(); ++j)
      sum += sign_[j] * ctx.input_scalar(static_cast<int>(j));
    y[0] = sum;
  }

 private:
  [[gnu::noinline]] void SumVectors(Context& ctx, std::span<double> y) const {
    for (size_t i = 0; i < y.size(); ++i) y[i] = 0;
    for (size_t j = 0; j < sign_.size(); ++j) {
      std::span<const double> u = ctx.input(static_cast<int>(j));
      for (size_t i = 0; i < y.size(); ++i) y[i] += sign_[j] * Element(u, i);
    }
  }

  std::vector<double> sign_;
};

BlockTypeInfo SumInfo() {
  return kit::Describe<Sum>(
      {.name = "Sum",
       .family = "Math and routing",
       .description =
           "The signed sum of its inputs, elementwise: `signs` has one character per input, '+' "
           "or '-', and the inputs are in1..inN in that order. Width-1 inputs apply to every "
           "element.",
       .params = {{.name = "signs",
                   .kind = ParamKind::kText,
                   .default_value = "\"++\"",
                   .description = "one '+' or '-' per input"}},
       .inputs = {{.name = "in1..inN",
                   .width = "inherited",
                   .feedthrough = "yes",
                   .description = "the terms, N = length of signs"}},
       .outputs = {{.name = "out",
                    .width = "common width of the inputs",
                    .description = "the signed sum"}}});
}
WIRESIM_REGISTER_BLOCK(SumInfo);

class Product : public Block {
 public:
  explicit Product(const BlockParams& params) : divide_(ParseOps(params, "ops", '*', '/')) {
    for (const std::string& name : NumberedNames("in", static_cast<int>(divide_.size())))
      DeclareInput(name);
    DeclareOutput("out");
  }

  void CalcOutputs(Context& ctx) const override {
    std::span<double> y = ctx.output(0);
    for (size_t i = 0; i < y.size(); ++i) y[i] = 1;
    for (size_t j = 0; j < divide_.size(); ++j) {
      std::span<const double> u = ctx.input(static_cast<int>(j));
      if (divide_[j]) {
        for (size_t i = 0; i < y.size(); ++i) y[i] /= Element(u, i);
      } else {
        for (size_t i = 0; i < y.size(); ++i) y[i] *= Element(u, i);
      }
    }
  }

 private:
  std::vector<bool> divide_;
};

BlockTypeInfo ProductInfo() {
  return kit::Describe<Product>(
      {.name = "Product",
       .family = "Math and routing",
       .description =
           "The product of its inputs, elementwise: `ops` has one character per input, '*' to "
           "multiply by it or '/' to divide by it, starting from 1 (so \"/\" gives 1/u). Width-1 "
           "inputs apply to every element. Division by zero follows IEEE arithmetic.",
       .params = {{.name = "ops",
                   .kind = ParamKind::kText,
                   .default_value = "\"**\"",
                   .description = "one '*' or '/' per input"}},
       .inputs = {{.name = "in1..inN",
                   .width = "inherited",
                   .feedthrough = "yes",
                   .description = "the factors, N = length of ops"}},
       .outputs = {
           {.name = "out", .width = "common width of the inputs", .description = "the product"}}});
}
WIRESIM_REGISTER_BLOCK(ProductInfo);

// ---------------------------------------------------------------------------------------------

// Fcn: a scalar expression over its inputs u1..uN (u with one input), t and the workspace.
//
//   in1 --> |
//   ...     |[Fcn: expr] --> out    (every port width 1)
//   inN --> |
class Fcn : public Block {
 public:
  explicit Fcn(const BlockParams& params) : num_inputs_(kit::Count(params, "inputs")) {
    std::vector<std::string> names = NumberedNames("u", num_inputs_);
    if (num_inputs_ == 1) names.push_back("u");
    names.push_back("t");
    // The block keeps the parsed expression; each run evaluates a copy bound to its own
    // variables (NewRunData).
    expr_.emplace(params.Text("expr"), params.workspace(), names, "expr");
    try {
      expr_->Evaluate();
    } catch (...) {
      throw ParamError("expr", "cannot evaluate '" + params.Text("expr") + "'");
    }
    for (const std::string& name : NumberedNames("in", num_inputs_)) DeclareInput(name, 1);
    DeclareOutput("out", 1);
    DeclareSampleTime(expr_->Uses("t") ? SampleTime::Continuous() : SampleTime::Inherited());
  }

  // The run's copy of the expression, its variables bound to the run's storage (and parsed
  // again for them here, not on the run's hot path).
  std::unique_ptr<BlockRunData> NewRunData() const override {
    auto run = std::make_unique<Run>(expr_->Clone());
    // vars: u1..uN, then t; `u` shares u1's storage.
    run->vars.assign(static_cast<size_t>(num_inputs_) + 1, 0.0);
    std::vector<std::string> names = NumberedNames("u", num_inputs_);
    std::vector<double*> storage;
    for (double& v : run->vars) storage.push_back(&v);
    storage.pop_back();  // u1..uN
    if (num_inputs_ == 1) {
      names.push_back("u");
      storage.push_back(&run->vars[0]);
    }
    names.push_back("t");
    storage.push_back(&run->vars.back());
    run->expr.Bind(names, storage);
    return run;
  }

  void CalcOutputs(Context& ctx) const override {
    Run& r = ctx.data<Run>();
    for (int i = 0; i < num_inputs_; ++i) r.vars[static_cast<size_t>(i)] = ctx.input_scalar(i);
    r.vars.back() = ctx.time();
    ctx.output(0)[0] = r.expr.Evaluate();
  }

 private:
  struct Run : BlockRunData {
    explicit Run(CompiledExpression e) : expr(std::move(e)) {}
    CompiledExpression expr;
    std::vector<double> vars;  // bound by address: never resized after NewRunData
  };

  const int num_inputs_;
  std::optional<CompiledExpression> expr_;  // bound to nothing: copied for each run
};

BlockTypeInfo FcnInfo() {
  return kit::Describe<Fcn>(
      {.name = "Fcn",
       .family = "Math and routing",
       .description =
           "Evaluates the scalar expression `expr` over its inputs u1..uN (with one input, `u` "
           "also names it), the time `t` and the names of the diagram's workspace, with the "
           "functions of diagram-format.md.",
       .params = {{.name = "expr",
                   .kind = ParamKind::kText,
                   .required = true,
                   .description = "the expression, e.g. \"u1*sin(t) + k*u2\""},
                  {.name = "inputs",
                   .kind = ParamKind::kInteger,
                   .default_value = "1",
                   .description = "number of inputs N"}},
       .inputs =
           {{.name = "in1..inN", .width = "1", .feedthrough = "yes", .description = "u1..uN"}},
       .outputs = {{.name = "out", .width = "1", .description = "the value of expr"}}});
}
WIRESIM_REGISTER_BLOCK(FcnInfo);

// ---------------------------------------------------------------------------------------------

// Abs and Sign: |u| and sgn(u), elementwise.
//
//   in --> [Abs] --> out     in --> [Sign] --> out   (inherited width)
//
// ZC: one function per element, g = u, and one mode, the input's sign (kit::SignModes): frozen
// while the solver integrates, the input's sign at every major step, the crossing's direction
// at a located crossing where the input is exactly 0 (and at the start, where the engine hands
// an input exactly at 0 such a crossing in the direction it leaves). Sign outputs the mode
// (0 while the input stays at 0); Abs outputs mode*u, and keeps its mode at u = 0, where
// either sign gives 0.
class SignOfInput : public Block {
 public:
  SignOfInput(const BlockParams& params, bool abs)
      : abs_(abs), zero_crossing_(params.Bool("zero_crossing")) {
    DeclareInput("in");
    DeclareOutput("out");
  }

  void Setup() override {
    if (!zero_crossing_) return;
    width_ = kit::ResolvedWidth(*this);
    DeclareZeroCrossings(width_);
  }

  std::unique_ptr<BlockRunData> NewRunData() const override {
    auto run = std::make_unique<Run>(abs_);
    run->modes.Resize(width_);
    return run;
  }

  void Start(Context& ctx) const override { ctx.data<Run>().modes.Reset(); }

  bool UpdateModes(Context& ctx) const override {
    return ctx.data<Run>().modes.Follow(ctx.input(0), ctx.time());
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) const override {
    std::span<const double> u = ctx.input(0);
    for (size_t i = 0; i < g.size(); ++i) g[i] = u[i];
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) const override {
    kit::SignModes& modes = ctx.data<Run>().modes;
    modes.Cross(ctx.input(0), directions, ctx.time());
  }

  void CalcOutputs(Context& ctx) const override {
    kit::SignModes& modes = ctx.data<Run>().modes;
    std::span<const double> u = ctx.input(0);
    std::span<double> y = ctx.output(0);
    for (size_t i = 0; i < y.size(); ++i) {
      const int m = zero_crossing_ ? modes[i] : kit::SignOf(u[i]);
      if (!abs_) {
        y[i] = m;
      } else {
        y[i] = zero_crossing_ ? m * u[i] : std::abs(u[i]);
      }
    }
  }

 private:
  struct Run : BlockRunData {
    explicit Run(bool keep_at_zero) : modes(keep_at_zero) {}
    kit::SignModes modes;  // per element, with zero_crossing
  };

  const bool abs_;
  const bool zero_crossing_;
  int width_ = 0;  // with zero_crossing
};

class Abs : public SignOfInput {
 public:
  explicit Abs(const BlockParams& params) : SignOfInput(params, /*abs=*/true) {}
};

class Sign : public SignOfInput {
 public:
  explicit Sign(const BlockParams& params) : SignOfInput(params, /*abs=*/false) {}
};

BlockTypeInfo AbsInfo() {
  return kit::Describe<Abs>(
      {.name = "Abs",
       .family = "Math and routing",
       .description =
           "The absolute value of its input, elementwise. ZC at u = 0: while the solver "
           "integrates, each element keeps the sign it had at the last major step, and the sign "
           "changes at the located crossing.",
       .params = {ZeroCrossingParam()},
       .inputs = {{.name = "in", .width = "inherited", .feedthrough = "yes", .description = "u"}},
       .outputs = {{.name = "out", .width = "width of in", .description = "|u|"}}});
}
WIRESIM_REGISTER_BLOCK(AbsInfo);

BlockTypeInfo SignInfo() {
  return kit::Describe<Sign>(
      {.name = "Sign",
       .family = "Math and routing",
       .description =
           "-1, 0 or 1 as its input is negative, zero or positive, elementwise. ZC at u = 0: "
           "while the solver integrates the output is frozen at its value of the last major "
           "step, and it changes at the located crossing. An input that starts at exactly zero "
           "gives 0 at the start instant only, then the sign of the side it leaves towards.",
       .params = {ZeroCrossingParam()},
       .inputs = {{.name = "in", .width = "inherited", .feedthrough = "yes", .description = "u"}},
       .outputs = {{.name = "out", .width = "width of in", .description = "sgn(u)"}}});
}
WIRESIM_REGISTER_BLOCK(SignInfo);

// Saturation: the input clamped to [lower, upper], elementwise.
//
//   in --> [Saturation] --> out   (inherited width; or n for limits that are vectors of n)
//
// ZC: two functions per element, g = u - upper and g = u - lower. The mode is +1 (at upper),
// 0 (linear) or -1 (at lower). An input exactly at a limit gives the same output in either
// adjacent mode, and keeps the mode it had (or takes the crossing's direction at an event).
class Saturation : public Block {
 public:
  explicit Saturation(const BlockParams& params)
      : zero_crossing_(params.Bool("zero_crossing")),
        upper_(Limit(params, "upper")),
        lower_(Limit(params, "lower")) {
    if (upper_.size() != lower_.size() && upper_.size() != 1 && lower_.size() != 1)
      throw ParamError("lower", "has " + std::to_string(lower_.size()) +
                                    " elements but upper has " + std::to_string(upper_.size()) +
                                    " (vector limits must have the same length, or be scalars)");
    param_width_ = std::max(upper_.size(), lower_.size());
    for (size_t i = 0; i < param_width_; ++i)
      if (Lower(i) > Upper(i))
        throw ParamError("lower", "must not exceed upper, got lower " + FormatDouble(Lower(i)) +
                                      " > upper " + FormatDouble(Upper(i)));
    DeclareInput("in");
    DeclareOutput("out");
  }

  void PropagateWidths(WidthContext& ctx) override {
    if (param_width_ > 1)
      PropagateParamWidth(ctx, static_cast<int>(param_width_), "the limits");
    else
      PropagateElementwise(ctx);
  }

  void Setup() override {
    if (!zero_crossing_) return;
    width_ = kit::ResolvedWidth(*this);
    DeclareZeroCrossings(2 * width_);
  }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override { ctx.data<Run>().mode.assign(width_, 0); }

  bool UpdateModes(Context& ctx) const override {
    std::vector<int>& mode = ctx.data<Run>().mode;
    std::span<const double> u = ctx.input(0);
    bool changed = false;
    for (size_t i = 0; i < mode.size(); ++i) {
      int m = Classify(Element(u, i), i, mode[i]);
      if (m != mode[i]) {
        mode[i] = m;
        changed = true;
      }
    }
    return changed;
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) const override {
    std::vector<int>& mode = ctx.data<Run>().mode;
    std::span<const double> u = ctx.input(0);
    for (size_t i = 0; i < mode.size(); ++i) {
      double x = Element(u, i);
      g[2 * i] = x - Upper(i);
      g[2 * i + 1] = x - Lower(i);
    }
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) const override {
    std::vector<int>& mode = ctx.data<Run>().mode;
    std::span<const double> u = ctx.input(0);
    for (size_t i = 0; i < mode.size(); ++i) {
      int up = directions[2 * i], low = directions[2 * i + 1];
      if (up == 0 && low == 0) continue;
      // The direction decides only for an input exactly at the limit it crossed: rising
      // through upper saturates there, falling through it leaves saturation (lower alike).
      int after = up > 0 ? 1 : (up < 0 ? 0 : (low < 0 ? -1 : 0));
      mode[i] = Classify(Element(u, i), i, after);
    }
  }

  void CalcOutputs(Context& ctx) const override {
    std::vector<int>& mode = ctx.data<Run>().mode;
    std::span<const double> u = ctx.input(0);
    std::span<double> y = ctx.output(0);
    for (size_t i = 0; i < y.size(); ++i) {
      double x = Element(u, i);
      int m = zero_crossing_ ? mode[i] : Classify(x, i, 0);
      y[i] = m > 0 ? Upper(i) : (m < 0 ? Lower(i) : x);
    }
  }

 private:
  struct Run : BlockRunData {
    std::vector<int> mode;  // per element, with zero_crossing: -1 lower, 0 linear, +1 upper
  };

  // A scalar or a vector; .inf and -.inf allowed, NaN not.
  static Eigen::VectorXd Limit(const BlockParams& params, const std::string& name) {
    return kit::ScalarOrVector(params, name, /*finite=*/false).values;
  }
  double Upper(size_t i) const {
    return upper_.size() == 1 ? upper_[0] : upper_[static_cast<Eigen::Index>(i)];
  }
  double Lower(size_t i) const {
    return lower_.size() == 1 ? lower_[0] : lower_[static_cast<Eigen::Index>(i)];
  }

  // The mode for input x of element i. Strictly outside or inside the limits the input decides.
  // Exactly at a limit both adjacent modes (saturated there, or linear) give the same output:
  // `preferred` is taken if it is one of them, else the saturated one.
  int Classify(double x, size_t i, int preferred) const {
    return kit::BandRegion(x, Lower(i), Upper(i), preferred);
  }

  const bool zero_crossing_;
  const Eigen::VectorXd upper_, lower_;
  size_t param_width_ = 1;
  int width_ = 0;  // with zero_crossing
};

BlockTypeInfo SaturationInfo() {
  return kit::Describe<Saturation>(
      {.name = "Saturation",
       .family = "Math and routing",
       .description =
           "Clamps its input to [lower, upper], elementwise. The limits are scalars, or vectors "
           "of the signal's width. ZC at both limits: while the solver integrates each element "
           "stays in the region (below, between, above) of the last major step, and changes at "
           "the located crossing.",
       .params = {{.name = "upper",
                   .kind = ParamKind::kVector,
                   .default_value = "0.5",
                   .description = "upper limit (may be .inf)",
                   .allow_non_finite = true},
                  {.name = "lower",
                   .kind = ParamKind::kVector,
                   .default_value = "-0.5",
                   .description = "lower limit (may be -.inf)",
                   .allow_non_finite = true},
                  ZeroCrossingParam()},
       .inputs = {{.name = "in", .width = "inherited", .feedthrough = "yes", .description = "u"}},
       .outputs = {
           {.name = "out", .width = "width of in", .description = "min(max(u, lower), upper)"}}});
}
WIRESIM_REGISTER_BLOCK(SaturationInfo);

// ---------------------------------------------------------------------------------------------

// Mux: the concatenation of its inputs.
//
//   in1 --> |
//   ...     |[Mux] --> out   (width: sum of the input widths)
//   inN --> |
class Mux : public Block {
 public:
  explicit Mux(const BlockParams& params) {
    for (const std::string& name : NumberedNames("in", kit::Count(params, "inputs")))
      DeclareInput(name);
    DeclareOutput("out");
  }

  void PropagateWidths(WidthContext& ctx) override {
    // 64 bits: thirty inputs of width 1e8 overflowed an int (undefined behaviour).
    long long known = 0;
    int unknown = -1, num_unknown = 0;
    for (int i = 0; i < ctx.num_inputs(); ++i) {
      int w = ctx.input_width(i);
      if (w == kInheritedWidth) {
        unknown = i;
        ++num_unknown;
      } else {
        known += w;
      }
    }
    if (known > 100000000)
      throw WidthError("the inputs have " + std::to_string(known) +
                       " elements together (widths go from 1 to 1e8)");
    if (num_unknown == 0) {
      ctx.SetOutputWidth(0, static_cast<int>(known));
      return;
    }
    // One input fed from a loop: it takes what the output leaves.
    int out = ctx.output_width(0);
    if (num_unknown == 1 && out != kInheritedWidth && ctx.stage() != WidthContext::Stage::kStrict) {
      if (out - known < 1)
        throw WidthError("output has width " + std::to_string(out) + " but the other inputs " +
                         "already have " + std::to_string(known) + " elements");
      ctx.SetInputWidth(unknown, static_cast<int>(out - known));
    }
  }

  void CalcOutputs(Context& ctx) const override {
    std::span<double> y = ctx.output(0);
    size_t k = 0;
    for (int j = 0; j < static_cast<int>(inputs().size()); ++j)
      for (double x : ctx.input(j)) y[k++] = x;
  }
};

BlockTypeInfo MuxInfo() {
  return kit::Describe<Mux>(
      {.name = "Mux",
       .family = "Math and routing",
       .description =
           "Concatenates its inputs in1..inN, in that order, into one signal whose width is the "
           "sum of theirs.",
       .params = {{.name = "inputs",
                   .kind = ParamKind::kInteger,
                   .default_value = "2",
                   .description = "number of inputs N"}},
       .inputs = {{.name = "in1..inN",
                   .width = "inherited",
                   .feedthrough = "yes",
                   .description = "the parts"}},
       .outputs = {{.name = "out",
                    .width = "sum of the input widths",
                    .description = "in1, then in2, ..."}}});
}
WIRESIM_REGISTER_BLOCK(MuxInfo);

// Demux: its input split into N equal parts.
//
//            | --> out1
//   in --> [Demux] ...      (each output: in width / N)
//            | --> outN
class Demux : public Block {
 public:
  explicit Demux(const BlockParams& params) {
    DeclareInput("in");
    for (const std::string& name : NumberedNames("out", kit::Count(params, "outputs")))
      DeclareOutput(name);
  }

  void PropagateWidths(WidthContext& ctx) override {
    int n = ctx.num_outputs();
    int in = ctx.input_width(0);
    if (in != kInheritedWidth) {
      if (in % n != 0)
        throw WidthError("input has width " + std::to_string(in) + ", which does not split into " +
                         std::to_string(n) + " equal parts");
      for (int j = 0; j < n; ++j) ctx.SetOutputWidth(j, in / n);
      return;
    }
    // Fed from a loop: an output whose width is known fixes all of them.
    if (ctx.stage() == WidthContext::Stage::kStrict) return;
    for (int j = 0; j < n; ++j) {
      int w = ctx.output_width(j);
      if (w == kInheritedWidth) continue;
      ctx.SetInputWidth(0, w * n);
      for (int k = 0; k < n; ++k) ctx.SetOutputWidth(k, w);
      return;
    }
  }

  void CalcOutputs(Context& ctx) const override {
    std::span<const double> u = ctx.input(0);
    size_t k = 0;
    for (int j = 0; j < static_cast<int>(outputs().size()); ++j)
      for (double& y : ctx.output(j)) y = u[k++];
  }
};

BlockTypeInfo DemuxInfo() {
  return kit::Describe<Demux>(
      {.name = "Demux",
       .family = "Math and routing",
       .description =
           "Splits its input into `outputs` equal parts out1..outN, in order; the input's width "
           "must be a multiple of N.",
       .params = {{.name = "outputs",
                   .kind = ParamKind::kInteger,
                   .default_value = "2",
                   .description = "number of outputs N"}},
       .inputs = {{.name = "in",
                   .width = "inherited (a multiple of N)",
                   .feedthrough = "yes",
                   .description = "the signal to split"}},
       .outputs = {{.name = "out1..outN",
                    .width = "in width / N",
                    .description = "consecutive parts of in"}}});
}
WIRESIM_REGISTER_BLOCK(DemuxInfo);

}  // namespace
}  // namespace wiresim
