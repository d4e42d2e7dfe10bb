// The event loop: one loop over any Stepper (engine/stepper.h). It lands on every time event,
// checks the zero-crossing functions along every accepted step on the stepper's dense output,
// restarts the stepper at the first located crossing, runs the blocks' event hooks and records
// the output grid. docs/engine.md describes the loop and why it is built this way.
#include "engine/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>

#include "engine/crossing_locator.h"
#include "engine/jacobian_structure.h"
#include "engine/output_grid.h"
#include "engine/sample_clock.h"
#include "engine/stepper.h"
#include "engine/value.h"

namespace wiresim {

namespace {

// Zero crossings closer together than this count as "consecutive" (blocks.md, the ZC rule).
double ZeroCrossingResolution(double t) { return 1e-10 * std::max(1.0, std::abs(t)); }

// Time events that come back within the time tolerance this many times in a row, with no
// step between them, come from a block asking for instants the time axis cannot resolve.
constexpr int kMaxDueEventsInARow = 1000;
// Rows recorded inside one step between two checks of the interrupt flag and the flush.
constexpr long kRowsBetweenChecks = 4096;
// Zero-crossing functions are checked at least this often along a step, as a fraction of
// the run's span (max_step auto is span / 50: eight checks per longest step).
constexpr double kChecksPerSpan = 400;

}  // namespace

class Simulator::Impl {
 public:
  Impl(const CompiledDiagram& cd, RunOptions options)
      : cd_(cd),
        s_(cd.settings()),
        options_(std::move(options)),
        ev_(cd),
        grid_(s_.start_time, s_.stop_time, s_.output_interval),
        clock_(cd.rates),
        locator_(cd.num_zero_crossings) {
    ValidateSettings(s_, s_.loc);
    ValidateTimeResolution();
    ev_.run().rel_tol = s_.rel_tol;
    ev_.run().abs_tol = s_.abs_tol;
    OpenEventLog();
    if (options_.record) {
      recorder_ = std::make_unique<Recorder>(cd, options_.output_dir);
      sinks_.push_back(recorder_.get());
    }
    for (RecordSink* sink : options_.extra_sinks)
      if (sink != nullptr) sinks_.push_back(sink);
    // A stepper needs at least one state; a diagram without any gets a dummy x' = 0, which also
    // gives its zero crossings a dense output to be located on.
    n_ = std::max(cd.num_states, 1);
    x_.assign(n_, 0.0);
    xtmp_.assign(n_, 0.0);
    xdot_.assign(n_, 0.0);
    nz_ = cd.num_zero_crossings;
    g_.assign(nz_, 0.0);
    g_step_end_.assign(nz_, 0.0);
    dirs_.assign(nz_, 0);
    max_step_ = s_.MaxStepLimit();
    for (const FlatBlock& fb : cd.flat.blocks)
      max_step_ = std::min(max_step_, fb.block->max_step_sec());
    check_spacing_ = (s_.stop_time - s_.start_time) / kChecksPerSpan;
  }

  SimulationStats Run() {
    auto wall_start = std::chrono::steady_clock::now();
    stats_ = {};
    stats_.start_time = s_.start_time;
    try {
      Begin(s_.start_time);
      while (t_ < s_.stop_time - TimeTolerance(s_.stop_time) && !Finished()) {
        CheckInterrupt(t_);
        // The next time event changes only at events and restarts (blocks answer from their
        // modes and the time), so it is asked for after each of them, not after every step.
        if (!next_event_known_) {
          next_event_ = NextEventTime(t_, &next_event_block_);
          next_event_known_ = true;
          NoteTimeEvent(next_event_, next_event_block_);
        }
        if (next_event_ <= t_ + TimeTolerance(t_)) {
          ConsumeDueEvent(next_event_, next_event_block_);
        } else {
          due_events_in_a_row_ = 0;
          StepOnce(next_event_);
        }
      }
    } catch (...) {
      Finish(wall_start);
      throw;
    }
    Finish(wall_start);
    if (stats_.stopped_by_block && ev_.run().stop_is_failure)
      throw SimulationError(stats_.final_time, stats_.stop_message);
    return stats_;
  }

  const SimulationStats& stats() const { return stats_; }

