#include "engine/value.h"

#include <charconv>
#include <cmath>

namespace wiresim {

Value Value::Vector(const Eigen::VectorXd& v) {
  Value out;
  out.shape_ = Shape::kVector;
  out.data_ = v;
  return out;
}

Value Value::Matrix(const Eigen::MatrixXd& m) {
  Value out;
  out.shape_ = Shape::kMatrix;
  out.data_ = m;
  return out;
}

Eigen::VectorXd Value::vector() const {
  return Eigen::Map<const Eigen::VectorXd>(data_.data(), data_.size());
}

std::string Value::ShapeName() const {
  switch (shape_) {
    case Shape::kScalar:
      return "a scalar";
    case Shape::kVector:
      return "a vector of " + std::to_string(size());
    case Shape::kMatrix:
      return "a " + std::to_string(rows()) + "x" + std::to_string(cols()) + " matrix";
  }
  return "?";
}

std::string FormatDouble(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

std::string Value::ToString() const {
  if (is_scalar()) return FormatDouble(scalar());
  auto row = [&](int r) {
    std::string s = "[";
    for (int c = 0; c < cols(); ++c) s += (c ? ", " : "") + FormatDouble(data_(r, c));
    return s + "]";
  };
  if (is_vector()) {
    std::string s = "[";
    for (int i = 0; i < size(); ++i) s += (i ? ", " : "") + FormatDouble(data_(i));
    return s + "]";
  }
  std::string s = "[";
  for (int r = 0; r < rows(); ++r) s += (r ? ", " : "") + row(r);
  return s + "]";
}

}  // namespace wiresim
