#include "tools/analysis/pid_lqr.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "tools/analysis/linear_response.h"
#include "tools/analysis/linear_systems.h"

namespace wiresim::analysis {

PidGains PaperTable1Gains() {
  PidGains g;
  g.Kpx = 300;
  g.Kix = 50;
  g.Kdx = 20;
  g.Kp_theta = 85.1;
  g.Ki_theta = 30.25;
  g.Kd_theta = 10.17;
  return g;
}

AugmentedPlant AugmentWithPositionIntegral(const TwbmrLinear& plant) {
  AugmentedPlant aug;
  aug.A = Eigen::MatrixXd::Zero(5, 5);
  aug.A.topLeftCorner(4, 4) = plant.A;
  aug.A(4, 0) = 1;  // xi' = x - x_d
  aug.B = Eigen::MatrixXd::Zero(5, 1);
  aug.B.topRows(4) = plant.B;
  return aug;
}

PidGains PidGainsFromStateFeedback(const Eigen::RowVectorXd& K) {
  if (K.size() != 5) throw std::invalid_argument("PidGainsFromStateFeedback: K must be 1 x 5");
  PidGains g;
  g.Kpx = K(0);
  g.Kdx = K(1);
  g.Kp_theta = K(2);
  g.Kd_theta = K(3);
  g.Kix = K(4);
  g.Ki_theta = 0;  // not controllable, see pid_lqr.h
  return g;
}

PidGains Negated(const PidGains& g) {
  PidGains n;
  n.Kpx = -g.Kpx;
  n.Kix = -g.Kix;
  n.Kdx = -g.Kdx;
  n.Kp_theta = -g.Kp_theta;
  n.Ki_theta = -g.Ki_theta;
  n.Kd_theta = -g.Kd_theta;
  return n;
}

Eigen::MatrixXd ParallelPidClosedLoop(const TwbmrLinear& plant, const PidGains& g) {
  const Eigen::RowVector4d F(g.Kpx, g.Kdx, g.Kp_theta, g.Kd_theta);
  Eigen::MatrixXd Acl = Eigen::MatrixXd::Zero(5, 5);
  Acl.topLeftCorner(4, 4) = plant.A - plant.B * F;
  Acl.topRightCorner(4, 1) = -plant.B;
  Acl(4, 0) = g.Kix;
  Acl(4, 2) = g.Ki_theta;
  return Acl;
}

Eigen::VectorXcd ParallelPidClosedLoopPoles(const TwbmrLinear& plant, const PidGains& gains) {
  return Poles(ParallelPidClosedLoop(plant, gains));
}

Eigen::VectorXd ParallelPidCharacteristicPolynomial(const TwbmrLinear& plant, const PidGains& g) {
  const Eigen::MatrixXd A = plant.A, B = plant.B, C = plant.C, D = plant.D;
  const TransferFunction gx = SsToTf(A, B, C, D, 0, 0);
  const TransferFunction ga = SsToTf(A, B, C, D, 1, 0);
  // Everything in degree 5, descending: index k holds the coefficient of s^(5-k).
  auto padded = [](const Eigen::VectorXd& p) {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(6);
    out.tail(p.size()) = p;
    return out;
  };
  auto times = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    Eigen::VectorXd c = Eigen::VectorXd::Zero(a.size() + b.size() - 1);
    for (Eigen::Index i = 0; i < a.size(); ++i) c.segment(i, b.size()) += a(i) * b;
    return c;
  };
  Eigen::VectorXd s_den = Eigen::VectorXd::Zero(6);
  s_den.head(5) = gx.den;  // s * den
  const Eigen::Vector3d pid_x(g.Kdx, g.Kpx, g.Kix), pid_a(g.Kd_theta, g.Kp_theta, g.Ki_theta);
  return s_den + padded(times(pid_x, gx.num)) + padded(times(pid_a, ga.num));
}

