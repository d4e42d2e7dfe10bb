// A sparse Jacobian by colored finite differences (Curtis, Powell and Reid 1974): columns that
// share no row are perturbed together, so one right-hand-side evaluation gives all of them.
// A chain of lags needs 2 evaluations per Jacobian, a ring 3, instead of n.
#pragma once

#include <memory>
#include <vector>

#include "engine/jacobian_structure.h"

namespace wiresim {

// Groups of structurally orthogonal columns: group g is columns[start[g] .. start[g + 1]).
struct ColumnGroups {
  std::vector<int> start;  // count() + 1 entries
  std::vector<int> columns;
  int count() const { return static_cast<int>(start.size()) - 1; }
};

// Greedy coloring in column order: each column takes the smallest group none of whose columns
// shares a row with it. When the rows are so full that this would cost more than about
// 50 nnz + 10^8 steps, every column is its own group (still valid, n evaluations).
ColumnGroups GroupColumns(const JacobianPattern& p);

class ColoredJacobian {
 public:
  using Rhs = int (*)(void* user, double t, const double* x, double* xdot);

  explicit ColoredJacobian(std::shared_ptr<const JacobianPattern> p);

  const JacobianPattern& pattern() const { return *pattern_; }
  const ColumnGroups& groups() const { return groups_; }

  // Forward differences of f about (t, y), where fy = f(t, y), one evaluation of f per group,
  // into `values` (nnz entries, in the pattern's order). The increment of column j is CVODE's
  // own (its band difference quotient): max(sqrt(u) |y_j|, min_inc / ewt_j), with min_inc =
  // 1000 |h| u n ||fy||_wrms (u the unit roundoff, ewt the error weights, h the step).
  // Returns the first nonzero return of f (the caller passes it on to CVODE), else 0.
  int Compute(Rhs f, void* user, double t, const double* y, const double* fy, const double* ewt,
              double h, double* values);

  long evaluations() const { return evaluations_; }

 private:
  std::shared_ptr<const JacobianPattern> pattern_;
  ColumnGroups groups_;
  std::vector<double> y_, f_, inc_;
  long evaluations_ = 0;
};

}  // namespace wiresim