  const std::vector<std::string>& output_files() const {
    static const std::vector<std::string> kNone;
    return recorder_ ? recorder_->paths() : kNone;
  }

 private:
  // ---- checks before the run ----

  // Instants closer than the time tolerance are one instant: an output interval, fixed step or
  // sample period below it would merge distinct rows or hits into one (or never advance).
  void ValidateTimeResolution() {
    const double far = std::max(std::abs(s_.start_time), std::abs(s_.stop_time));
    const double resolution = 4 * TimeTolerance(far);
    const std::string why = " is below the time resolution at t=" + FormatDouble(far) + " (" +
                            FormatDouble(resolution) + " s): distinct instants would merge";
    if (!(s_.output_interval > resolution))
      throw DiagramError(s_.loc, "output_interval " + FormatDouble(s_.output_interval) + why);
    if (!s_.variable_step() && !(s_.step > resolution))
      throw DiagramError(s_.loc, "step " + FormatDouble(s_.step) + why);
    for (size_t b = 0; b < cd_.flat.blocks.size(); ++b) {
      const FlatBlock& fb = cd_.flat.blocks[b];
      if (s_.variable_step() && !(fb.block->max_step_sec() > resolution))
        throw DiagramError(fb.loc, "block '" + fb.name + "': its time scale " +
                                       FormatDouble(fb.block->max_step_sec()) +
                                       " s (the largest step it allows)" + why);
      const int r = cd_.info[b].rate_index;
      if (r < 0 || cd_.rates[r].period_sec > resolution) continue;
      throw DiagramError(fb.loc, "block '" + fb.name + "': sample time " +
                                     FormatDouble(cd_.rates[r].period_sec) + why);
    }
  }

  // ---- the start ----

  void Begin(double t0) {
    t_ = t0;
    ev_.Start(t0, x_);
    ev_.run().x = x_.data();
    clock_.Start(t0);
    stepper_ =
        MakeStepper(WithJacobianStructure(s_, cd_), n_, max_step_,
                    [this](double t, const double* x, double* xdot) { Derivatives(t, x, xdot); });
    stepper_->Reset(t0, x_.data());
    ev_.run().dense_output = stepper_.get();
    ProcessEvent(t0);
    Restart(t0);
    if (!Finished()) ApplyStartRule(t0);
  }

  // blocks.md: an input exactly on a threshold at the start counts as a crossing in the
  // direction it leaves the threshold, so no step is integrated with the threshold's mode.
  // The direction is read a short time later along the predicted trajectory
  // (Heun's prediction from x0, PredictState), with the modes of the start.
  // A mode chosen by one such crossing may let another function leave zero (a PID whose
  // integrator is released, and then its output leaves the limit): a few passes.
  void ApplyStartRule(double t0) {
    std::vector<char> handled(nz_, 0);
    for (int pass = 0; pass < 3 && !Finished(); ++pass)
      if (!StartRulePass(t0, &handled)) return;
  }

  // One pass: true when some function got a direction (and the blocks were told).
  bool StartRulePass(double t0, std::vector<char>* handled) {
    std::vector<int> pending;
    for (int i = 0; i < nz_; ++i)
      if (locator_.left()[i] == 0 && !(*handled)[i]) pending.push_back(i);
    if (pending.empty()) return false;
    std::fill(dirs_.begin(), dirs_.end(), 0);
    Derivatives(t0, x_.data(), xdot_.data());
    const double horizon = NextEventTime(t0, nullptr) - t0;
    for (double d : {1e-10, 1e-7, 1e-4}) {
      d *= std::max(1.0, std::abs(t0));
      if (d >= 0.5 * horizon) break;
      PredictState(t0, d);
      ZeroCrossingsAt(t0 + d, xtmp_.data(), g_.data());
      for (int i : pending)
        if (dirs_[i] == 0 && g_[i] != 0) dirs_[i] = g_[i] > 0 ? 1 : -1;
    }
    bool any = false;
    for (int i : pending)
      if (dirs_[i] != 0) {
        (*handled)[i] = 1;
        any = true;
      }
    if (!any) return false;
    EvaluateMinor(t0, x_.data());
    HandleRoots(t0);
    SettleModes();
    LogModeChanges(t0);
    ev_.CompleteMajorStep();
    CheckStop(t0);
    Restart(t0);
    return true;
  }

