// The paper's plant and its control law as blocks (blocks.md, "Two-wheeled balancing mobile
// robot"): TWBMR, the nonlinear two-wheeled balancing robot, and SlidingMode, u = ueq -
// gain*sgn(s).
//
// The model is the coupled pair of docs/twbmr-model.md, equations (1)-(2) of
// Abougarair and Elmolih (2020) rewritten for theta = the tilt from upright (the paper's
// theta_p - pi):
//
//   beta*xdd - Mp*l*cos(theta)*thdd = -(2*ke*km/(R*r^2))*xd + (2*km/(R*r))*Va
//                                     - Mp*l*thd^2*sin(theta) - F
//   J*thdd - Mp*l*cos(theta)*xdd    =  (2*ke*km/(R*r))*xd - (2*km/R)*Va
//                                     + Mp*g*l*sin(theta) + F*Z*cos(theta)
//
// with beta = 2*Mw + 2*Iw/r^2 + Mp and J = Ip + Mp*l^2. The paper states each acceleration in
// terms of the other (its Figure 1 is an algebraic loop); the block solves the 2x2 system in
// closed form instead, so it has no loop and no iteration.
#include <algorithm>
#include <cmath>
#include <memory>
#include <span>
#include <string>

#include "blocks/kit.h"
#include "engine/block.h"
#include "engine/block_registry.h"
#include "engine/diagnostics.h"
#include "engine/params.h"
#include "engine/value.h"

namespace wiresim {
namespace {

// ---------------------------------------------------------------------------------------------
// TWBMR
//
//   Va (1, not feedthrough) --> |       | --> x, xdot, theta, thetadot  (each width 1)
//   F  (1, not feedthrough,     | TWBMR |
//       0 when unconnected) --> |       |
//
// States [x, xdot, theta, thetadot]; the outputs are the states, so no input reaches an output
// at the same instant, which is what lets a controller close the loop without an algebraic loop.
class Twbmr : public Block {
 public:
  explicit Twbmr(const BlockParams& p)
      : Mp_(Positive(p, "Mp")),
        Mw_(NonNegative(p, "Mw")),
        Ip_(NonNegative(p, "Ip")),
        Iw_(NonNegative(p, "Iw")),
        l_(NonNegative(p, "l")),
        r_(Positive(p, "r")),
        km_(p.Scalar("km")),
        ke_(p.Scalar("ke")),
        R_(Positive(p, "R")),
        g_(p.Scalar("g")),
        Z_(p.Scalar("Z")) {
    Eigen::VectorXd init = p.Vector("initial");
    if (init.size() != 4)
      throw ParamError("initial", "expected 4 values [x, xdot, theta, thetadot], got " +
                                      std::to_string(init.size()));
    if (!init.allFinite()) throw ParamError("initial", "must be finite");
    for (int i = 0; i < 4; ++i) initial_[i] = init[i];
    beta_ = 2 * Mw_ + 2 * Iw_ / (r_ * r_) + Mp_;
    J_ = Ip_ + Mp_ * l_ * l_;
    // The coefficients of CalcDerivatives, computed once: the same expressions, so the same
    // doubles as when they were computed in every evaluation (six divisions fewer a call).
    back_emf_x_ = 2 * ke_ * km_ / (R_ * r_ * r_);
    volt_x_ = 2 * km_ / (R_ * r_);
    back_emf_theta_ = 2 * ke_ * km_ / (R_ * r_);
    volt_theta_ = 2 * km_ / R_;
    mpl_ = Mp_ * l_;
    mpgl_ = Mp_ * g_ * l_;
    // The determinant beta*J - (Mp*l*cos)^2 is smallest at cos = +-1, where it is the paper's
    // alpha = Ip*beta + 2*Mp*l^2*(Mw + Iw/r^2); it must stay positive for the pair to be
    // solvable at every angle. With Mp > 0 it is zero only when Ip, Mw and Iw all are (then,
    // in floating point, only nearly zero: hence the relative test).
    if (!(beta_ * J_ - Mp_ * Mp_ * l_ * l_ > 1e-12 * beta_ * J_))
      throw ParamError("Ip", "the mass matrix is singular (Ip, Mw and Iw are all zero)");
    DeclareInput("Va", 1, false);
    DeclareInputWithDefault("F", 1, false, 0.0);
    DeclareOutput("x", 1);
    DeclareOutput("xdot", 1);
    DeclareOutput("theta", 1);
    DeclareOutput("thetadot", 1);
    DeclareSampleTime(SampleTime::Continuous());
  }

