// The Continuous family: Integrator, TransferFcn, StateSpace, PID, PadeDelay, TransportDelay.
//
// TransferFcn, StateSpace and PadeDelay are one linear state-space block, x' = Ax + Bu,
// y = Cx + Du; the two transfer-function types build (A, B, C, D) from polynomial coefficients
// with RealizeTransferFunction (blocks/linear_realization.h).
//
// The blocks with limits (Integrator, PID) are ZC blocks: with `zero_crossing: true` each keeps
// a mode that is frozen while the solver integrates and changes only at a major step or at a
// located zero crossing; with `zero_crossing: false` they evaluate the limits directly.

#include "blocks/continuous.h"
#include "blocks/integrator_reset.h"
#include "blocks/linear_realization.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "blocks/kit.h"
#include "engine/block.h"
#include "engine/block_registry.h"
#include "engine/params.h"
#include "engine/signal_history.h"
#include "engine/value.h"

namespace wiresim {
namespace {

using ConstVecMap = Eigen::Map<const Eigen::VectorXd>;
using VecMap = Eigen::Map<Eigen::VectorXd>;

ConstVecMap AsVector(std::span<const double> s) {
  return ConstVecMap(s.data(), static_cast<Eigen::Index>(s.size()));
}
VecMap AsVector(std::span<double> s) {
  return VecMap(s.data(), static_cast<Eigen::Index>(s.size()));
}

std::vector<std::string> IndexedNames(const std::string& base, int n) {
  if (n == 1) return {base};
  std::vector<std::string> names;
  for (int i = 1; i <= n; ++i) names.push_back(base + "[" + std::to_string(i) + "]");
  return names;
}

// A scalar or a vector parameter (`initial`); a matrix is an error. A scalar comes back as a
// vector of one and `*is_scalar` tells the two apart: a scalar broadcasts, a vector fixes a width.
Eigen::VectorXd ScalarOrVector(const BlockParams& p, const std::string& name, bool* is_scalar) {
  const Value& v = p.Numeric(name);
  if (v.is_matrix()) throw ParamError(name, "expected a scalar or a vector, got " + v.ShapeName());
  *is_scalar = v.is_scalar();
  return v.vector();
}

std::string Fmt(double x) { return FormatDouble(x); }

// ---------------------------------------------------------------------------------------------
// Linear systems (realisations in blocks/linear_realization.h).

// x' = A x + B u, y = C x + D u, with n states (none: a pure gain D), m inputs, p outputs.
//
//   in (width m; feedthrough iff D != 0) -> [ A B C D ] -> out (width p)
class LinearSystemBlock : public Block {
 public:
  LinearSystemBlock(LinearRealization sys, Eigen::VectorXd initial)
      : sys_(std::move(sys)), initial_(std::move(initial)) {
    feedthrough_ = (sys_.D.array() != 0).any();
    DeclareInput("in", static_cast<int>(sys_.D.cols()), feedthrough_);
    DeclareOutput("out", static_cast<int>(sys_.D.rows()));
    if (num_states_declared() > 0) DeclareSampleTime(SampleTime::Continuous());
  }

  // The widths are fixed by the matrices; the compiler checks what is connected.
  void PropagateWidths(WidthContext& /*ctx*/) override {}

  void Setup() override {
    const int n = num_states_declared();
    if (n > 0) DeclareContinuousStates(n, IndexedNames("x", n));
  }

  void Start(Context& ctx) const override {
    if (num_states_declared() > 0) AsVector(ctx.mutable_state()) = initial_;
  }

  void CalcOutputs(Context& ctx) const override {
    VecMap y = AsVector(ctx.output(0));
    if (num_states_declared() > 0) {
      y.noalias() = sys_.C * AsVector(ctx.state());
    } else {
      y.setZero();
    }
    // A non-feedthrough input may not have been computed yet at this evaluation: not read.
    if (feedthrough_) y.noalias() += sys_.D * AsVector(ctx.input(0));
  }

  void CalcDerivatives(Context& ctx) const override {
    VecMap xdot = AsVector(ctx.derivatives());
    xdot.noalias() = sys_.A * AsVector(ctx.state());
    xdot.noalias() += sys_.B * AsVector(ctx.input(0));
  }

 private:
  int num_states_declared() const { return static_cast<int>(sys_.A.rows()); }

  LinearRealization sys_;
  Eigen::VectorXd initial_;
  bool feedthrough_ = false;
};

// ---- TransferFcn ----
//
//   in (width 1; feedthrough iff deg num = deg den) -> [ num(s)/den(s) ] -> out (width 1)
class TransferFcn : public LinearSystemBlock {
 public:
  explicit TransferFcn(const BlockParams& p)
      : TransferFcn(RealizeTransferFunction(p.Vector("num"), p.Vector("den"), "num", "den")) {}

 private:
  explicit TransferFcn(LinearRealization sys)
      : LinearSystemBlock(sys, Eigen::VectorXd::Zero(sys.A.rows())) {}
};

BlockTypeInfo TransferFcnInfo() {
  return kit::Describe<TransferFcn>(
      {.name = "TransferFcn",
       .family = "Continuous",
       .description =
           "A single-input single-output transfer function num(s)/den(s), coefficients in "
           "descending "
           "powers of s. It must be proper (deg num <= deg den; leading zeros of num do not "
           "count). "
           "It is realised in controllable canonical form (balanced by powers of two) with deg den "
           "states starting at zero; the input is direct feedthrough only when deg num = deg den, "
           "and a transfer function of degree 0 is a pure gain without states.",
       .params =
           {{.name = "num",
             .kind = ParamKind::kVector,
             .required = true,
             .description = "numerator coefficients, descending powers of s"},
            {.name = "den",
             .kind = ParamKind::kVector,
             .required = true,
             .description =
                 "denominator coefficients, descending powers of s; the first must not be zero"}},
       .inputs = {{.name = "in",
                   .width = "1",
                   .feedthrough = "when deg num = deg den",
                   .description = "u"}},
       .outputs = {
           {.name = "out", .width = "1", .description = "y, with Y(s) = num(s)/den(s) U(s)"}}});
}

// ---- StateSpace ----
//
//   in (width m; feedthrough iff D != 0) -> [ x' = Ax + Bu, y = Cx + Du ] -> out (width p)

class StateSpace : public LinearSystemBlock {
 public:
  explicit StateSpace(const BlockParams& p) : StateSpace(p, ReadStateSpace(p)) {}

