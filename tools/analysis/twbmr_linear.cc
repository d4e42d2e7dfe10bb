#include "tools/analysis/twbmr_linear.h"

namespace wiresim::analysis {

double TwbmrBeta(const TwbmrParams& p) { return 2 * p.Mw + 2 * p.Iw / (p.r * p.r) + p.Mp; }

double TwbmrAlpha(const TwbmrParams& p) {
  return p.Ip * TwbmrBeta(p) + 2 * p.Mp * p.l * p.l * (p.Mw + p.Iw / (p.r * p.r));
}

TwbmrLinear TwbmrLinearModel(const TwbmrParams& p) {
  const double alpha = TwbmrAlpha(p);
  const double beta = TwbmrBeta(p);
  const double Mpl = p.Mp * p.l;
  const double J = p.Ip + p.Mp * p.l * p.l;  // body inertia about the axle, 1/gamma
  TwbmrLinear m;
  m.A.setZero();
  m.A(0, 1) = 1;
  m.A(1, 1) = 2 * p.km * p.ke * (Mpl * p.r - J) / (p.R * p.r * p.r * alpha);
  m.A(1, 2) = p.Mp * p.Mp * p.g * p.l * p.l / alpha;
  m.A(2, 3) = 1;
  m.A(3, 1) = 2 * p.km * p.ke * (p.r * beta - Mpl) / (p.R * p.r * p.r * alpha);
  m.A(3, 2) = Mpl * p.g * beta / alpha;
  m.B << 0, 2 * p.km * (J - Mpl * p.r) / (p.R * p.r * alpha), 0,
      2 * p.km * (Mpl - p.r * beta) / (p.R * p.r * alpha);
  m.C << 1, 0, 0, 0, 0, 0, 1, 0;
  m.D.setZero();
  return m;
}

}  // namespace wiresim::analysis