  void PropagateWidths(WidthContext& /*ctx*/) override {}  // every port is declared width 1

  void Setup() override { DeclareContinuousStates(4, {"x", "xdot", "theta", "thetadot"}); }

  void Start(Context& ctx) const override {
    std::span<double> x = ctx.mutable_state();
    std::copy(initial_, initial_ + 4, x.begin());
  }

  void CalcOutputs(Context& ctx) const override {
    std::span<const double> x = ctx.state();
    for (int j = 0; j < 4; ++j) ctx.output(j)[0] = x[static_cast<size_t>(j)];
  }

  void CalcDerivatives(Context& ctx) const override {
    std::span<const double> x = ctx.state();
    const double xd = x[1], th = x[2], thd = x[3];
    const double Va = ctx.input_scalar(0), F = ctx.input_scalar(1);
    const double s = std::sin(th), c = std::cos(th);
    const double m = mpl_ * c;  // the coupling coefficient, Mp*l*cos(theta)
    // Right-hand sides of the two rows above.
    const double f1 = -back_emf_x_ * xd + volt_x_ * Va - mpl_ * thd * thd * s - F;
    const double f2 = back_emf_theta_ * xd - volt_theta_ * Va + mpgl_ * s + F * Z_ * c;
    // [beta -m; -m J] [xdd; thdd] = [f1; f2], by Cramer's rule.
    const double det = beta_ * J_ - m * m;
    std::span<double> dx = ctx.derivatives();
    dx[0] = xd;
    dx[1] = (J_ * f1 + m * f2) / det;
    dx[2] = thd;
    dx[3] = (beta_ * f2 + m * f1) / det;
  }

 private:
  static double Positive(const BlockParams& p, const std::string& name) {
    double v = p.Scalar(name);
    if (!(v > 0)) throw ParamError(name, "must be positive, got " + FormatDouble(v));
    return v;
  }
  static double NonNegative(const BlockParams& p, const std::string& name) {
    double v = p.Scalar(name);
    if (!(v >= 0)) throw ParamError(name, "must not be negative, got " + FormatDouble(v));
    return v;
  }

