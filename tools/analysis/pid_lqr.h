// The PID-LQR design of the paper's section 4 for the linearised TWBMR, and the check of the
// paper's own Table 1 gains (twbmr-model.md, "The paper's controllers, as checked").
//
// Convention (the paper's (36)): u = -D_x(s) e_x - D_a(s) e_theta, with e_x = x - x_d,
// e_theta = theta - theta_d (theta_d = 0, upright) and D(s) = Kd s + Kp + Ki/s.
//
// The LQR works on the augmented error state z = [e_x, xdot, theta, thetadot, xi], xi' = e_x
// (the integral of the position error). A's first column is zero (nothing depends on absolute
// position), so for a constant x_d the error state obeys z' = Aaug z + Baug u exactly, and
// u = -K z reads term by term as
//   u = -(K1 e_x + K2 xdot + K5 xi) - (K3 e_theta + K4 thetadot)
//     = -(Kpx e_x + Kdx d(e_x)/dt + Kix int e_x) - (Kp_theta e_theta + Kd_theta d(e_theta)/dt)
// since d(e_x)/dt = xdot for constant x_d. Hence Kpx = K1, Kdx = K2, Kp_theta = K3,
// Kd_theta = K4, Kix = K5 and Ki_theta = 0. (Differentiating the measurement rather than the
// error avoids the derivative kick at a step of x_d; the poles are the same either way.)
//
// Ki_theta is not an LQR output because the integral of theta is not controllable: eliminating u
// between the xdot and thetadot rows of (3) gives
//   b4 xdd - b2 thdd = (b4 a22 - b2 a42) xdot + (b4 a23 - b2 a43) theta,
// so int theta = [b4 xdot - b2 thetadot - (b4 a22 - b2 a42) x] / (b4 a23 - b2 a43) + constant:
// a fixed combination of the other states whatever u does. That is the paper's "six unknowns and
// five equations"; Ki_theta is a free choice, 0 here.
#pragma once

#include <string>

#include <Eigen/Dense>

#include "tools/analysis/riccati.h"
#include "tools/analysis/twbmr_linear.h"

namespace wiresim::analysis {

struct PidGains {
  double Kpx = 0, Kix = 0, Kdx = 0;                 // position loop D_x(s)
  double Kp_theta = 0, Ki_theta = 0, Kd_theta = 0;  // angle loop D_a(s)
};

// Table 1 of the paper, PID-LQR column.
PidGains PaperTable1Gains();

// All six gains negated: the same controller with the errors taken as reference minus
// measurement (e_x = x_d - x), the other common reading of (36).
PidGains Negated(const PidGains& g);

// Aaug = [A 0; e1' 0], Baug = [B; 0]: the plant with the integral of the position error appended.
struct AugmentedPlant {
  Eigen::MatrixXd A;  // 5 x 5
  Eigen::MatrixXd B;  // 5 x 1
};
AugmentedPlant AugmentWithPositionIntegral(const TwbmrLinear& plant);

// The mapping above; K is 1 x 5 in the order of z.
PidGains PidGainsFromStateFeedback(const Eigen::RowVectorXd& K);

// The plant under the parallel PID, built from A, B and the gains alone (no LQR K involved).
// The two integral terms feed the same input, so one integrator w = Kix int e_x +
// Ki_theta int e_theta realises both (the minimal realisation; two separate integrators would
// add an uncontrollable eigenvalue at 0, see the note above). State [x, xdot, theta, thetadot, w]
// with x_d = theta_d = 0:
//   [x..]' = (A - B F) [x..] - B w,  F = [Kpx, Kdx, Kp_theta, Kd_theta],
//   w'     = Kix x + Ki_theta theta.
Eigen::MatrixXd ParallelPidClosedLoop(const TwbmrLinear& plant, const PidGains& gains);

// Its eigenvalues, sorted as Poles().
Eigen::VectorXcd ParallelPidClosedLoopPoles(const TwbmrLinear& plant, const PidGains& gains);

// The same loop's characteristic polynomial through the transfer functions, the paper's (41)-(43):
//   s den(s) + (Kd_theta s^2 + Kp_theta s + Ki_theta) N_theta(s)
//            + (Kdx s^2 + Kpx s + Kix) N_x(s),
// with G_x = N_x/den and G_a = N_theta/den from SsToTf (degree 5, monic). A third, independent
// route to the same poles.
Eigen::VectorXd ParallelPidCharacteristicPolynomial(const TwbmrLinear& plant,
                                                    const PidGains& gains);

// The inputs of a design. The defaults are the chosen design (the same as DefaultPidLqrOptions();
// the reasoning is next to it in pid_lqr.cc): Q = diag(200, 300, 100, 1, 0.01), R = 1.
struct LqrDesignOptions {
  TwbmrParams params;
  // Diagonal of Q, in the order of z: [x - x_d (m), xdot (m/s), theta (rad), thetadot (rad/s),
  // integral of x - x_d (m s)].
  Eigen::Matrix<double, 5, 1> q_diag =
      (Eigen::Matrix<double, 5, 1>() << 200, 300, 100, 1, 0.01).finished();
  double r = 1;  // weight on Va^2 (V^-2)
  // The step used to judge the design: x_d jumps by step_m at t = 0, from rest upright.
  double step_m = 1.0;
  double horizon_s = 20.0;
  double dt_s = 1e-3;
};
LqrDesignOptions DefaultPidLqrOptions();

struct StepMetrics {
  double settling_time_s = 0;  // x within 2 % of the step for good
  double overshoot_m = 0;      // max of x - x_d beyond the target (>= 0)
  double undershoot_m = 0;     // max excursion of x away from the target at the start (>= 0):
                               // the robot must roll back to tip itself forward
  double peak_voltage = 0;     // max |Va|
  double peak_theta_rad = 0;   // max |theta|
};

struct PidLqrDesign {
  AugmentedPlant plant;
  Eigen::MatrixXd Q, R;
  LqrResult lqr;                 // K, P and eig(Aaug - Baug K)
  PidGains gains;                // K read as parallel PID gains
  Eigen::VectorXcd pid_poles;    // eig(ParallelPidClosedLoop(gains)): must equal lqr's poles
  double max_pole_mismatch = 0;  // max |pid_poles - lqr.closed_loop_poles| (sorted pairing)
  StepMetrics step;              // linear closed loop, step of options.step_m
};

// Q (5 x 5) and R (1 x 1) given in full. Throws as SolveCare does.
PidLqrDesign DesignPidLqr(const TwbmrLinear& plant, const Eigen::MatrixXd& Q,
                          const Eigen::MatrixXd& R, double step_m = 1.0, double horizon_s = 20.0,
                          double dt_s = 1e-3);
PidLqrDesign DesignPidLqr(const LqrDesignOptions& options);

// The design as YAML, for `wiresim lqr`, numbers to 17 digits: plant, weights, K, P, the PID gains
// under the names Kpx, Kix, Kdx, Kp_theta, Ki_theta, Kd_theta, closed-loop poles, step metrics, and
// the Table 1 gains' poles in both sign readings of (36), for comparison. Throws as SolveCare does.
std::string LqrReportYaml(const LqrDesignOptions& options = DefaultPidLqrOptions());

}  // namespace wiresim::analysis
