#pragma once
// Minimum-snap single segment: the 7th-order polynomial that minimises the integral of
// snap^2 (d^4q/dt^4 squared) over [0, T] subject to position, velocity, acceleration and jerk
// fixed at both ends.  The Euler-Lagrange equation of that problem is q^(8) = 0, so the
// minimiser is the unique degree-7 polynomial meeting the eight boundary conditions.
//
// Note: fixing the end jerk (to zero by default) is a constraint, so this is *not* smoother in
// the snap sense than a quintic with the same position/velocity/acceleration ends; rest to
// rest, the integral of snap^2 is 100800 h^2 / T^7 here against 43200 h^2 / T^7 for the
// quintic (whose end jerk is not zero).  make_min_snap_free_jerk() leaves the end jerks free
// (natural condition: snap = 0 at both ends) and is the minimiser over all trajectories
// with the given position/velocity/acceleration ends, so it never exceeds the quintic.
//
// Normalised-time storage and the out-of-range policy are described in cubic.hpp.

#include <array>
#include <cstddef>

#include "runtime/traj/cubic.hpp"

namespace runtime::traj {

using MinSnap = Polynomial<7>;
template <int N>
using JointMinSnap = JointPolynomial<7, N>;

// Boundary state for the minimum-snap segment; jerk defaults to zero.
struct SnapBoundary {
  double q = 0.0;
  double qd = 0.0;
  double qdd = 0.0;
  double qddd = 0.0;
};

namespace detail {

// i! / (i - k)!, zero for k > i.
constexpr double falling(int i, int k) noexcept {
  if (k > i) return 0.0;
  double f = 1.0;
  for (int j = 0; j < k; ++j) f *= static_cast<double>(i - j);
  return f;
}

}  // namespace detail

// q, qd, qdd, qddd fixed at both ends.
inline MinSnap make_min_snap(const SnapBoundary& start, const SnapBoundary& end,
                             double duration) noexcept {
  if (!(duration > 0.0) ||
      !detail::all_finite({start.q, start.qd, start.qdd, start.qddd, end.q, end.qd, end.qdd,
                           end.qddd, duration})) {
    return MinSnap::invalid(end.q);
  }
  const double t2 = duration * duration;
  // End derivatives in normalised time: d^j p / ds^j = T^j d^j q / dt^j.
  const std::array<double, 4> d0{start.q, start.qd * duration, start.qdd * t2,
                                 start.qddd * t2 * duration};
  const std::array<double, 4> d1{end.q, end.qd * duration, end.qdd * t2, end.qddd * t2 * duration};
  MinSnap::Coefficients c{};
  // At s = 0 only c_j contributes to the j-th derivative: c_j = d0_j / j!.
  c[0] = d0[0];
  c[1] = d0[1];
  c[2] = d0[2] / 2.0;
  c[3] = d0[3] / 6.0;
  // At s = 1: sum_k k!/(k-j)! c_k = d1_j, j = 0..3; solve for c_4..c_7.
  std::array<std::array<double, 4>, 4> a{};
  std::array<double, 4> b{};
  for (int j = 0; j < 4; ++j) {
    double rhs = d1[static_cast<std::size_t>(j)];
    for (int k = 0; k < 4; ++k) rhs -= detail::falling(k, j) * c[static_cast<std::size_t>(k)];
    b[static_cast<std::size_t>(j)] = rhs;
    for (int k = 4; k < 8; ++k) {
      a[static_cast<std::size_t>(j)][static_cast<std::size_t>(k - 4)] = detail::falling(k, j);
    }
  }
  const std::array<double, 4> x = detail::solve4(a, b);
  for (std::size_t k = 0; k < 4; ++k) c[k + 4] = x[k];
  return MinSnap(c, duration);
}

// Rest-to-rest minimum snap (all derivatives up to jerk zero at both ends).
inline MinSnap make_min_snap(double q0, double qf, double duration) noexcept {
  return make_min_snap(SnapBoundary{q0}, SnapBoundary{qf}, duration);
}

// Minimum snap with q, qd, qdd fixed at both ends and the jerks free.  The natural boundary
// condition is snap = 0 at both ends; the result is still a degree-7 polynomial.
inline MinSnap make_min_snap_free_jerk(const Sample& start, const Sample& end,
                                       double duration) noexcept {
  if (!(duration > 0.0) ||
      !detail::all_finite({start.q, start.qd, start.qdd, end.q, end.qd, end.qdd, duration})) {
    return MinSnap::invalid(end.q);
  }
  const double t2 = duration * duration;
  MinSnap::Coefficients c{};
  c[0] = start.q;
  c[1] = start.qd * duration;
  c[2] = start.qdd * t2 / 2.0;
  c[4] = 0.0;  // snap(0) = 24 c_4 = 0
  // Unknowns c3, c5, c6, c7; rows: position, velocity, acceleration, snap at s = 1.
  constexpr std::array<int, 4> kUnknown{3, 5, 6, 7};
  constexpr std::array<int, 4> kOrder{0, 1, 2, 4};
  const std::array<double, 4> target{end.q, end.qd * duration, end.qdd * t2, 0.0};
  std::array<std::array<double, 4>, 4> a{};
  std::array<double, 4> b{};
  for (std::size_t r = 0; r < 4; ++r) {
    double rhs = target[r];
    for (int k : {0, 1, 2}) rhs -= detail::falling(k, kOrder[r]) * c[static_cast<std::size_t>(k)];
    b[r] = rhs;
    for (std::size_t u = 0; u < 4; ++u) a[r][u] = detail::falling(kUnknown[u], kOrder[r]);
  }
  const std::array<double, 4> x = detail::solve4(a, b);
  for (std::size_t u = 0; u < 4; ++u) c[static_cast<std::size_t>(kUnknown[u])] = x[u];
  return MinSnap(c, duration);
}

template <int N>
JointMinSnap<N> make_joint_min_snap(const std::array<SnapBoundary, N>& start,
                                    const std::array<SnapBoundary, N>& end,
                                    double duration) noexcept {
  std::array<MinSnap, N> j;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
    j[i] = make_min_snap(start[i], end[i], duration);
  }
  return JointMinSnap<N>(j);
}

template <int N>
JointMinSnap<N> make_joint_min_snap(const std::array<double, N>& q0,
                                    const std::array<double, N>& qf, double duration) noexcept {
  std::array<MinSnap, N> j;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) j[i] = make_min_snap(q0[i], qf[i], duration);
  return JointMinSnap<N>(j);
}

}  // namespace runtime::traj
