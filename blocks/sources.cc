// The Sources family of blocks.md: blocks with no inputs that produce a signal from the
// parameters and the time alone.
//
//   Constant, Step, Ramp, Sine, Clock (the random sources are in noise.cc)
#include <algorithm>
#include <cmath>
#include <memory>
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

using kit::Finite;

// Constant: `value`, computed once.
//
//   Constant --> out   (width: size of value)
class Constant : public Block {
 public:
  explicit Constant(const BlockParams& params) {
    const Value& v = params.Numeric("value");
    if (v.is_matrix())
      throw ParamError("value", "expected a scalar or a vector, got " + v.ShapeName());
    value_ = v.vector();
    if (value_.size() == 0) throw ParamError("value", "must not be empty");
    for (double x : value_)
      if (!std::isfinite(x)) throw ParamError("value", "must be finite, got " + v.ToString());
    DeclareOutput("out", static_cast<int>(value_.size()));
    DeclareSampleTime(SampleTime::Constant());
  }

  void CalcOutputs(Context& ctx) const override {
    std::span<double> y = ctx.output(0);
    for (size_t i = 0; i < y.size(); ++i) y[i] = value_[static_cast<Eigen::Index>(i)];
  }

 private:
  Eigen::VectorXd value_;
};

BlockTypeInfo ConstantInfo() {
  return kit::Describe<Constant>(
      {.name = "Constant",
       .family = "Sources",
       .description =
           "Outputs `value`, a scalar or a vector (the output's width is the vector's length). "
           "Computed once, at the start of the run.",
       .params = {{.name = "value",
                   .kind = ParamKind::kNumeric,
                   .required = true,
                   .description = "the output: a scalar or a vector"}},
       .outputs = {{.name = "out", .width = "size of value", .description = "value"}}});
}
WIRESIM_REGISTER_BLOCK(ConstantInfo);

// Step: `before` for t < time, `after` from t = time on.
//
//   Step --> out   (width 1)
//
// The edge is a time event. The level is a mode, updated only at major steps, so that the
// solver never sees the edge inside a step.
class Step : public Block {
 public:
  explicit Step(const BlockParams& params)
      : time_(Finite(params, "time")),
        before_(Finite(params, "before")),
        after_(Finite(params, "after")) {
    DeclareOutput("out", 1);
    DeclareSampleTime(SampleTime::Continuous());
  }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override { ctx.data<Run>().on = ctx.time() >= time_; }

  bool UpdateModes(Context& ctx) const override {
    bool on = ctx.time() >= time_;
    bool& was_on = ctx.data<Run>().on;
    bool changed = on != was_on;
    was_on = on;
    return changed;
  }

  void CalcOutputs(Context& ctx) const override {
    ctx.output(0)[0] = ctx.data<Run>().on ? after_ : before_;
  }

  double NextTimeEvent(const Context& ctx) const override {
    return ctx.time() < time_ ? time_ : kInfinity;
  }

 private:
  struct Run : BlockRunData {
    bool on = false;  // the level, a mode: after the step
  };

  const double time_, before_, after_;
};

BlockTypeInfo StepInfo() {
  return kit::Describe<Step>(
      {.name = "Step",
       .family = "Sources",
       .description =
           "Outputs `before` for t < `time` and `after` from t = `time` on. The edge is a time "
           "event: every solver lands on it exactly.",
       .params = {{.name = "time",
                   .default_value = "1",
                   .unit = "s",
                   .description = "instant of the step"},
                  {.name = "before", .default_value = "0", .description = "output before the step"},
                  {.name = "after",
                   .default_value = "1",
                   .description = "output from the step on"}},
       .outputs = {{.name = "out", .width = "1", .description = "before, then after"}}});
}
WIRESIM_REGISTER_BLOCK(StepInfo);

// Ramp: `initial` until t = start, then initial + slope*(t - start).
//
//   Ramp --> out   (width 1)
//
// The kink at `start` is a time event; whether the ramp has started is a mode.
class Ramp : public Block {
 public:
  explicit Ramp(const BlockParams& params)
      : slope_(Finite(params, "slope")),
        start_(Finite(params, "start")),
        initial_(Finite(params, "initial")) {
    DeclareOutput("out", 1);
    DeclareSampleTime(SampleTime::Continuous());
  }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override { ctx.data<Run>().started = ctx.time() >= start_; }

