#include "engine/evaluator.h"

#include <algorithm>
#include <cmath>

#include "engine/value.h"

namespace wiresim {

Evaluator::Evaluator(const CompiledDiagram& cd) : cd_(cd), defaults_(cd.defaults) {
  signals_.assign(cd.signal_buffer_size, 0.0);
  run_.rate_hit.assign(cd.rates.size(), 0);
  const auto& blocks = cd.flat.blocks;
  contexts_.resize(blocks.size());
  PlanSelfFedCopies();
  for (size_t b = 0; b < blocks.size(); ++b) {
    const CompiledBlock& info = cd.info[b];
    std::vector<const double*> in;
    for (size_t i = 0; i < info.input_signals.size(); ++i) {
      int s = info.input_signals[i];
      in.push_back(s >= 0 ? signals_.data() + cd.signals[s].offset
                          : defaults_.data() + info.default_offsets[i]);
    }
    for (const SelfFedCopy& copy : self_fed_[b]) in[copy.input] = self_fed_values_.data() + copy.to;
    std::vector<double*> out;
    std::vector<int> out_widths;
    for (int s : info.output_signals) {
      out.push_back(signals_.data() + cd.signals[s].offset);
      out_widths.push_back(cd.signals[s].width);
    }
    contexts_[b].Wire(&run_, std::move(in), info.input_widths, std::move(out),
                      std::move(out_widths), info.state_offset, blocks[b].block->num_states(),
                      info.rate_index, static_cast<int>(b));
    const Block& block = *blocks[b].block;
    if (block.num_states() > 0) derivative_blocks_.push_back(static_cast<int>(b));
    if (block.num_zero_crossings() > 0) zc_blocks_.push_back(static_cast<int>(b));
    if (info.rate_index >= 0) discrete_blocks_.push_back(static_cast<int>(b));
    if (block.keeps_history()) history_blocks_.push_back(static_cast<int>(b));
  }
  loop_work_.resize(cd.loops.size());
  BuildSchedule();
}

// The flat schedule of the minor evaluations, which the solver calls many times per step:
// contiguous (block, context) pairs, without the constant blocks (computed once, at the start)
// and the blocks without outputs (Scopes, Terminators: they compute nothing). The right-hand
// side runs only the part the derivatives read.
void Evaluator::BuildSchedule() {
  const std::vector<char> upstream = BlocksUpstreamOfStates();
  minor_calls_.clear();
  derivative_path_.clear();
  for (const ScheduleItem& item : cd_.schedule) {
    if (item.loop >= 0) {
      minor_calls_.push_back({nullptr, nullptr, item.loop});
      derivative_path_.push_back(minor_calls_.back());
      continue;
    }
    const int b = item.block;
    const Block* block = cd_.flat.blocks[b].block.get();
    if (cd_.info[b].resolved.kind == SampleTime::Kind::kConstant || block->outputs().empty())
      continue;
    minor_calls_.push_back({block, &contexts_[b], -1});
    if (upstream[b]) derivative_path_.push_back(minor_calls_.back());
  }
  derivative_calls_.clear();
  for (int b : derivative_blocks_)
    derivative_calls_.push_back({cd_.flat.blocks[b].block.get(), &contexts_[b], -1});
  BuildHookLists();
}

// The optional hooks are called only where a block's class has them (Block::hooks()): most
// blocks have neither modes nor a major-step hook nor time events.
void Evaluator::BuildHookLists() {
  const size_t n = cd_.flat.blocks.size();
  completing_blocks_.clear();
  time_event_blocks_.clear();
  for (size_t b = 0; b < n; ++b) {
    const Block& block = *cd_.flat.blocks[b].block;
    if (block.has_hook(Block::kCompleteMajorStepHook))
      completing_blocks_.push_back(static_cast<int>(b));
    if (block.has_hook(Block::kNextTimeEventHook))
      time_event_blocks_.push_back(static_cast<int>(b));
  }
  major_calls_.clear();
  for (const ScheduleItem& item : cd_.schedule) {
    if (item.loop >= 0) {
      major_calls_.push_back({nullptr, nullptr, item.loop, false, false});
      continue;
    }
    const int b = item.block;
    const CompiledBlock& info = cd_.info[b];
    if (info.resolved.kind == SampleTime::Kind::kConstant) continue;
    const Block* block = cd_.flat.blocks[b].block.get();
    major_calls_.push_back(
        {block, &contexts_[b], b, block->has_hook(Block::kUpdateModesHook), info.rate_index >= 0});
  }
  modes_alone_ = cd_.loops.empty() && discrete_blocks_.empty() && completing_blocks_.empty();
  modal_calls_.clear();
  for (size_t k = 0; k < major_calls_.size(); ++k) {
    const MajorCall& call = major_calls_[k];
    if (!call.modes) continue;
    modal_calls_.push_back(k);
    if (!call.block->inputs().empty()) modes_alone_ = false;
  }
}

// Blocks whose outputs the derivatives may read, directly or through other blocks: every
// block with states, every block of an algebraic loop (always solved, so that its warm start
// does not depend on which evaluation ran last), and everything feeding them through any input.
std::vector<char> Evaluator::BlocksUpstreamOfStates() const {
  std::vector<char> marked(cd_.flat.blocks.size(), 0);
  std::vector<int> pending = derivative_blocks_;
  for (const AlgebraicLoop& loop : cd_.loops)
    pending.insert(pending.end(), loop.order.begin(), loop.order.end());
  for (int b : pending) marked[b] = 1;
  while (!pending.empty()) {
    const int b = pending.back();
    pending.pop_back();
    for (int s : cd_.info[b].input_signals) {
      if (s < 0) continue;
      const int src = cd_.signals[s].block;
      if (marked[src]) continue;
      marked[src] = 1;
      pending.push_back(src);
    }
  }
  return marked;
}

// The aliasing rule: a block never reads a buffer it is writing. A direct-feedthrough input fed
// by the block's own output would otherwise read, in the middle of CalcOutputs, the values it
// has begun to overwrite (a Sum accumulating in place computed y = t - y as 0). Such an input
// reads a private copy, refreshed just before the block computes. A feedthrough self-loop is
// always an algebraic loop, so only the loop code refreshes copies; a non-feedthrough input is
// never read by CalcOutputs and keeps reading the signal itself.
void Evaluator::PlanSelfFedCopies() {
  const auto& blocks = cd_.flat.blocks;
  self_fed_.assign(blocks.size(), {});
  int size = 0;
  for (size_t b = 0; b < blocks.size(); ++b) {
    const CompiledBlock& info = cd_.info[b];
    for (size_t i = 0; i < info.input_signals.size(); ++i) {
      int s = info.input_signals[i];
      if (s < 0 || cd_.signals[s].block != static_cast<int>(b)) continue;
      if (!blocks[b].block->inputs()[i].direct_feedthrough) continue;
      self_fed_[b].push_back(
          {static_cast<int>(i), cd_.signals[s].offset, size, info.input_widths[i]});
      size += info.input_widths[i];
    }
  }
  self_fed_values_.assign(size, 0.0);
}

void Evaluator::RefreshSelfFedInputs(int b) {
  for (const SelfFedCopy& c : self_fed_[b])
    std::copy_n(signals_.data() + c.from, c.width, self_fed_values_.data() + c.to);
}

void Evaluator::Start(double t0, std::vector<double>& x) {
  run_.time = t0;
  run_.major = true;
  run_.x = x.data();
  run_.x_mutable = x.data();
  run_.stop_requested = false;
  std::fill(run_.rate_hit.begin(), run_.rate_hit.end(), 0);
  BuildSchedule();  // the block instances of this run
  // This run's data of every block, new: nothing of an earlier run survives.
  run_data_.resize(contexts_.size());
  for (size_t b = 0; b < contexts_.size(); ++b) {
    run_data_[b] = cd_.flat.blocks[b].block->NewRunData();
    contexts_[b].SetRunData(run_data_[b].get());
  }
  for (size_t b = 0; b < contexts_.size(); ++b) cd_.flat.blocks[b].block->Start(contexts_[b]);
  run_.x_mutable = nullptr;
  for (LoopWork& w : loop_work_) w.have_jacobian = false;
  // Constant blocks are computed here, once, with every other block.
  bool ignored = false;
  for (const ScheduleItem& item : cd_.schedule) {
    if (item.block >= 0) {
      EvaluateBlock(item.block, true, &ignored);
    } else {
      SolveLoop(item.loop, true, &ignored);
    }
  }
}

bool Evaluator::UpdateModesOf(int b, const Block& block) {
  if (!block.UpdateModes(contexts_[b])) return false;
  if (keep_mode_changes_ && (mode_changes_.empty() || mode_changes_.back() != b))
    mode_changes_.push_back(b);
  return true;
}

void Evaluator::EvaluateBlock(int b, bool major, bool* modes_changed) {
  const Block& block = *cd_.flat.blocks[b].block;
  if (major && UpdateModesOf(b, block)) *modes_changed = true;
  block.CalcOutputs(contexts_[b]);
}

void Evaluator::RunMinor(const std::vector<Call>& calls) {
  run_.major = false;
  bool ignored = false;
  for (const Call& call : calls) {
    if (call.block != nullptr) {
      call.block->CalcOutputs(*call.ctx);
    } else {
      SolveLoop(call.loop, false, &ignored);
    }
  }
}

void Evaluator::CalcOutputs() { RunMinor(minor_calls_); }

void Evaluator::CalcOutputsForDerivatives() { RunMinor(derivative_path_); }

bool Evaluator::CalcOutputsMajor() {
  // First every output at this point, so that a mode reading a non-feedthrough input (one fed
  // by a block later in the order) sees its value here, not at the solver's last trial point.
  CalcOutputs();
  run_.major = true;
  bool changed = false;
  // Then modes in order. A block's outputs are computed again only where they may differ from
  // the pass above: its own mode changed, or a block before it was computed again (its inputs
  // may have moved), or it is discrete or at an event (where outputs follow the hit or the
  // event, not only the inputs). Until then the pass above already holds the same values.
  bool recompute = run_.event;
  for (const MajorCall& call : major_calls_) {
    if (call.block == nullptr) {
      SolveLoop(call.index, true, &changed);
      recompute = true;
      continue;
    }
    const bool own = call.modes && UpdateModesOf(call.index, *call.block);
    changed = changed || own;
    if (!(own || recompute || call.discrete)) continue;
    call.block->CalcOutputs(*call.ctx);
    recompute = true;
  }
  run_.major = false;
  return changed;
}

bool Evaluator::UpdateModesMajor() {
  if (!modes_alone_ || run_.event) return CalcOutputsMajor();
  run_.major = true;
  size_t first = major_calls_.size();  // the first block whose mode changed
  for (size_t k : modal_calls_) {
    const MajorCall& call = major_calls_[k];
    if (UpdateModesOf(call.index, *call.block) && first == major_calls_.size()) first = k;
  }
  if (first == major_calls_.size() && !run_.stop_requested) {
    run_.major = false;
    return false;
  }
  // What CalcOutputsMajor gives: every output here, in major mode from the first change on.
  CalcOutputs();
  run_.major = true;
  for (size_t k = first; k < major_calls_.size(); ++k)
    major_calls_[k].block->CalcOutputs(*major_calls_[k].ctx);
  run_.major = false;
  return first < major_calls_.size();
}

void Evaluator::CalcDerivatives(double* xdot) {
  run_.xdot = xdot;
  for (const Call& call : derivative_calls_) call.block->CalcDerivatives(*call.ctx);
}

void Evaluator::CalcZeroCrossings(double* g) {
  for (int b : zc_blocks_) {
    const Block& block = *cd_.flat.blocks[b].block;
    block.CalcZeroCrossings(
        contexts_[b], {g + cd_.info[b].zc_offset, static_cast<size_t>(block.num_zero_crossings())});
  }
}

int Evaluator::HandleZeroCrossings(const std::vector<int>& directions, double* x_mutable) {
  run_.major = true;
  run_.x_mutable = x_mutable;
  int first = -1;
  for (int b : zc_blocks_) {
    const Block& block = *cd_.flat.blocks[b].block;
    std::span<const int> dirs(directions.data() + cd_.info[b].zc_offset,
                              static_cast<size_t>(block.num_zero_crossings()));
    bool any = false;
    for (int d : dirs) any = any || d != 0;
    if (!any) continue;
    if (first < 0) first = b;
    block.HandleZeroCrossing(contexts_[b], dirs);
  }
  run_.x_mutable = nullptr;
  return first;
}

void Evaluator::OnSampleHits() {
  run_.major = true;
  for (int b : discrete_blocks_)
    if (run_.rate_hit[cd_.info[b].rate_index]) cd_.flat.blocks[b].block->OnSampleHit(contexts_[b]);
}

void Evaluator::UpdateDiscrete() {
  run_.major = true;
  for (int b : discrete_blocks_)
    if (run_.rate_hit[cd_.info[b].rate_index])
      cd_.flat.blocks[b].block->UpdateDiscrete(contexts_[b]);
}

void Evaluator::CompleteMajorStep() {
  run_.major = true;
  for (int b : completing_blocks_) cd_.flat.blocks[b].block->CompleteMajorStep(contexts_[b]);
  run_.major = false;
}

std::vector<int> Evaluator::TakeModeChanges() {
  std::vector<int> changed;
  changed.swap(mode_changes_);
  std::sort(changed.begin(), changed.end());
  changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
  return changed;
}

std::vector<int> Evaluator::TimeEventBlocks(double t_event, double tol) {
  std::vector<int> asking;
  for (int b : time_event_blocks_) {
    double t = cd_.flat.blocks[b].block->NextTimeEvent(contexts_[b]);
    if (t > run_.time && std::abs(t - t_event) <= tol) asking.push_back(b);
  }
  return asking;
}

void Evaluator::SampleHistory() {
  run_.major = false;
  for (int b : history_blocks_) cd_.flat.blocks[b].block->SampleHistory(contexts_[b]);
}

double Evaluator::HistorySpacing() const {
  double spacing = kInfinity;
  for (int b : history_blocks_)
    spacing = std::min(spacing, cd_.flat.blocks[b].block->HistorySpacing(contexts_[b]));
  return spacing;
}

double Evaluator::NextTimeEvent(int* asking_block) {
  double next = kInfinity;
  int asking = -1;
  for (int b : time_event_blocks_) {
    double t = cd_.flat.blocks[b].block->NextTimeEvent(contexts_[b]);
    if (t > run_.time && t < next) {
      next = t;
      asking = b;
    }
  }
  if (asking_block != nullptr) *asking_block = asking;
  return next;
}

std::span<const double> Evaluator::output(int block, int port) const {
  const Signal& s = cd_.signals[cd_.info[block].output_signals[port]];
  return {signals_.data() + s.offset, static_cast<size_t>(s.width)};
}

std::span<const double> Evaluator::input(int block, int port) const {
  return contexts_[block].input(port);
}

std::span<double> Evaluator::input_default(int block, int port) {
  const CompiledBlock& info = cd_.info[block];
  return {defaults_.data() + info.default_offsets[port],
          static_cast<size_t>(info.input_widths[port])};
}

// ---- algebraic loops ----

void Evaluator::GatherUnknowns(const AlgebraicLoop& loop, Eigen::VectorXd* z) const {
  z->resize(loop.size);
  int k = 0;
  for (int s : loop.unknown_signals) {
    const Signal& sig = cd_.signals[s];
    for (int i = 0; i < sig.width; ++i) (*z)(k++) = signals_[sig.offset + i];
  }
}

void Evaluator::ScatterUnknowns(const AlgebraicLoop& loop, const Eigen::VectorXd& z) {
  int k = 0;
  for (int s : loop.unknown_signals) {
    const Signal& sig = cd_.signals[s];
    for (int i = 0; i < sig.width; ++i) signals_[sig.offset + i] = z(k++);
  }
}

void Evaluator::CalcLoopBlockOutputs(int b) {
  RefreshSelfFedInputs(b);
  cd_.flat.blocks[b].block->CalcOutputs(contexts_[b]);
}

void Evaluator::LoopResidual(const AlgebraicLoop& loop, const Eigen::VectorXd& z,
                             Eigen::VectorXd* r) {
  ScatterUnknowns(loop, z);
  for (int b : loop.order) CalcLoopBlockOutputs(b);
  GatherUnknowns(loop, r);
  *r -= z;
}

void Evaluator::UpdateJacobian(const AlgebraicLoop& loop, LoopWork& w) {
  const int n = loop.size;
  w.jacobian.resize(n, n);
  Eigen::VectorXd r0(n), r1(n);
  LoopResidual(loop, w.z, &r0);
  for (int j = 0; j < n; ++j) {
    double h = 1e-7 * std::max(1.0, std::abs(w.z(j)));
    Eigen::VectorXd zp = w.z;
    zp(j) += h;
    LoopResidual(loop, zp, &r1);
    w.jacobian.col(j) = (r1 - r0) / h;
  }
  w.lu.compute(w.jacobian);
  w.have_jacobian = true;
}

void Evaluator::SolveLoop(int loop_index, bool major, bool* modes_changed) {
  const AlgebraicLoop& loop = cd_.loops[loop_index];
  LoopWork& w = loop_work_[loop_index];
  GatherUnknowns(loop, &w.z);  // warm start: the last solution
  if (major) {
    // Modes first, with the last solution; then solve with modes frozen.
    for (int b : loop.order) {
      RefreshSelfFedInputs(b);
      if (cd_.flat.blocks[b].block->UpdateModes(contexts_[b])) *modes_changed = true;
    }
  }
  // Newton's method with a finite-difference Jacobian, kept between calls while it converges
  // (a linear loop converges in one step and never needs a new one).
  const double tol = 1e-12;
  double previous_norm = kInfinity;
  bool restarted = false;
  for (int iter = 0; iter < 100; ++iter) {
    LoopResidual(loop, w.z, &w.r);
    ++loop_iterations_;
    const double scale = 1.0 + w.z.lpNorm<Eigen::Infinity>();
    const double norm = w.r.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(norm)) {
      // A guess where the loop is undefined (y = c / y from the zero every signal starts at):
      // start again, once, from ones, before declaring that the loop has no solution.
      if (iter > 0 || restarted) break;
      restarted = true;
      w.z.setOnes();
      w.have_jacobian = false;
      previous_norm = kInfinity;
      continue;
    }
    if (norm <= tol * scale) {
      ScatterUnknowns(loop, w.z);
      // One last pass so every loop signal is consistent with the solution.
      for (int b : loop.order) CalcLoopBlockOutputs(b);
      return;
    }
    // A kept Jacobian that no longer gives fast convergence is renewed at the current point.
    if (!w.have_jacobian || norm > 0.25 * previous_norm) UpdateJacobian(loop, w);
    previous_norm = norm;
    w.z -= w.lu.solve(w.r);
  }
  std::string names;
  for (int b : loop.order) names += (names.empty() ? "" : ", ") + cd_.flat.blocks[b].name;
  throw SimulationError(run_.time, "the algebraic loop through " + names + " did not converge");
}

}  // namespace wiresim
