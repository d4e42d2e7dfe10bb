#include "engine/colored_jacobian.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace wiresim {
namespace {

ColumnGroups OneColumnPerGroup(int n) {
  ColumnGroups g;
  g.start.resize(static_cast<size_t>(n) + 1);
  std::iota(g.start.begin(), g.start.end(), 0);
  g.columns.resize(static_cast<size_t>(n));
  std::iota(g.columns.begin(), g.columns.end(), 0);
  return g;
}

// The transpose of the pattern: the columns of row i are cols[start[i] .. start[i + 1]).
struct RowIndex {
  std::vector<int> start, cols;
};

RowIndex Rows(const JacobianPattern& p) {
  RowIndex r;
  r.start.assign(static_cast<size_t>(p.n) + 1, 0);
  for (int i : p.rows) ++r.start[static_cast<size_t>(i) + 1];
  for (int i = 0; i < p.n; ++i)
    r.start[static_cast<size_t>(i) + 1] += r.start[static_cast<size_t>(i)];
  r.cols.resize(p.rows.size());
  std::vector<int> next(r.start.begin(), r.start.end() - 1);
  for (int j = 0; j < p.n; ++j)
    for (int k = p.col_start[static_cast<size_t>(j)]; k < p.col_start[static_cast<size_t>(j) + 1];
         ++k)
      r.cols[static_cast<size_t>(next[static_cast<size_t>(p.rows[static_cast<size_t>(k)])]++)] = j;
  return r;
}

}  // namespace

ColumnGroups GroupColumns(const JacobianPattern& p) {
  const RowIndex rows = Rows(p);
  const long limit = 50 * p.nnz() + 100'000'000L;
  long work = 0;
  std::vector<int> color(static_cast<size_t>(p.n), -1);
  std::vector<int> taken_by(static_cast<size_t>(p.n) + 1, -1);  // color -> last column marking it
  int colors = 0;
  for (int j = 0; j < p.n; ++j) {
    for (int k = p.col_start[static_cast<size_t>(j)]; k < p.col_start[static_cast<size_t>(j) + 1];
         ++k) {
      const int i = p.rows[static_cast<size_t>(k)];
      const int b = rows.start[static_cast<size_t>(i)], e = rows.start[static_cast<size_t>(i) + 1];
      work += e - b;
      if (work > limit) return OneColumnPerGroup(p.n);
      for (int q = b; q < e; ++q) {
        const int c = color[static_cast<size_t>(rows.cols[static_cast<size_t>(q)])];
        if (c >= 0) taken_by[static_cast<size_t>(c)] = j;
      }
    }
    int c = 0;
    while (taken_by[static_cast<size_t>(c)] == j) ++c;
    color[static_cast<size_t>(j)] = c;
    colors = std::max(colors, c + 1);
  }
  ColumnGroups g;
  g.start.assign(static_cast<size_t>(colors) + 1, 0);
  for (int c : color) ++g.start[static_cast<size_t>(c) + 1];
  for (int c = 0; c < colors; ++c)
    g.start[static_cast<size_t>(c) + 1] += g.start[static_cast<size_t>(c)];
  g.columns.resize(static_cast<size_t>(p.n));
  std::vector<int> next(g.start.begin(), g.start.end() - 1);
  for (int j = 0; j < p.n; ++j)
    g.columns[static_cast<size_t>(next[static_cast<size_t>(color[static_cast<size_t>(j)])]++)] = j;
  return g;
}

ColoredJacobian::ColoredJacobian(std::shared_ptr<const JacobianPattern> p)
    : pattern_(std::move(p)), groups_(GroupColumns(*pattern_)) {
  const size_t n = static_cast<size_t>(pattern_->n);
  y_.resize(n);
  f_.resize(n);
  inc_.resize(n);
}

int ColoredJacobian::Compute(Rhs f, void* user, double t, const double* y, const double* fy,
                             const double* ewt, double h, double* values) {
  const JacobianPattern& p = *pattern_;
  const double u = std::numeric_limits<double>::epsilon();
  double sum = 0;
  for (int i = 0; i < p.n; ++i) sum += (fy[i] * ewt[i]) * (fy[i] * ewt[i]);
  const double fnorm = std::sqrt(sum / p.n);
  const double min_inc = fnorm != 0 ? 1000 * std::abs(h) * u * p.n * fnorm : 1.0;
  std::copy(y, y + p.n, y_.begin());
  for (int g = 0; g < groups_.count(); ++g) {
    const int* first = groups_.columns.data() + groups_.start[static_cast<size_t>(g)];
    const int* last = groups_.columns.data() + groups_.start[static_cast<size_t>(g) + 1];
    for (const int* j = first; j != last; ++j) {
      const double yj = y[*j];
      const double inc = std::max(std::sqrt(u) * std::abs(yj), min_inc / ewt[*j]);
      y_[static_cast<size_t>(*j)] = yj + inc;
      inc_[static_cast<size_t>(*j)] = y_[static_cast<size_t>(*j)] - yj;  // the step taken exactly
    }
    ++evaluations_;
    const int flag = f(user, t, y_.data(), f_.data());
    if (flag != 0) return flag;
    for (const int* j = first; j != last; ++j) {
      const double inv = 1 / inc_[static_cast<size_t>(*j)];
      for (int k = p.col_start[static_cast<size_t>(*j)];
           k < p.col_start[static_cast<size_t>(*j) + 1]; ++k) {
        const int i = p.rows[static_cast<size_t>(k)];
        values[k] = (f_[static_cast<size_t>(i)] - fy[i]) * inv;
      }
      y_[static_cast<size_t>(*j)] = y[*j];
    }
  }
  return 0;
}

}  // namespace wiresim
