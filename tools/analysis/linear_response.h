// Time responses of linear systems, computed exactly at sample points (no ODE solver): used to
// judge a controller design (settling time, peak input) without the simulation engine.
#pragma once

#include <Eigen/Dense>

namespace wiresim::analysis {

struct FreeResponse {
  Eigen::VectorXd t;  // sample times 0, dt, 2 dt, ..., t_end
  Eigen::MatrixXd x;  // one column per sample time, one row per state
};

// x(t) = exp(A t) x0 for x' = A x, sampled every dt up to t_end (inclusive, rounded to whole
// steps). The one-step propagator exp(A dt) is computed once (Pade, scaling and squaring), so the
// samples carry no truncation error, only the rounding of repeated multiplication.
// Throws std::invalid_argument for dt <= 0, t_end < 0 or mismatched sizes.
FreeResponse SimulateFree(const Eigen::MatrixXd& A, const Eigen::VectorXd& x0, double dt,
                          double t_end);

// The last sample time at which |y - final| > band (the settling time: y stays within band of
// final from then on), 0 when it never leaves the band, and +infinity when the last sample
// itself is outside the band (not settled within the horizon).
double SettlingTime(const Eigen::VectorXd& t, const Eigen::VectorXd& y, double final, double band);

}  // namespace wiresim::analysis