 private:
  StateSpace(const BlockParams& p, LinearRealization sys)
      : LinearSystemBlock(sys, StateSpaceInitial(p, static_cast<int>(sys.A.rows()))) {}
};

BlockTypeInfo StateSpaceInfo() {
  return kit::Describe<StateSpace>(
      {.name = "StateSpace",
       .family = "Continuous",
       .description =
           "A linear time-invariant system x' = Ax + Bu, y = Cx + Du with n states, m inputs and p "
           "outputs: A is n x n, B n x m, C p x n, D p x m (a scalar is a 1x1 matrix, a flat list "
           "a row, or a column where only that fits; D: 0 means zeros of the right shape). The "
           "input is direct feedthrough when D has a nonzero entry. `initial` is x at the start "
           "(a scalar applies to every state).",
       .params = StateSpaceParams(),
       .inputs = {{.name = "in",
                   .width = "m (columns of B)",
                   .feedthrough = "when D != 0",
                   .description = "u"}},
       .outputs = {{.name = "out", .width = "p (rows of C)", .description = "y"}}});
}

// ---- PadeDelay ----
//
//   in (width 1; feedthrough) -> [ Pade approximant of exp(-s*delay) ] -> out (width 1)

double Factorial(int k) {
  double f = 1;
  for (int i = 2; i <= k; ++i) f *= i;
  return f;
}

// The order-n Pade approximant of exp(-s*T): coefficient of s^k in the numerator is
// (2n-k)! n! / ((2n)! k! (n-k)!) (-T)^k, in the denominator the same with +T. Returned in
// descending powers of s.
void PadeCoefficients(double delay, int order, Eigen::VectorXd* num, Eigen::VectorXd* den) {
  const int n = order;
  num->resize(n + 1);
  den->resize(n + 1);
  for (int k = 0; k <= n; ++k) {
    double c = Factorial(2 * n - k) * Factorial(n) /
               (Factorial(2 * n) * Factorial(k) * Factorial(n - k)) * std::pow(delay, k);
    (*den)[n - k] = c;
    (*num)[n - k] = (k % 2 == 0) ? c : -c;
  }
}

class PadeDelay : public LinearSystemBlock {
 public:
  explicit PadeDelay(const BlockParams& p) : PadeDelay(Delay(p), Order(p)) {}

 private:
  PadeDelay(double delay, int order)
      : LinearSystemBlock(Realize(delay, order), Eigen::VectorXd::Zero(delay > 0 ? order : 0)) {}

  static double Delay(const BlockParams& p) {
    double d = p.Scalar("delay");
    if (!(d >= 0)) throw ParamError("delay", "a delay must not be negative, got " + Fmt(d));
    return d;
  }
  static int Order(const BlockParams& p) {
    int n = p.Integer("order");
    if (n < 1 || n > 10)
      throw ParamError("order", "the order must be from 1 to 10, got " + std::to_string(n));
    return n;
  }
  static LinearRealization Realize(double delay, int order) {
    if (delay == 0) {  // exp(0) = 1: a pass-through without states
      LinearRealization sys;
      sys.A.resize(0, 0);
      sys.B.resize(0, 1);
      sys.C.resize(1, 0);
      sys.D = Eigen::MatrixXd::Ones(1, 1);
      return sys;
    }
    Eigen::VectorXd num, den;
    PadeCoefficients(delay, order, &num, &den);
    return RealizeTransferFunction(num, den, "delay", "delay");
  }
};

BlockTypeInfo PadeDelayInfo() {
  return kit::Describe<PadeDelay>(
      {.name = "PadeDelay",
       .family = "Continuous",
       .description =
           "The Pade approximant of a delay, exp(-s*delay), of the given order, as a transfer "
           "function: the coefficient of s^k is (2n-k)! n! / ((2n)! k! (n-k)!) (-delay)^k in the "
           "numerator and the same with +delay in the denominator, so order 1 is "
           "(1 - s*delay/2)/(1 + s*delay/2). It has `order` states starting at zero and is direct "
           "feedthrough (its high-frequency gain is (-1)^order); delay 0 is a pass-through.",
       .params = {{.name = "delay",
                   .required = true,
                   .unit = "s",
                   .description = "the delay approximated, >= 0"},
                  {.name = "order",
                   .kind = ParamKind::kInteger,
                   .default_value = "1",
                   .description = "order of the approximant, 1 to 10"}},
       .inputs = {{.name = "in", .width = "1", .feedthrough = "yes", .description = "u"}},
       .outputs = {{.name = "out", .width = "1", .description = "u delayed, approximately"}}});
}

// ---------------------------------------------------------------------------------------------
// Integrator
//
//   in (inherited or 1; not feedthrough) -> [ x' = u, lower <= x <= upper ] -> out (width of
//   `initial` if a vector, else inherited; width 1 when nothing else decides)
//
// With a finite limit, x is held at it while u pushes outwards. Each element has a mode (free,
// at upper, at lower), frozen between major steps so that the right-hand side stays smooth.
// With zero_crossing, the mode changes where the solver locates a crossing of
//   free:     x - upper (rising: hold at upper),  x - lower (falling: hold at lower)
//   held:     u (crossing back inwards: free),    a constant 1
// and the state is set exactly to the limit there. Without zero_crossing nothing is located and
// there are no events: the modes change at major steps only (as Simulink's do when its
// zero-crossing detection is cleared), the output is clamped, a state found beyond a limit at
// a major step is put back on it, and a held state follows u as soon as u turns inwards
// (x' = min(u, 0) at the upper limit), so the release needs no major step.
//
// A state may also pass a limit between two major steps unseen (without zero_crossing, or
// when it starts exactly on a limit, where the solver reports no root). The block cannot write
// its states at a major step, so it keeps a per-element offset instead: the integrated state
// minus the block's state, re-set at the major step so that the block's state is back on the
// limit. The offset is a discrete state changed only at major steps, with a mode change, so the
// engine re-initialises the solver there.
class Integrator : public Block {
 public:
  explicit Integrator(const BlockParams& p) {
    initial_ = ScalarOrVector(p, "initial", &scalar_initial_);
    const kit::Limits limits = kit::ReadLimits(p);
    upper_ = limits.upper;
    lower_ = limits.lower;
    limited_ = limits.any_finite();
    locate_ = limited_ && p.Bool("zero_crossing");
    reset_ = IntegratorReset(IntegratorReset::Parse(p.Text("reset")));
    locate_reset_ = reset_.has_edges() && p.Bool("zero_crossing");
    const int width = scalar_initial_ ? kInheritedWidth : static_cast<int>(initial_.size());
    DeclareInput("in", kInheritedWidth, /*direct_feedthrough=*/false);
    // Neither acts on the output at the same instant but through the state, at an event: no
    // feedthrough, so x0 may be computed from the state port without an algebraic loop.
    if (reset_.active()) reset_port_ = DeclareInput("reset", kInheritedWidth, false);
    if (p.Bool("external_initial")) x0_port_ = DeclareInput("x0", kInheritedWidth, false);
    DeclareOutput("out", width);
    if (p.Bool("state_port")) state_port_ = DeclareOutput("state", width);
    DeclareSampleTime(SampleTime::Continuous());
  }