  const double Mp_, Mw_, Ip_, Iw_, l_, r_, km_, ke_, R_, g_, Z_;
  double beta_ = 0, J_ = 0;
  // 2 ke km / (R r^2), 2 km / (R r), 2 ke km / (R r), 2 km / R, Mp l, Mp g l.
  double back_emf_x_ = 0, volt_x_ = 0, back_emf_theta_ = 0, volt_theta_ = 0, mpl_ = 0, mpgl_ = 0;
  double initial_[4] = {0, 0, 0, 0};
};

BlockTypeInfo TwbmrInfo() {
  return kit::Describe<Twbmr>(
      {.name = "TWBMR",
       .family = "Two-wheeled balancing mobile robot",
       .description =
           "The nonlinear two-wheeled balancing mobile robot of Abougarair and Elmolih (2020), "
           "equations (1)-(2), with theta the tilt from upright (the paper's theta_p - pi): "
           "beta*xdd - Mp*l*cos(theta)*thdd = -(2*ke*km/(R*r^2))*xd + (2*km/(R*r))*Va - "
           "Mp*l*thd^2*sin(theta) - F and (Ip + Mp*l^2)*thdd - Mp*l*cos(theta)*xdd = "
           "(2*ke*km/(R*r))*xd - (2*km/R)*Va + Mp*g*l*sin(theta) + F*Z*cos(theta), beta = 2*Mw + "
           "2*Iw/r^2 + Mp, solved in closed form for the two accelerations. Four states [x, xdot, "
           "theta, thetadot], which are the outputs; the defaults are the parameter set (Ooi, "
           "2003) "
           "that reproduces the paper's transfer functions (39).",
       .params =
           {{.name = "Mp", .default_value = "1.13", .unit = "kg", .description = "body mass"},
            {.name = "Mw", .default_value = "0.03", .unit = "kg", .description = "wheel mass"},
            {.name = "Ip",
             .default_value = "0.0041",
             .unit = "kg m^2",
             .description = "body inertia"},
            {.name = "Iw",
             .default_value = "0.000039",
             .unit = "kg m^2",
             .description = "wheel inertia"},
            {.name = "l",
             .default_value = "0.07",
             .unit = "m",
             .description = "wheel axle to the body's centre of gravity"},
            {.name = "r", .default_value = "0.051", .unit = "m", .description = "wheel radius"},
            {.name = "km",
             .default_value = "0.006123",
             .unit = "N m/A",
             .description = "motor torque constant"},
            {.name = "ke",
             .default_value = "0.006087",
             .unit = "V s/rad",
             .description = "back-EMF constant"},
            {.name = "R", .default_value = "3", .unit = "ohm", .description = "motor resistance"},
            {.name = "g", .default_value = "9.8", .unit = "m/s^2", .description = "gravity"},
            {.name = "Z",
             .default_value = "0",
             .unit = "m",
             .description = "height at which the disturbance F acts"},
            {.name = "initial",
             .kind = ParamKind::kVector,
             .default_value = "[0, 0, 0, 0]",
             .description = "[x (m), xdot (m/s), theta (rad), thetadot (rad/s)] at the start"}},
       .inputs =
           {{.name = "Va", .width = "1", .feedthrough = "no", .description = "motor voltage (V)"},
            {.name = "F",
             .width = "1",
             .feedthrough = "no",
             .description = "disturbance force (N); 0 when unconnected"}},
       .outputs = {{.name = "x", .width = "1", .description = "position (m)"},
                   {.name = "xdot", .width = "1", .description = "velocity (m/s)"},
                   {.name = "theta", .width = "1", .description = "tilt from upright (rad)"},
                   {.name = "thetadot", .width = "1", .description = "tilt rate (rad/s)"}}});
}
WIRESIM_REGISTER_BLOCK(TwbmrInfo);

// ---------------------------------------------------------------------------------------------
// SlidingMode: the reaching law of the paper's (21) and (30), u = ueq - gain*sgn(s).
//
//   s   (1, feedthrough) --> |             |
//   ueq (1, feedthrough) --> | SlidingMode | --> u (1)
//
// With boundary > 0, sgn(s) becomes sat(s/boundary), a continuous function: no mode, no zero
// crossing. With boundary 0, sgn(s) is a ZC mode handled exactly as the Sign block does (mode
// frozen while the solver integrates, the input's sign at each major step, the crossing's
// direction at a located crossing where s is exactly zero), so a trajectory that slides on
// s = 0 chatters through located events, and the engine's max_consecutive_zero_crossings
// rule stops it if the events pile up at one instant.
class SlidingMode : public Block {
 public:
  explicit SlidingMode(const BlockParams& p)
      : label_(kit::BlockLabel(p.block_name(), "SlidingMode")),
        gain_(p.Scalar("gain")),
        boundary_(p.Scalar("boundary")),
        zero_crossing_(p.Bool("zero_crossing") && boundary_ == 0) {
    if (!std::isfinite(gain_)) throw ParamError("gain", "must be finite");
    if (!(boundary_ >= 0) || !std::isfinite(boundary_))
      throw ParamError("boundary",
                       "must be finite and not negative, got " + FormatDouble(boundary_));
    DeclareInput("s", 1, true);
    DeclareInput("ueq", 1, true);
    DeclareOutput("u", 1);
  }

  void PropagateWidths(WidthContext& /*ctx*/) override {}

  void Setup() override {
    if (zero_crossing_) DeclareZeroCrossings(1);
  }

  std::unique_ptr<BlockRunData> NewRunData() const override {
    if (!zero_crossing_) return nullptr;
    auto run = std::make_unique<Run>();
    run->sgn.Resize(1);
    return run;
  }

  void Start(Context& ctx) const override {
    if (!zero_crossing_) return;
    Run& r = ctx.data<Run>();
    r.sgn.Reset();
    r.changed_at = std::nan("");
    r.visited = 0;
  }

  // Right after a located crossing, s may sit at exactly zero: it keeps the crossing's direction.
  bool UpdateModes(Context& ctx) const override {
    if (!zero_crossing_) return false;
    Run& r = ctx.data<Run>();
    const int before = r.sgn[0];
    const bool changed = r.sgn.Follow(ctx.input(0), ctx.time());
    if (changed) CheckConsistent(ctx, r, before);
    return changed;
  }

  void CalcZeroCrossings(Context& ctx, std::span<double> g) const override {
    g[0] = ctx.input_scalar(0);
  }

