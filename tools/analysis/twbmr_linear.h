// The linearised two-wheeled balancing mobile robot: equation (3) of the paper, from its
// physical parameters (docs: docs/twbmr-model.md, "Linearization").
#pragma once

#include <Eigen/Dense>

namespace wiresim::analysis {

// Ooi's (UWA, 2003) parameter set, which reproduces the paper's transfer functions (39).
struct TwbmrParams {
  double Mp = 1.13;      // body mass, kg
  double Mw = 0.03;      // wheel mass, kg
  double Ip = 0.0041;    // body inertia, kg m^2
  double Iw = 0.000039;  // wheel inertia, kg m^2
  double l = 0.07;       // axle to the body's centre of gravity, m
  double r = 0.051;      // wheel radius, m
  double km = 0.006123;  // motor torque constant, N m / A
  double ke = 0.006087;  // back-EMF constant, V s / rad
  double R = 3;          // motor resistance, ohm
  double g = 9.8;        // gravity, m / s^2
};

// beta = 2 Mw + 2 Iw / r^2 + Mp (the paper's 1/delta) and
// alpha = Ip beta + 2 Mp l^2 (Mw + Iw / r^2).
double TwbmrBeta(const TwbmrParams& p);
double TwbmrAlpha(const TwbmrParams& p);

// State [x, xdot, theta, thetadot] (theta the tilt from upright), input Va, outputs [x, theta].
struct TwbmrLinear {
  Eigen::Matrix4d A;
  Eigen::Vector4d B;
  Eigen::Matrix<double, 2, 4> C;  // rows: x, theta
  Eigen::Vector2d D;              // zero
};

// Equation (3) about the upright equilibrium, with the misprinted entry corrected:
//   A(4,2) = 2 km ke (r beta - Mp l) / (R r^2 alpha).
// The paper prints 2 km ke (R beta - Mp l) / (R r alpha). Solving the coupled pair of
// twbmr-model.md for thdd gives thdd = [Mp l (x row) + beta (theta row)] / alpha, whose xdot term
// is (2 ke km / R) (beta / r - Mp l / r^2) = 2 km ke (r beta - Mp l) / (R r^2 alpha): r beta in
// the numerator and r^2 in the denominator. This is the value -0.02931862 of twbmr-model.md and
// what reproduces the s coefficient -1.3463517 of (39)'s denominator. The other seven entries are
// as printed (and agree with the same derivation).
TwbmrLinear TwbmrLinearModel(const TwbmrParams& p = {});

}  // namespace wiresim::analysis