  // xtmp_ = x(t0 + d) by Heun's method from xdot_ = x'(t0): second order, so that a state
  // whose derivative is zero at t0 but not after (an integrator of sin t) is seen to move.
  void PredictState(double t0, double d) {
    for (int k = 0; k < n_; ++k) xtmp_[k] = x_[k] + d * xdot_[k];
    std::vector<double> f_end(n_);
    Derivatives(t0 + d, xtmp_.data(), f_end.data());
    for (int k = 0; k < n_; ++k) xtmp_[k] = x_[k] + 0.5 * d * (xdot_[k] + f_end[k]);
  }

  // ---- one pass of the loop ----

  void StepOnce(double t_event) {
    double t_stop = t_event;
    if (stepper_->lands_on_output_times() && grid_.Left() &&
        grid_.NextTime() > t_ + TimeTolerance(t_))
      t_stop = std::min(t_stop, grid_.NextTime());
    const double ta = t_;
    const double tb = stepper_->Step(t_stop);
    CheckProgress(ta, tb, stepper_->state());
    if (ScanStep(ta, tb)) return;  // a crossing inside the step: restarted there
    SampleStep(ta, tb, stepper_->state());
    t_ = tb;
    std::copy(stepper_->state(), stepper_->state() + n_, x_.begin());
    if (tb >= t_event - TimeTolerance(t_event)) {
      ProcessEvent(tb);
      Restart(tb);
    } else if (ProcessStep(tb)) {
      Restart(tb);
    } else if (nz_ > 0) {
      locator_.SetLeft(tb, g_step_end_.data());  // modes unchanged: the values stand
    }
  }

  // The accepted step (ta, tb]: output times inside it are recorded from the dense output;
  // the zero-crossing functions are sampled there, at check points where the step is long,
  // and at tb. Returns true when a crossing was located (and handled: restarted there).
  bool ScanStep(double ta, double tb) {
    double next_check = ta + check_spacing_;
    while (true) {
      const double tg = grid_.Left() ? grid_.NextTime() : kInfinity;
      const bool grid_due = tg < tb - TimeTolerance(tb);
      const bool check_due = nz_ > 0 && next_check < tb - 0.25 * check_spacing_;
      if (!grid_due && !check_due) break;
      const bool at_grid = grid_due && (!check_due || tg <= next_check);
      const double t = at_grid ? tg : next_check;
      if (SampleCrossed(t, g_.data())) return HandleCrossing(t, g_.data());
      if (at_grid) RecordGridPoint(t);
      next_check = t + check_spacing_;
    }
    ev_.run().x = x_.data();
    if (nz_ == 0) return false;
    ZeroCrossingsAt(tb, stepper_->state(), g_step_end_.data());
    if (locator_.CrossedSince(g_step_end_.data())) return HandleCrossing(tb, g_step_end_.data());
    return false;
  }

  // Evaluates the outputs at t on the dense output (and the ZC functions, if any); true when
  // one of them changed sign since the last sample. Otherwise t becomes the last sample.
  bool SampleCrossed(double t, double* g) {
    stepper_->StateAt(t, xtmp_.data());
    EvaluateMinor(t, xtmp_.data());
    if (nz_ == 0) return false;
    ev_.CalcZeroCrossings(g);
    if (locator_.CrossedSince(g)) return true;
    locator_.SetLeft(t, g);
    return false;
  }

  // A crossing in (left, t_right]: locate the first one, switch modes there, restart.
  bool HandleCrossing(double t_right, const double* g_right) {
    const double t_root = locator_.Locate(t_right, g_right, [this](double t, double* g) {
      stepper_->StateAt(t, xtmp_.data());
      ZeroCrossingsAt(t, xtmp_.data(), g);
    });
    dirs_ = locator_.directions();
    stepper_->StateAt(t_root, x_.data());
    SampleStep(stepper_->step_begin(), t_root, x_.data());  // the step up to the crossing
    t_ = t_root;
    EvaluateMinor(t_root, x_.data());  // the blocks see their inputs at the crossing
    HandleRoots(t_root);
    ProcessEvent(t_root);
    Restart(t_root);
    return true;
  }

