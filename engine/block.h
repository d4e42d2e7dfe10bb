// The block protocol: what every block of a diagram declares and computes.
//
// Modelled on FMI 2.0 Model Exchange and Simulink S-functions. A block declares its whole
// interface in its constructor (ports, sample time, direct feedthrough per input) and, once the
// compiler has fixed every port width, in Setup() (continuous states, zero-crossing functions).
// During a run the engine calls, in the order the compiler sorted the blocks:
//
//   Start            once, at the start time: reset run state, write initial states
//   CalcOutputs      every evaluation, major or minor: y = g(t, x, u, mode)
//   CalcDerivatives  every evaluation of a block with states: x' = f(t, x, u, mode)
//   CalcZeroCrossings  every evaluation of a block with ZC functions (the solver's root functions)
//   UpdateModes      at every major step, just before CalcOutputs: modes follow the inputs
//   HandleZeroCrossing  when the solver located a root of one of this block's functions
//   OnSampleHit / UpdateDiscrete  discrete blocks, at their sample hits, before and after outputs
//   CompleteMajorStep  after every accepted step and event (history for delays)
//   SampleHistory  blocks that DeclareHistory(): at points inside each accepted step (from the
//                  solver's interpolated state, modes frozen) and at its end, before the
//                  step's CompleteMajorStep; HistorySpacing says how dense the block wants them
//   NextTimeEvent    the next instant the solver must land on exactly
//
// At a located zero crossing the engine calls HandleZeroCrossing first, then a major output
// pass (UpdateModes, CalcOutputs in order); UpdateModes must therefore keep a mode that the
// crossing direction chose while the input sits exactly on its threshold. Setup() reads the
// resolved widths from inputs()[i].width and outputs()[j].width, which the compiler has fixed.
//
// Modes are frozen while the solver integrates: outputs and derivatives computed between major
// steps use the mode of the last major step, so the right-hand side stays smooth and a
// discontinuity happens only at a located event, where the engine re-initialises the solver.
//
// A block is immutable once compiled: every run-time call is const. Everything a run changes
// that is not a continuous state (modes, discrete states, histories, generators, scratch
// buffers, expression evaluators) lives in the block's run data, a BlockRunData the block makes
// in NewRunData() and reaches through ctx.data<T>(); each run owns its own, so one compiled
// diagram can be run from many threads at once. Start() initialises the run data.
#pragma once

#include <cassert>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/run_state.h"

namespace wiresim {

inline constexpr int kInheritedWidth = -1;
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// When a block computes: its sample time.
struct SampleTime {
  enum class Kind {
    kContinuous,  // every evaluation (depends on t or on continuous states)
    kDiscrete,    // changes only at hits offset_sec + k * period_sec
    kInherited,   // a function of its inputs: as fast as they are
    kConstant,    // computed once, at the start
  };
  Kind kind = Kind::kInherited;
  double period_sec = 0;
  double offset_sec = 0;

  static SampleTime Continuous() { return {Kind::kContinuous, 0, 0}; }
  static SampleTime Inherited() { return {Kind::kInherited, 0, 0}; }
  static SampleTime Constant() { return {Kind::kConstant, 0, 0}; }
  // Throws ParamError(param) for a period that is not finite and positive, or an offset outside
  // [0, period).
  static SampleTime Discrete(double period_sec, double offset_sec, const std::string& param);
  std::string ToString() const;  // "continuous", "discrete 0.1 s", "discrete 0.1 s offset 0.05 s"
};

struct InputPort {
  std::string name;
  int width = kInheritedWidth;
  bool direct_feedthrough = true;  // does any output depend on this input at the same instant?
  bool has_default = false;        // may be left unconnected
  double default_value = 0;
};

struct OutputPort {
  std::string name;
  int width = kInheritedWidth;
};

// What one run of one block changes, besides its continuous states: a block that has any
// derives a struct from this and returns a new one from Block::NewRunData(). The engine makes
// one per block for each run (in the run's Evaluator::Start, before Block::Start), owns it for
// the run, and hands it to every run-time call through Context::data<T>().
struct BlockRunData {
  virtual ~BlockRunData() = default;
};

// A block's view of the run, handed to every run-time call.
class Context {
 public:
  double time() const { return run_->time; }
  // True at major steps (step completions and events); false while the solver evaluates.
  bool is_major_step() const;
  // True in the major pass at an event (a time event, a located zero crossing, the start),
  // where signals may jump or kink: a history must not interpolate across it.
  bool is_event() const;
  // True during the output pass of this block's own sample hit (discrete blocks only).
  bool is_sample_hit() const;