  void PropagateWidths(WidthContext& ctx) override { kit::PropagateElementwiseElseScalar(ctx); }

  void Setup() override {
    width_ = kit::ResolvedWidth(*this);
    DeclareContinuousStates(width_, IndexedNames("x", width_));
    reset_width_ = reset_port_ >= 0 ? inputs()[reset_port_].width : 0;
    limit_zcs_ = locate_ ? 2 * width_ : 0;
    DeclareZeroCrossings(limit_zcs_ + (locate_reset_ ? reset_width_ : 0));
  }

  std::unique_ptr<BlockRunData> NewRunData() const override {
    auto run = std::make_unique<Run>();
    run->reset = reset_;
    return run;
  }

  void Start(Context& ctx) const override {
    std::span<double> x = ctx.mutable_state();
    for (int i = 0; i < width_; ++i)
      x[i] = std::clamp(scalar_initial_ ? initial_[0] : initial_[i], lower_, upper_);
    Run& r = ctx.data<Run>();
    r.mode.assign(width_, Mode::kFree);
    r.offset.assign(width_, 0.0);
    r.held.assign(width_, false);
    r.reset.Start(reset_width_);
  }

  void CalcOutputs(Context& ctx) const override {
    std::span<const double> x = ctx.state();
    std::span<double> y = ctx.output(0);
    const Run& r = ctx.data<Run>();
    for (int i = 0; i < width_; ++i) {
      const double xi = x[i] - r.offset[i];
      if (!locate_) {
        y[i] = limited_ ? std::clamp(xi, lower_, upper_) : xi;
      } else if (r.mode[i] == Mode::kFree) {
        y[i] = xi;  // as is, smooth: the crossing is located
      } else {
        y[i] = r.mode[i] == Mode::kUpper ? upper_ : lower_;
      }
    }
    if (state_port_ >= 0) std::copy(y.begin(), y.end(), ctx.output(state_port_).begin());
  }

  // Never a function of the state's value, only of the mode: a derivative that switches on x
  // gives the solver a finite-difference Jacobian of u / (tiny), which it keeps for many steps
  // and which then freezes the state.
  void CalcDerivatives(Context& ctx) const override {
    std::span<const double> u = ctx.input(0);
    std::span<double> xdot = ctx.derivatives();
    const Run& r = ctx.data<Run>();
    const bool broadcast = u.size() == 1;
    for (int i = 0; i < width_; ++i) {
      const double ui = r.held[i] ? 0 : u[broadcast ? 0 : i];  // held by a level reset
      switch (r.mode[i]) {
        case Mode::kFree:
          xdot[i] = ui;
          break;
        // Located: held until the release is located. Else the release happens as u turns.
        case Mode::kUpper:
          xdot[i] = locate_ ? 0 : std::min(ui, 0.0);
          break;
        case Mode::kLower:
          xdot[i] = locate_ ? 0 : std::max(ui, 0.0);
          break;
      }
    }
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) const override {
    if (locate_reset_) {
      std::span<const double> r = ctx.input(reset_port_);
      std::copy(r.begin(), r.end(), g.begin() + limit_zcs_);
    }
    if (locate_) LimitCrossings(ctx, g);
  }

  bool UpdateModes(Context& ctx) const override {
    bool changed = limited_ && UpdateLimitModes(ctx);
    if (reset_.active()) changed = ResetAtMajorStep(ctx) || changed;
    return changed;
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) const override {
    if (locate_) HandleLimitCrossings(ctx, directions);
    if (!locate_reset_) return;
    std::span<double> x = ctx.mutable_state();
    Run& r = ctx.data<Run>();
    for (int j = 0; j < reset_width_; ++j) {
      if (!r.reset.CrossingFires(j, directions[limit_zcs_ + j], ctx.time())) continue;
      ForEachResetElement(j, [&](int i) {
        x[i] = Target(ctx, i) + r.offset[i];
        r.mode[i] = Mode::kFree;
      });
      ctx.ReportEvent("reset", ResetDetail(ctx, j));
    }
  }

 private:
  enum class Mode : char { kFree, kUpper, kLower };

  struct Run : BlockRunData {
    std::vector<Mode> mode;      // per element
    std::vector<double> offset;  // integrated state minus the block's state, per element
    std::vector<bool> held;      // per element: held by a level reset
    IntegratorReset reset;       // the reset signal's last signs and crossings
  };

