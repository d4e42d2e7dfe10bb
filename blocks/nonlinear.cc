// The "Nonlinearities" of blocks.md version 2 with memoryless switching: DeadZone and
// Quantizer. (RateLimiter and Backlash, which have memory, are in blocks/nonlinear_memory.cc;
// the tables in blocks/lookup.cc.)
#include <cmath>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "blocks/kit.h"

namespace wiresim {
namespace {

// ---------------------------------------------------------------------------------------------
// DeadZone: 0 inside [start, end], u - end above, u - start below; elementwise.
//
//   in --> [DeadZone] --> out   (inherited width)
//
// Each element has a region mode (-1 below, 0 inside, +1 above), ZC on u - end and u - start:
// frozen while the solver integrates, so the solver never steps across a kink unseen. Exactly
// on an edge both adjacent regions give the same output; the mode is kept there (at a located
// crossing, the crossing's direction chose it).
class DeadZone : public kit::ModalBlock {
 public:
  explicit DeadZone(const BlockParams& p)
      : ModalBlock(p.Bool("zero_crossing"), 2, 0),
        start_(kit::Finite(p, "start")),
        end_(kit::Finite(p, "end")) {
    if (start_ > end_)
      throw ParamError("start", "must not be above end (" + FormatDouble(end_) + "), got " +
                                    FormatDouble(start_));
    DeclareInput("in");
    DeclareOutput("out");
  }

  bool UpdateModes(Context& ctx) const override {
    kit::ElementModes& modes = Modes(ctx);
    return FollowInputs(ctx, [this, &modes](size_t i, double x) {
      return std::pair{Region(x, modes[i]), false};  // on an edge Region keeps the mode
    });
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) const override {
    kit::ElementModes& modes = Modes(ctx);
    std::span<const double> u = ctx.input(0);
    for (size_t i = 0; i < modes.size(); ++i) {
      g[2 * i] = kit::Element(u, i) - end_;
      g[2 * i + 1] = kit::Element(u, i) - start_;
    }
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) const override {
    kit::ElementModes& modes = Modes(ctx);
    std::span<const double> u = ctx.input(0);
    for (size_t i = 0; i < modes.size(); ++i) {
      const int up = directions[2 * i], low = directions[2 * i + 1];
      if (up == 0 && low == 0) continue;
      // Where the input sits exactly on the edge it crossed, the direction decides.
      const int after = up > 0 ? 1 : (low < 0 ? -1 : 0);
      modes.Cross(i, Region(kit::Element(u, i), after), ctx.time());
    }
  }

  void CalcOutputs(Context& ctx) const override {
    kit::ElementModes& modes = Modes(ctx);
    std::span<const double> u = ctx.input(0);
    std::span<double> y = ctx.output(0);
    for (size_t i = 0; i < y.size(); ++i) {
      const double x = kit::Element(u, i);
      const int m = zero_crossing() ? modes[i] : Region(x, 0);
      y[i] = m > 0 ? x - end_ : (m < 0 ? x - start_ : 0.0);
    }
  }

 private:
  int Region(double x, int preferred) const { return kit::BandRegion(x, start_, end_, preferred); }

  const double start_, end_;
};

BlockTypeInfo DeadZoneInfo() {
  return kit::Describe<DeadZone>({
      .name = "DeadZone",
      .family = "Nonlinearities",
      .description =
          "0 for start <= u <= end, u - end above, u - start below, elementwise (Simulink's "
          "Dead Zone). start > end is an error; start = end is a kink without a zone. ZC at "
          "both edges: the region is frozen while the solver integrates and changes at the "
          "located crossing.",
      .params = {{.name = "start",
                  .default_value = "-0.5",
                  .description = "lower edge of the zone"},
                 {.name = "end", .default_value = "0.5", .description = "upper edge of the zone"},
                 kit::ZeroCrossingParam()},
      .inputs = {{.name = "in", .width = "inherited", .feedthrough = "yes", .description = "u"}},
      .outputs = {{.name = "out",
                   .width = "width of in",
                   .description = "u outside the zone, "
                                  "shifted to its edge"}},
  });
}
WIRESIM_REGISTER_BLOCK(DeadZoneInfo);

// ---------------------------------------------------------------------------------------------
// Quantizer: interval * round(u / interval), halves rounded away from zero; elementwise.
//
//   in --> [Quantizer] --> out   (inherited width)
//
// Each element's mode is its level k (out = k * interval). ZC on u - (k + 1/2) interval and
// u - (k - 1/2) interval, the two boundaries of the current level: frozen while the solver
// integrates, the level changes at the located crossing of a boundary. An input exactly on a
// boundary gives the level away from zero, except at the instant of a located crossing there,
// where the crossing's direction chose it.
class Quantizer : public kit::ModalBlock {
 public:
  explicit Quantizer(const BlockParams& p)
      : ModalBlock(p.Bool("zero_crossing"), 2, 0), interval_(kit::Positive(p, "interval")) {
    DeclareInput("in");
    DeclareOutput("out");
  }

