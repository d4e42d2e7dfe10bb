// A numeric value of the diagram language: a scalar, a vector or a matrix of doubles.
#pragma once

#include <string>

#include <Eigen/Dense>

namespace wiresim {

class Value {
 public:
  enum class Shape { kScalar, kVector, kMatrix };

  Value() : Value(0.0) {}
  explicit Value(double scalar) : shape_(Shape::kScalar), data_(1, 1) { data_(0, 0) = scalar; }
  static Value Vector(const Eigen::VectorXd& v);
  static Value Matrix(const Eigen::MatrixXd& m);

  Shape shape() const { return shape_; }
  bool is_scalar() const { return shape_ == Shape::kScalar; }
  bool is_vector() const { return shape_ == Shape::kVector; }
  bool is_matrix() const { return shape_ == Shape::kMatrix; }
  double scalar() const { return data_(0, 0); }
  // Vectors are stored as one column; a scalar reads as a vector of one element.
  Eigen::VectorXd vector() const;
  const Eigen::MatrixXd& matrix() const { return data_; }
  int rows() const { return static_cast<int>(data_.rows()); }
  int cols() const { return static_cast<int>(data_.cols()); }
  int size() const { return static_cast<int>(data_.size()); }

  std::string ShapeName() const;  // "a scalar", "a vector of 3", "a 2x2 matrix"
  std::string ToString() const;   // YAML-like: 3, [1, 2], [[1, 0], [0, 1]]

 private:
  Shape shape_;
  Eigen::MatrixXd data_;
};

// Shortest text that reads back as the same double (std::to_chars).
std::string FormatDouble(double x);

}  // namespace wiresim