  std::span<const double> input(int i) const {
    return {inputs_[i], static_cast<size_t>(in_widths_[i])};
  }
  double input_scalar(int i) const { return inputs_[i][0]; }
  std::span<double> output(int j) const {
    return {outputs_[j], static_cast<size_t>(out_widths_[j])};
  }

  // This block's continuous states (inline: blocks read them in every evaluation).
  std::span<const double> state() const {
    return {run_->x + state_offset_, static_cast<size_t>(num_states_)};
  }
  // Writable states: only in Start() and HandleZeroCrossing() (the engine re-initialises the
  // solver afterwards). Elsewhere this throws std::logic_error.
  std::span<double> mutable_state() const;
  // In CalcDerivatives: where the derivatives go.
  std::span<double> derivatives() const {
    return {run_->xdot + state_offset_, static_cast<size_t>(num_states_)};
  }

  // The variable-step solvers' tolerances (a history kept to the accuracy of the integration).
  double rel_tol() const;
  double abs_tol() const;

  // Records an event of this block at the current instant in the run's events.csv (when the
  // run keeps one): e.g. ReportEvent("reset", "x = 0") when a block resets its state.
  void ReportEvent(const std::string& event, const std::string& detail = "") const;

  // Ends the run at the current instant; `failure` makes the exit status 1.
  void RequestStop(bool failure, const std::string& message) const;

  // This block's run data (made by its NewRunData()), as the type T it made. Inline: blocks
  // reach it in every evaluation, one pointer away.
  template <class T>
  T& data() const {
    assert(dynamic_cast<T*>(data_) != nullptr);
    return *static_cast<T*>(data_);
  }

  // Engine use: wiring of this context.
  void Wire(RunState* run, std::vector<const double*> inputs, std::vector<int> in_widths,
            std::vector<double*> outputs, std::vector<int> out_widths, int state_offset,
            int num_states, int rate_index, int block_index);
  void SetRunData(BlockRunData* data) { data_ = data; }
  int state_offset() const { return state_offset_; }

 private:
  RunState* run_ = nullptr;
  BlockRunData* data_ = nullptr;
  std::vector<const double*> inputs_;
  std::vector<int> in_widths_;
  std::vector<double*> outputs_;
  std::vector<int> out_widths_;
  int state_offset_ = 0;
  int num_states_ = 0;
  int rate_index_ = -1;
  int block_index_ = -1;
};

// The compiler's view while it resolves port widths. A block sees its own ports only.
class WidthContext {
 public:
  // How bold the block may be. kStrict: resolve only from complete information. kPartial: some
  // inputs are still unknown (a feedback loop); resolve from what is known. kDefault: nothing
  // else resolves; fall back to a default (an Integrator with a scalar initial state: width 1).
  enum class Stage { kStrict, kPartial, kDefault };

  WidthContext(std::vector<int>* in, std::vector<int>* out, Stage stage)
      : in_(in), out_(out), stage_(stage) {}
  Stage stage() const { return stage_; }
  int num_inputs() const { return static_cast<int>(in_->size()); }
  int num_outputs() const { return static_cast<int>(out_->size()); }
  int input_width(int i) const { return (*in_)[i]; }    // kInheritedWidth while unknown
  int output_width(int j) const { return (*out_)[j]; }  // kInheritedWidth while unknown
  // Fixes a width; a conflicting width is a compile error naming the port.
  void SetOutputWidth(int j, int width);
  void SetInputWidth(int i, int width);
  bool changed() const { return changed_; }

 private:
  std::vector<int>* in_;
  std::vector<int>* out_;
  Stage stage_;
  bool changed_ = false;
};

// Thrown by a block that finds its port widths inconsistent; the compiler locates it.
class WidthError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Block {
 public:
  Block() = default;
  virtual ~Block() = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;

  // ---- compile time ----
  // Resolves inherited widths from known ones. The default treats the block as elementwise:
  // every inherited port takes the common width of the others, and width-1 inputs broadcast.
  virtual void PropagateWidths(WidthContext& ctx);
  // That elementwise width rule, for blocks (and blocks/kit.h) overriding PropagateWidths that
  // still want it.
  static void PropagateElementwise(WidthContext& ctx);
  // Called once every width is fixed: declare states and zero crossings here.
  virtual void Setup() {}