  void HandleZeroCrossing(Context& ctx, std::span<const int> directions) const override {
    if (!zero_crossing_) return;
    Run& r = ctx.data<Run>();
    const int before = r.sgn[0];
    r.sgn.Cross(ctx.input(0), directions, ctx.time());
    if (r.sgn[0] != before) CheckConsistent(ctx, r, before);
  }

  void CalcOutputs(Context& ctx) const override {
    const double s = ctx.input_scalar(0), ueq = ctx.input_scalar(1);
    double sw;
    if (boundary_ > 0) {
      sw = std::clamp(s / boundary_, -1.0, 1.0);
    } else if (zero_crossing_) {
      sw = ctx.data<Run>().sgn[0];
    } else {
      sw = kit::SignOf(s);
    }
    ctx.output(0)[0] = ueq - gain_ * sw;
  }

 private:
  struct Run : BlockRunData {
    kit::SignModes sgn;                // sgn(s) as frozen at the last major step or event
    double changed_at = std::nan("");  // the instant of the last change of sgn(s)
    unsigned visited = 0;              // the values sgn(s) took at that instant, as bits
  };

  // sgn(s) just changed from `before`, at ctx.time(). When s depends on u at the same instant
  // (an algebraic loop through sgn: s = u, or s computed from u by blocks with feedthrough),
  // each value of sgn may give an s of the other sign: the mode would change back at the same
  // instant, and with its modes never settling the run would integrate a law that flips at
  // every step, a wrong answer. Filippov's solution slides on s = 0 with sgn(s) the
  // equivalent value that holds s there, which the block cannot compute from inside the loop:
  // a mode that comes back at one instant is an error that says why.
  void CheckConsistent(const Context& ctx, Run& r, int before) const {
    const auto bit = [](int mode) { return 1u << static_cast<unsigned>(mode + 1); };
    if (ctx.time() != r.changed_at) {
      r.changed_at = ctx.time();
      r.visited = bit(before);
    }
    if ((r.visited & bit(r.sgn[0])) != 0)
      throw SimulationError(
          ctx.time(),
          label_ +
              ": sgn(s) has no consistent value: s depends on the output u at the same instant "
              "(an algebraic loop through sgn) and changes sign with each value of sgn(s) "
              "(the loop slides on s = 0, which needs the equivalent control). Put a state or "
              "a delay in the loop, or give the block a boundary > 0 (sat(s/boundary) instead "
              "of sgn)");
    r.visited |= bit(r.sgn[0]);
  }

  const std::string label_;
  const double gain_, boundary_;
  const bool zero_crossing_;  // a ZC mode is kept only for the discontinuous law
};

BlockTypeInfo SlidingModeInfo() {
  return kit::Describe<SlidingMode>(
      {.name = "SlidingMode",
       .family = "Two-wheeled balancing mobile robot",
       .description =
           "The sliding-mode control law u = ueq - gain*sgn(s) of the paper's (21) and (30): `s` "
           "is the sliding surface, `ueq` the equivalent control. With boundary > 0, sgn(s) is "
           "replaced by sat(s/boundary), a boundary layer that removes chattering (and the zero "
           "crossing). With boundary 0, sgn is ZC: frozen while the solver integrates, changed at "
           "the located "
           "crossing; an s exactly 0 at the start gives sgn 0 at that instant only, then the sign "
           "of the side it leaves towards. When s depends on u at the same instant (an algebraic "
           "loop through sgn, such as the block fed by itself) and changes sign with each value "
           "of sgn(s), sgn has no consistent value and the run fails with an error that says so "
           "(the loop would slide on s = 0, which needs the equivalent control; a state or a "
           "delay in the loop, or boundary > 0, gives it a solution).",
       .params = {{.name = "gain",
                   .required = true,
                   .description = "switching gain, in the units of u"},
                  {.name = "boundary",
                   .default_value = "0",
                   .description =
                       "boundary layer half-width, in the units of s (0: the discontinuous sgn)"},
                  ZeroCrossingParam()},
       .inputs =
           {{.name = "s", .width = "1", .feedthrough = "yes", .description = "sliding surface"},
            {.name = "ueq",
             .width = "1",
             .feedthrough = "yes",
             .description = "equivalent control"}},
       .outputs = {{.name = "u",
                    .width = "1",
                    .description = "ueq - gain*sgn(s), or ueq - gain*sat(s/boundary)"}}});
}
WIRESIM_REGISTER_BLOCK(SlidingModeInfo);

}  // namespace
}  // namespace wiresim