  bool UpdateModes(Context& ctx) const override {
    kit::ElementModes& modes = Modes(ctx);
    return FollowInputs(ctx, [this, &modes](size_t i, double x) {
      const int k = modes[i];
      return std::pair{Level(x), x == Boundary(k, +1) || x == Boundary(k, -1)};
    });
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) const override {
    kit::ElementModes& modes = Modes(ctx);
    std::span<const double> u = ctx.input(0);
    for (size_t i = 0; i < modes.size(); ++i) {
      g[2 * i] = kit::Element(u, i) - Boundary(modes[i], +1);
      g[2 * i + 1] = kit::Element(u, i) - Boundary(modes[i], -1);
    }
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) const override {
    kit::ElementModes& modes = Modes(ctx);
    std::span<const double> u = ctx.input(0);
    for (size_t i = 0; i < modes.size(); ++i) {
      const int up = directions[2 * i], down = directions[2 * i + 1];
      if (up == 0 && down == 0) continue;
      const double x = kit::Element(u, i);
      const int k = modes[i];
      int after = Level(x);
      if (x == Boundary(k, +1) && up > 0) after = k + 1;    // on the boundary it rose through
      if (x == Boundary(k, -1) && down < 0) after = k - 1;  // on the one it fell through
      modes.Cross(i, after, ctx.time());
    }
  }

  void CalcOutputs(Context& ctx) const override {
    kit::ElementModes& modes = Modes(ctx);
    std::span<const double> u = ctx.input(0);
    std::span<double> y = ctx.output(0);
    for (size_t i = 0; i < y.size(); ++i)
      y[i] = interval_ * (zero_crossing() ? modes[i] : Level(kit::Element(u, i)));
  }

 private:
  // The boundary of level k on `side` (+1 above, -1 below).
  double Boundary(int k, int side) const { return (k + 0.5 * side) * interval_; }

  // The level of x: round(x / interval), halves away from zero, made consistent with the
  // boundaries the ZC functions use (x / interval may round differently from them).
  int Level(double x) const {
    int k = static_cast<int>(std::round(x / interval_));
    if (x > Boundary(k, +1) || (x == Boundary(k, +1) && Boundary(k, +1) > 0))
      ++k;
    else if (x < Boundary(k, -1) || (x == Boundary(k, -1) && Boundary(k, -1) < 0))
      --k;
    return k;
  }

  const double interval_;  // modes_: per element, the level k
};

BlockTypeInfo QuantizerInfo() {
  return kit::Describe<Quantizer>({
      .name = "Quantizer",
      .family = "Nonlinearities",
      .description =
          "interval * round(u / interval), halves rounded away from zero, elementwise "
          "(Simulink's Quantizer). ZC at the half-interval boundaries: the level is frozen while "
          "the solver integrates and changes at the located crossing of a boundary.",
      .params = {{.name = "interval",
                  .default_value = "0.5",
                  .description = "the quantization interval, > 0"},
                 kit::ZeroCrossingParam()},
      .inputs = {{.name = "in", .width = "inherited", .feedthrough = "yes", .description = "u"}},
      .outputs = {{.name = "out", .width = "width of in", .description = "u quantized"}},
  });
}
WIRESIM_REGISTER_BLOCK(QuantizerInfo);

}  // namespace
}  // namespace wiresim
