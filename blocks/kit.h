// The block-author kit: what every block file of blocks/ shares. Read this before writing a block.
//
// A block type is a class derived from Block (engine/block.h: the protocol and the order of the
// calls) plus a description registered by name. With the kit, a new block file reads:
//
//   #include "blocks/kit.h"
//   namespace wiresim {
//   namespace {
//   // DeadZone: 0 inside [start, end], u - end above, u - start below, elementwise.
//   class DeadZone : public kit::ModalBlock {            // one mode per element, 2 ZC each
//    public:
//     explicit DeadZone(const BlockParams& p)
//         : ModalBlock(p.Bool("zero_crossing"), 2, 0),
//           start_(kit::Finite(p, "start")), end_(kit::Finite(p, "end")) {
//       if (start_ > end_) throw ParamError("start", "must not be above end ...");
//       DeclareInput("in");
//       DeclareOutput("out");
//     }
//     bool UpdateModes(Context& ctx) const override;  // Modes(ctx).Follow(...) per element
//     void CalcZeroCrossings(Context& ctx, std::span<double> g) const override;
//     void HandleZeroCrossing(Context& ctx, std::span<const int> directions) const override;
//     void CalcOutputs(Context& ctx) const override;  // from Modes(ctx)[i] (or directly if
//                                                     // !zero_crossing())
//    private:
//     const double start_, end_;
//   };
//   BlockTypeInfo DeadZoneInfo() {
//     return kit::Describe<DeadZone>({
//         .name = "DeadZone",
//         .family = "Nonlinearities",
//         .description = "...",           // one paragraph; it becomes docs/blocks.md
//         .params = {{.name = "start", .default_value = "-0.5", .description = "..."},
//                    {.name = "end", .default_value = "0.5", .description = "..."},
//                    kit::ZeroCrossingParam()},
//         .inputs = {{.name = "in", .width = "inherited", .feedthrough = "yes", .description =
//         "u"}}, .outputs = {{.name = "out", .width = "width of in", .description = "..."}},
//     });
//   }
//   WIRESIM_REGISTER_BLOCK(DeadZoneInfo);
//   }  // namespace
//   }  // namespace wiresim
//
// (blocks/nonlinear.cc has it whole.)
//
// Rules the kit encodes (blocks.md version 2):
// - Write BlockTypeInfo, ParamSpec and PortDoc with designated initializers (named fields, in
//   their declaration order), never positionally: `{"upper", ParamKind::kScalar, ".inf", false,
//   "", "...", true}` cannot be read without counting.
// - Register with kit::Describe<Class>(info) (or kit::Describe(info, factory)) and
//   WIRESIM_REGISTER_BLOCK: Describe fills the factory and checks every default at
//   registration (a default that is not YAML, or a required parameter with a default, fails
//   every test at start-up, not a user's diagram); the flattener parses each default once per
//   process and every instance shares it.
// - Read and check parameters in the constructor only, with the readers below; they throw
//   ParamError(name, message), which the compiler turns into FILE:LINE:COL of that parameter
//   ("block 'x' (Type): parameter 'p': message"). A parameter set that cannot work is an error
//   there, at compile time, never a wrong run.
// - Port names and widths: the ports a block declares with its example parameters must be the
//   ones its PortDoc entries name (tests/block_ports_test.cc checks it); "in1..inN" documents
//   numbered ports.
// - ZC blocks take kit::ZeroCrossingParam(); with it false they evaluate directly, without modes
//   or events. An elementwise one derives from kit::ModalBlock; its modes are kit::ElementModes,
//   which carry the rule for an input sitting exactly on a threshold.
// - A block is immutable once compiled: every run-time call is const. What a run changes
//   (modes, discrete states, histories, generators, scratch buffers, expression evaluators)
//   goes in a `struct Run : BlockRunData {...}` of the block, made by NewRunData() (sized from
//   the resolved widths, if need be), initialised by Start() and reached as ctx.data<Run>(); no
//   `mutable` members and no const_cast (tests/block_const_test.cc checks it). Continuous
//   states stay in the engine's state vector (ctx.state()). Each run owns its run data, so one
//   compiled diagram runs on many threads at once.
// - Test a block directly with tests/block_harness.h, and end to end with a diagram.
#pragma once

