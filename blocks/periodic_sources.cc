// The periodic sources of blocks.md version 2: PulseGenerator, SignalGenerator and Chirp.
//
// Discontinuous waveforms are modes: the level (or the sawtooth's current tooth) changes only
// at major steps, and every edge is a time event the solvers land on exactly, so no step ever
// integrates across an edge. Edges are counted, not recomputed from floor(t / period): edge n
// sits at a time computed one way only (EdgeTime(n)), so the instant the solver lands on and
// the instant the mode compares with are the same double.
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "blocks/kit.h"
#include "engine/block.h"
#include "engine/block_registry.h"
#include "engine/params.h"
#include "engine/value.h"

namespace wiresim {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// SignalGenerator's `waveform`, in the order of its Waveform.
const std::vector<std::string> kWaveforms = {"sine", "square", "sawtooth"};

// A source whose output is a function of t and of how many edges have passed. Subclasses say
// where edge n is; the base keeps the count, follows it at major steps and asks for the next
// edge as a time event.
class EdgeCountingSource : public Block {
 public:
  EdgeCountingSource() {
    DeclareOutput("out", 1);
    DeclareSampleTime(SampleTime::Continuous());
  }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override {
    long& passed = ctx.data<Run>().passed;
    passed = FirstEdgeNear(ctx.time());
    Advance(ctx.time(), passed);
  }

  bool UpdateModes(Context& ctx) const override {
    long& passed = ctx.data<Run>().passed;
    const long before = passed;
    Advance(ctx.time(), passed);
    return passed != before;
  }

  double NextTimeEvent(const Context& ctx) const override {
    long n = ctx.data<Run>().passed;
    while (EdgeTime(n) <= ctx.time()) ++n;
    return EdgeTime(n);
  }

 protected:
  // The instant of edge n (n = 0, 1, ...), increasing in n.
  virtual double EdgeTime(long n) const = 0;
  // An edge index at or before the first edge after t (a cheap estimate; Advance corrects it).
  virtual long FirstEdgeNear(double t) const = 0;
  // The number of edges at or before the current time (edge n has passed when t >= EdgeTime(n)).
  static long passed(const Context& ctx) { return ctx.data<Run>().passed; }

 private:
  struct Run : BlockRunData {
    long passed = 0;  // a mode, followed at major steps
  };

  void Advance(double t, long& passed) const {
    while (EdgeTime(passed) <= t) ++passed;
  }
};

// ---- PulseGenerator ----
//
//   PulseGenerator --> out (width 1)
//
// Edges: 2k rises at delay + k period, 2k+1 falls at delay + k period + duty period. With an
// odd number of edges passed the pulse is on.
class PulseGenerator : public EdgeCountingSource {
 public:
  explicit PulseGenerator(const BlockParams& p)
      : amplitude_(kit::Finite(p, "amplitude")),
        period_(kit::Positive(p, "period")),
        duty_(kit::Finite(p, "duty")),
        delay_(kit::Finite(p, "delay")) {
    if (duty_ < 0 || duty_ > 1)
      throw ParamError("duty", "must be a fraction of the period in [0, 1], got " + Fmt(duty_));
    if (delay_ < 0) throw ParamError("delay", "must not be negative, got " + Fmt(delay_));
  }

  void CalcOutputs(Context& ctx) const override {
    ctx.output(0)[0] = passed(ctx) % 2 ? amplitude_ : 0;
  }

 private:
  static std::string Fmt(double x) { return FormatDouble(x); }
  double EdgeTime(long n) const override {
    const double rise = delay_ + static_cast<double>(n / 2) * period_;
    return n % 2 ? rise + duty_ * period_ : rise;
  }
  long FirstEdgeNear(double t) const override {
    if (t <= delay_) return 0;
    return 2 * std::max(0L, static_cast<long>(std::floor((t - delay_) / period_)) - 1);
  }

  const double amplitude_, period_, duty_, delay_;
};

BlockTypeInfo PulseGeneratorInfo() {
  return kit::Describe<PulseGenerator>(
      {.name = "PulseGenerator",
       .family = "Sources",
       .description =
           "`amplitude` during [delay + k period, delay + k period + duty period), else 0 (and 0 "
           "before `delay`), as Simulink's time-based Pulse Generator; `duty` is a fraction of the "
           "period (not a percentage). Both edges are time events: every solver lands on them.",
       .params = {{.name = "amplitude", .default_value = "1", .description = "the pulse's height"},
                  {.name = "period",
                   .default_value = "1",
                   .unit = "s",
                   .description = "time from one rise to the next, > 0"},
                  {.name = "duty",
                   .default_value = "0.5",
                   .description = "pulse width as a fraction of the period"},
                  {.name = "delay",
                   .default_value = "0",
                   .unit = "s",
                   .description = "instant of the first rise, >= 0"}},
       .outputs = {{.name = "out", .width = "1", .description = "the pulse train"}}});
}

// ---- SignalGenerator ----
//
//   SignalGenerator --> out (width 1)
//
// sine: amplitude sin(w t), smooth, with the step bounded by a quarter period (as Sine), so
// that no zero is stepped over.
// square and sawtooth: edge n at n pi / w (square flips at every zero of sin(w t): + from a
// rising zero, - from a falling one) or at n 2 pi / w (the sawtooth's drops).
class SignalGenerator : public EdgeCountingSource {
 public:
  enum class Waveform { kSine, kSquare, kSawtooth };

