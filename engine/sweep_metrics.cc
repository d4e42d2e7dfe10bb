#include "engine/sweep_metrics.h"

#include <cmath>

namespace wiresim {

namespace {

template <class F>
double Trapezoid(std::span<const double> t, std::span<const double> y, F f) {
  double sum = 0;
  for (size_t i = 0; i + 1 < t.size(); ++i)
    sum += 0.5 * (t[i + 1] - t[i]) * (f(y[i]) + f(y[i + 1]));
  return sum;
}

std::optional<double> At(std::span<const double> t, std::span<const double> y, double when) {
  if (!(when >= t.front() && when <= t.back())) return std::nullopt;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] == when) return y[i];
    if (t[i] > when) return y[i - 1] + (y[i] - y[i - 1]) * (when - t[i - 1]) / (t[i] - t[i - 1]);
  }
  return std::nullopt;
}

// The earliest recorded time from which every recorded value stays within the band.
std::optional<double> SettlingTime(std::span<const double> t, std::span<const double> y,
                                   double target, double band) {
  const double width = target == 0 ? band : band * std::abs(target);
  size_t first = t.size();
  for (size_t i = t.size(); i-- > 0;) {
    if (!(std::abs(y[i] - target) <= width)) break;
    first = i;
  }
  if (first == t.size()) return std::nullopt;
  return t[first];
}

// The first recorded interval in which y - level changes sign or reaches 0, interpolated.
std::optional<double> CrossingTime(std::span<const double> t, std::span<const double> y,
                                   double level) {
  if (y[0] == level) return t[0];
  for (size_t i = 0; i + 1 < t.size(); ++i) {
    const double d0 = y[i] - level, d1 = y[i + 1] - level;
    if (d1 == 0) return t[i + 1];
    if ((d0 < 0 && d1 > 0) || (d0 > 0 && d1 < 0))
      return t[i] + (t[i + 1] - t[i]) * (level - y[i]) / (y[i + 1] - y[i]);
  }
  return std::nullopt;
}

}  // namespace

std::optional<double> ComputeMetric(MetricFunction f, std::span<const double> t,
                                    std::span<const double> y, std::span<const double> args) {
  if (t.empty()) return std::nullopt;
  const size_t n = y.size();
  switch (f) {
    case MetricFunction::kFinal:
      return y[n - 1];
    case MetricFunction::kInitial:
      return y[0];
    case MetricFunction::kMin: {
      double m = y[0];
      for (double v : y) m = std::min(m, v);
      return m;
    }
    case MetricFunction::kMax: {
      double m = y[0];
      for (double v : y) m = std::max(m, v);
      return m;
    }
    case MetricFunction::kMaxAbs: {
      double m = 0;
      for (double v : y) m = std::max(m, std::abs(v));
      return m;
    }
    case MetricFunction::kMean: {
      double s = 0;
      for (double v : y) s += v;
      return s / static_cast<double>(n);
    }
    case MetricFunction::kRms: {
      double s = 0;
      for (double v : y) s += v * v;
      return std::sqrt(s / static_cast<double>(n));
    }
    case MetricFunction::kIntegral:
      return Trapezoid(t, y, [](double v) { return v; });
    case MetricFunction::kIntegralAbs:
      return Trapezoid(t, y, [](double v) { return std::abs(v); });
    case MetricFunction::kIntegralSquare:
      return Trapezoid(t, y, [](double v) { return v * v; });
    case MetricFunction::kAt:
      return At(t, y, args[0]);
    case MetricFunction::kSettlingTime:
      return SettlingTime(t, y, args[0], args[1]);
    case MetricFunction::kCrossingTime:
      return CrossingTime(t, y, args[0]);
  }
  return std::nullopt;
}

}  // namespace wiresim
