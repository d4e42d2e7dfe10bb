// The lookup tables of "Nonlinearities" (blocks.md version 2): Lookup1D and Lookup2D, as
// Simulink's 1-D and 2-D Lookup Table blocks. Memoryless and continuous (for "linear"), so they
// declare no zero crossings; "nearest" jumps halfway between breakpoints, unlocated.
#include <algorithm>
#include <span>
#include <string>
#include <vector>

#include "blocks/kit.h"

namespace wiresim {
namespace {

// The interval of `x` in breakpoints b (size n >= 2): the k with b[k] <= x < b[k+1], clamped to
// [0, n-2] so that the first and last intervals extend outwards (for linear extrapolation).
Eigen::Index Interval(const Eigen::VectorXd& b, double x) {
  const double* first = b.data();
  const double* last = b.data() + b.size();
  Eigen::Index k = std::upper_bound(first, last, x) - first - 1;
  return std::clamp<Eigen::Index>(k, 0, b.size() - 2);
}

// The fraction of x in interval k: 0 at b[k], 1 at b[k+1]; below 0 or above 1 outside, unless
// `clip`, which holds the end values.
double Fraction(const Eigen::VectorXd& b, Eigen::Index k, double x, bool clip) {
  double f = (x - b[k]) / (b[k + 1] - b[k]);
  return clip ? std::clamp(f, 0.0, 1.0) : f;
}

const std::vector<std::string>& Extrapolations() {
  static const std::vector<std::string> e = {"linear", "clip"};
  return e;
}

// ---------------------------------------------------------------------------------------------
// Lookup1D: y = table(u), interpolated in `breakpoints`; elementwise.
//
//   in --> [Lookup1D] --> out   (inherited width)
class Lookup1D : public Block {
 public:
  explicit Lookup1D(const BlockParams& p)
      : breakpoints_(kit::StrictlyIncreasing(p, "breakpoints")),
        table_(kit::ScalarOrVector(p, "table").values),
        nearest_(kit::Choice(p, "method", {"linear", "nearest"}) == 1),
        clip_(kit::Choice(p, "extrapolation", Extrapolations()) == 1) {
    if (table_.size() != breakpoints_.size())
      throw ParamError("table",
                       "has " + std::to_string(table_.size()) + " values but breakpoints has " +
                           std::to_string(breakpoints_.size()) + " (one value per breakpoint)");
    DeclareInput("in");
    DeclareOutput("out");
  }

  void CalcOutputs(Context& ctx) const override {
    std::span<const double> u = ctx.input(0);
    std::span<double> y = ctx.output(0);
    for (size_t i = 0; i < y.size(); ++i) y[i] = Lookup(kit::Element(u, i));
  }

 private:
  double Lookup(double x) const {
    const Eigen::Index k = Interval(breakpoints_, x);
    if (nearest_) {
      // Halfway goes to the upper breakpoint, as in Simulink; outside, the end values.
      const double f = Fraction(breakpoints_, k, x, true);
      return table_[f >= 0.5 ? k + 1 : k];
    }
    const double f = Fraction(breakpoints_, k, x, clip_);
    return table_[k] + f * (table_[k + 1] - table_[k]);
  }