#include <cmath>
#include <functional>
#include <initializer_list>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Dense>

#include "engine/block.h"
#include "engine/block_registry.h"
#include "engine/params.h"
#include "engine/value.h"

namespace wiresim::kit {

// ---- Registration -------------------------------------------------------------------------

// Checks `info` (unique parameter names; required parameters have no default; every default
// parses as YAML) and throws std::logic_error naming the type otherwise.
void CheckInfo(const BlockTypeInfo& info);

using BlockFactory = std::function<std::unique_ptr<Block>(const BlockParams&)>;

// `info` with its factory, checked (CheckInfo, except the YAML of the defaults, which
// tests/startup_test.cc checks for every registered type). The one registration style of blocks/:
// with a class, Describe<B>(info) makes a new B(params); a type that builds its block from a
// function (several types of one class, a realisation computed first) passes the function.
BlockTypeInfo Describe(BlockTypeInfo info, BlockFactory factory);
// The optional hooks B overrides (Block::Hook): &B::F names Block::F, with Block's own member
// type, exactly when neither B nor a class between it and Block declares F.
template <class B>
constexpr unsigned OverriddenHooks() {
  unsigned hooks = 0;
  if constexpr (!std::is_same_v<decltype(&B::UpdateModes), bool (Block::*)(Context&) const>)
    hooks |= Block::kUpdateModesHook;
  if constexpr (!std::is_same_v<decltype(&B::CompleteMajorStep), void (Block::*)(Context&) const>)
    hooks |= Block::kCompleteMajorStepHook;
  if constexpr (!std::is_same_v<decltype(&B::NextTimeEvent),
                                double (Block::*)(const Context&) const>)
    hooks |= Block::kNextTimeEventHook;
  return hooks;
}

template <class B>
BlockTypeInfo Describe(BlockTypeInfo info) {
  return Describe(std::move(info), [](const BlockParams& p) -> std::unique_ptr<Block> {
    auto block = std::make_unique<B>(p);
    block->SetHooks(OverriddenHooks<B>());
    return block;
  });
}

// The parameter lists of `parts`, one after the other (a block's own parameters around shared
// ones such as LimitParams).
std::vector<ParamSpec> Params(std::initializer_list<std::vector<ParamSpec>> parts);

// The `zero_crossing` parameter every ZC block takes (default true).
inline ParamSpec ZeroCrossingParam() { return wiresim::ZeroCrossingParam(); }

// A text parameter that is one of `options`; the first is the default. Its description lists
// them, so the catalogue cannot forget one, and they are its ParamSpec::choices, so the
// compiler rejects any other text (located) and `wiresim schema` makes them an enumeration.
// Read it with Choice().
ParamSpec ChoiceParam(const std::string& name, std::vector<std::string> options,
                      const std::string& description);

// `upper` (.inf) and `lower` (-.inf), read with ReadLimits: "upper limit " + `of`, e.g. "of the
// state" (Integrator, DiscreteIntegrator) or "of the output" (PID, DiscretePID).
std::vector<ParamSpec> LimitParams(const std::string& of);

// The gains P, I, D and the derivative filter's N of PID, PID2DOF and DiscretePID.
std::vector<ParamSpec> PidGainParams();

// The required `sample_time` of a discrete block: its period, in seconds.
ParamSpec SampleTimeParam();

// "block 'name' (Type)": the one way an error names a block.
std::string BlockLabel(const std::string& name, const std::string& type);

// ---- Parameter readers (in constructors; each throws ParamError naming the parameter) ------

double Finite(const BlockParams& p, const std::string& name);
double Positive(const BlockParams& p, const std::string& name);     // finite and > 0
double NonNegative(const BlockParams& p, const std::string& name);  // finite and >= 0
// A whole number from `lo` to `hi` (a count of ports is 1 to 10000).
int Count(const BlockParams& p, const std::string& name, int lo = 1, int hi = 10000);
// The index of the text of `name` in `options` (as given to ChoiceParam).
int Choice(const BlockParams& p, const std::string& name, const std::vector<std::string>& options);

// A scalar (which applies to every element) or a vector (which fixes the width); a matrix is
// an error. `finite`: NaN and infinities are errors (else only NaN is).
struct Broadcast {
  Eigen::VectorXd values;
  bool scalar = true;
  // Element i (any i for a scalar).
  double at(size_t i) const { return values[scalar ? 0 : static_cast<Eigen::Index>(i)]; }
  // The width the parameter fixes: kInheritedWidth for a scalar.
  int width() const { return scalar ? kInheritedWidth : static_cast<int>(values.size()); }
};
Broadcast ScalarOrVector(const BlockParams& p, const std::string& name, bool finite = true);

// A vector of at least `min_size` finite values, each larger than the one before.
Eigen::VectorXd StrictlyIncreasing(const BlockParams& p, const std::string& name, int min_size = 2);

// Limits `lower` <= `upper` (Integrator, PID, DiscreteIntegrator): either may be infinite
// outwards (upper .inf, lower -.inf), never inwards; NaN and lower > upper are errors.
struct Limits {
  double upper = kInfinity;
  double lower = -kInfinity;
  bool any_finite() const { return std::isfinite(upper) || std::isfinite(lower); }
};
Limits ReadLimits(const BlockParams& p, const std::string& upper_name = "upper",
                  const std::string& lower_name = "lower");

// ---- Widths (compile time) -----------------------------------------------------------------

// The width of output `j`, in Setup() or later: fixed by the compiler by then.
int ResolvedWidth(const Block& block, int j = 0);

// The rule of blocks with one elementwise input and output whose width nothing else decides (a
// loop of integrators and gains): elementwise, else width 1 at the compiler's last stage.
void PropagateElementwiseElseScalar(WidthContext& ctx);

// Widths of a one-input block whose parameter has n > 1 elements: the output has width n and
// the input n or 1 (broadcast). `what` names the parameter in the error.
void PropagateParamWidth(WidthContext& ctx, int n, const std::string& what);

// ---- Run time --------------------------------------------------------------------------------

// Element i of an input that is either full width or a broadcast scalar.
inline double Element(std::span<const double> u, size_t i) { return u.size() == 1 ? u[0] : u[i]; }

inline int SignOf(double x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

// The region of x in the band [lo, hi]: -1 below, 0 inside, +1 above. Exactly on an edge
// both adjacent regions give the same (continuous) result, and `preferred` is kept if it is
// one of them, else the outer one (Saturation, DeadZone, RateLimiter).
int BandRegion(double x, double lo, double hi, int preferred);

// prefix1 .. prefixN.
std::vector<std::string> NumberedNames(const std::string& prefix, int n);

// The per-element modes of a ZC block, with blocks.md's rule for thresholds.
//
// At every major step a mode follows its input (Follow), except that at the instant of a
// located crossing (Cross; the start counts as one when the engine reports it so) an input
// sitting exactly on a threshold keeps the mode the crossing's direction gave it, so that the
// step integrated next uses the mode the input is going into. An input that stays on the
// threshold afterwards gets the mode the block gives it there (Sign: 0; a Switch decides by
// equality).
//
// Use (the modes are run state: a member of the block's run data, here `modes`):
//   NewRunData:         modes.Resize(width, initial_mode)
//   Start:              modes.Reset()
//   UpdateModes:        changed |= modes.Follow(i, mode_from_input, on_threshold, ctx.time())
//   HandleZeroCrossing: if (direction) modes.Cross(i, mode_after, ctx.time())
//   CalcOutputs:        modes[i]
class ElementModes {
 public:
  void Resize(int n, int initial);
  void Reset();
  size_t size() const { return mode_.size(); }
  int operator[](size_t i) const { return mode_[i]; }
  // Returns true when the mode changed.
  bool Follow(size_t i, int mode, bool on_threshold, double t);
  // At a located crossing of element i (or at the start): the mode from now on.
  void Cross(size_t i, int mode, double t);

 private:
  int initial_ = 0;
  std::vector<int> mode_;
  std::vector<double> crossed_at_;  // time of the last Cross, NaN for none
};

// The base of an elementwise ZC block: one mode per element of output 0 (kit::ElementModes, in
// the run data) and `functions_per_element` zero-crossing functions each, declared only when
// `zero_crossing` (usually p.Bool("zero_crossing"), from kit::ZeroCrossingParam()). It declares
// the functions in Setup(), makes the run data (a ModalBlock::Run) in NewRunData() and resets
// the modes in Start(); a derived class that overrides those calls the base's first. A derived
// class with more run data derives its Run from ModalBlock::Run and makes it with
// NewModalRunData<Its Run>().
class ModalBlock : public Block {
 protected:
  struct Run : BlockRunData {
    ElementModes modes;
  };

  ModalBlock(bool zero_crossing, int functions_per_element, int initial_mode)
      : zero_crossing_(zero_crossing),
        functions_per_element_(functions_per_element),
        initial_mode_(initial_mode) {}

  void Setup() override {
    width_ = ResolvedWidth(*this);
    if (zero_crossing_) DeclareZeroCrossings(functions_per_element_ * width_);
  }
  std::unique_ptr<BlockRunData> NewRunData() const override { return NewModalRunData<Run>(); }
  void Start(Context& ctx) const override { Modes(ctx).Reset(); }

  // A run data R (derived from ModalBlock::Run) with its modes sized.
  template <class R>
  std::unique_ptr<R> NewModalRunData() const {
    auto run = std::make_unique<R>();
    run->modes.Resize(width_, initial_mode_);
    return run;
  }

  bool zero_crossing() const { return zero_crossing_; }
  // This run's modes.
  static ElementModes& Modes(const Context& ctx) { return ctx.data<Run>().modes; }

  // The usual UpdateModes: each element's mode follows its input x = Element(input 0, i), as
  // `follow(i, x)` says: {the mode for x, whether x sits exactly on a threshold}. Returns true
  // when a mode changed; false (and nothing done) without zero_crossing.
  template <class Follow>
  bool FollowInputs(const Context& ctx, Follow follow) const {
    if (!zero_crossing_) return false;
    std::span<const double> u = ctx.input(0);
    ElementModes& modes = Modes(ctx);
    bool changed = false;
    for (size_t i = 0; i < modes.size(); ++i) {
      const auto [mode, on_threshold] = follow(i, Element(u, i));
      changed |= modes.Follow(i, mode, on_threshold, ctx.time());
    }
    return changed;
  }

 private:
  const bool zero_crossing_;
  const int functions_per_element_;
  const int initial_mode_;
  int width_ = 0;
};

// The sign of an input as a mode, for Sign, Abs and SlidingMode: -1, 0 or +1 from the input,
// and at a located crossing where the input is exactly 0, the crossing's direction.
// `keep_at_zero` (Abs): an input at 0 keeps its mode (either sign gives |0| = 0).
class SignModes {
 public:
  explicit SignModes(bool keep_at_zero = false) : keep_at_zero_(keep_at_zero) {}
  void Resize(int n) { modes_.Resize(n, keep_at_zero_ ? 1 : 0); }
  void Reset() { modes_.Reset(); }
  int operator[](size_t i) const { return modes_[i]; }
  size_t size() const { return modes_.size(); }
  bool Follow(std::span<const double> u, double t);
  void Cross(std::span<const double> u, std::span<const int> directions, double t);

 private:
  bool keep_at_zero_;
  ElementModes modes_;
};

}  // namespace wiresim::kit