  // Calls f(i) for every state element that reset element j resets (all, for a scalar reset).
  template <class F>
  void ForEachResetElement(int j, F f) const {
    if (reset_width_ == 1) {
      for (int i = 0; i < width_; ++i) f(i);
    } else {
      f(j);
    }
  }

  // events.csv's detail of a reset by reset element j: the value set (of its first element).
  std::string ResetDetail(const Context& ctx, int j) const {
    return "x = " + Fmt(Target(ctx, reset_width_ == 1 ? 0 : j));
  }

  // What a reset sets element i to: `initial`, or the x0 input, within the limits.
  double Target(const Context& ctx, int i) const {
    double v = scalar_initial_ ? initial_[0] : initial_[i];
    if (x0_port_ >= 0) {
      std::span<const double> x0 = ctx.input(x0_port_);
      v = x0[x0.size() == 1 ? 0 : i];
    }
    return std::clamp(v, lower_, upper_);
  }

  // At a major step: edges the crossings did not locate (a reset input that jumps at a time
  // event, or zero_crossing: false), and level holds, applied through the offset (the block
  // cannot write its states here; the engine re-initialises the solver on a mode change).
  bool ResetAtMajorStep(const Context& ctx) const {
    std::span<const double> r = ctx.input(reset_port_);
    std::span<const double> x = ctx.state();
    Run& run = ctx.data<Run>();
    bool changed = false;
    for (int j = 0; j < reset_width_; ++j) {
      const bool level = reset_.kind() == IntegratorReset::Kind::kLevel;
      const bool fire = level ? r[j] != 0 : run.reset.ChangeFires(j, r[j], ctx.time());
      if (fire && !(level && run.held[reset_width_ == 1 ? 0 : j]))
        ctx.ReportEvent("reset", ResetDetail(ctx, j));
      ForEachResetElement(j, [&](int i) {
        if (level && run.held[i] != fire) {
          run.held[i] = fire;
          changed = true;
        }
        if (!fire) return;
        const double offset = x[i] - Target(ctx, i);
        if (offset != run.offset[i] || run.mode[i] != Mode::kFree) changed = true;
        run.offset[i] = offset;
        run.mode[i] = Mode::kFree;
      });
    }
    return changed;
  }

  void LimitCrossings(const Context& ctx, std::span<double> g) const {
    std::span<const double> x = ctx.state();
    const Run& r = ctx.data<Run>();
    std::span<const double> u = ctx.input(0);
    const bool broadcast = u.size() == 1;
    for (int i = 0; i < width_; ++i) {
      if (r.mode[i] == Mode::kFree) {
        const double xi = x[i] - r.offset[i];
        g[2 * i] = std::isfinite(upper_) ? xi - upper_ : -1;
        g[2 * i + 1] = std::isfinite(lower_) ? xi - lower_ : 1;
      } else {
        g[2 * i] = u[broadcast ? 0 : i];
        g[2 * i + 1] = 1;
      }
    }
  }

  // At every major step a state beyond a limit is put back on it (through the offset), and, with
  // located crossings, the modes follow the state and the input. A state on a limit with an
  // input of exactly zero is held: a free state sitting on its limit gives a ZC function that
  // is zero where the solver restarts, and the solver reports no root there.
  bool UpdateLimitModes(const Context& ctx) const {
    std::span<const double> x = ctx.state();
    Run& r = ctx.data<Run>();
    std::span<const double> u = ctx.input(0);
    const bool broadcast = u.size() == 1;
    bool changed = false;
    for (int i = 0; i < width_; ++i) {
      if (r.mode[i] != Mode::kFree) {
        const double ui = u[broadcast ? 0 : i];
        if ((r.mode[i] == Mode::kUpper && ui < 0) || (r.mode[i] == Mode::kLower && ui > 0)) {
          r.mode[i] = Mode::kFree;
          changed = true;
        }
        continue;
      }
      const double xi = x[i] - r.offset[i];
      if (xi > upper_ || xi < lower_) {
        r.offset[i] = x[i] - (xi > upper_ ? upper_ : lower_);
        changed = true;
      }
      const double xc = x[i] - r.offset[i];
      const double ui = u[broadcast ? 0 : i];
      if (xc >= upper_ && ui >= 0) {
        r.mode[i] = Mode::kUpper;
        changed = true;
      } else if (xc <= lower_ && ui <= 0) {
        r.mode[i] = Mode::kLower;
        changed = true;
      }
    }
    return changed;
  }

  void HandleLimitCrossings(const Context& ctx, std::span<const int> directions) const {
    std::span<double> x = ctx.mutable_state();
    Run& r = ctx.data<Run>();
    for (int i = 0; i < width_; ++i) {
      const int d_first = directions[2 * i], d_second = directions[2 * i + 1];
      switch (r.mode[i]) {
        case Mode::kFree:
          if (d_first > 0) {
            r.mode[i] = Mode::kUpper;
            x[i] = upper_ + r.offset[i];
          } else if (d_second < 0) {
            r.mode[i] = Mode::kLower;
            x[i] = lower_ + r.offset[i];
          }
          break;
        case Mode::kUpper:
          if (d_first < 0) r.mode[i] = Mode::kFree;
          break;
        case Mode::kLower:
          if (d_first > 0) r.mode[i] = Mode::kFree;
          break;
      }
    }
  }

