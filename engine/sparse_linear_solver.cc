#include "engine/sparse_linear_solver.h"

#include <stdexcept>

#include "engine/jacobian_structure.h"

#ifdef WIRESIM_HAVE_KLU
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>
#endif

namespace wiresim {

#ifdef WIRESIM_HAVE_KLU

bool HaveSparseSolver() { return true; }

void MakeSparseSolver(const JacobianPattern& p, N_Vector y, SUNContext ctx, SUNMatrix* a,
                      SUNLinearSolver* ls) {
  *a = SUNSparseMatrix(p.n, p.n, p.nnz(), CSC_MAT, ctx);
  if (*a == nullptr) return;
  SetSparsePattern(p, *a);  // KLU's first analysis reads a complete structure
  *ls = SUNLinSol_KLU(y, *a, ctx);
}

double* SetSparsePattern(const JacobianPattern& p, SUNMatrix a) {
  sunindextype* starts = SUNSparseMatrix_IndexPointers(a);
  sunindextype* rows = SUNSparseMatrix_IndexValues(a);
  for (size_t j = 0; j < p.col_start.size(); ++j) starts[j] = p.col_start[j];
  for (size_t k = 0; k < p.rows.size(); ++k) rows[k] = p.rows[k];
  return SUNSparseMatrix_Data(a);
}

#else

bool HaveSparseSolver() { return false; }

void MakeSparseSolver(const JacobianPattern&, N_Vector, SUNContext, SUNMatrix*, SUNLinearSolver*) {
  throw std::runtime_error("linear_solver sparse needs CVODE's KLU solver, which this build lacks");
}

double* SetSparsePattern(const JacobianPattern&, SUNMatrix) { return nullptr; }

#endif

}  // namespace wiresim
