#pragma once
// Unit quaternions (x, y, z, w), the generated kernels' order for a floating base's orientation:
// the product, the rotation matrix (the kernels' own polynomial, a rotation only at unit norm),
// and the exponential and logarithm between rotation vectors and quaternions. Shared by the
// configuration space (configuration.hpp), the floating plant and the whole-body controller.
// noexcept, no allocation.

#include <array>
#include <cmath>

namespace runtime::math::quat {

using Quat = std::array<double, 4>;  // x, y, z, w
using V3 = std::array<double, 3>;
using M3 = std::array<V3, 3>;

inline Quat multiply(const Quat& a, const Quat& b) noexcept {
  return {a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1], a[3] * b[1] + a[1] * b[3] + a[2] * b[0] - a[0] * b[2],
          a[3] * b[2] + a[2] * b[3] + a[0] * b[1] - a[1] * b[0], a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2]};
}
inline Quat conjugate(const Quat& a) noexcept { return {-a[0], -a[1], -a[2], a[3]}; }

// R (body axes -> world axes) as the kernels compute it: 1 - 2(y² + z²), 2(xy - zw), ...
inline M3 rotation(const Quat& q) noexcept {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  return {V3{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
          V3{2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
          V3{2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
}

// R v, and Rᵀ v.
inline V3 rotate(const Quat& q, const V3& v) noexcept {
  const M3 R = rotation(q);
  V3 r{};
  for (std::size_t i = 0; i < 3; ++i) r[i] = R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2];
  return r;
}
inline V3 rotate_inverse(const Quat& q, const V3& v) noexcept {
  const M3 R = rotation(q);
  V3 r{};
  for (std::size_t i = 0; i < 3; ++i) r[i] = R[0][i] * v[0] + R[1][i] * v[1] + R[2][i] * v[2];
  return r;
}

// exp of the rotation vector w: the unit quaternion turning by |w| about w.
inline Quat exp(const V3& w) noexcept {
  const double t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2], t = std::sqrt(t2);
  // sin(t/2)/t, by its series below 1e-4 rad (the error of two terms is t⁴/3840, below an ulp).
  const double s = t < 1e-4 ? 0.5 - t2 / 48 : std::sin(t / 2) / t;
  return {s * w[0], s * w[1], s * w[2], std::cos(t / 2)};
}

// log of a unit quaternion: the rotation vector, angle in [0, π] (the shorter arc).
inline V3 log(Quat q) noexcept {
  if (q[3] < 0)
    for (double& c : q) c = -c;  // the same rotation, on the shorter arc
  const double s = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
  // angle / s = 2 atan2(s, w) / s, by its series 2/w (1 − s²/(3w²)) when s is tiny.
  const double k = s < 1e-8 ? 2 / q[3] * (1 - s * s / (3 * q[3] * q[3])) : 2 * std::atan2(s, q[3]) / s;
  return {k * q[0], k * q[1], k * q[2]};
}

}  // namespace runtime::math::quat