  Eigen::VectorXd initial_;
  bool scalar_initial_ = true;
  double upper_ = kInfinity, lower_ = -kInfinity;
  bool limited_ = false;
  bool locate_ = false;
  int width_ = 0;
  IntegratorReset reset_;  // the kind of reset (a run's copy keeps its signs)
  bool locate_reset_ = false;
  int reset_port_ = -1, x0_port_ = -1, state_port_ = -1;
  int reset_width_ = 0, limit_zcs_ = 0;
};

BlockTypeInfo IntegratorInfo() {
  return kit::Describe<Integrator>(
      {.name = "Integrator",
       .family = "Continuous",
       .description =
           "x' = u, out = x, elementwise. With a finite `upper` or `lower`, the state is held at "
           "the "
           "limit while the input pushes it outwards and released when the input turns back (ZC: "
           "the crossing is located and the state set exactly to the limit; with zero_crossing: "
           "false the limits are applied at major steps, and the output clamped in between). The "
           "width "
           "is that of "
           "`initial` when it is a vector, else inherited, and 1 when nothing else decides (a loop "
           "of "
           "integrators and gains). An initial state outside the limits starts at the nearer "
           "limit. "
           "With `reset`, an input `reset` resets the state to `initial` (or, with "
           "external_initial, "
           "to the input x0, read at resets only): rising is a change of the reset signal from "
           "negative to zero or positive, or from zero to positive (Simulink's rule), falling the "
           "mirror image, either both, each a located zero crossing (with zero_crossing: false, "
           "seen at major steps); level holds the state there while the reset signal is nonzero, "
           "applied at major steps and time events. A reset input of width 1 resets every element. "
           "With state_port, an output `state` carries the state and has no feedthrough, so x0 may "
           "be computed from it without an algebraic loop (Simulink's bouncing ball).",
       .params = kit::Params(
           {{{.name = "initial",
              .kind = ParamKind::kNumeric,
              .default_value = "0",
              .description = "x at the start: a scalar or a vector"}},
            kit::LimitParams("of the state"),
            {kit::ChoiceParam("reset", IntegratorReset::Names(),
                              "what of the reset input resets the state"),
             {.name = "external_initial",
              .kind = ParamKind::kBool,
              .default_value = "false",
              .description = "a reset sets the state to the x0 input instead of `initial`"},
             {.name = "state_port",
              .kind = ParamKind::kBool,
              .default_value = "false",
              .description = "an output `state`: the state, without feedthrough from x0"},
             kit::ZeroCrossingParam()}}),
       .inputs = {{.name = "in",
                   .width = "inherited",
                   .feedthrough = "no",
                   .description = "u, the derivative of the state"},
                  {.name = "reset",
                   .width = "1 or inherited",
                   .feedthrough = "no",
                   .description = "the reset signal (when reset != none)"},
                  {.name = "x0",
                   .width = "1 or inherited",
                   .feedthrough = "no",
                   .description = "the value a reset sets (when external_initial)"}},
       .outputs = {{.name = "out", .width = "width of initial, or inherited", .description = "x"},
                   {.name = "state",
                    .width = "as out",
                    .description = "x, before a reset at the reset instant (state_port)"}}});
}

// ---------------------------------------------------------------------------------------------
// PID
//
//   in (width 1; feedthrough when P != 0 or D != 0) -> [ P + I/s + D*N*s/(s+N) ] -> out (1)
//
// Parallel form on the error e at `in`, two states: the integrator z_i (z_i' = I e, starting at
// `initial`) and the derivative filter z_d (z_d' = N (D e - z_d), starting at 0, so the
// derivative term N (D e - z_d) is D N s/(s+N) e). Unclamped output v = P e + z_i + N(D e - z_d).
// With I = 0 and `initial` = 0 the integrator would stay 0 for ever: the block has the filter's
// state alone (an unused state would still enter the solver's error norm and Jacobian, and
// change its steps). So I crossing 0 changes the number of states: a sweep re-binds a new
// non-zero I in place and compiles the run anew when I becomes or leaves 0 (SameStructure).
// With finite limits the output is v clamped to [lower, upper], and the integrator stops while
// the output is saturated and I e would drive it further in (clamping anti-windup). The
// saturation (none, upper, lower) and the stop are modes frozen between major steps. With
// zero_crossing their changes are located, on ZC functions v - upper, v - lower and, while
// saturated, I e; without, they change at major steps only, the output is v clamped, and a
// stopped integrator resumes as soon as I e turns inwards.
//
// PID2DOF is the same block with two inputs, ref and y, and setpoint weights b and c: the
// proportional term acts on b ref - y, the integral on ref - y, the derivative on c ref - y
// (PID is b = c = 1 on e = ref with y = 0).
class Pid : public Block {
 public:
  Pid(const BlockParams& p, bool two_dof)
      : two_dof_(two_dof),
        b_(two_dof ? p.Scalar("b") : 1),
        c_(two_dof ? p.Scalar("c") : 1),
        p_(p.Scalar("P")),
        i_(p.Scalar("I")),
        d_(p.Scalar("D")),
        n_(p.Scalar("N")),
        initial_(p.Scalar("initial")),
        upper_(kit::ReadLimits(p).upper),  // checks both limits
        lower_(p.Scalar("lower")) {
    if (!(n_ > 0))
      throw ParamError("N", "the filter coefficient N must be positive, got " + Fmt(n_));
    has_integrator_ = i_ != 0 || initial_ != 0;
    filter_ = has_integrator_ ? 1 : 0;
    limited_ = std::isfinite(upper_) || std::isfinite(lower_);
    locate_ = limited_ && p.Bool("zero_crossing");
    if (!std::isfinite(b_)) throw ParamError("b", "must be finite");
    if (!std::isfinite(c_)) throw ParamError("c", "must be finite");
    reads_ref_ = p_ * b_ != 0 || d_ * c_ != 0;
    reads_y_ = two_dof_ && (p_ != 0 || d_ != 0);
    DeclareInput(two_dof_ ? "ref" : "in", 1, /*direct_feedthrough=*/reads_ref_);
    if (two_dof_) DeclareInput("y", 1, /*direct_feedthrough=*/reads_y_);
    DeclareOutput("out", 1);
    DeclareSampleTime(SampleTime::Continuous());
  }

  void Setup() override {
    if (has_integrator_) {
      DeclareContinuousStates(2, {"integrator", "filter"});
    } else {
      DeclareContinuousStates(1, {"filter"});
    }
    if (locate_) DeclareZeroCrossings(3);
    // Without limits there is no mode: the engine need not call UpdateModes.
    if (!limited_) SetHooks(hooks() & ~kUpdateModesHook);
  }

