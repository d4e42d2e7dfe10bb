// Evaluates a compiled diagram at one instant: outputs in execution order (algebraic loops
// solved by Newton's method), derivatives, zero-crossing functions, and the major-step hooks.
// The solvers drive it; it knows nothing of time stepping.
//
// An Evaluator is one run's context: it owns everything the run changes (the signals, the
// blocks' contexts and run data, the defaults of unconnected inputs, the loops' Newton state)
// and only reads the compiled diagram, so any number of evaluators may run one diagram at once,
// each on its own thread.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include <Eigen/Dense>

#include "engine/compiled_diagram.h"
#include "engine/run_state.h"

namespace wiresim {

class Evaluator {
 public:
  explicit Evaluator(const CompiledDiagram& cd);

  const CompiledDiagram& diagram() const { return cd_; }
  RunState& run() { return run_; }

  // Resets every block for a run at `t0`; blocks write their initial states into `x`.
  void Start(double t0, std::vector<double>& x);

  // All non-constant outputs at run().time with states run().x (a minor evaluation: modes frozen).
  void CalcOutputs();
  // The same, restricted to what the derivatives read: the blocks upstream of a block with
  // states (and every algebraic loop). The solver's right-hand side calls this; the other
  // signals keep their last values, which nothing reads before the next CalcOutputs.
  void CalcOutputsForDerivatives();
  // A major evaluation: each block's modes follow its inputs just before its outputs are
  // computed. Returns true when any mode changed.
  bool CalcOutputsMajor();
  // The same at a point whose outputs nothing reads afterwards unless a mode changes (a step's
  // end with no grid point): when no modal block reads an input (and there is no loop, no
  // discrete block, no block completing the step), the modes are updated alone, and the
  // outputs are computed only if one changed or a block asked to stop.
  bool UpdateModesMajor();
  // After CalcOutputs: derivatives of every block with states into `xdot`.
  void CalcDerivatives(double* xdot);
  // After CalcOutputs: every zero-crossing function into `g`.
  void CalcZeroCrossings(double* g);

  // Event hooks. `directions` has one entry per zero-crossing function of the diagram.
  // Returns the block that owns the first located crossing, or -1.
  int HandleZeroCrossings(const std::vector<int>& directions, double* x_mutable);
  void OnSampleHits();    // blocks whose rate hits now (run().rate_hit)
  void UpdateDiscrete();  // the same blocks, after the outputs
  void CompleteMajorStep();
  // After CalcOutputs at a point of the step just accepted: blocks that keep a history record
  // their inputs (Block::SampleHistory).
  bool has_history() const { return !history_blocks_.empty(); }
  // Blocks whose modes changed in major passes since the last call (kept only after
  // KeepModeChanges(true), for the event log).
  void KeepModeChanges(bool keep) { keep_mode_changes_ = keep; }
  std::vector<int> TakeModeChanges();
  // The blocks whose next time event (asked at run().time) is within `tol` of `t_event`.
  std::vector<int> TimeEventBlocks(double t_event, double tol);
  void SampleHistory();
  // The densest spacing of those points any block asks for (kInfinity: no wish).
  double HistorySpacing() const;
  // The earliest time event any block asks for, strictly after run().time; `asking_block`
  // (if given) receives the block that asks for it, or -1.
  double NextTimeEvent(int* asking_block = nullptr);

  // The value of an output port, for recording and analysis.
  std::span<const double> output(int block, int port) const;
  std::span<const double> input(int block, int port) const;
  // Writable defaults of an unconnected input (root Inports: linearization inputs), this run's.
  std::span<double> input_default(int block, int port);

  long loop_iterations() const { return loop_iterations_; }

 private:
  // One entry of the flat schedule: a block's call, or a whole algebraic loop (block null).
  // Built from the compiled diagram at construction and again at every Start, so that a block
  // instance swapped between runs (parameter re-binding) is the one called.
  struct Call {
    const Block* block;
    Context* ctx;
    int loop;
  };
  void BuildSchedule();
  void BuildHookLists();
  std::vector<char> BlocksUpstreamOfStates() const;
  void RunMinor(const std::vector<Call>& calls);
  void EvaluateBlock(int b, bool major, bool* modes_changed);
  bool UpdateModesOf(int b,
                     const Block& block);  // true when a mode changed (and noted for the log)
  // The aliasing rule (evaluator.cc): self-fed feedthrough inputs read a copy.
  struct SelfFedCopy {
    int input;  // the block's input index
    int from;   // offset of the feeding signal in signals_
    int to;     // offset of the copy in self_fed_values_
    int width;
  };
  void PlanSelfFedCopies();
  void RefreshSelfFedInputs(int b);
  void CalcLoopBlockOutputs(int b);  // refresh, then CalcOutputs
  void SolveLoop(int loop_index, bool major, bool* modes_changed);

  struct LoopWork {
    Eigen::MatrixXd jacobian;
    Eigen::PartialPivLU<Eigen::MatrixXd> lu;
    bool have_jacobian = false;
    Eigen::VectorXd z, r, z_trial, r_trial;
  };
  void GatherUnknowns(const AlgebraicLoop& loop, Eigen::VectorXd* z) const;
  void ScatterUnknowns(const AlgebraicLoop& loop, const Eigen::VectorXd& z);
  // r = F(z) - z: evaluates the loop's blocks with the unknowns set to z.
  void LoopResidual(const AlgebraicLoop& loop, const Eigen::VectorXd& z, Eigen::VectorXd* r);
  void UpdateJacobian(const AlgebraicLoop& loop, LoopWork& w);

  const CompiledDiagram& cd_;
  RunState run_;
  std::vector<double> signals_;
  std::vector<double> defaults_;  // this run's copy of CompiledDiagram::defaults
  std::vector<Context> contexts_;
  std::vector<std::unique_ptr<BlockRunData>> run_data_;  // per block, this run's (or null)
  std::vector<std::vector<SelfFedCopy>> self_fed_;       // per block, usually empty
  std::vector<double> self_fed_values_;
  std::vector<LoopWork> loop_work_;
  std::vector<int> derivative_blocks_, zc_blocks_, discrete_blocks_, history_blocks_;
  std::vector<Call> minor_calls_;       // every non-constant output, in order
  std::vector<Call> derivative_path_;   // the part of minor_calls_ the derivatives read
  std::vector<Call> derivative_calls_;  // CalcDerivatives of the blocks with states
  // The blocks whose class has the optional hooks (Block::hooks()), of this run's instances.
  // The major pass's schedule: every non-constant block (and loop) in order, with what the
  // pass asks of it, so that a block without modes costs a test, not a call.
  struct MajorCall {
    const Block* block;
    Context* ctx;
    int index;  // the block, or the loop (block null)
    bool modes;
    bool discrete;
  };
  std::vector<MajorCall> major_calls_;
  bool modes_alone_ = false;         // UpdateModesMajor may update the modes without the outputs
  std::vector<size_t> modal_calls_;  // the entries of major_calls_ with modes, in order
  std::vector<int> completing_blocks_, time_event_blocks_;
  long loop_iterations_ = 0;
  bool keep_mode_changes_ = false;
  std::vector<int> mode_changes_;
};

}  // namespace wiresim