// Why these weights (R = 1 V^-2; only Q/R matters):
// - q_x = 200 sets the position bandwidth. At the step the error jumps and so does the voltage,
//   by |Kpx| ~ sqrt(q_x / r) = 14 V per metre: the peak input, moderate for this plant.
// - q_xdot = 300 damps the position mode: its poles go from zeta 0.71 (q_xdot = 0) to
//   -0.89 +- 0.38i (zeta 0.92); overshoot 1.5 %, 2 % settling in 4.8 s.
// - q_theta = 100, q_thetadot = 1 barely matter: keeping the body up already needs
//   Kp_theta > 171.94 / 0.2456 = 700 V/rad, and the LQR puts it near 1600 whatever theta's weight.
// - q_xi = 0.01 keeps the integral gentle (Kix = -sqrt(q_xi / r) = -0.1, pole -0.007). The plant
//   is type 1 already (free integrator from xdot to x), so a step needs no integral action; and
//   because xi returns to 0 at equilibrium, the integral of e_x over a step is zero: every bit of
//   integral speed is paid in overshoot. q_xi = 10 puts the integral pole at -0.2 but gives 25-45 %
//   overshoot and settling beyond 15 s; q_xi = 30 with q_x = 100, q_xdot = 0 settles in 8.2 s but
//   overshoots 38 %. The integral here only removes offsets from constant disturbances, slowly.
LqrDesignOptions DefaultPidLqrOptions() { return LqrDesignOptions{}; }

PidLqrDesign DesignPidLqr(const TwbmrLinear& plant, const Eigen::MatrixXd& Q,
                          const Eigen::MatrixXd& R, double step_m, double horizon_s, double dt_s) {
  PidLqrDesign d;
  d.plant = AugmentWithPositionIntegral(plant);
  d.Q = Q;
  d.R = R;
  d.lqr = Lqr(d.plant.A, d.plant.B, Q, R);
  d.gains = PidGainsFromStateFeedback(d.lqr.K.row(0));
  d.pid_poles = ParallelPidClosedLoopPoles(plant, d.gains);
  d.max_pole_mismatch = PoleSetDistance(d.pid_poles, d.lqr.closed_loop_poles);

  // Step of x_d from rest: in error coordinates the loop starts at z = [-step, 0, 0, 0, 0].
  const Eigen::MatrixXd Acl = d.plant.A - d.plant.B * d.lqr.K;
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(5);
  z0(0) = -step_m;
  const FreeResponse resp = SimulateFree(Acl, z0, dt_s, horizon_s);
  const Eigen::VectorXd e_x = resp.x.row(0).transpose();
  const Eigen::VectorXd u = -(d.lqr.K * resp.x).transpose();
  const double sign = step_m < 0 ? -1.0 : 1.0;  // metrics along the direction of the step
  d.step.settling_time_s = SettlingTime(resp.t, e_x, 0.0, 0.02 * std::abs(step_m));
  d.step.overshoot_m = std::max(0.0, (sign * e_x).maxCoeff());
  d.step.undershoot_m = std::max(0.0, -(sign * e_x).minCoeff() - std::abs(step_m));
  d.step.peak_voltage = u.cwiseAbs().maxCoeff();
  d.step.peak_theta_rad = resp.x.row(2).cwiseAbs().maxCoeff();
  return d;
}

PidLqrDesign DesignPidLqr(const LqrDesignOptions& o) {
  const Eigen::MatrixXd Q = o.q_diag.asDiagonal();
  const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, o.r);
  return DesignPidLqr(TwbmrLinearModel(o.params), Q, R, o.step_m, o.horizon_s, o.dt_s);
}

namespace {

std::string Num(double v) {
  char buf[32];
  // 17 significant digits: every printed number reads back as the same double, so the design
  // can be checked against another tool to the last bit.
  std::snprintf(buf, sizeof buf, "%.17g", v == 0.0 ? 0.0 : v);  // no "-0"
  return buf;
}

std::string FlowList(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Num(v(i));
  return s + "]";
}

void WritePoles(std::ostringstream& os, const std::string& indent, const Eigen::VectorXcd& p) {
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    os << indent << "- {re: " << Num(p(i).real()) << ", im: " << Num(p(i).imag()) << "}\n";
  }
}