  void Start(Context& ctx) const override {
    std::span<double> x = ctx.mutable_state();
    if (has_integrator_) x[0] = initial_;
    x[filter_] = 0;
    ctx.data<Run>() = Run{};
  }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void CalcOutputs(Context& ctx) const override {
    const Saturation saturation = ctx.data<Run>().saturation;
    const double v = Unclamped(ctx);
    double y = v;
    if (locate_) {
      if (saturation == Saturation::kUpper) y = upper_;
      if (saturation == Saturation::kLower) y = lower_;
    } else if (limited_) {
      y = std::clamp(v, lower_, upper_);
    }
    ctx.output(0)[0] = y;
  }

  void CalcDerivatives(Context& ctx) const override {
    std::span<const double> x = ctx.state();
    std::span<double> xdot = ctx.derivatives();
    if (has_integrator_) xdot[0] = IntegratorDerivative(ctx);
    xdot[filter_] = n_ * (d_ * (c_ * ctx.input_scalar(0) - Measured(ctx)) - x[filter_]);
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) const override {
    const double v = Unclamped(ctx);
    g[0] = std::isfinite(upper_) ? v - upper_ : -1;
    g[1] = std::isfinite(lower_) ? v - lower_ : 1;
    g[2] = ctx.data<Run>().saturation == Saturation::kNone ? 1 : i_ * IntegralError(ctx);
  }

  // Modes follow the values at every major step. Exactly on a limit, the integrator decides:
  // saturated when I e pushes outwards or is zero, else not (a ZC function that is zero where
  // the solver restarts is not reported, so the mode must already be the one that follows).
  // A saturated output with I e zero stops the integrator, so a wind-up cannot start unseen.
  bool UpdateModes(Context& ctx) const override {
    if (!limited_) return false;
    const double v = Unclamped(ctx);
    const double ie = i_ * IntegralError(ctx);
    Saturation s = Saturation::kNone;
    if (v > upper_ || (v == upper_ && ie >= 0)) {
      s = Saturation::kUpper;
    } else if (v < lower_ || (v == lower_ && ie <= 0)) {
      s = Saturation::kLower;
    }
    // Right after a located crossing, an output exactly on a limit keeps the saturation the
    // crossing chose, and I e exactly zero keeps the stop it chose (the engine hands such
    // crossings at the start, too).
    Run& r = ctx.data<Run>();
    const bool just_crossed = r.crossed_at == ctx.time();
    if (just_crossed && (v == upper_ || v == lower_)) s = r.saturation;
    const bool keep = just_crossed && ie == 0 && s == r.saturation;
    const bool stopped = keep ? r.stopped : StopFor(s, ie);
    const bool changed = s != r.saturation || stopped != r.stopped;
    r.saturation = s;
    r.stopped = stopped;
    return changed;
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) const override {
    if (!locate_) return;
    Run& r = ctx.data<Run>();
    r.crossed_at = ctx.time();
    switch (r.saturation) {
      case Saturation::kNone:
        if (directions[0] > 0) r.saturation = Saturation::kUpper;
        if (directions[1] < 0) r.saturation = Saturation::kLower;
        break;
      case Saturation::kUpper:
        if (directions[0] < 0) r.saturation = Saturation::kNone;
        break;
      case Saturation::kLower:
        if (directions[1] > 0) r.saturation = Saturation::kNone;
        break;
    }
    const double ie = i_ * IntegralError(ctx);
    if (r.saturation == Saturation::kNone) {
      r.stopped = false;
    } else if (directions[2] != 0) {
      // I e crossed zero while saturated: outwards stops the integrator, inwards releases it.
      const int outwards = r.saturation == Saturation::kUpper ? 1 : -1;
      r.stopped = directions[2] == outwards;
    } else {
      r.stopped = StopFor(r.saturation, ie);
    }
  }

 private:
  enum class Saturation : char { kNone, kUpper, kLower };

  struct Run : BlockRunData {
    Saturation saturation = Saturation::kNone;
    bool stopped = false;
    double crossed_at = std::nan("");  // time of the last located crossing
  };

  // z_i'. Never a function of the state's value, only of the modes (see Integrator): located,
  // the integrator is stopped until the release is located; else it follows I e as soon as that
  // turns inwards.
  double IntegratorDerivative(const Context& ctx) const {
    const double ie = i_ * IntegralError(ctx);
    const Run& r = ctx.data<Run>();
    if (!r.stopped) return ie;
    if (locate_) return 0;
    return r.saturation == Saturation::kUpper ? std::min(ie, 0.0) : std::max(ie, 0.0);
  }

  bool StopFor(Saturation s, double ie) const {
    return (s == Saturation::kUpper && ie >= 0) || (s == Saturation::kLower && ie <= 0);
  }

  // y, the measurement (0 for PID). Outside CalcOutputs every input is computed.
  double Measured(const Context& ctx) const { return two_dof_ ? ctx.input_scalar(1) : 0; }
  // ref - y (PID: e), what the integrator integrates.
  double IntegralError(const Context& ctx) const { return ctx.input_scalar(0) - Measured(ctx); }

  // v = P (b ref - y) + z_i + N (D (c ref - y) - z_d): the output before the limits. An input
  // without feedthrough may not be computed yet; it is not needed then.
  double Unclamped(const Context& ctx) const {
    std::span<const double> x = ctx.state();
    const double ref = reads_ref_ ? ctx.input_scalar(0) : 0;
    const double y = reads_y_ ? ctx.input_scalar(1) : 0;
    const double integral = has_integrator_ ? x[0] : 0;
    return p_ * (b_ * ref - y) + integral + n_ * (d_ * (c_ * ref - y) - x[filter_]);
  }