  // A time event within the tolerance of now: coincident instants are one event, processed at
  // the later of them, so that every block whose instant it is sees it reached.
  void ConsumeDueEvent(double t_event, int asking_block) {
    if (++due_events_in_a_row_ > kMaxDueEventsInARow) {
      std::string who =
          asking_block >= 0 ? "block '" + cd_.flat.blocks[asking_block].name + "'" : "the diagram";
      throw SimulationError(t_, who +
                                    " asks for time events closer together than the time "
                                    "resolution at t=" +
                                    FormatDouble(t_));
    }
    t_ = std::max(t_, t_event);
    ProcessEvent(t_);
    Restart(t_);
  }

  // After a discontinuity at t: the stepper starts afresh, and the ZC functions' signs are
  // taken with the new modes. A function exactly at zero there (one that just crossed, or a
  // held limit) has no sign yet: it takes the first nonzero value it meets, so that staying
  // on zero is no crossing.
  void Restart(double t) {
    stepper_->Reset(t, x_.data());
    next_event_known_ = false;
    if (nz_ == 0) return;
    ZeroCrossingsAt(t, x_.data(), g_.data());
    locator_.SetLeft(t, g_.data());
    ev_.run().time = t;
    ev_.run().x = x_.data();
  }

  // ---- the event log ----

  void OpenEventLog() {
    if (options_.events) {
      std::filesystem::path dir(options_.output_dir);
      std::error_code ec;
      std::filesystem::create_directories(dir, ec);
      own_log_ = std::make_unique<EventLog>((dir / "events.csv").string());
      log_ = own_log_.get();
    } else {
      log_ = options_.event_log;
    }
    if (log_ == nullptr) return;
    ev_.KeepModeChanges(true);
    ev_.run().report_event = [this](int block, const std::string& event,
                                    const std::string& detail) {
      LogEvent(ev_.run().time, block, event, detail);
    };
  }

  void LogEvent(double t, int block, const std::string& event, const std::string& detail = "") {
    if (log_ == nullptr) return;
    log_->Add(t, block >= 0 ? cd_.flat.blocks[block].name : "", event, detail);
    if (t != logged_time_) {
      logged_time_ = t;
      logged_blocks_.clear();
    }
    logged_blocks_.push_back(block);
  }

  // The crossings of dirs_, one row per function that crossed.
  void LogCrossings(double t) {
    if (log_ == nullptr) return;
    for (size_t b = 0; b < cd_.flat.blocks.size(); ++b) {
      const int n = cd_.flat.blocks[b].block->num_zero_crossings();
      for (int i = 0; i < n; ++i) {
        const int d = dirs_[cd_.info[b].zc_offset + i];
        if (d != 0)
          LogEvent(t, static_cast<int>(b), "zero_crossing",
                   std::string(d > 0 ? "rising " : "falling ") + std::to_string(i + 1));
      }
    }
  }

  // Modes that changed at t, except at the start (where they are set, not changed) and those
  // of blocks whose own crossing or time event at t is logged already (that is the change).
  void LogModeChanges(double t) {
    if (log_ == nullptr) return;
    for (int b : ev_.TakeModeChanges()) {
      const bool own = t == logged_time_ && std::find(logged_blocks_.begin(), logged_blocks_.end(),
                                                      b) != logged_blocks_.end();
      if (!own && t > s_.start_time) LogEvent(t, b, "mode");
    }
  }

  // Before stepping towards a time event: which blocks ask for it (logged when it is reached).
  void NoteTimeEvent(double t_event, int asking_block) {
    if (log_ == nullptr || asking_block < 0) return;
    if (t_event == pending_event_time_) return;
    pending_event_time_ = t_event;
    pending_event_blocks_ = ev_.TimeEventBlocks(t_event, TimeTolerance(t_event));
  }

  void LogTimeEvents(double t) {
    if (log_ == nullptr || pending_event_blocks_.empty()) return;
    if (std::abs(t - pending_event_time_) > TimeTolerance(t)) return;
    for (int b : pending_event_blocks_) LogEvent(t, b, "time_event");
    pending_event_blocks_.clear();
  }

  // ---- the history of delay lines ----