  bool UpdateModes(Context& ctx) const override {
    bool started = ctx.time() >= start_;
    bool& was_started = ctx.data<Run>().started;
    bool changed = started != was_started;
    was_started = started;
    return changed;
  }

  void CalcOutputs(Context& ctx) const override {
    ctx.output(0)[0] =
        ctx.data<Run>().started ? initial_ + slope_ * (ctx.time() - start_) : initial_;
  }

  double NextTimeEvent(const Context& ctx) const override {
    return ctx.time() < start_ ? start_ : kInfinity;
  }

 private:
  struct Run : BlockRunData {
    bool started = false;  // a mode
  };

  const double slope_, start_, initial_;
};

BlockTypeInfo RampInfo() {
  return kit::Describe<Ramp>(
      {.name = "Ramp",
       .family = "Sources",
       .description =
           "Outputs `initial` for t < `start`, then `initial + slope*(t - start)`. The start is a "
           "time event.",
       .params = {{.name = "slope",
                   .default_value = "1",
                   .unit = "1/s",
                   .description = "rate of change after the start"},
                  {.name = "start",
                   .default_value = "0",
                   .unit = "s",
                   .description = "instant the ramp starts"},
                  {.name = "initial",
                   .default_value = "0",
                   .description = "output before the start"}},
       .outputs = {{.name = "out", .width = "1", .description = "the ramp"}}});
}
WIRESIM_REGISTER_BLOCK(RampInfo);

// Sine: bias + amplitude*sin(frequency*t + phase).
//
//   Sine --> out   (width 1)
class Sine : public Block {
  static constexpr double kQuarterTurn = 1.5707963267948966;  // a quarter of 2 pi rad

 public:
  explicit Sine(const BlockParams& params)
      : amplitude_(Finite(params, "amplitude")),
        frequency_(Finite(params, "frequency")),
        phase_(Finite(params, "phase")),
        bias_(Finite(params, "bias")) {
    DeclareOutput("out", 1);
    DeclareSampleTime(SampleTime::Continuous());
    // The signal's time scale bounds the step (docs/user-guide.md, Accuracy):
    // a quarter period, so that the sine cannot change sign twice within one step.
    if (frequency_ != 0 && amplitude_ != 0) DeclareMaxStep(kQuarterTurn / std::abs(frequency_));
  }

  void CalcOutputs(Context& ctx) const override {
    ctx.output(0)[0] = bias_ + amplitude_ * std::sin(frequency_ * ctx.time() + phase_);
  }

 private:
  const double amplitude_, frequency_, phase_, bias_;
};

BlockTypeInfo SineInfo() {
  return kit::Describe<Sine>(
      {.name = "Sine",
       .family = "Sources",
       .description =
           "Outputs `bias + amplitude*sin(frequency*t + phase)`. The variable-step solvers' "
           "step is at most a quarter period, so that no zero of the sine is stepped over.",
       .params =
           {{.name = "amplitude",
             .default_value = "1",
             .description = "peak deviation from the bias"},
            {.name = "frequency",
             .default_value = "1",
             .unit = "rad/s",
             .description = "angular frequency"},
            {.name = "phase", .default_value = "0", .unit = "rad", .description = "phase at t = 0"},
            {.name = "bias", .default_value = "0", .description = "offset added to the sine"}},
       .outputs = {{.name = "out", .width = "1", .description = "the sine wave"}}});
}
WIRESIM_REGISTER_BLOCK(SineInfo);

// Clock: the simulation time.
//
//   Clock --> out   (width 1)
class Clock : public Block {
 public:
  explicit Clock(const BlockParams& /*params*/) {
    DeclareOutput("out", 1);
    DeclareSampleTime(SampleTime::Continuous());
  }

  void CalcOutputs(Context& ctx) const override { ctx.output(0)[0] = ctx.time(); }
};

BlockTypeInfo ClockInfo() {
  return kit::Describe<Clock>(
      {.name = "Clock",
       .family = "Sources",
       .description = "Outputs the simulation time t.",
       .outputs = {{.name = "out", .width = "1", .description = "t, in seconds"}}});
}
WIRESIM_REGISTER_BLOCK(ClockInfo);

}  // namespace
}  // namespace wiresim
