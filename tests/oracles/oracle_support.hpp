#pragma once
// Shared helpers of the third-party oracle tests (KDL, MuJoCo, urdfdom): the generated kernels'
// friction-free quantities at a state, a relative error measure, and per-quantity statistics.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "reference/numeric_rnea.hpp"
#include "support/kernel_table.hpp"

namespace gendyn_test::oracle {

inline constexpr int kStates = 200;
inline constexpr std::uint64_t kSeed = 0x6f7261636c65ULL;  // "oracle"
inline constexpr double kTol = 1e-9;
// Absolute floor of the scale in rel_error: below it, the reference counts as zero.
inline constexpr double kFloor = 1e-6;

// max|a - b| / max(max|b|, kFloor): relative to the reference's size (max norm), absolute only
// for a reference that is essentially zero. NaN counts as infinite.
inline double rel_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return std::numeric_limits<double>::infinity();
  if (a.size() == 0) return 0.0;
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (!std::isfinite(err)) return std::numeric_limits<double>::infinity();
  return err / std::max(b.cwiseAbs().maxCoeff(), kFloor);
}

// The generated kernels at one state, friction-free. The kernels' inverse_dynamics includes the
// model's friction; neither KDL nor MuJoCo can express the CRS-lab friction model, so the
// comparison uses tau - F, where F is the kernels' own force term from `dynamics` at zero base
// acceleration and zero tool wrench, i.e. exactly the friction the kernels add to tau.
struct KernelState {
  Eigen::VectorXd tau_rigid;  // inverse_dynamics - friction (includes N^2 J_m qdd)
  Eigen::MatrixXd m;          // mass_matrix (includes N^2 J_m)
  Eigen::VectorXd g;          // gravity
  Eigen::VectorXd v;          // dynamics' V
  Eigen::VectorXd friction;   // dynamics' F at zero base acceleration and wrench
  std::vector<Eigen::Matrix4d> frames;  // transforms: frames 1..n, then the tool
};

inline KernelState kernel_state(const KernelTable& kt, const Eigen::VectorXd& q,
                                const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  const int n = kt.dof;
  const auto un = static_cast<std::size_t>(n);
  std::vector<double> tau(un, kNan), m(un * un, kNan), g(un, kNan), dm(un * un, kNan),
      v(un, kNan), dg(un, kNan), f(un, kNan), t(16 * (un + 1), kNan);
  const double zero3[3] = {0, 0, 0};
  kt.inverse_dynamics(q.data(), qd.data(), qdd.data(), tau.data());
  kt.mass_matrix(q.data(), m.data());
  kt.gravity(q.data(), g.data());
  kt.dynamics(q.data(), qd.data(), zero3, zero3, zero3, dm.data(), v.data(), dg.data(), f.data());
  kt.transforms(q.data(), t.data());
  KernelState s;
  s.friction = Eigen::Map<Eigen::VectorXd>(f.data(), n);
  s.tau_rigid = Eigen::Map<Eigen::VectorXd>(tau.data(), n) - s.friction;
  s.m = ref::from_row_major(m.data(), n, n);
  s.g = Eigen::Map<Eigen::VectorXd>(g.data(), n);
  s.v = Eigen::Map<Eigen::VectorXd>(v.data(), n);
  s.frames = ref::transforms_from_buffer(t.data(), n + 1);
  return s;
}

// Worst error per quantity over the states of one model.
class ErrorLog {
 public:
  explicit ErrorLog(std::string title) : title_(std::move(title)) {}
  void add(const std::string& quantity, double err) {
    if (std::isnan(err)) err = std::numeric_limits<double>::infinity();
    auto [it, inserted] = max_.try_emplace(quantity, err);
    if (!inserted) it->second = std::max(it->second, err);
    if (inserted) order_.push_back(quantity);
  }
  double max(const std::string& quantity) const {
    auto it = max_.find(quantity);
    return it == max_.end() ? std::numeric_limits<double>::infinity() : it->second;
  }
  const std::vector<std::string>& quantities() const { return order_; }
  void print() const {
    std::cout << title_ << ":";
    for (const auto& q : order_) std::cout << "  " << q << " " << max_.at(q);
    std::cout << "\n";
  }

 private:
  std::string title_;
  std::map<std::string, double> max_;
  std::vector<std::string> order_;
};

}  // namespace gendyn_test::oracle