  // Samples the accepted step (t_from, t_to] for the blocks that keep a history, ending with
  // t_to itself and state `x_end` (before any event at t_to changes the outputs, so that a jump
  // there is kept as one). The variable-step methods are sampled inside the step too, as
  // densely as the blocks ask; a block that finds the samples too sparse for the tolerances
  // asks for denser ones, and the step is sampled again (its dense output is still at hand; a
  // history forgets its samples after the first new one), at most twice. The fixed-step
  // methods, whose steps are short, are sampled at the step's end only.
  void SampleStep(double t_from, double t_to, const double* x_end) {
    if (!ev_.has_history() || !(t_to > t_from)) return;
    int points = s_.variable_step() ? HistoryPoints(t_from, t_to) : 1;
    SampleHistory(t_from, t_to, points, x_end);
    for (int pass = 0; pass < 2 && s_.variable_step(); ++pass) {
      const int denser = HistoryPoints(t_from, t_to);
      if (denser <= points) break;
      points = denser;
      SampleHistory(t_from, t_to, points, x_end);
    }
  }

  // Points per step: as dense as the blocks ask (HistorySpacing), 2 to 64, 4 when they do not
  // say.
  int HistoryPoints(double t_from, double t_to) const {
    const double spacing = ev_.HistorySpacing();
    if (!(spacing < kInfinity)) return 4;
    return static_cast<int>(std::clamp(std::ceil((t_to - t_from) / spacing), 2.0, 64.0));
  }

  // `points` equal intervals of (t_from, t_to], from the dense output with frozen modes.
  void SampleHistory(double t_from, double t_to, int points, const double* x_end) {
    RunState& run = ev_.run();
    for (int j = 1; j <= points; ++j) {
      if (j < points) {
        const double t = t_from + (t_to - t_from) * j / points;
        stepper_->StateAt(t, xtmp_.data());
        EvaluateMinor(t, xtmp_.data());
      } else {
        EvaluateMinor(t_to, x_end);
      }
      ev_.SampleHistory();
    }
    run.x = x_.data();
  }

  // ---- major points ----

  // Everything that happens at a major point that is an event (or the start): sample hits,
  // modes, recording, discrete updates, history.
  void ProcessEvent(double t) {
    RunState& run = ev_.run();
    run.time = t;
    run.x = x_.data();
    run.event = true;
    LogTimeEvents(t);
    const bool any_hit = clock_.HitsAt(t, &run.rate_hit);
    if (any_hit) ev_.OnSampleHits();
    SettleModes();
    LogModeChanges(t);
    RecordAt(t);
    if (any_hit) {
      ev_.UpdateDiscrete();
      clock_.Consume(run.rate_hit, t);
      std::fill(run.rate_hit.begin(), run.rate_hit.end(), 0);
      ev_.CalcOutputs();  // outputs after the update, for what follows
    }
    ev_.CompleteMajorStep();
    run.event = false;
    // The start and the stop time are not events the diagram asked for.
    if (t > s_.start_time && (any_hit || t < s_.stop_time - TimeTolerance(s_.stop_time)))
      ++stats_.events;
    CheckStop(t);
  }

  // A major output pass; modes can cascade through a mode-dependent feedback: settle them
  // (bounded).
  void SettleModes() {
    ev_.CalcOutputsMajor();
    for (int k = 0; k < 8 && ev_.CalcOutputsMajor(); ++k) {
    }
  }

  // A major point that is no event: modes follow their inputs. True when a mode changed.
  bool ProcessStep(double t) {
    ev_.run().time = t;
    ev_.run().x = x_.data();
    // A grid point at t reads the outputs; otherwise they are needed only where a mode changed.
    const bool grid_point = grid_.Left() && std::abs(grid_.NextTime() - t) <= TimeTolerance(t);
    bool changed = grid_point ? ev_.CalcOutputsMajor() : ev_.UpdateModesMajor();
    LogModeChanges(t);
    RecordAt(t);
    ev_.CompleteMajorStep();
    CheckStop(t);
    return changed;
  }

  void CheckStop(double t) {
    if (ev_.run().stop_requested && !stats_.stopped_by_block) {
      stats_.stopped_by_block = true;
      stats_.stop_message = ev_.run().stop_message;
      stop_time_ = t;
      LogEvent(t, ev_.run().stop_block, "stop", ev_.run().stop_message);
      for (RecordSink* sink : sinks_) sink->Record(ev_, t, grid_.next(), true);  // the last row
    }
  }

