#include "engine/params.h"

#include <algorithm>
#include <cmath>

namespace wiresim {

void BlockParams::Missing(const std::string& name) const {
  // A block asked for a parameter its type does not declare with that kind: a programming error
  // in the block, reported as such rather than crashing.
  throw ParamError(name, "internal error: block '" + block_name_ +
                             "' reads undeclared parameter '" + name + "'");
}

const Value& BlockParams::Numeric(const std::string& name) const {
  auto it = numeric_.find(name);
  if (it == numeric_.end()) Missing(name);
  return it->second;
}

double BlockParams::Scalar(const std::string& name) const {
  const Value& v = Numeric(name);
  if (!v.is_scalar()) throw ParamError(name, "expected a scalar, got " + v.ShapeName());
  return v.scalar();
}

int BlockParams::Integer(const std::string& name) const {
  double x = Scalar(name);
  if (x != std::floor(x) || std::abs(x) > 1e9)
    throw ParamError(name, "expected a whole number, got " + FormatDouble(x));
  return static_cast<int>(x);
}

bool BlockParams::Bool(const std::string& name) const {
  auto it = bool_.find(name);
  if (it == bool_.end()) Missing(name);
  return it->second;
}

Eigen::VectorXd BlockParams::Vector(const std::string& name) const {
  const Value& v = Numeric(name);
  if (v.is_matrix() && v.rows() != 1 && v.cols() != 1)
    throw ParamError(name, "expected a vector, got " + v.ShapeName());
  return v.vector();
}

Eigen::MatrixXd BlockParams::Matrix(const std::string& name) const {
  const Value& v = Numeric(name);
  if (v.is_vector()) return v.matrix().transpose();  // a flat list is one row
  return v.matrix();
}

const std::string& BlockParams::Text(const std::string& name) const {
  auto it = text_.find(name);
  if (it == text_.end()) Missing(name);
  return it->second;
}

const std::vector<std::string>& BlockParams::Names(const std::string& name) const {
  auto it = names_.find(name);
  if (it == names_.end()) Missing(name);
  return it->second;
}

const YNode& BlockParams::Mapping(const std::string& name) const {
  auto it = mapping_.find(name);
  if (it == mapping_.end()) Missing(name);
  return it->second;
}

bool BlockParams::IsSet(const std::string& name) const {
  return std::find(set_.begin(), set_.end(), name) != set_.end();
}

}  // namespace wiresim
