#pragma once
// Numerical rank of a stacked regressor: modified Gram–Schmidt (twice, for stability); a column,
// or what remains of it after projection, counts only if it is above `tol` relative to the
// largest column.

#include <Eigen/Dense>

#include <algorithm>
#include <vector>

namespace gendyn_test {

inline int numerical_rank(const Eigen::MatrixXd& w, double tol = 1e-9) {
  double scale = 0;
  for (Eigen::Index k = 0; k < w.cols(); ++k) scale = std::max(scale, w.col(k).norm());
  std::vector<Eigen::VectorXd> basis;
  for (Eigen::Index k = 0; k < w.cols(); ++k) {
    Eigen::VectorXd c = w.col(k);
    for (int pass = 0; pass < 2; ++pass)
      for (const Eigen::VectorXd& b : basis) c -= b.dot(c) * b;
    if (c.norm() > tol * scale) basis.push_back(c / c.norm());
  }
  return static_cast<int>(basis.size());
}

}  // namespace gendyn_test