  explicit SignalGenerator(const BlockParams& p)
      : amplitude_(kit::Finite(p, "amplitude")), frequency_(kit::Finite(p, "frequency")) {
    waveform_ = static_cast<Waveform>(kit::Choice(p, "waveform", kWaveforms));
    if (waveform_ == Waveform::kSine) {
      if (frequency_ != 0 && amplitude_ != 0) DeclareMaxStep(kTwoPi / std::abs(frequency_) / 4);
      return;
    }
    frequency_ = kit::Positive(p, "frequency");
    // Edges: every half period for the square wave, every period for the sawtooth.
    edge_spacing_ = (waveform_ == Waveform::kSquare ? std::numbers::pi : kTwoPi) / frequency_;
  }

  void CalcOutputs(Context& ctx) const override {
    const double t = ctx.time();
    double y = 0;
    switch (waveform_) {
      case Waveform::kSine:
        y = std::sin(frequency_ * t);
        break;
      case Waveform::kSquare:
        y = passed(ctx) % 2 ? 1 : -1;  // edge 0 (t = 0) is a rise
        break;
      case Waveform::kSawtooth:
        // The tooth that started at the last edge passed: -1 there, rising to +1.
        y = 2 * (t - EdgeTime(passed(ctx) - 1)) / edge_spacing_ - 1;
        break;
    }
    ctx.output(0)[0] = amplitude_ * y;
  }

 private:
  // Edge n (n may be negative before t = 0) at n * spacing. A sine has none.
  double EdgeTime(long n) const override {
    if (waveform_ == Waveform::kSine) return kInfinity;
    return static_cast<double>(n) * edge_spacing_;
  }
  long FirstEdgeNear(double t) const override {
    if (waveform_ == Waveform::kSine) return 0;
    return static_cast<long>(std::floor(t / edge_spacing_)) - 1;
  }

  const double amplitude_;
  double frequency_;
  Waveform waveform_ = Waveform::kSine;
  double edge_spacing_ = kInfinity;
};

BlockTypeInfo SignalGeneratorInfo() {
  return kit::Describe<SignalGenerator>(
      {.name = "SignalGenerator",
       .family = "Sources",
       .description =
           "sine: amplitude sin(frequency t). square: +amplitude from each rising zero of "
           "sin(frequency t) (t = 0 included), -amplitude from each falling one. sawtooth: "
           "amplitude (2 frac(frequency t / 2 pi) - 1). Every discontinuity is a time event; the "
           "sine bounds the variable-step solvers' step to a quarter period, as Sine does.",
       .params = {kit::ChoiceParam("waveform", kWaveforms, "the wave"),
                  {.name = "amplitude", .default_value = "1", .description = "peak value"},
                  {.name = "frequency",
                   .default_value = "1",
                   .unit = "rad/s",
                   .description = "angular frequency (> 0 for square and sawtooth)"}},
       .outputs = {{.name = "out", .width = "1", .description = "the waveform"}}});
}

// ---- Chirp ----
//
//   Chirp --> out (width 1)
//
// sin(2 pi (f0 + (f1 - f0) t / (2 T)) t): the instantaneous frequency sweeps linearly from f0
// at t = 0 to f1 at t = T (Simulink's Chirp Signal). Smooth; the step is bounded by a quarter
// of the shortest period the sweep reaches by t = 2 T, and by 2 T itself.
class Chirp : public Block {
 public:
  explicit Chirp(const BlockParams& p)
      : f0_(kit::Finite(p, "initial_frequency")),
        target_time_(kit::Positive(p, "target_time")),
        f1_(kit::Finite(p, "target_frequency")) {
    DeclareOutput("out", 1);
    DeclareSampleTime(SampleTime::Continuous());
    const double f_max = std::max({std::abs(f0_), std::abs(2 * f1_ - f0_), std::abs(f1_)});
    DeclareMaxStep(f_max > 0 ? std::min(1 / f_max / 4, 2 * target_time_) : 2 * target_time_);
  }

  void CalcOutputs(Context& ctx) const override {
    const double t = ctx.time();
    ctx.output(0)[0] = std::sin(kTwoPi * (f0_ + (f1_ - f0_) * t / (2 * target_time_)) * t);
  }

 private:
  const double f0_, target_time_, f1_;
};

BlockTypeInfo ChirpInfo() {
  return kit::Describe<Chirp>(
      {.name = "Chirp",
       .family = "Sources",
       .description =
           "sin(2 pi (f0 + (f1 - f0) t / (2 target_time)) t), as Simulink's Chirp Signal: the "
           "instantaneous frequency sweeps linearly from initial_frequency at t = 0 to "
           "target_frequency at t = target_time (and on at the same rate after it). Frequencies in "
           "Hz. The variable-step solvers' step is bounded by a quarter of the shortest period "
           "reached by t = 2 target_time.",
       .params = {{.name = "initial_frequency",
                   .default_value = "0.1",
                   .unit = "Hz",
                   .description = "frequency at t = 0"},
                  {.name = "target_time",
                   .default_value = "100",
                   .unit = "s",
                   .description = "when target_frequency is reached"},
                  {.name = "target_frequency",
                   .default_value = "1",
                   .unit = "Hz",
                   .description = "frequency at target_time"}},
       .outputs = {{.name = "out", .width = "1", .description = "the swept sine"}}});
}

}  // namespace

WIRESIM_REGISTER_BLOCK(PulseGeneratorInfo);
WIRESIM_REGISTER_BLOCK(SignalGeneratorInfo);
WIRESIM_REGISTER_BLOCK(ChirpInfo);

}  // namespace wiresim
