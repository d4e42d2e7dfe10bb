// The discrete controllers of blocks.md version 2: DiscreteIntegrator and DiscretePID, each at
// its own sample time (hits at k * sample_time, period T). Both compute their output at a hit
// from the state of that hit (and, where the method has feedthrough, the input of that
// instant), hold it until the next hit, and move the state on after every block's outputs at
// the hit (UpdateDiscrete).
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "blocks/kit.h"
#include "engine/block.h"
#include "engine/block_registry.h"
#include "engine/params.h"
#include "engine/value.h"

namespace wiresim {
namespace {

const std::vector<std::string> kMethods = {"forward_euler", "backward_euler", "trapezoidal"};

// ---- DiscreteIntegrator ----
//
//   in (inherited; feedthrough for backward_euler and trapezoidal) -> [ K T / (z - 1) ... ]
//   -> out (width of `initial` if a vector, else inherited; 1 when nothing else decides)
//
// With y(0) = initial at the first hit and y clamped to [lower, upper] at every hit:
//   forward_euler:  y(n) = y(n-1) + K T u(n-1)
//   backward_euler: y(n) = y(n-1) + K T u(n)
//   trapezoidal:    y(n) = y(n-1) + K T (u(n) + u(n-1)) / 2
class DiscreteIntegrator : public Block {
 public:
  enum class Method { kForwardEuler, kBackwardEuler, kTrapezoidal };

  explicit DiscreteIntegrator(const BlockParams& p) : gain_(p.Scalar("gain")) {
    method_ = static_cast<Method>(kit::Choice(p, "method", kMethods));
    if (!std::isfinite(gain_)) throw ParamError("gain", "must be finite");
    const kit::Limits limits = kit::ReadLimits(p);
    lower_ = limits.lower;
    upper_ = limits.upper;
    const Value& v = p.Numeric("initial");
    if (v.is_matrix())
      throw ParamError("initial", "expected a scalar or a vector, got " + v.ShapeName());
    scalar_initial_ = v.is_scalar();
    initial_ = v.vector();
    const SampleTime st = SampleTime::Discrete(p.Scalar("sample_time"), 0, "sample_time");
    period_ = st.period_sec;
    DeclareSampleTime(st);
    DeclareInput("in", kInheritedWidth, method_ != Method::kForwardEuler);
    DeclareOutput("out", scalar_initial_ ? kInheritedWidth : static_cast<int>(initial_.size()));
  }

  void PropagateWidths(WidthContext& ctx) override {
    PropagateElementwise(ctx);
    if (ctx.stage() == WidthContext::Stage::kDefault && ctx.output_width(0) == kInheritedWidth) {
      ctx.SetOutputWidth(0, 1);
      if (ctx.input_width(0) == kInheritedWidth) ctx.SetInputWidth(0, 1);
    }
  }

  void Setup() override { width_ = outputs().at(0).width; }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override {
    Run& r = ctx.data<Run>();
    r.y.resize(width_);
    for (size_t i = 0; i < r.y.size(); ++i)
      r.y[i] =
          std::clamp(initial_[scalar_initial_ ? 0 : static_cast<Eigen::Index>(i)], lower_, upper_);
    r.y_prev = r.y;
    r.u_prev.assign(width_, 0.0);
    r.first_hit = true;
  }

  // At a hit, y(n) from y(n-1) and the inputs: a pure function of them, so that evaluating the
  // hit again (an algebraic loop's iterations, a repeated major pass) gives the same value.
  void CalcOutputs(Context& ctx) const override {
    Run& r = ctx.data<Run>();
    if (ctx.is_sample_hit() && !r.first_hit) Advance(ctx, r);
    std::copy(r.y.begin(), r.y.end(), ctx.output(0).begin());
  }

  // The hit is over: y(n) and u(n) become the previous ones.
  void UpdateDiscrete(Context& ctx) const override {
    std::span<const double> u = ctx.input(0);
    Run& r = ctx.data<Run>();
    for (size_t i = 0; i < r.u_prev.size(); ++i) r.u_prev[i] = u[u.size() == 1 ? 0 : i];
    r.y_prev = r.y;
    r.first_hit = false;
  }

 private:
  struct Run : BlockRunData {
    std::vector<double> y, y_prev, u_prev;
    bool first_hit = true;
  };

  void Advance(const Context& ctx, Run& r) const {
    // Forward Euler reads no input at the hit: it is not feedthrough, and may not be computed.
    std::span<const double> u =
        method_ == Method::kForwardEuler ? std::span<const double>() : ctx.input(0);
    const double kt = gain_ * period_;
    for (size_t i = 0; i < r.y.size(); ++i) {
      const double un = u.empty() ? 0 : u[u.size() == 1 ? 0 : i];
      double increment = 0;
      switch (method_) {
        case Method::kForwardEuler:
          increment = kt * r.u_prev[i];
          break;
        case Method::kBackwardEuler:
          increment = kt * un;
          break;
        case Method::kTrapezoidal:
          increment = kt * (un + r.u_prev[i]) / 2;
          break;
      }
      r.y[i] = std::clamp(r.y_prev[i] + increment, lower_, upper_);
    }
  }

