#pragma once
// The configuration space of a generated model (Model = NAME::Kernels), fixed or floating base:
// q has Model::kNq entries and a velocity Model::kDof. On a fixed base they are the same vector
// space and everything here is q1 − q0 and q0 + v. On a floating base (Model::kFloatingBase)
// q = (x, y, z, qx, qy, qz, qw, joints) and v = (v, ω in base axes, joints), and
//
//   integrate(q0, v):   p = p0 + R0 v_lin,   quat = quat0 ⊗ quat(ω) (the turn by |ω| about ω),   joints q0 + v
//   difference(q0, q1): the v with integrate(q0, v) = q1: (R0ᵀ(p1 − p0), log(R0ᵀ R1), q1 − q0),
//
// the rotation part on the shorter arc (|angle| ≤ π). This is the product R³ × SO(3) with both
// parts in the base axes of q0, the error a servo in base axes wants; it differs from SE(3)'s
// exponential (Pinocchio's) only in how the translation is coupled to the turn. The kernels take
// the quaternion as given, so a configuration whose quaternion is not of unit norm (valid()) must
// not reach them: the servo returns zero torque for it and the safety monitor latches
// kInvalidConfiguration (core/safety.hpp). Fixed-size arrays, noexcept, no allocation.

#include <array>
#include <cmath>
#include <cstddef>

#include "runtime/math/quaternion.hpp"

namespace runtime::math {

template <class Model>
using Configuration = std::array<double, static_cast<std::size_t>(Model::kNq)>;
template <class Model>
using Velocity = std::array<double, static_cast<std::size_t>(Model::kDof)>;

// The kernels' tolerance on a floating base's quaternion: |‖quat‖ − 1| within it.
inline constexpr double kUnitQuaternionTolerance = 1e-9;

template <class Model>
constexpr bool floating_base() noexcept {
  if constexpr (requires { Model::kFloatingBase; }) {
    return Model::kFloatingBase;
  } else {
    return false;
  }
}

// ‖quat‖ of a floating base's configuration; 1 on a fixed base.
template <class Model>
double quaternion_norm(const Configuration<Model>& q) noexcept {
  if constexpr (!floating_base<Model>()) {
    return 1.0;
  } else {
    return std::sqrt(q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]);
  }
}

// Finite, and (floating base) a quaternion of unit norm within `tol`: what the kernels take.
template <class Model>
bool valid(const Configuration<Model>& q, double tol = kUnitQuaternionTolerance) noexcept {
  for (double x : q)
    if (!std::isfinite(x)) return false;
  return std::abs(quaternion_norm<Model>(q) - 1.0) <= tol;
}

// q0 ⊕ v (above); the quaternion is renormalised.
template <class Model>
Configuration<Model> integrate(const Configuration<Model>& q0, const Velocity<Model>& v) noexcept {
  Configuration<Model> q = q0;
  std::size_t jq = 0, jv = 0;
  if constexpr (floating_base<Model>()) {
    const quat::Quat r0{q0[3], q0[4], q0[5], q0[6]};
    const quat::V3 dp = quat::rotate(r0, {v[0], v[1], v[2]});
    for (std::size_t i = 0; i < 3; ++i) q[i] = q0[i] + dp[i];
    const quat::Quat r = quat::multiply(r0, quat::exp({v[3], v[4], v[5]}));
    const double n = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
    for (std::size_t i = 0; i < 4; ++i) q[3 + i] = r[i] / n;
    jq = 7, jv = 6;
  }
  for (; jq < q.size(); ++jq, ++jv) q[jq] = q0[jq] + v[jv];
  return q;
}

// q1 ⊖ q0: the velocity that integrate() takes from q0 to q1 in unit time (above).
template <class Model>
Velocity<Model> difference(const Configuration<Model>& q0, const Configuration<Model>& q1) noexcept {
  Velocity<Model> v{};
  std::size_t jq = 0, jv = 0;
  if constexpr (floating_base<Model>()) {
    const quat::Quat r0{q0[3], q0[4], q0[5], q0[6]}, r1{q1[3], q1[4], q1[5], q1[6]};
    const quat::V3 dp = quat::rotate_inverse(r0, {q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2]});
    const quat::V3 w = quat::log(quat::multiply(quat::conjugate(r0), r1));
    for (std::size_t i = 0; i < 3; ++i) {
      v[i] = dp[i];
      v[3 + i] = w[i];
    }
    jq = 7, jv = 6;
  }
  for (; jq < q0.size(); ++jq, ++jv) v[jv] = q1[jq] - q0[jq];
  return v;
}

}  // namespace runtime::math