  bool Finished() const { return stats_.stopped_by_block; }

  // The located crossings of dirs_: the blocks switch modes (and may reset states). The ZC
  // guard of blocks.md counts crossings that pile up at one instant.
  void HandleRoots(double t) {
    LogCrossings(t);
    int block = ev_.HandleZeroCrossings(dirs_, x_.data());
    ++stats_.zero_crossings;
    if (t - last_crossing_ <= ZeroCrossingResolution(t)) {
      if (++consecutive_crossings_ >= s_.max_consecutive_zero_crossings) {
        std::string name = block >= 0 ? cd_.flat.blocks[block].name : "?";
        throw SimulationError(t,
                              "block '" + name + "': " + std::to_string(consecutive_crossings_) +
                                  " consecutive zero crossings (a signal chattering across zero, "
                                  "as a sliding mode on sgn does; give the "
                                  "law a boundary layer, or raise max_consecutive_zero_crossings)");
      }
    } else {
      consecutive_crossings_ = 1;
    }
    last_crossing_ = t;
  }

  // ---- time events ----

  double NextEventTime(double t, int* asking_block) {
    ev_.run().time = t;
    double next = std::min(s_.stop_time, clock_.NextHit());
    const double block_event = ev_.NextTimeEvent(asking_block);
    if (block_event < next) return block_event;
    if (asking_block != nullptr) *asking_block = -1;
    return next;
  }

  // ---- the output grid ----

  void RecordGridPoint(double t_grid) {
    for (RecordSink* sink : sinks_) sink->Record(ev_, t_grid, grid_.next(), false);
    grid_.Advance();
    stepper_->OutputReached();
    // One step may span millions of rows: stay responsive to an interrupt in between.
    if (++rows_since_check_ >= kRowsBetweenChecks) {
      rows_since_check_ = 0;
      CheckInterrupt(t_grid);
    }
  }

  // After a major point at t: the grid point at t, if there is one.
  void RecordAt(double t) {
    while (grid_.Left() && std::abs(grid_.NextTime() - t) <= TimeTolerance(t))
      RecordGridPoint(grid_.NextTime());
  }

  // ---- health of the run ----

  // A solution that blows up in finite time makes the solver take ever smaller steps towards
  // the singularity without failing. Fail when the state is no longer finite, or when time
  // stops advancing.
  void CheckProgress(double t_before, double t_after, const double* x) {
    if (!AllFinite(x, cd_.num_states)) {
      const int i = FirstNonFinite(x);
      throw SimulationError(
          t_after, DescribeState(i) + " is " + FormatDouble(x[i]) + " (a finite-time blow-up?)");
    }
    if (t_after - t_before <= 4 * TimeTolerance(t_after)) {
      if (++stalled_steps_ > 1000 && stepper_->recent_failure())
        std::rethrow_exception(stepper_->recent_failure());
      if (stalled_steps_ > 1000)
        throw SimulationError(t_after,
                              "the step size fell below the time resolution (a "
                              "singularity or a finite-time blow-up?)");
    } else {
      stalled_steps_ = 0;
    }
  }

  // "block 'plant': state 'x2'", for the state at index i of the diagram's state vector.
  std::string DescribeState(int i) const {
    for (size_t b = 0; b < cd_.flat.blocks.size(); ++b) {
      const Block& block = *cd_.flat.blocks[b].block;
      const int first = cd_.info[b].state_offset;
      if (i < first || i >= first + block.num_states()) continue;
      const int k = i - first;
      std::string local = k < static_cast<int>(block.state_names().size())
                              ? block.state_names()[k]
                              : std::string("x").append(std::to_string(k + 1));
      return "block '" + cd_.flat.blocks[b].name + "': state '" + local + "'";
    }
    return "state " + std::to_string(i + 1);
  }

  void CheckInterrupt(double t) {
    if (options_.interrupt != nullptr && *options_.interrupt != 0)
      throw InterruptedError(t, static_cast<int>(*options_.interrupt));
    for (RecordSink* sink : sinks_) sink->FlushIfDue();
    if (options_.progress) options_.progress(t);
  }

  // ---- evaluations ----

