#include "engine/fixed_stepper.h"

#include <algorithm>
#include <cmath>

namespace wiresim {

FixedStepper::FixedStepper(const SimulationSettings& s, int num_states, Rhs rhs)
    : rhs_(std::move(rhs)),
      euler_(s.solver == SolverKind::kEuler),
      n_(num_states),
      t0_(s.start_time),
      h_(s.step) {
  for (auto* v : {&x_begin_, &x_end_, &k1_, &k2_, &k3_, &k4_, &stage_}) v->assign(n_, 0.0);
}

void FixedStepper::Reset(double t, const double* x) {
  t_begin_ = t_end_ = t;
  std::copy(x, x + n_, x_end_.begin());
  std::copy(x, x + n_, x_begin_.begin());
}

double FixedStepper::Step(double t_stop) {
  const double t = t_end_;
  // The next point of the grid t0 + k*h (never accumulated), or t_stop if that is sooner.
  const long k = static_cast<long>(std::floor((t - t0_) / h_ + 1e-9)) + 1;
  double target = std::min(t0_ + static_cast<double>(k) * h_, t_stop);
  if (std::abs(target - t_stop) <= TimeTolerance(t_stop)) target = t_stop;
  x_begin_ = x_end_;
  Advance(t, x_begin_.data(), target - t, x_end_.data());
  ++steps_;
  t_begin_ = t;
  t_end_ = target;
  return target;
}

void FixedStepper::StateAt(double t, double* out) {
  if (t >= t_end_) {
    std::copy(x_end_.begin(), x_end_.end(), out);
  } else if (t <= t_begin_) {
    std::copy(x_begin_.begin(), x_begin_.end(), out);
  } else {
    Advance(t_begin_, x_begin_.data(), t - t_begin_, out);
  }
}

void FixedStepper::Advance(double t, const double* x, double h, double* out) {
  rhs_(t, x, k1_.data());
  ++rhs_evaluations_;
  if (euler_) {
    for (int i = 0; i < n_; ++i) out[i] = x[i] + h * k1_[i];
    return;
  }
  for (int i = 0; i < n_; ++i) stage_[i] = x[i] + 0.5 * h * k1_[i];
  rhs_(t + 0.5 * h, stage_.data(), k2_.data());
  for (int i = 0; i < n_; ++i) stage_[i] = x[i] + 0.5 * h * k2_[i];
  rhs_(t + 0.5 * h, stage_.data(), k3_.data());
  for (int i = 0; i < n_; ++i) stage_[i] = x[i] + h * k3_[i];
  rhs_(t + h, stage_.data(), k4_.data());
  rhs_evaluations_ += 3;
  for (int i = 0; i < n_; ++i)
    out[i] = x[i] + h / 6.0 * (k1_[i] + 2 * k2_[i] + 2 * k3_[i] + k4_[i]);
}

}  // namespace wiresim
