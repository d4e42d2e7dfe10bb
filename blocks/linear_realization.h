// State-space realisations shared by the continuous and the discrete linear blocks
// (TransferFcn, StateSpace, PadeDelay; DiscreteTransferFcn, DiscreteStateSpace). The algebra of
// a realisation is the same in s and in z: only what the state equation means differs.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "engine/params.h"

namespace wiresim {

// x' = A x + B u (or x(k+1) = A x(k) + B u(k)), y = C x + D u.
struct LinearRealization {
  Eigen::MatrixXd A, B, C, D;
};

// A single-input single-output transfer function num/den, coefficients in descending powers
// (of s or z), as a balanced controllable canonical realisation with deg den states. Throws
// ParamError(num_param / den_param) for an improper or malformed function.
LinearRealization RealizeTransferFunction(Eigen::VectorXd num, const Eigen::VectorXd& den,
                                          const std::string& num_param,
                                          const std::string& den_param);

// The parameters A, B, C, D (required matrices) and `initial` (default 0) of StateSpace and
// DiscreteStateSpace, read with ReadStateSpace and StateSpaceInitial.
std::vector<ParamSpec> StateSpaceParams();

// Reads the parameters A, B, C, D (n x n, n x m, p x n, p x m; D: 0 means zeros).
LinearRealization ReadStateSpace(const BlockParams& p);

// Reads `initial`: n values, or a scalar for every state.
Eigen::VectorXd StateSpaceInitial(const BlockParams& p, int n);

}  // namespace wiresim
