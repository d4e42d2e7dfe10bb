// CVODE's sparse direct linear solver, KLU (SuiteSparse), on a compressed-column SUNSparseMatrix
// with the Jacobian's pattern from the diagram's structure. Optional: a SUNDIALS built without
// KLU gives a build where `linear_solver: sparse` is a located error and `auto` never picks it.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

namespace wiresim {

struct JacobianPattern;

// Whether this build has KLU.
bool HaveSparseSolver();

// A CSC matrix with room for the pattern's nonzeros, and KLU on it; both null when out of
// memory. Throws std::runtime_error in a build without KLU.
void MakeSparseSolver(const JacobianPattern& p, N_Vector y, SUNContext ctx, SUNMatrix* a,
                      SUNLinearSolver* ls);

// Writes the pattern's column starts and row indices into `a` (CVODE zeroes them with the
// values before every Jacobian) and returns its value array, nnz entries in the pattern's order.
double* SetSparsePattern(const JacobianPattern& p, SUNMatrix a);

}  // namespace wiresim