  const Eigen::VectorXd breakpoints_, table_;
  const bool nearest_, clip_;
};

BlockTypeInfo Lookup1DInfo() {
  return kit::Describe<Lookup1D>({
      .name = "Lookup1D",
      .family = "Nonlinearities",
      .description =
          "A 1-D lookup table, elementwise (Simulink's 1-D Lookup Table): `table[k]` at "
          "`breakpoints[k]`, linear interpolation in between, or with method \"nearest\" the "
          "value of the nearer breakpoint (halfway: the upper one). Outside the breakpoints, "
          "extrapolation \"linear\" continues the end segments, \"clip\" holds the end values "
          "(\"nearest\" always holds them). The breakpoints must be strictly increasing, at "
          "least two, with one table value each. No zero crossings: a \"linear\" table is "
          "continuous, and the jumps of \"nearest\" are not located.",
      .params = {{.name = "breakpoints",
                  .kind = ParamKind::kVector,
                  .required = true,
                  .description = "input values, strictly increasing"},
                 {.name = "table",
                  .kind = ParamKind::kVector,
                  .required = true,
                  .description = "output values, one per breakpoint"},
                 kit::ChoiceParam("method", {"linear", "nearest"}, "interpolation"),
                 kit::ChoiceParam("extrapolation", Extrapolations(), "outside the breakpoints")},
      .inputs = {{.name = "in", .width = "inherited", .feedthrough = "yes", .description = "u"}},
      .outputs = {{.name = "out", .width = "width of in", .description = "table(u)"}},
  });
}
WIRESIM_REGISTER_BLOCK(Lookup1DInfo);

// ---------------------------------------------------------------------------------------------
// Lookup2D: y = table(row, column), bilinear in the two breakpoint vectors; elementwise.
//
//   row    --> |
//              |[Lookup2D] --> out   (common width; a width-1 input applies to every element)
//   column --> |
class Lookup2D : public Block {
 public:
  explicit Lookup2D(const BlockParams& p)
      : rows_(kit::StrictlyIncreasing(p, "row_breakpoints")),
        columns_(kit::StrictlyIncreasing(p, "column_breakpoints")),
        table_(p.Matrix("table")),
        clip_(kit::Choice(p, "extrapolation", Extrapolations()) == 1) {
    if (table_.rows() != rows_.size() || table_.cols() != columns_.size())
      throw ParamError("table", "is " + std::to_string(table_.rows()) + "x" +
                                    std::to_string(table_.cols()) + " but must be " +
                                    std::to_string(rows_.size()) + "x" +
                                    std::to_string(columns_.size()) +
                                    " (rows of row_breakpoints by columns of column_breakpoints)");
    if (!table_.allFinite()) throw ParamError("table", "must be finite");
    DeclareInput("row");
    DeclareInput("column");
    DeclareOutput("out");
  }

  void CalcOutputs(Context& ctx) const override {
    std::span<double> y = ctx.output(0);
    for (size_t i = 0; i < y.size(); ++i)
      y[i] = Lookup(kit::Element(ctx.input(0), i), kit::Element(ctx.input(1), i));
  }

 private:
  double Lookup(double r, double c) const {
    const Eigen::Index i = Interval(rows_, r), j = Interval(columns_, c);
    const double fr = Fraction(rows_, i, r, clip_), fc = Fraction(columns_, j, c, clip_);
    const double low = table_(i, j) + fc * (table_(i, j + 1) - table_(i, j));
    const double high = table_(i + 1, j) + fc * (table_(i + 1, j + 1) - table_(i + 1, j));
    return low + fr * (high - low);
  }

  const Eigen::VectorXd rows_, columns_;
  const Eigen::MatrixXd table_;
  const bool clip_;
};

BlockTypeInfo Lookup2DInfo() {
  return kit::Describe<Lookup2D>({
      .name = "Lookup2D",
      .family = "Nonlinearities",
      .description =
          "A 2-D lookup table with bilinear interpolation, elementwise (Simulink's 2-D Lookup "
          "Table): `table[i][j]` at (row_breakpoints[i], column_breakpoints[j]). Outside the "
          "breakpoints, extrapolation \"linear\" continues the end cells bilinearly, \"clip\" "
          "holds the edge values. Both breakpoint vectors must be strictly increasing, at least "
          "two each, and the table must have one row per row breakpoint and one column per "
          "column breakpoint.",
      .params = {{.name = "row_breakpoints",
                  .kind = ParamKind::kVector,
                  .required = true,
                  .description = "values of the row input, strictly increasing"},
                 {.name = "column_breakpoints",
                  .kind = ParamKind::kVector,
                  .required = true,
                  .description = "values of the column input, strictly increasing"},
                 {.name = "table",
                  .kind = ParamKind::kMatrix,
                  .required = true,
                  .description = "output values, rows x columns"},
                 kit::ChoiceParam("extrapolation", Extrapolations(), "outside the breakpoints")},
      .inputs = {{.name = "row",
                  .width = "inherited",
                  .feedthrough = "yes",
                  .description = "selects along row_breakpoints"},
                 {.name = "column",
                  .width = "inherited",
                  .feedthrough = "yes",
                  .description = "selects along column_breakpoints"}},
      .outputs = {{.name = "out",
                   .width = "common width of the inputs",
                   .description = "table(row, column)"}},
  });
}
WIRESIM_REGISTER_BLOCK(Lookup2DInfo);

}  // namespace
}  // namespace wiresim
