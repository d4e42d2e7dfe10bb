#include "engine/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>

#include "engine/cvode_integrator.h"
#include "engine/value.h"

namespace wiresim {

namespace {

// Two instants closer than this are one instant (a grid point and a sample hit computed by
// different multiplications, say).
double TimeTolerance(double t) { return 64 * 2.220446049250313e-16 * std::max(1.0, std::abs(t)); }

// Zero crossings closer together than this count as "consecutive" (blocks.md, the ZC rule).
double ZeroCrossingResolution(double t) { return 1e-10 * std::max(1.0, std::abs(t)); }

}  // namespace

class Simulator::Impl {
 public:
  Impl(CompiledDiagram& cd, RunOptions options)
      : cd_(cd), s_(cd.settings()), options_(std::move(options)), ev_(cd) {
    ValidateSettings(s_, s_.loc);
    if (options_.record) recorder_ = std::make_unique<Recorder>(cd, options_.output_dir);
    // CVODE needs at least one state; a diagram without any gets a dummy x' = 0, which also
    // gives its zero crossings a solver to locate them.
    n_ = std::max(cd.num_states, 1);
    x_.assign(n_, 0.0);
    xtmp_.assign(n_, 0.0);
    nz_ = cd.num_zero_crossings;
    g_old_.assign(nz_, 0.0);
    g_new_.assign(nz_, 0.0);
    dirs_.assign(nz_, 0);
    next_hit_.assign(cd.rates.size(), 0);
    max_step_ = s_.max_step > 0 ? s_.max_step : kInfinity;
    for (const FlatBlock& fb : cd.flat.blocks)
      max_step_ = std::min(max_step_, fb.block->max_step_sec());
    const double span = s_.stop_time - s_.start_time;
    last_grid_ = static_cast<long>(std::floor(span / s_.output_interval + 1e-9));
    if (s_.start_time + last_grid_ * s_.output_interval <
        s_.stop_time - TimeTolerance(s_.stop_time))
      ++last_grid_;  // the stop time itself closes the grid
  }

