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

  void Start(Context& ctx) const override {
    std::span<double> y = ctx.mutable_state();
    ModalBlock::Start(ctx);
    for (int i = 0; i < width_; ++i) y[i] = initial_.at(static_cast<size_t>(i));
  }

  void CalcOutputs(Context& ctx) const override {
    std::span<const double> y = ctx.state();
    std::copy(y.begin(), y.end(), ctx.output(0).begin());
  }

  void CalcDerivatives(Context& ctx) const override {
    kit::ElementModes& modes = Modes(ctx);
    std::span<double> ydot = ctx.derivatives();
    for (int i = 0; i < width_; ++i) {
      const double s = Slope(ctx, i);
      const int m = zero_crossing() ? modes[static_cast<size_t>(i)] : Region(s, 0);
      ydot[i] = m > 0 ? rising_ : (m < 0 ? falling_ : s);
    }
  }

  bool UpdateModes(Context& ctx) const override {
    kit::ElementModes& modes = Modes(ctx);
    if (!zero_crossing()) return false;
    bool changed = false;
    for (int i = 0; i < width_; ++i) {
      const size_t k = static_cast<size_t>(i);
      changed |= modes.Follow(k, Region(Slope(ctx, i), modes[k]), false, ctx.time());
    }
    return changed;
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) const override {
    for (int i = 0; i < width_; ++i) {
      const double s = Slope(ctx, i);
      g[2 * i] = std::isfinite(rising_) ? s - rising_ : -1;
      g[2 * i + 1] = std::isfinite(falling_) ? s - falling_ : 1;
    }
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) const override {
    kit::ElementModes& modes = Modes(ctx);
    for (int i = 0; i < width_; ++i) {
      const int up = directions[2 * i], low = directions[2 * i + 1];
      if (up == 0 && low == 0) continue;
      const int after = up > 0 ? 1 : (low < 0 ? -1 : 0);
      modes.Cross(static_cast<size_t>(i), Region(Slope(ctx, i), after), ctx.time());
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
// The extreme of a smooth input from its samples in time order (the solver's dense output,
// sampled inside every step): the most extreme sample with up to four before it and two after,
// and the extreme of the polynomial through those points (degree up to 6), found by Newton's method
// on its derivative. For an input known exactly at the samples (a source) the extreme comes out
// to about h^4 in time and far better in value (h the sample spacing); for an integrated
// input, to the solver's accuracy.
class ExtremeTracker {
 public:
  struct Sample {
    double t = 0, u = 0;
  };

  // Starts anew at (t, u), looking for a maximum (sign +1) or a minimum (-1).
  void Reset(int sign, double t, double u) {
    sign_ = sign;
    window_.assign(1, Sample{t, u});
    best_ = 0;
    recent_.assign(1, Sample{t, u});
  }

  // A sample after the last one (one at or before it, from a step sampled again, is dropped).
  void Add(double t, double u) {
    if (!(t > recent_.back().t)) return;
    if (sign_ * (u - window_[best_].u) > 0) {
      window_.assign(recent_.begin(), recent_.end());
      window_.push_back(Sample{t, u});
      best_ = window_.size() - 1;
    } else if (window_.size() - best_ < 3) {
      window_.push_back(Sample{t, u});
    }
    recent_.push_back(Sample{t, u});
    if (recent_.size() > 4) recent_.erase(recent_.begin());
  }

  // The input's slope at t, where it is u, from the cubic through the last three samples and
  // (t, u) (at the last sample itself, the quadratic through the three); NaN with fewer
  // samples. A function of t on one step's dense output, so the engine can locate its zero.
  double SlopeAt(double t, double u) const {
    if (recent_.size() < 3) return std::nan("");
    const double t0 = recent_.back().t;
    std::vector<double> x, c;
    for (auto r = recent_.end() - 3; r != recent_.end(); ++r) {
      x.push_back(r->t - t0);
      c.push_back(r->u);
    }
    if (t > t0) {
      x.push_back(t - t0);
      c.push_back(u);
    }
    const size_t n = x.size();
    for (size_t k = 1; k < n; ++k)
      for (size_t i = n - 1; i >= k; --i) c[i] = (c[i] - c[i - 1]) / (x[i] - x[i - k]);
    return Evaluate(x, c, x.back()).first;
  }

  // The extreme: of the polynomial through the window when it has one between the window's
  // ends (or just past its end, when the best sample is the last), else the best sample.
  Sample Extreme() const {
    const Sample best = window_[best_];
    const size_t n = window_.size();
    if (n < 3 || best_ == 0) return best;
    // Newton's divided differences on s = t - best.t (for conditioning).
    std::vector<double> x(n), c(n);
    for (size_t i = 0; i < n; ++i) {
      x[i] = window_[i].t - best.t;
      c[i] = window_[i].u;
    }
    for (size_t k = 1; k < n; ++k)
      for (size_t i = n - 1; i >= k; --i) c[i] = (c[i] - c[i - 1]) / (x[i] - x[i - k]);
    // With the best sample the last, the release came just before the extreme (the slope's
    // extrapolation turned first): the extreme lies a little ahead, within the window's length.
    const double reach = best_ + 1 == n ? 2 * x.back() - x.front() : x.back();
    double s = 0;
    for (int iteration = 0; iteration < 30; ++iteration) {
      const Derivatives d = Evaluate(x, c, s);
      if (!(sign_ * d.second < 0)) return best;  // not a maximum (minimum) there
      const double next = std::clamp(s - d.first / d.second, x.front(), reach);
      if (next == s) break;
      s = next;
    }
    const double value = Evaluate(x, c, s).value;
    if (!(sign_ * (value - best.u) >= 0)) return best;
    return Sample{best.t + s, value};
  }

 private:
  struct Derivatives {
    double value, first, second;
  };
  // The Newton-form polynomial and its first two derivatives at s (Horner).
  static Derivatives Evaluate(const std::vector<double>& x, const std::vector<double>& c,
                              double s) {
    Derivatives d{c.back(), 0, 0};
    for (size_t i = c.size() - 1; i-- > 0;) {
      d.second = d.second * (s - x[i]) + 2 * d.first;
      d.first = d.first * (s - x[i]) + d.value;
      d.value = d.value * (s - x[i]) + c[i];
    }
    return d;
  }

  int sign_ = 1;
  std::vector<Sample> window_;  // up to four samples, the best, up to two more
  size_t best_ = 0;
  std::vector<Sample> recent_;  // the last four samples
};

// ---------------------------------------------------------------------------------------------
// Backlash: a gear with play of width `deadband`; elementwise.
//
//   in --> [Backlash] --> out   (inherited width)
//
// With h = deadband/2, each element is free (the output holds), driven up (out = u - h) or
// driven down (out = u + h). Free, the output is held until the input has moved h past it: ZC
// on u - (held + h) (rising: driven up) and u - (held - h) (falling: driven down).
//
// Driven up, the release is a located zero crossing too: of the input's slope, which the
// block takes from the input itself. It keeps a history of the input (the engine samples the
// dense output inside every accepted step, 64 points a step while an element is driven), and
// its ZC function is the slope at t of the cubic through the last three samples and (t, u(t)):
// on one step's dense output a function of t, whose zero the engine locates just after the
// input has turned (after by the extrapolation's error, about u''''/24 times the step cubed, in
// slope). Until a step has been sampled it is u - u_last, u_last the input at the last major
// step, and a turn that no crossing caught is seen at the next major step. At the release the
// output holds at the extreme of the local polynomial through the samples around the largest
// one, - h (driven down alike, with + h), and the extreme's instant is reported in events.csv
// ("release"). Between the extreme and the located crossing the output still follows the
// input.
// Without zero_crossing the output is the play operator clamp(y, u - h, u + h) on the output y
// of the last major step.
class Backlash : public Block {
 public:
  explicit Backlash(const BlockParams& p)
      : zero_crossing_(p.Bool("zero_crossing")),
        half_(kit::Positive(p, "deadband") / 2),
        initial_(kit::ScalarOrVector(p, "initial")) {
    DeclareInput("in");
    DeclareOutput("out", initial_.width());
    if (zero_crossing_) DeclareHistory();
  }

  void Setup() override {
    width_ = kit::ResolvedWidth(*this);
    if (zero_crossing_) DeclareZeroCrossings(2 * width_);
  }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override {
    std::vector<Element>& elements = ctx.data<Run>().elements;
    elements.resize(static_cast<size_t>(width_));
    for (size_t i = 0; i < elements.size(); ++i) elements[i] = Element{.held = initial_.at(i)};
  }

  void CalcOutputs(Context& ctx) const override {
    std::vector<Element>& elements = ctx.data<Run>().elements;
    std::span<double> y = ctx.output(0);
    for (size_t i = 0; i < elements.size(); ++i) y[i] = Output(elements[i], Input(ctx, i));
  }

  bool UpdateModes(Context& ctx) const override {
    std::vector<Element>& elements = ctx.data<Run>().elements;
    bool changed = false;
    for (size_t i = 0; i < elements.size(); ++i) {
      Element& e = elements[i];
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
        e.last_u = u;                // still driven: the newest extreme so far
        e.input.Add(ctx.time(), u);  // (the step's end, unless the engine sampled it already)
      } else {
        Release(ctx, e, u);  // turned back within the last step, no crossing located
      }
      changed |= e.drive != before;
    }
    return changed;
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) const override {
    std::vector<Element>& elements = ctx.data<Run>().elements;
    for (size_t i = 0; i < elements.size(); ++i) {
      const Element& e = elements[i];
      const double u = Input(ctx, i);
      if (e.drive == Drive::kFree) {
        g[2 * i] = u - (e.held + half_);
        g[2 * i + 1] = u - (e.held - half_);
      } else {
        // The input's slope, from its samples; u - u_last until there are enough of them.
        const double slope = e.input.SlopeAt(ctx.time(), u);
        g[2 * i] = std::isnan(slope) ? u - e.last_u : slope;
        g[2 * i + 1] = Sign(e);
      }
    }
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) const override {
    std::vector<Element>& elements = ctx.data<Run>().elements;
    for (size_t i = 0; i < elements.size(); ++i) {
      Element& e = elements[i];
      const double u = Input(ctx, i);
      const int d = directions[2 * i];
      if (e.drive == Drive::kFree) {
        if (d > 0)
          Engage(e, Drive::kUp, ctx.time(), u);
        else if (directions[2 * i + 1] < 0)
          Engage(e, Drive::kDown, ctx.time(), u);
      } else if (d == -Sign(e)) {
        Release(ctx, e, u);
      }
    }
  }

  // The input inside every accepted step, for the extremes of the driven elements.
  void SampleHistory(Context& ctx) const override {
    std::vector<Element>& elements = ctx.data<Run>().elements;
    for (size_t i = 0; i < elements.size(); ++i)
      if (elements[i].drive != Drive::kFree) elements[i].input.Add(ctx.time(), Input(ctx, i));
  }

  double HistorySpacing(const Context& ctx) const override {
    for (const Element& e : ctx.data<Run>().elements)
      if (e.drive != Drive::kFree) return 0;  // as dense as the engine samples (64 a step)
    return kInfinity;
  }

 private:
  enum class Drive : char { kFree, kUp, kDown };
  struct Element {
    Drive drive = Drive::kFree;
    double held = 0;         // the output while free
    double last_u = 0;       // driven: the input at the last major step
    ExtremeTracker input{};  // driven: the input's samples around its extreme so far
  };
  struct Run : BlockRunData {
    std::vector<Element> elements;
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
    e.last_u = u;
    e.input.Reset(Sign(e), t, u);
  }

  // Driven, the input turned back before now: hold at its extreme -+ h.
  void Release(const Context& ctx, Element& e, double u) const {
    e.input.Add(ctx.time(), u);
    const ExtremeTracker::Sample extreme = e.input.Extreme();
    const int s = Sign(e);
    e.held = extreme.u - s * half_;
    e.drive = Drive::kFree;
    ctx.ReportEvent("release",
                    "extreme " + FormatDouble(extreme.u) + " at t=" + FormatDouble(extreme.t));
  }

  const bool zero_crossing_;
  const double half_;
  const kit::Broadcast initial_;
  int width_ = 0;
};

BlockTypeInfo BacklashInfo() {
  return kit::Describe<Backlash>({
      .name = "Backlash",
      .family = "Nonlinearities",
      .description =
          "A gear with play (Simulink's Backlash), elementwise: the output holds until the input "
          "has moved deadband/2 past it, then follows at u - deadband/2 (driven up) or u + "
          "deadband/2 (driven down). ZC at engagement and at the release: when the input turns, "
          "the crossing of the input back through its value at the last major step is located, "
          "and the output holds at the input's extreme -+ deadband/2, the extreme found to the "
          "solver's accuracy from the input sampled inside the solver's steps (64 points a step "
          "while driven); its instant is the \"release\" row of events.csv. Between the extreme "
          "and that crossing (less than one solver step) the output still follows the input. "
          "`initial` is the output at the start. "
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