  const bool two_dof_;
  const double b_, c_;
  bool reads_ref_ = true, reads_y_ = false;
  double p_, i_, d_, n_, initial_, upper_, lower_;
  bool has_integrator_ = true;  // I != 0 or initial != 0: state 0 is z_i
  int filter_ = 1;              // the index of z_d among the block's states
  bool limited_ = false;
  bool locate_ = false;
};

// PID: the one-degree-of-freedom form of the block above.
class OneDofPid : public Pid {
 public:
  explicit OneDofPid(const BlockParams& p) : Pid(p, /*two_dof=*/false) {}
};

// PID2DOF: with ref, y and the setpoint weights.
class TwoDofPid : public Pid {
 public:
  explicit TwoDofPid(const BlockParams& p) : Pid(p, /*two_dof=*/true) {}
};

// The parameters of PID and PID2DOF: the gains, the setpoint weights (PID2DOF only), the limits.
std::vector<ParamSpec> PidParams(bool two_dof) {
  std::vector<ParamSpec> weights;
  if (two_dof)
    weights = {{.name = "b", .default_value = "1", .description = "setpoint weight of the P term"},
               {.name = "c", .default_value = "1", .description = "setpoint weight of the D term"}};
  return kit::Params({kit::PidGainParams(),
                      {{.name = "initial",
                        .default_value = "0",
                        .description = "the integrator's initial output"}},
                      kit::LimitParams("of the output"),
                      weights,
                      {kit::ZeroCrossingParam()}});
}

BlockTypeInfo PidInfo() {
  return kit::Describe<OneDofPid>(
      {.name = "PID",
       .family = "Continuous",
       .description =
           "A PID controller in parallel form, P + I/s + D*N*s/(s+N), on the error at `in`. "
           "`initial` is the integrator's start; the derivative filter's state starts at 0 "
           "(Simulink's default). With a finite `upper` or `lower` the output is clamped to the "
           "limits, and while it is saturated and the error would drive it further in, the "
           "integrator stops (clamping anti-windup); with zero_crossing the saturation and the "
           "stop are modes changed at located crossings of the unclamped output and of I*e. "
           "States: `integrator` and `filter`; with I = 0 and `initial` = 0 the filter's alone "
           "(so a sweep of I compiles a run anew where I becomes or leaves 0).",
       .params = PidParams(/*two_dof=*/false),
       .inputs = {{.name = "in",
                   .width = "1",
                   .feedthrough = "when P != 0 or D != 0",
                   .description = "e, the error"}},
       .outputs = {{.name = "out",
                    .width = "1",
                    .description = "the control, clamped to [lower, upper]"}}});
}

BlockTypeInfo Pid2DofInfo() {
  return kit::Describe<TwoDofPid>(
      {.name = "PID2DOF",
       .family = "Continuous",
       .description =
           "A two-degree-of-freedom PID controller: u = P (b ref - y) + I/s (ref - y) + D N s/(s "
           "+ N) (c ref - y), with PID's `initial`, limits and clamping anti-windup (the "
           "integrator stops while the output is saturated and I (ref - y) would drive it "
           "further). The setpoint weights shape the response to a reference step without "
           "changing the loop: c: 0 removes the derivative kick, b < 1 the proportional one. "
           "With b = c = 1 it is PID on ref - y. As PID, no integrator state when I = 0 and "
           "`initial` = 0.",
       .params = PidParams(/*two_dof=*/true),
       .inputs = {{.name = "ref",
                   .width = "1",
                   .feedthrough = "when P b != 0 or D c != 0",
                   .description = "the reference"},
                  {.name = "y",
                   .width = "1",
                   .feedthrough = "when P != 0 or D != 0",
                   .description = "the measurement"}},
       .outputs = {{.name = "out",
                    .width = "1",
                    .description = "the control, clamped to [lower, upper]"}}});
}

// ---------------------------------------------------------------------------------------------
// TransportDelay
//
//   in (inherited; not feedthrough unless delay = 0) -> [ y(t) = u(t - delay) ] -> out (same;
//   width of `initial` if a vector; width 1 when nothing else decides)
//
// The past of the input is a SignalHistory: sampled inside every accepted step from the
// solver's interpolated state (SampleHistory, as densely as the tolerances need), and at every
// major step, and read back with a degree-5 interpolation that never crosses an event's jump.
// The solver never steps further than the delay, so every value it asks for lies in the
// recorded past. Memory: samples older than the delay needs are dropped at every major step,
// and a history that would still outgrow kMaxHistoryDoubles fails the run, naming the block.
//
// A delay line in a loop (x' = -x(t - T)) carries the start's discontinuity forward: a jump in
// the first derivative at t0 is one in the second at t0 + T, in the third at t0 + 2T, and so
// on. The block makes the first kPropagatedEvents of those instants time events, so the solver
// lands on them and restarts there rather than stepping over a kink its error test cannot see.

std::atomic<std::size_t> g_peak_history{0};
std::atomic<std::size_t> g_history_limit_for_testing{0};
constexpr std::size_t kMaxHistoryDoubles = std::size_t{1} << 25;  // 256 MiB per block
constexpr int kPropagatedEvents = 6;

class TransportDelay : public Block {
 public:
  explicit TransportDelay(const BlockParams& p) : name_(p.block_name()), delay_(p.Scalar("delay")) {
    if (!(delay_ >= 0) || !std::isfinite(delay_))
      throw ParamError("delay", "a delay must be finite and not negative, got " + Fmt(delay_));
    initial_ = ScalarOrVector(p, "initial", &scalar_initial_);
    DeclareInput("in", kInheritedWidth, /*direct_feedthrough=*/delay_ == 0);
    DeclareOutput("out", scalar_initial_ ? kInheritedWidth : static_cast<int>(initial_.size()));
    if (delay_ > 0) {
      DeclareSampleTime(SampleTime::Continuous());
      DeclareMaxStep(delay_);
      DeclareHistory();
    }
  }

  void PropagateWidths(WidthContext& ctx) override { kit::PropagateElementwiseElseScalar(ctx); }

  void Setup() override {
    width_ = kit::ResolvedWidth(*this);
    if (scalar_initial_) initial_ = Eigen::VectorXd::Constant(width_, initial_[0]);
  }

  std::unique_ptr<BlockRunData> NewRunData() const override { return std::make_unique<Run>(); }

