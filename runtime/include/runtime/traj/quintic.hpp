#pragma once
// Quintic segment: position, velocity and acceleration fixed at both ends (the minimum-jerk
// polynomial for those six conditions).  Normalised-time storage and the out-of-range policy
// are described in cubic.hpp.

#include <array>
#include <cstddef>

#include "runtime/traj/cubic.hpp"

namespace runtime::traj {

using Quintic = Polynomial<5>;
template <int N>
using JointQuintic = JointPolynomial<5, N>;

// start / end: {q, qd, qdd} at t = 0 and t = T.
inline Quintic make_quintic(const Sample& start, const Sample& end, double duration) noexcept {
  if (!(duration > 0.0) ||
      !detail::all_finite({start.q, start.qd, start.qdd, end.q, end.qd, end.qdd, duration})) {
    return Quintic::invalid(end.q);
  }
  const double h = end.q - start.q;
  const double v0 = start.qd * duration;  // boundary derivatives in normalised time
  const double vf = end.qd * duration;
  const double a0 = start.qdd * duration * duration;
  const double af = end.qdd * duration * duration;
  // Craig's quintic coefficients, times T^k.
  return Quintic({start.q, v0, 0.5 * a0,
                  0.5 * (20.0 * h - (8.0 * vf + 12.0 * v0) - (3.0 * a0 - af)),
                  0.5 * (-30.0 * h + (14.0 * vf + 16.0 * v0) + (3.0 * a0 - 2.0 * af)),
                  0.5 * (12.0 * h - 6.0 * (vf + v0) - (a0 - af))},
                 duration);
}

// Rest-to-rest quintic (zero velocity and acceleration at both ends).
inline Quintic make_quintic(double q0, double qf, double duration) noexcept {
  return make_quintic(Sample{q0, 0.0, 0.0}, Sample{qf, 0.0, 0.0}, duration);
}

template <int N>
JointQuintic<N> make_joint_quintic(const JointSample<N>& start, const JointSample<N>& end,
                                   double duration) noexcept {
  std::array<Quintic, N> j;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
    j[i] = make_quintic(Sample{start.q[i], start.qd[i], start.qdd[i]},
                        Sample{end.q[i], end.qd[i], end.qdd[i]}, duration);
  }
  return JointQuintic<N>(j);
}

template <int N>
JointQuintic<N> make_joint_quintic(const std::array<double, N>& q0, const std::array<double, N>& qf,
                                   double duration) noexcept {
  std::array<Quintic, N> j;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) j[i] = make_quintic(q0[i], qf[i], duration);
  return JointQuintic<N>(j);
}

}  // namespace runtime::traj