  void EvaluateMinor(double t, const double* x) {
    RunState& run = ev_.run();
    run.time = t;
    run.x = x;
    ev_.CalcOutputs();
  }

  void Derivatives(double t, const double* x, double* xdot) {
    RunState& run = ev_.run();
    run.time = t;
    run.x = x;
    ev_.CalcOutputsForDerivatives();  // only what the derivatives read
    xdot[n_ - 1] = 0;                 // the dummy state, when there is one
    ev_.CalcDerivatives(xdot);
    // One test per evaluation (AllFinite), the message built out of line.
    if (!AllFinite(xdot, cd_.num_states)) ThrowNonFiniteDerivative(t, xdot);
  }

  // v * 0 is 0 for a finite v and NaN for an infinite or NaN one, so the sum is NaN exactly
  // when some v is not finite: one test, without a branch per value.
  static bool AllFinite(const double* v, int n) {
    double probe = 0;
    for (int i = 0; i < n; ++i) probe += v[i] * 0.0;
    return !std::isnan(probe);
  }

  // The index of the first value that is not finite, where AllFinite said there is one.
  static int FirstNonFinite(const double* v) {
    int i = 0;
    while (std::isfinite(v[i])) ++i;
    return i;
  }

  [[gnu::noinline, noreturn]] void ThrowNonFiniteDerivative(double t, const double* xdot) const {
    const int i = FirstNonFinite(xdot);
    throw NonFiniteDerivative(t, DescribeState(i) + ": its derivative is " + FormatDouble(xdot[i]) +
                                     " (a finite-time blow-up, or an input out of a "
                                     "block's domain?)");
  }

  // The ZC functions at (t, x), modes frozen.
  void ZeroCrossingsAt(double t, const double* x, double* g) {
    if (nz_ == 0) return;
    EvaluateMinor(t, x);
    ev_.CalcZeroCrossings(g);
  }

  void Finish(std::chrono::steady_clock::time_point wall_start) {
    stats_.final_time = stats_.stopped_by_block ? stop_time_ : ev_.run().time;
    stats_.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    if (stepper_) {
      stats_.steps = stepper_->steps();
      stats_.rhs_evaluations = stepper_->rhs_evaluations();
    }
    ev_.run().dense_output = nullptr;
    for (RecordSink* sink : sinks_) sink->Flush();
    if (log_ != nullptr) log_->Flush();
  }

  const CompiledDiagram& cd_;
  SimulationSettings s_;
  RunOptions options_;
  Evaluator ev_;
  OutputGrid grid_;
  std::unique_ptr<EventLog> own_log_;  // DIR/events.csv, with RunOptions::events
  EventLog* log_ = nullptr;            // where events go, or null
  double pending_event_time_ = -kInfinity;
  std::vector<int> pending_event_blocks_;  // the blocks asking for that time event
  double logged_time_ = -kInfinity;        // the instant of the last row, and its blocks
  std::vector<int> logged_blocks_;
  SampleClock clock_;
  CrossingLocator locator_;
  std::unique_ptr<Recorder> recorder_;
  std::vector<RecordSink*> sinks_;
  std::unique_ptr<Stepper> stepper_;
  SimulationStats stats_;
  int n_ = 1, nz_ = 0;
  double t_ = 0;
  std::vector<double> x_, xtmp_, xdot_, g_, g_step_end_;
  std::vector<int> dirs_;
  double max_step_ = kInfinity;
  double check_spacing_ = kInfinity;
  double stop_time_ = 0;
  double last_crossing_ = -kInfinity;
  int consecutive_crossings_ = 0;
  int stalled_steps_ = 0;
  int due_events_in_a_row_ = 0;
  bool next_event_known_ = false;
  double next_event_ = kInfinity;
  int next_event_block_ = -1;
  long rows_since_check_ = 0;
};

Simulator::Simulator(const CompiledDiagram& cd, RunOptions options)
    : impl_(std::make_unique<Impl>(cd, std::move(options))) {}
Simulator::~Simulator() = default;
SimulationStats Simulator::Run() { return impl_->Run(); }
const std::vector<std::string>& Simulator::output_files() const { return impl_->output_files(); }
const SimulationStats& Simulator::stats() const { return impl_->stats(); }

}  // namespace wiresim
