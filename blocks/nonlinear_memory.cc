// The "Nonlinearities" of blocks.md version 2 that remember: RateLimiter (a state) and
// Backlash (a held output).
#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "blocks/kit.h"

namespace wiresim {
namespace {

// ---------------------------------------------------------------------------------------------
// RateLimiter: a state y with y' = min(rising, max(falling, (u - y) / time_constant)), out = y;
// elementwise.
//
//   in (inherited; not feedthrough) --> [RateLimiter] --> out (width of `initial` if a vector,
//   else inherited; width 1 when nothing else decides)
//
// Each element has a mode: +1 rising at the limit, -1 falling at the limit, 0 tracking (y' =
// (u - y)/time_constant). ZC on s - rising and s - falling, s = (u - y)/time_constant: frozen
// while the solver integrates, so the right-hand side is smooth in every step and the solver
// locates where a limit engages or lets go. Without zero_crossing the min/max is evaluated
// directly (a right-hand side with kinks, which the solver steps over).
class RateLimiter : public kit::ModalBlock {
 public:
  explicit RateLimiter(const BlockParams& p)
      : ModalBlock(p.Bool("zero_crossing"), 2, 0),
        rising_(p.Scalar("rising")),
        falling_(p.Scalar("falling")),
        tau_(kit::Positive(p, "time_constant")),
        initial_(kit::ScalarOrVector(p, "initial")) {
    if (!(rising_ > 0))
      throw ParamError("rising", "must be positive (or .inf), got " + FormatDouble(rising_));
    if (!(falling_ < 0))
      throw ParamError("falling", "must be negative (or -.inf), got " + FormatDouble(falling_));
    DeclareInput("in", kInheritedWidth, /*direct_feedthrough=*/false);
    DeclareOutput("out", initial_.width());
    DeclareSampleTime(SampleTime::Continuous());
  }

  void PropagateWidths(WidthContext& ctx) override { kit::PropagateElementwiseElseScalar(ctx); }

  void Setup() override {
    ModalBlock::Setup();
    width_ = kit::ResolvedWidth(*this);
    DeclareContinuousStates(width_);
  }

  void Start(Context& ctx) override {
    std::span<double> y = ctx.mutable_state();
    ModalBlock::Start(ctx);
    for (int i = 0; i < width_; ++i) y[i] = initial_.at(static_cast<size_t>(i));
  }

  void CalcOutputs(Context& ctx) override {
    std::span<const double> y = ctx.state();
    std::copy(y.begin(), y.end(), ctx.output(0).begin());
  }

  void CalcDerivatives(Context& ctx) override {
    std::span<double> ydot = ctx.derivatives();
    for (int i = 0; i < width_; ++i) {
      const double s = Slope(ctx, i);
      const int m = zero_crossing() ? modes_[static_cast<size_t>(i)] : Region(s, 0);
      ydot[i] = m > 0 ? rising_ : (m < 0 ? falling_ : s);
    }
  }

  bool UpdateModes(Context& ctx) override {
    if (!zero_crossing()) return false;
    bool changed = false;
    for (int i = 0; i < width_; ++i) {
      const size_t k = static_cast<size_t>(i);
      changed |= modes_.Follow(k, Region(Slope(ctx, i), modes_[k]), false, ctx.time());
    }
    return changed;
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) override {
    for (int i = 0; i < width_; ++i) {
      const double s = Slope(ctx, i);
      g[2 * i] = std::isfinite(rising_) ? s - rising_ : -1;
      g[2 * i + 1] = std::isfinite(falling_) ? s - falling_ : 1;
    }
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) override {
    for (int i = 0; i < width_; ++i) {
      const int up = directions[2 * i], low = directions[2 * i + 1];
      if (up == 0 && low == 0) continue;
      const int after = up > 0 ? 1 : (low < 0 ? -1 : 0);
      modes_.Cross(static_cast<size_t>(i), Region(Slope(ctx, i), after), ctx.time());
    }
  }

 private:
  double Slope(const Context& ctx, int i) const {
    return (kit::Element(ctx.input(0), static_cast<size_t>(i)) -
            ctx.state()[static_cast<size_t>(i)]) /
           tau_;
  }
  // +1 above the rising limit, -1 below the falling one, 0 between; on a limit, `preferred`.
  int Region(double s, int preferred) const {
    return kit::BandRegion(s, falling_, rising_, preferred);
  }