  Method method_ = Method::kForwardEuler;
  double gain_, lower_ = -kInfinity, upper_ = kInfinity, period_ = 1;
  Eigen::VectorXd initial_;
  bool scalar_initial_ = true;
  int width_ = 0;
};

BlockTypeInfo DiscreteIntegratorInfo() {
  return kit::Describe<DiscreteIntegrator>(
      {.name = "DiscreteIntegrator",
       .family = "Discrete",
       .description =
           "Simulink's Discrete-Time Integrator at the hits k*T (T = sample_time), elementwise: "
           "y(0) = initial at the first hit, then forward_euler y(n) = y(n-1) + K T u(n-1), "
           "backward_euler y(n) = y(n-1) + K T u(n), trapezoidal y(n) = y(n-1) + K T (u(n) + "
           "u(n-1))/2, held between hits. The limits clamp the state (and so the output) at "
           "every hit. The input is direct feedthrough for backward_euler and trapezoidal only.",
       .params = kit::Params(
           {{kit::ChoiceParam("method", kMethods, "the integration method"),
             {.name = "gain", .default_value = "1", .description = "K, the integrator's gain"},
             {.name = "initial",
              .kind = ParamKind::kNumeric,
              .default_value = "0",
              .description = "the output at the first hit"}},
            kit::LimitParams("of the state"),
            {kit::SampleTimeParam()}}),
       .inputs = {{.name = "in",
                   .width = "inherited",
                   .feedthrough = "unless forward_euler",
                   .description = "u"}},
       .outputs = {{.name = "out",
                    .width = "width of initial, or inherited",
                    .description = "y, held between hits"}}});
}

// ---- DiscretePID ----
//
//   in (width 1; feedthrough) -> [ P + I T/(z - 1) + D N / (1 + N T/(z - 1)) ] -> out (1)
//
// Forward Euler for the integrator and the filter, at each hit on the error e:
//   d = N (e - f),  v = P e + z + D d,  u = clamp(v, lower, upper)
//   then z += T I e (skipped while u is saturated and I e drives it further), f += T d
// z is the integral term I xi of blocks.md's form u = P e + I xi + D d (xi += T e), kept
// multiplied by I so that `initial` means what it means for PID: the integral term's start.
class DiscretePid : public Block {
 public:
  explicit DiscretePid(const BlockParams& p)
      : p_(p.Scalar("P")),
        i_(p.Scalar("I")),
        d_(p.Scalar("D")),
        n_(p.Scalar("N")),
        initial_(p.Scalar("initial")) {
    if (!(n_ > 0)) throw ParamError("N", "the filter coefficient N must be positive");
    const kit::Limits limits = kit::ReadLimits(p);
    lower_ = limits.lower;
    upper_ = limits.upper;
    const SampleTime st = SampleTime::Discrete(p.Scalar("sample_time"), 0, "sample_time");
    period_ = st.period_sec;
    DeclareSampleTime(st);
    DeclareInput("in", 1, /*direct_feedthrough=*/true);
    DeclareOutput("out", 1);
  }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override {
    Run& r = ctx.data<Run>();
    r.integral = initial_;
    r.filter = 0;
    r.held = std::clamp(initial_, lower_, upper_);
    r.derivative = 0;
    r.saturated_push = false;
  }

  void CalcOutputs(Context& ctx) const override {
    Run& r = ctx.data<Run>();
    if (ctx.is_sample_hit()) {
      const double e = ctx.input_scalar(0);
      r.derivative = n_ * (e - r.filter);
      const double v = p_ * e + r.integral + d_ * r.derivative;
      r.held = std::clamp(v, lower_, upper_);
      const double ie = i_ * e;
      r.saturated_push = (v > upper_ && ie > 0) || (v < lower_ && ie < 0);
    }
    ctx.output(0)[0] = r.held;
  }

  void UpdateDiscrete(Context& ctx) const override {
    Run& r = ctx.data<Run>();
    const double e = ctx.input_scalar(0);
    if (!r.saturated_push) r.integral += period_ * i_ * e;
    r.filter += period_ * r.derivative;
  }

 private:
  struct Run : BlockRunData {
    double integral = 0, filter = 0, held = 0, derivative = 0;
    bool saturated_push = false;
  };

  double p_, i_, d_, n_, initial_, lower_ = -kInfinity, upper_ = kInfinity, period_ = 1;
};

BlockTypeInfo DiscretePidInfo() {
  return kit::Describe<DiscretePid>(
      {.name = "DiscretePID",
       .family = "Discrete",
       .description =
           "A PID controller at the hits k*T (T = sample_time), forward Euler for the integrator "
           "and the derivative filter: d = N (e - f), u = P e + I xi + D d, then xi += T e, f += "
           "T d; the output is held between hits. `initial` is the integral term I xi at the "
           "start (as PID's `initial`). With limits the output is clamped and the integrator "
           "stops while the output is saturated and I e would drive it further (clamping "
           "anti-windup, as PID).",
       .params = kit::Params({kit::PidGainParams(),
                              {{.name = "initial",
                                .default_value = "0",
                                .description = "the integral term's initial value"}},
                              kit::LimitParams("of the output"),
                              {kit::SampleTimeParam()}}),
       .inputs =
           {{.name = "in", .width = "1", .feedthrough = "yes", .description = "e, the error"}},
       .outputs = {
           {.name = "out", .width = "1", .description = "the control, held between hits"}}});
}

}  // namespace

WIRESIM_REGISTER_BLOCK(DiscreteIntegratorInfo);
WIRESIM_REGISTER_BLOCK(DiscretePidInfo);

}  // namespace wiresim