  void Start(Context& ctx) const override {
    Run& r = ctx.data<Run>();
    const std::size_t limit = g_history_limit_for_testing.load();
    r.history = std::make_unique<SignalHistory>(width_, limit ? limit : kMaxHistoryDoubles);
    r.start = ctx.time();
    // Until the samples tell (SuggestSpacing needs seven in a run), 64 per delay.
    r.spacing = delay_ / 64;
  }

  void CalcOutputs(Context& ctx) const override {
    std::span<double> y = ctx.output(0);
    if (delay_ == 0) {
      std::span<const double> u = ctx.input(0);
      for (int i = 0; i < width_; ++i) y[i] = u[u.size() == 1 ? 0 : i];
      return;
    }
    const double t = ctx.time();
    const Run& r = ctx.data<Run>();
    if (t < r.start + delay_ || r.history->empty()) {
      std::copy(initial_.data(), initial_.data() + width_, y.begin());
      return;
    }
    r.history->Lookup(std::max(t - delay_, r.start), y);
  }

  void SampleHistory(Context& ctx) const override { Append(ctx); }

  void CompleteMajorStep(Context& ctx) const override {
    if (delay_ == 0) return;
    Append(ctx);
    SignalHistory& history = *ctx.data<Run>().history;
    if (ctx.is_event()) Guard(ctx, [&] { history.MarkBreak(); });  // the input may kink here
    // Later lookups ask for t' - delay with t' >= now.
    history.DropBefore(ctx.time() - delay_);
  }

  double HistorySpacing(const Context& ctx) const override { return ctx.data<Run>().spacing; }

  double NextTimeEvent(const Context& ctx) const override {
    if (delay_ == 0) return kInfinity;
    // The output jumps from `initial` to u(start) at start + delay; the instants after it
    // carry the start's discontinuity to higher derivatives.
    const double t = ctx.time();
    const double start = ctx.data<Run>().start;
    const double resolution = 256 * 2.220446049250313e-16 * std::max(1.0, std::abs(t));
    for (int k = 1; k <= kPropagatedEvents; ++k) {
      const double tk = start + k * delay_;
      if (tk > t + resolution) return tk;
    }
    return kInfinity;
  }

 private:
  struct Run : BlockRunData {
    std::unique_ptr<SignalHistory> history;
    double start = 0;            // the run's start time
    double spacing = kInfinity;  // of the history samples wanted in the next step
  };

  void Append(const Context& ctx) const {
    Run& r = ctx.data<Run>();
    Guard(ctx, [&] {
      r.history->Append(ctx.time(), ctx.input(0), std::min(r.spacing, delay_ / 16) / 4);
    });
    const double suggested = r.history->SuggestSpacing(ctx.rel_tol(), ctx.abs_tol());
    if (suggested > 0) r.spacing = suggested;
    std::size_t peak = g_peak_history.load(std::memory_order_relaxed);
    const std::size_t size = r.history->size();
    while (size > peak && !g_peak_history.compare_exchange_weak(peak, size)) {
    }
  }

  // Runs f, turning a history past its limit into a run-time error naming the block.
  template <class F>
  void Guard(const Context& ctx, F&& f) const {
    try {
      f();
    } catch (const HistoryLimitError& e) {
      throw SimulationError(ctx.time(),
                            kit::BlockLabel(name_, "TransportDelay") + ": " + e.what() +
                                " (a TransportDelay keeps the last " + Fmt(delay_) +
                                " s of its input of width " + std::to_string(width_) +
                                ", sampled inside every solver step: a shorter delay, or a "
                                "diagram the solver can take larger steps in, needs less)");
    }
  }

  std::string name_;
  double delay_;
  Eigen::VectorXd initial_;
  bool scalar_initial_ = true;
  int width_ = 0;
};

BlockTypeInfo TransportDelayInfo() {
  return kit::Describe<TransportDelay>(
      {.name = "TransportDelay",
       .family = "Continuous",
       .description =
           "y(t) = u(t - delay), and `initial` before t = start + delay (that instant is a time "
           "event, as are start + k*delay for k = 2..6, where a delay in a loop carries the "
           "start's discontinuity to higher derivatives). The input's past is sampled inside "
           "every solver step from the solver's interpolated state, as densely as the tolerances "
           "need, and interpolated with degree 5 between those samples (never across an event's "
           "jump); the variable-step solvers never step further than the delay. The history "
           "keeps what the last delay needs, so its memory is bounded by the delay, not by the "
           "run; a history that would exceed 256 MiB fails the run. The input is not direct "
           "feedthrough (delay 0 is a pass-through, which is). Elementwise on vectors.",
       .params =
           {{.name = "delay", .required = true, .unit = "s", .description = "the delay, >= 0"},
            {.name = "initial",
             .kind = ParamKind::kNumeric,
             .default_value = "0",
             .description = "output before start + delay: a scalar or a vector"}},
       .inputs = {{.name = "in",
                   .width = "inherited",
                   .feedthrough = "no (yes when delay = 0)",
                   .description = "u"}},
       .outputs = {{.name = "out", .width = "as in", .description = "u(t - delay)"}}});
}

}  // namespace

std::size_t TransportDelayPeakHistoryForTesting() { return g_peak_history.load(); }
void ResetTransportDelayPeakHistoryForTesting() { g_peak_history.store(0); }
void SetTransportDelayHistoryLimitForTesting(std::size_t max_doubles) {
  g_history_limit_for_testing.store(max_doubles);
}

WIRESIM_REGISTER_BLOCK(IntegratorInfo);
WIRESIM_REGISTER_BLOCK(TransferFcnInfo);
WIRESIM_REGISTER_BLOCK(StateSpaceInfo);
WIRESIM_REGISTER_BLOCK(PidInfo);
WIRESIM_REGISTER_BLOCK(Pid2DofInfo);
WIRESIM_REGISTER_BLOCK(PadeDelayInfo);
WIRESIM_REGISTER_BLOCK(TransportDelayInfo);

}  // namespace wiresim