  const double rising_, falling_, tau_;
  const kit::Broadcast initial_;
  int width_ = 0;
};

BlockTypeInfo RateLimiterInfo() {
  return kit::Describe<RateLimiter>({
      .name = "RateLimiter",
      .family = "Nonlinearities",
      .description =
          "The output tracks the input with its slope limited: a state y with y' = min(rising, "
          "max(falling, (u - y)/time_constant)), out = y, elementwise. Unlike Simulink's "
          "Rate Limiter (a limit on the difference quotient between steps) it is a continuous "
          "system, so its output does not depend on the solver's steps: time_constant sets how "
          "closely it tracks an input whose slope is within the limits. The input is not direct "
          "feedthrough (a RateLimiter breaks an algebraic loop). ZC where the slope limits "
          "engage and let go. rising must be positive and falling negative (either may be "
          "infinite).",
      .params = {{.name = "rising",
                  .default_value = "1",
                  .unit = "1/s",
                  .description = "largest slope, > 0 (may be .inf)",
                  .allow_non_finite = true},
                 {.name = "falling",
                  .default_value = "-1",
                  .unit = "1/s",
                  .description = "smallest slope, < 0 (may be -.inf)",
                  .allow_non_finite = true},
                 {.name = "time_constant",
                  .default_value = "1e-3",
                  .unit = "s",
                  .description = "tracking time constant, > 0"},
                 {.name = "initial",
                  .kind = ParamKind::kNumeric,
                  .default_value = "0",
                  .description = "y at the start: a scalar or a vector"},
                 kit::ZeroCrossingParam()},
      .inputs = {{.name = "in", .width = "inherited", .feedthrough = "no", .description = "u"}},
      .outputs = {{.name = "out",
                   .width = "width of initial, or inherited",
                   .description = "y, the rate-limited u"}},
  });
}
WIRESIM_REGISTER_BLOCK(RateLimiterInfo);

// ---------------------------------------------------------------------------------------------
// Backlash: a gear with play of width `deadband`; elementwise.
//
//   in --> [Backlash] --> out   (inherited width)
//
// With h = deadband/2, each element is free (the output holds), driven up (out = u - h) or
// driven down (out = u + h). Free, the output is held until the input has moved h past it: ZC
// on u - (held + h) (rising: driven up) and u - (held - h) (falling: driven down). Driven up,
// the block keeps the input's value at the last major step, u_last, the largest so far; the
// input turning back is located as the crossing of u - u_last, and the output is then held at
// the input's extreme - h, the extreme estimated from the parabola through the last two major
// steps and the release point (driven down alike, with + h). That puts the held value within
// the solver's accuracy of the true extreme, not within one step of it. Without zero_crossing
// the output is the play operator clamp(y, u - h, u + h) on the output y of the last major step.
class Backlash : public Block {
 public:
  explicit Backlash(const BlockParams& p)
      : zero_crossing_(p.Bool("zero_crossing")),
        half_(kit::Positive(p, "deadband") / 2),
        initial_(kit::ScalarOrVector(p, "initial")) {
    DeclareInput("in");
    DeclareOutput("out", initial_.width());
  }

  void Setup() override {
    elements_.assign(static_cast<size_t>(kit::ResolvedWidth(*this)), Element{});
    if (zero_crossing_) DeclareZeroCrossings(2 * static_cast<int>(elements_.size()));
  }

  void Start(Context& /*ctx*/) override {
    for (size_t i = 0; i < elements_.size(); ++i) elements_[i] = Element{.held = initial_.at(i)};
  }

  void CalcOutputs(Context& ctx) override {
    std::span<double> y = ctx.output(0);
    for (size_t i = 0; i < elements_.size(); ++i) y[i] = Output(elements_[i], Input(ctx, i));
  }

  bool UpdateModes(Context& ctx) override {
    bool changed = false;
    for (size_t i = 0; i < elements_.size(); ++i) {
      Element& e = elements_[i];
      const double u = Input(ctx, i);
      if (!zero_crossing_) {
        e.held = Output(e, u);  // the play operator, one major step at a time
        continue;
      }
      const Drive before = e.drive;
      if (e.drive == Drive::kFree) {
        if (u > e.held + half_) Engage(e, Drive::kUp, ctx.time(), u);
        if (u < e.held - half_) Engage(e, Drive::kDown, ctx.time(), u);
      } else if (Sign(e) * (u - e.last_u) >= 0) {
        e.previous_t = e.last_t;  // still driven: the newest extreme so far
        e.previous_u = e.last_u;
        e.last_t = ctx.time();
        e.last_u = u;
      } else {
        Release(e, ctx.time(), u);  // turned back within the last step, no crossing located
      }
      changed |= e.drive != before;
    }
    return changed;
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) override {
    for (size_t i = 0; i < elements_.size(); ++i) {
      const Element& e = elements_[i];
      const double u = Input(ctx, i);
      if (e.drive == Drive::kFree) {
        g[2 * i] = u - (e.held + half_);
        g[2 * i + 1] = u - (e.held - half_);
      } else {
        g[2 * i] = u - e.last_u;
        g[2 * i + 1] = Sign(e);
      }
    }
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) override {
    for (size_t i = 0; i < elements_.size(); ++i) {
      Element& e = elements_[i];
      const double u = Input(ctx, i);
      const int d = directions[2 * i];
      if (e.drive == Drive::kFree) {
        if (d > 0)
          Engage(e, Drive::kUp, ctx.time(), u);
        else if (directions[2 * i + 1] < 0)
          Engage(e, Drive::kDown, ctx.time(), u);
      } else if (d == -Sign(e)) {
        Release(e, ctx.time(), u);
      }
    }
  }