  SimulationStats Run() {
    auto wall_start = std::chrono::steady_clock::now();
    stats_ = {};
    stats_.start_time = s_.start_time;
    double t = s_.start_time;
    try {
      ev_.Start(t, x_);
      ev_.run().x = x_.data();
      for (size_t r = 0; r < cd_.rates.size(); ++r) {
        const SampleTime& rate = cd_.rates[r];
        next_hit_[r] = static_cast<long>(std::ceil((t - rate.offset_sec) / rate.period_sec - 1e-9));
        if (next_hit_[r] < 0) next_hit_[r] = 0;
      }
      ProcessEvent(t);
      if (!Finished()) {
        if (s_.variable_step()) {
          RunVariableStep(t);
        } else {
          RunFixedStep(t);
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

  const std::vector<std::string>& output_files() const {
    static const std::vector<std::string> kNone;
    return recorder_ ? recorder_->paths() : kNone;
  }

 private:
  // ---- the output grid ----
  double GridTime(long i) const {
    return std::min(s_.start_time + static_cast<double>(i) * s_.output_interval, s_.stop_time);
  }
  bool GridLeft() const { return next_grid_ <= last_grid_; }

  void RecordGrid(double t_grid) {
    if (recorder_) recorder_->Record(ev_, t_grid, next_grid_, false);
    ++next_grid_;
    steps_since_output_ = 0;
  }

  // Grid points strictly before `t_end` (less the tolerance when `t_end` is an event, whose
  // grid point is recorded after it), each from the interpolated state and frozen modes.
  template <class StateAt>
  void RecordInterpolated(double t_end, bool t_end_is_event, StateAt state_at) {
    double limit = t_end_is_event ? t_end - TimeTolerance(t_end) : t_end;
    while (GridLeft() && GridTime(next_grid_) < limit) {
      double tg = GridTime(next_grid_);
      state_at(tg, xtmp_.data());
      ev_.run().time = tg;
      ev_.run().x = xtmp_.data();
      ev_.CalcOutputs();
      RecordGrid(tg);
    }
    ev_.run().x = x_.data();
  }

  // After a major step at t: the grid point at t, if there is one.
  void RecordAt(double t) {
    while (GridLeft() && std::abs(GridTime(next_grid_) - t) <= TimeTolerance(t))
      RecordGrid(GridTime(next_grid_));
  }

  // ---- time events ----
  double HitTime(size_t r, long k) const {
    return cd_.rates[r].offset_sec + static_cast<double>(k) * cd_.rates[r].period_sec;
  }

  double NextEventTime(double t) {
    double next = s_.stop_time;
    for (size_t r = 0; r < cd_.rates.size(); ++r) next = std::min(next, HitTime(r, next_hit_[r]));
    ev_.run().time = t;
    next = std::min(next, ev_.NextTimeEvent());
    return next;
  }

  // Everything that happens at a major point that is an event (or the start): sample hits,
  // modes, recording, discrete updates, history.
  void ProcessEvent(double t) {
    RunState& run = ev_.run();
    run.time = t;
    run.x = x_.data();
    bool any_hit = false;
    for (size_t r = 0; r < cd_.rates.size(); ++r) {
      bool hit = std::abs(HitTime(r, next_hit_[r]) - t) <= TimeTolerance(t);
      run.rate_hit[r] = hit;
      any_hit = any_hit || hit;
    }
    if (any_hit) ev_.OnSampleHits();
    ev_.CalcOutputsMajor();
    // Modes can cascade through a mode-dependent feedback; settle them (bounded).
    for (int k = 0; k < 8 && ev_.CalcOutputsMajor(); ++k) {
    }
    RecordAt(t);
    if (any_hit) {
      ev_.UpdateDiscrete();
      for (size_t r = 0; r < cd_.rates.size(); ++r)
        if (run.rate_hit[r]) ++next_hit_[r];
      std::fill(run.rate_hit.begin(), run.rate_hit.end(), 0);
      ev_.CalcOutputs();  // outputs after the update, for what follows
    }
    ev_.CompleteMajorStep();
    // The start and the stop time are not events the diagram asked for.
    if (t > s_.start_time && (any_hit || t < s_.stop_time - TimeTolerance(s_.stop_time)))
      ++stats_.events;
    CheckStop(t);
  }

  // A major point that is no event: modes follow their inputs.
  bool ProcessStep(double t) {
    ev_.run().time = t;
    ev_.run().x = x_.data();
    bool changed = ev_.CalcOutputsMajor();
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
      if (recorder_) recorder_->Record(ev_, t, next_grid_, true);  // the last instant
    }
  }

  bool Finished() const { return stats_.stopped_by_block; }

  void HandleRoots(double t) {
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

  // A solution that blows up in finite time makes CVODE take ever smaller steps towards the
  // singularity without failing; in one-step mode its own step limit never trips. Fail when
  // the state is no longer finite, or when time stops advancing.
  void CheckProgress(double t_before, double t_after) {
    for (int i = 0; i < n_; ++i) {
      if (!std::isfinite(x_[i]))
        throw SimulationError(t_after, "the state is no longer finite (a finite-time blow-up?)");
    }
    if (t_after - t_before <= 4 * TimeTolerance(t_after)) {
      if (++stalled_steps_ > 1000)
        throw SimulationError(t_after,
                              "the step size fell below the time resolution (a "
                              "singularity or a finite-time blow-up?)");
    } else {
      stalled_steps_ = 0;
    }
  }

  void CheckInterrupt(double t) {
    if (options_.interrupt != nullptr && *options_.interrupt != 0)
      throw InterruptedError(t, static_cast<int>(*options_.interrupt));
    if (recorder_) recorder_->FlushIfDue();
    if (options_.progress) options_.progress(t);
  }

  // ---- the right-hand side, shared by both solver families ----
  void Derivatives(double t, const double* x, double* xdot) {
    RunState& run = ev_.run();
    run.time = t;
    run.x = x;
    ev_.CalcOutputs();
    xdot[n_ - 1] = 0;  // the dummy state, when there is one
    ev_.CalcDerivatives(xdot);
  }
  void Roots(double t, const double* x, double* g) {
    RunState& run = ev_.run();
    run.time = t;
    run.x = x;
    ev_.CalcOutputs();
    ev_.CalcZeroCrossings(g);
  }

  // Exceptions must not cross CVODE's C frames: keep the first and report failure.
  template <class F>
  int Guarded(F&& f) {
    try {
      f();
      return 0;
    } catch (...) {
      if (!callback_error_) callback_error_ = std::current_exception();
      return -1;
    }
  }

  // ---- variable step: CVODE ----
  void RunVariableStep(double t) {
    SimulationSettings solver_settings = s_;
    if (max_step_ < kInfinity) solver_settings.max_step = max_step_;  // delays cap the step
    // The dummy state of a stateless diagram has no local error, so CVODE's steps would grow
    // without bound and could step over a pair of crossings between two root checks: there,
    // the output interval bounds the step.
    if (cd_.num_states == 0 && nz_ > 0 &&
        (solver_settings.max_step <= 0 || solver_settings.max_step > s_.output_interval))
      solver_settings.max_step = s_.output_interval;
    CvodeIntegrator cvode(
        n_, nz_, solver_settings,
        [this](double tt, const double* x, double* xdot) {
          return Guarded([&] { Derivatives(tt, x, xdot); });
        },
        [this](double tt, const double* x, double* g) {
          return Guarded([&] { Roots(tt, x, g); });
        });
    cvode.Reset(t, x_.data());
    const double tf = s_.stop_time;
    while (t < tf - TimeTolerance(tf) && !Finished()) {
      double t_event = NextEventTime(t);
      if (t_event <= t + TimeTolerance(t)) {  // an event due now (a block asked for it)
        ProcessEvent(t);
        cvode.Reset(t, x_.data());
        continue;
      }
      while (true) {
        double tret = t;
        int flag = cvode.Step(t_event, &tret);
        if (callback_error_) std::rethrow_exception(callback_error_);
        if (flag < 0)
          throw SimulationError(
              tret, "CVODE gave up with " + CvodeIntegrator::FlagName(flag) + Advice(flag));
        bool at_event = flag == CV_TSTOP_RETURN || tret >= t_event - TimeTolerance(t_event);
        if (at_event) tret = t_event;
        bool is_root = flag == CV_ROOT_RETURN;
        RecordInterpolated(tret, at_event || is_root,
                           [&](double tg, double* out) { cvode.Interpolate(tg, out); });
        if (callback_error_) std::rethrow_exception(callback_error_);
        std::copy(cvode.state(), cvode.state() + n_, x_.begin());
        CheckProgress(t, tret);
        // CVODE's own step limit counts steps per call, and one-step mode makes every call one
        // step: count them between output times here, as CVODE would in normal mode.
        if (++steps_since_output_ > kMaxStepsPerOutput)
          throw SimulationError(tret, "CVODE gave up with CV_TOO_MUCH_WORK: more than " +
                                          std::to_string(kMaxStepsPerOutput) +
                                          " steps without reaching the next output time (a "
                                          "stiff problem for this solver, or a blow-up?)");
        t = tret;
        if (is_root) {
          cvode.RootDirections(dirs_.data());
          ev_.run().time = t;
          ev_.run().x = x_.data();
          ev_.CalcOutputs();
          HandleRoots(t);
          ProcessEvent(t);
          cvode.Reset(t, x_.data());
          break;
        }
        if (at_event) {
          ProcessEvent(t);
          cvode.Reset(t, x_.data());
          break;
        }
        bool changed = ProcessStep(t);
        CheckInterrupt(t);
        if (Finished()) break;
        if (changed) {
          cvode.Reset(t, x_.data());
          break;
        }
      }
      CheckInterrupt(t);
    }
    stats_.steps = cvode.steps();
    stats_.rhs_evaluations = cvode.rhs_evaluations();
  }

  static std::string Advice(int flag) {
    switch (flag) {
      case CV_TOO_MUCH_WORK:
        return " (too many steps: the solution may blow up in finite time, or the problem is "
               "stiff for the chosen solver)";
      case CV_TOO_CLOSE:
        return " (start and stop times too close)";
      case CV_ERR_FAILURE:
      case CV_CONV_FAILURE:
        return " (the step size fell to the minimum: a singularity or a finite-time blow-up?)";
      case CV_RHSFUNC_FAIL:
      case CV_RTFUNC_FAIL:
        return " (the right-hand side failed)";
      default:
        return "";
    }
  }

  // ---- fixed step: RK4 and Euler ----
  void FixedStep(double t, const double* x, double h, double* out) {
    if (s_.solver == SolverKind::kEuler) {
      Derivatives(t, x, k1_.data());
      for (int i = 0; i < n_; ++i) out[i] = x[i] + h * k1_[i];
      return;
    }
    Derivatives(t, x, k1_.data());
    for (int i = 0; i < n_; ++i) stage_[i] = x[i] + 0.5 * h * k1_[i];
    Derivatives(t + 0.5 * h, stage_.data(), k2_.data());
    for (int i = 0; i < n_; ++i) stage_[i] = x[i] + 0.5 * h * k2_[i];
    Derivatives(t + 0.5 * h, stage_.data(), k3_.data());
    for (int i = 0; i < n_; ++i) stage_[i] = x[i] + h * k3_[i];
    Derivatives(t + h, stage_.data(), k4_.data());
    for (int i = 0; i < n_; ++i)
      out[i] = x[i] + h / 6.0 * (k1_[i] + 2 * k2_[i] + 2 * k3_[i] + k4_[i]);
  }

  int StageEvaluations() const { return s_.solver == SolverKind::kEuler ? 1 : 4; }

  // Signs of the zero-crossing functions at (t, x).
  void ZeroCrossingsAt(double t, const double* x, std::vector<double>& g) {
    if (nz_ == 0) return;
    Roots(t, x, g.data());
  }

  static bool Crossed(double before, double after) {
    return (before < 0 && after >= 0) || (before > 0 && after <= 0);
  }

  void RunFixedStep(double t) {
    k1_.assign(n_, 0);
    k2_.assign(n_, 0);
    k3_.assign(n_, 0);
    k4_.assign(n_, 0);
    stage_.assign(n_, 0);
    std::vector<double> x_new(n_), x_start(n_);
    const double h = s_.step, tf = s_.stop_time, t0 = s_.start_time;
    ZeroCrossingsAt(t, x_.data(), g_old_);
    while (t < tf - TimeTolerance(tf) && !Finished()) {
      double t_event = NextEventTime(t);
      if (t_event <= t + TimeTolerance(t)) {
        ProcessEvent(t);
        ZeroCrossingsAt(t, x_.data(), g_old_);
        continue;
      }
      // The next landing point: the fixed grid t0 + k*h, an event, or an output time.
      long k = static_cast<long>(std::floor((t - t0) / h + 1e-9)) + 1;
      double t_target = std::min(t0 + static_cast<double>(k) * h, t_event);
      if (GridLeft() && GridTime(next_grid_) > t + TimeTolerance(t))
        t_target = std::min(t_target, GridTime(next_grid_));
      bool is_event = std::abs(t_target - t_event) <= TimeTolerance(t_event);
      if (is_event) t_target = t_event;
      x_start = x_;
      FixedStep(t, x_start.data(), t_target - t, x_new.data());
      ++stats_.steps;
      stats_.rhs_evaluations += StageEvaluations();
      ZeroCrossingsAt(t_target, x_new.data(), g_new_);
      bool crossed = false;
      for (int i = 0; i < nz_; ++i) crossed = crossed || Crossed(g_old_[i], g_new_[i]);
      if (crossed) {
        // Bisect the step for the first crossing, re-stepping from its start.
        double lo = 0, hi = t_target - t;
        std::vector<double> g_mid(nz_), x_mid(n_);
        while (hi - lo > ZeroCrossingResolution(t) / 10) {
          double mid = 0.5 * (lo + hi);
          FixedStep(t, x_start.data(), mid, x_mid.data());
          stats_.rhs_evaluations += StageEvaluations();
          ZeroCrossingsAt(t + mid, x_mid.data(), g_mid);
          bool any = false;
          for (int i = 0; i < nz_; ++i) any = any || Crossed(g_old_[i], g_mid[i]);
          if (any) {
            hi = mid;
          } else {
            lo = mid;
          }
        }
        double t_root = t + hi;
        FixedStep(t, x_start.data(), hi, x_.data());
        ZeroCrossingsAt(t_root, x_.data(), g_new_);
        for (int i = 0; i < nz_; ++i)
          dirs_[i] = Crossed(g_old_[i], g_new_[i]) ? (g_new_[i] > g_old_[i] ? 1 : -1) : 0;
        RecordInterpolated(t_root, true, [&](double tg, double* out) {
          FixedStep(t, x_start.data(), tg - t, out);
        });
        t = t_root;
        ev_.run().time = t;
        ev_.run().x = x_.data();
        ev_.CalcOutputs();
        HandleRoots(t);
        ProcessEvent(t);
      } else {
        x_ = x_new;
        CheckProgress(t, t_target);
        t = t_target;
        if (is_event) {
          ProcessEvent(t);
        } else {
          ProcessStep(t);
        }
      }
      ZeroCrossingsAt(t, x_.data(), g_old_);
      CheckInterrupt(t);
    }
  }

  void Finish(std::chrono::steady_clock::time_point wall_start) {
    stats_.final_time = stats_.stopped_by_block ? stop_time_ : ev_.run().time;
    stats_.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    if (recorder_) recorder_->Flush();
  }

  CompiledDiagram& cd_;
  SimulationSettings s_;
  RunOptions options_;
  Evaluator ev_;
  std::unique_ptr<Recorder> recorder_;
  SimulationStats stats_;
  int n_ = 1, nz_ = 0;
  std::vector<double> x_, xtmp_, g_old_, g_new_;
  std::vector<int> dirs_;
  std::vector<long> next_hit_;
  std::vector<double> k1_, k2_, k3_, k4_, stage_;
  long next_grid_ = 0, last_grid_ = 0;
  double max_step_ = kInfinity;
  double stop_time_ = 0;
  double last_crossing_ = -kInfinity;
  int consecutive_crossings_ = 0;
  int stalled_steps_ = 0;
  static constexpr long kMaxStepsPerOutput = 100000;  // CVodeSetMaxNumSteps in normal mode
  long steps_since_output_ = 0;
  std::exception_ptr callback_error_;
};

Simulator::Simulator(CompiledDiagram& cd, RunOptions options)
    : impl_(std::make_unique<Impl>(cd, std::move(options))) {}
Simulator::~Simulator() = default;
SimulationStats Simulator::Run() { return impl_->Run(); }
const std::vector<std::string>& Simulator::output_files() const { return impl_->output_files(); }

}  // namespace wiresim