void WriteGains(std::ostringstream& os, const std::string& indent, const PidGains& g) {
  os << indent << "Kpx: " << Num(g.Kpx) << "\n"
     << indent << "Kix: " << Num(g.Kix) << "\n"
     << indent << "Kdx: " << Num(g.Kdx) << "\n"
     << indent << "Kp_theta: " << Num(g.Kp_theta) << "\n"
     << indent << "Ki_theta: " << Num(g.Ki_theta) << "\n"
     << indent << "Kd_theta: " << Num(g.Kd_theta) << "\n";
}

}  // namespace

std::string LqrReportYaml(const LqrDesignOptions& o) {
  const PidLqrDesign d = DesignPidLqr(o);
  const TwbmrLinear plant = TwbmrLinearModel(o.params);
  std::ostringstream os;
  os << "# PID-LQR design for the linearised TWBMR (paper section 4).\n"
     << "# u = -K z, z = [x - x_d, xdot, theta, thetadot, integral of (x - x_d)];\n"
     << "# equivalently u = -D_x(s) e_x - D_a(s) e_theta, D(s) = Kd s + Kp + Ki/s.\n"
     << "plant:\n"
     << "  state: [x, xdot, theta, thetadot]\n"
     << "  A:\n";
  for (int i = 0; i < 4; ++i) os << "    - " << FlowList(plant.A.row(i).transpose()) << "\n";
  os << "  B: " << FlowList(plant.B) << "\n"
     << "  open_loop_poles:\n";
  WritePoles(os, "    ", Poles(plant.A));
  os << "weights:\n"
     << "  state: [x - x_d, xdot, theta, thetadot, integral of (x - x_d)]\n"
     << "  Q_diagonal: " << FlowList(o.q_diag) << "\n"
     << "  R: " << Num(o.r) << "\n"
     << "K: " << FlowList(d.lqr.K.row(0).transpose()) << "\n"
     << "# the stabilizing solution of A'P + PA - P B R^-1 B' P + Q = 0 (K = R^-1 B' P)\n"
     << "P:\n";
  for (Eigen::Index i = 0; i < d.lqr.P.rows(); ++i) {
    os << "  - " << FlowList(d.lqr.P.row(i).transpose()) << "\n";
  }
  os << "pid:\n";
  WriteGains(os, "  ", d.gains);
  os << "closed_loop_poles:\n";
  WritePoles(os, "  ", d.lqr.closed_loop_poles);
  os << "parallel_pid_pole_mismatch: " << Num(d.max_pole_mismatch) << "\n"
     << "step:\n"
     << "  x_d: " << Num(o.step_m) << "\n"
     << "  settling_time_2pct_s: " << Num(d.step.settling_time_s) << "\n"
     << "  overshoot_m: " << Num(d.step.overshoot_m) << "\n"
     << "  undershoot_m: " << Num(d.step.undershoot_m) << "\n"
     << "  peak_voltage_V: " << Num(d.step.peak_voltage) << "\n"
     << "  peak_theta_rad: " << Num(d.step.peak_theta_rad) << "\n"
     << "paper_table1:\n"
     << "  pid:\n";
  WriteGains(os, "    ", PaperTable1Gains());
  const Eigen::VectorXcd eq36 = ParallelPidClosedLoopPoles(plant, PaperTable1Gains());
  const Eigen::VectorXcd reversed = ParallelPidClosedLoopPoles(plant, Negated(PaperTable1Gains()));
  os << "  # u = -D_x(s) (x - x_d) - D_a(s) (theta - theta_d), as (36) is printed\n"
     << "  closed_loop_poles:\n";
  WritePoles(os, "    ", eq36);
  os << "  # the same with the error taken as reference minus measurement\n"
     << "  closed_loop_poles_reversed_error:\n";
  WritePoles(os, "    ", reversed);
  os << "  stable: " << (IsHurwitz(eq36) || IsHurwitz(reversed) ? "true" : "false") << "\n";
  return os.str();
}

}  // namespace wiresim::analysis