 private:
  enum class Drive : char { kFree, kUp, kDown };
  struct Element {
    Drive drive = Drive::kFree;
    double held = 0;  // the output while free
    // Driven: the input at the last two major steps (previous_t NaN: only one so far).
    double last_t = 0, last_u = 0;
    double previous_t = std::nan(""), previous_u = 0;
  };

  static int Sign(const Element& e) { return e.drive == Drive::kUp ? 1 : -1; }
  double Input(const Context& ctx, size_t i) const { return kit::Element(ctx.input(0), i); }

  double Output(const Element& e, double u) const {
    if (!zero_crossing_) return std::clamp(e.held, u - half_, u + half_);
    switch (e.drive) {
      case Drive::kUp:
        return u - half_;
      case Drive::kDown:
        return u + half_;
      case Drive::kFree:
        break;
    }
    return e.held;
  }

  void Engage(Element& e, Drive drive, double t, double u) const {
    e.drive = drive;
    e.last_t = t;
    e.last_u = u;
    e.previous_t = std::nan("");
  }

  // Driven, the input turned back at some instant before t: hold at its extreme -+ h.
  void Release(Element& e, double t, double u) const {
    const int s = Sign(e);
    double extreme = s > 0 ? std::max(e.last_u, u) : std::min(e.last_u, u);
    if (!std::isnan(e.previous_t))
      extreme = ParabolaExtreme(e.previous_t, e.previous_u, e.last_t, e.last_u, t, u, extreme, s);
    e.held = extreme - s * half_;
    e.drive = Drive::kFree;
  }

  // The extreme of the parabola through three points, if it has one of the right kind (a
  // maximum for s = +1) between the first and the last (the input rose from t0 to t1 and was
  // back at u1 by t2, so its extreme may lie on either side of t1); else `fallback`.
  static double ParabolaExtreme(double t0, double u0, double t1, double u1, double t2, double u2,
                                double fallback, int s) {
    if (!(t0 < t1 && t1 < t2)) return fallback;
    // Newton's divided differences.
    const double d01 = (u1 - u0) / (t1 - t0), d12 = (u2 - u1) / (t2 - t1);
    const double c = (d12 - d01) / (t2 - t0);
    if (!(s * c < 0)) return fallback;  // no maximum (minimum) there
    // u(t) = u0 + d01 (t - t0) + c (t - t0)(t - t1), whose slope is zero at the vertex.
    const double vertex = 0.5 * (t0 + t1) - d01 / (2 * c);
    if (!(vertex >= t0 && vertex <= t2)) return fallback;
    const double value = u0 + d01 * (vertex - t0) + c * (vertex - t0) * (vertex - t1);
    return s > 0 ? std::max(value, fallback) : std::min(value, fallback);
  }

  const bool zero_crossing_;
  const double half_;
  const kit::Broadcast initial_;
  std::vector<Element> elements_;
};

BlockTypeInfo BacklashInfo() {
  return kit::Describe<Backlash>({
      .name = "Backlash",
      .family = "Nonlinearities",
      .description =
          "A gear with play (Simulink's Backlash), elementwise: the output holds until the input "
          "has moved deadband/2 past it, then follows at u - deadband/2 (driven up) or u + "
          "deadband/2 (driven down). ZC at engagement; the release, when the input turns, holds "
          "the output at the input's extreme -+ deadband/2, the extreme estimated to the "
          "solver's accuracy (a parabola through the last two major steps and the located "
          "instant the input is back at its last value). `initial` is the output at the start. "
          "With zero_crossing: false the output is clamp(y, u - deadband/2, u + deadband/2) on "
          "the output y of the last major step.",
      .params = {{.name = "deadband",
                  .default_value = "1",
                  .description = "width of the play, > 0"},
                 {.name = "initial",
                  .kind = ParamKind::kNumeric,
                  .default_value = "0",
                  .description = "output at the start: a scalar or a vector"},
                 kit::ZeroCrossingParam()},
      .inputs = {{.name = "in", .width = "inherited", .feedthrough = "yes", .description = "u"}},
      .outputs = {{.name = "out",
                   .width = "width of initial, or inherited",
                   .description = "the driven side of the gear"}},
  });
}
WIRESIM_REGISTER_BLOCK(BacklashInfo);

}  // namespace
}  // namespace wiresim