  // ---- run time ----
  // A new run data for one run (null: the block changes nothing but its continuous states).
  // Called after Setup(), once per run; it may size its buffers from the resolved widths.
  virtual std::unique_ptr<BlockRunData> NewRunData() const { return nullptr; }
  virtual void Start(Context& /*ctx*/) const {}
  virtual void CalcOutputs(Context& ctx) const = 0;
  virtual void CalcDerivatives(Context& /*ctx*/) const {}
  virtual void CalcZeroCrossings(Context& /*ctx*/, std::span<double> /*g*/) const {}
  // Returns true when a mode changed (the engine then re-initialises the solver).
  virtual bool UpdateModes(Context& /*ctx*/) const { return false; }
  // `directions[i]` is +1 (g_i rose through zero), -1 (fell) or 0 (this function had no root).
  virtual void HandleZeroCrossing(Context& /*ctx*/, std::span<const int> /*directions*/) const {}
  virtual void OnSampleHit(Context& /*ctx*/) const {}
  virtual void UpdateDiscrete(Context& /*ctx*/) const {}
  virtual void CompleteMajorStep(Context& /*ctx*/) const {}
  // The next instant strictly after ctx.time() the solver must land on, or kInfinity.
  virtual double NextTimeEvent(const Context& /*ctx*/) const { return kInfinity; }
  // Blocks that DeclareHistory(): record the inputs at ctx.time(), a point of the step just
  // accepted (outputs computed with frozen modes, ctx.is_major_step() false). The points of one
  // step come in time order, the step's end last.
  virtual void SampleHistory(Context& /*ctx*/) const {}
  // The spacing of those points the block wants in the next step, in seconds (kInfinity: any).
  virtual double HistorySpacing(const Context& /*ctx*/) const { return kInfinity; }

  // ---- what the block declared (read by the engine) ----
  const std::vector<InputPort>& inputs() const { return inputs_; }
  const std::vector<OutputPort>& outputs() const { return outputs_; }
  std::vector<InputPort>& mutable_inputs() { return inputs_; }
  std::vector<OutputPort>& mutable_outputs() { return outputs_; }
  const SampleTime& sample_time() const { return sample_time_; }
  int num_states() const { return num_states_; }
  const std::vector<std::string>& state_names() const { return state_names_; }
  int num_zero_crossings() const { return num_zero_crossings_; }
  bool records_inputs() const { return record_decimation_ > 0; }
  int record_decimation() const { return record_decimation_; }
  double max_step_sec() const { return max_step_sec_; }
  bool keeps_history() const { return keeps_history_; }
  int FindInput(const std::string& name) const;
  int FindOutput(const std::string& name) const;

  // ---- which optional run-time hooks the block's class overrides ----
  // The evaluator calls UpdateModes, CompleteMajorStep and NextTimeEvent only on the blocks
  // whose class overrides them, so that a major step of a diagram with few modal blocks makes
  // no virtual call per block that returns the default. kit::Describe<B> sets the mask from B's
  // declarations at compile time; a block made any other way keeps kAllHooks (every hook is
  // called). A class that overrides a hook must not rely on the engine calling the default.
  enum Hook : unsigned {
    kUpdateModesHook = 1,
    kCompleteMajorStepHook = 2,
    kNextTimeEventHook = 4,
    kAllHooks = 7,
  };
  unsigned hooks() const { return hooks_; }
  bool has_hook(Hook h) const { return (hooks_ & h) != 0; }
  void SetHooks(unsigned hooks) { hooks_ = hooks; }  // kit::Describe, and Setup() to drop one

 protected:
  // ---- declarations, in the constructor (ports, sample time) or Setup (states, ZC) ----
  int DeclareInput(const std::string& name, int width = kInheritedWidth,
                   bool direct_feedthrough = true);
  // An input that may be left unconnected; it then reads `value` in every element.
  int DeclareInputWithDefault(const std::string& name, int width, bool direct_feedthrough,
                              double value);
  int DeclareOutput(const std::string& name, int width = kInheritedWidth);
  void DeclareSampleTime(SampleTime st) { sample_time_ = st; }
  // `names` (optional) label the states in `wiresim check` and `wiresim linearize`.
  void DeclareContinuousStates(int n, std::vector<std::string> names = {});
  void DeclareZeroCrossings(int n) { num_zero_crossings_ = n; }
  // The engine records this block's inputs on the output grid, every `decimation`-th point.
  void DeclareRecording(int decimation) { record_decimation_ = decimation; }
  // The variable-step solvers never step further than this (a delay's length).
  void DeclareMaxStep(double max_step_sec) { max_step_sec_ = max_step_sec; }
  // The engine calls SampleHistory inside every step (a delay line).
  void DeclareHistory() { keeps_history_ = true; }

 private:
  std::vector<InputPort> inputs_;
  std::vector<OutputPort> outputs_;
  SampleTime sample_time_;
  int num_states_ = 0;
  std::vector<std::string> state_names_;
  int num_zero_crossings_ = 0;
  int record_decimation_ = 0;
  double max_step_sec_ = kInfinity;
  bool keeps_history_ = false;
  unsigned hooks_ = kAllHooks;
};

}  // namespace wiresim
