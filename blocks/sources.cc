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

#include "engine/block.h"
#include "engine/block_registry.h"
#include "engine/params.h"
#include "engine/value.h"

namespace wiresim {
namespace {

double FiniteScalar(const BlockParams& params, const std::string& name) {
  double x = params.Scalar(name);
  if (!std::isfinite(x)) throw ParamError(name, "must be finite, got " + FormatDouble(x));
  return x;
}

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

  void CalcOutputs(Context& ctx) override {
    std::span<double> y = ctx.output(0);
    for (size_t i = 0; i < y.size(); ++i) y[i] = value_[static_cast<Eigen::Index>(i)];
  }

 private:
  Eigen::VectorXd value_;
};

BlockTypeInfo ConstantInfo() {
  return {"Constant",
          "Sources",
          "Outputs `value`, a scalar or a vector (the output's width is the vector's length). "
          "Computed once, at the start of the run.",
          {{"value", ParamKind::kNumeric, "", true, "", "the output: a scalar or a vector"}},
          {},
          {{"out", "size of value", "", "value"}},
          [](const BlockParams& p) { return std::make_unique<Constant>(p); }};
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
      : time_(FiniteScalar(params, "time")),
        before_(FiniteScalar(params, "before")),
        after_(FiniteScalar(params, "after")) {
    DeclareOutput("out", 1);
    DeclareSampleTime(SampleTime::Continuous());
  }

  void Start(Context& ctx) override { on_ = ctx.time() >= time_; }

  bool UpdateModes(Context& ctx) override {
    bool on = ctx.time() >= time_;
    bool changed = on != on_;
    on_ = on;
    return changed;
  }

  void CalcOutputs(Context& ctx) override { ctx.output(0)[0] = on_ ? after_ : before_; }

  double NextTimeEvent(const Context& ctx) const override {
    return ctx.time() < time_ ? time_ : kInfinity;
  }

 private:
  const double time_, before_, after_;
  bool on_ = false;
};

BlockTypeInfo StepInfo() {
  return {"Step",
          "Sources",
          "Outputs `before` for t < `time` and `after` from t = `time` on. The edge is a time "
          "event: every solver lands on it exactly.",
          {{"time", ParamKind::kScalar, "1", false, "s", "instant of the step"},
           {"before", ParamKind::kScalar, "0", false, "", "output before the step"},
           {"after", ParamKind::kScalar, "1", false, "", "output from the step on"}},
          {},
          {{"out", "1", "", "before, then after"}},
          [](const BlockParams& p) { return std::make_unique<Step>(p); }};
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
      : slope_(FiniteScalar(params, "slope")),
        start_(FiniteScalar(params, "start")),
        initial_(FiniteScalar(params, "initial")) {
    DeclareOutput("out", 1);
    DeclareSampleTime(SampleTime::Continuous());
  }

  void Start(Context& ctx) override { started_ = ctx.time() >= start_; }

  bool UpdateModes(Context& ctx) override {
    bool started = ctx.time() >= start_;
    bool changed = started != started_;
    started_ = started;
    return changed;
  }

  void CalcOutputs(Context& ctx) override {
    ctx.output(0)[0] = started_ ? initial_ + slope_ * (ctx.time() - start_) : initial_;
  }

  double NextTimeEvent(const Context& ctx) const override {
    return ctx.time() < start_ ? start_ : kInfinity;
  }

 private:
  const double slope_, start_, initial_;
  bool started_ = false;
};

BlockTypeInfo RampInfo() {
  return {"Ramp",
          "Sources",
          "Outputs `initial` for t < `start`, then `initial + slope*(t - start)`. The start is a "
          "time event.",
          {{"slope", ParamKind::kScalar, "1", false, "1/s", "rate of change after the start"},
           {"start", ParamKind::kScalar, "0", false, "s", "instant the ramp starts"},
           {"initial", ParamKind::kScalar, "0", false, "", "output before the start"}},
          {},
          {{"out", "1", "", "the ramp"}},
          [](const BlockParams& p) { return std::make_unique<Ramp>(p); }};
}
WIRESIM_REGISTER_BLOCK(RampInfo);

// Sine: bias + amplitude*sin(frequency*t + phase).
//
//   Sine --> out   (width 1)
class Sine : public Block {
  static constexpr double kQuarterTurn = 1.5707963267948966;  // a quarter of 2 pi rad

 public:
  explicit Sine(const BlockParams& params)
      : amplitude_(FiniteScalar(params, "amplitude")),
        frequency_(FiniteScalar(params, "frequency")),
        phase_(FiniteScalar(params, "phase")),
        bias_(FiniteScalar(params, "bias")) {
    DeclareOutput("out", 1);
    DeclareSampleTime(SampleTime::Continuous());
    // The signal's time scale bounds the step (docs/user-guide.md, Accuracy):
    // a quarter period, so that the sine cannot change sign twice within one step.
    if (frequency_ != 0 && amplitude_ != 0) DeclareMaxStep(kQuarterTurn / std::abs(frequency_));
  }

  void CalcOutputs(Context& ctx) override {
    ctx.output(0)[0] = bias_ + amplitude_ * std::sin(frequency_ * ctx.time() + phase_);
  }

 private:
  const double amplitude_, frequency_, phase_, bias_;
};

BlockTypeInfo SineInfo() {
  return {"Sine",
          "Sources",
          "Outputs `bias + amplitude*sin(frequency*t + phase)`. The variable-step solvers' "
          "step is at most a quarter period, so that no zero of the sine is stepped over.",
          {{"amplitude", ParamKind::kScalar, "1", false, "", "peak deviation from the bias"},
           {"frequency", ParamKind::kScalar, "1", false, "rad/s", "angular frequency"},
           {"phase", ParamKind::kScalar, "0", false, "rad", "phase at t = 0"},
           {"bias", ParamKind::kScalar, "0", false, "", "offset added to the sine"}},
          {},
          {{"out", "1", "", "the sine wave"}},
          [](const BlockParams& p) { return std::make_unique<Sine>(p); }};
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

  void CalcOutputs(Context& ctx) override { ctx.output(0)[0] = ctx.time(); }
};

BlockTypeInfo ClockInfo() {
  return {"Clock",
          "Sources",
          "Outputs the simulation time t.",
          {},
          {},
          {{"out", "1", "", "t, in seconds"}},
          [](const BlockParams& p) { return std::make_unique<Clock>(p); }};
}
WIRESIM_REGISTER_BLOCK(ClockInfo);


}  // namespace
}  // namespace wiresim
