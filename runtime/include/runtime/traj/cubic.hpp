#pragma once
// Single-segment polynomial trajectories, cubic case (and the machinery the quintic and
// minimum-snap headers share).
//
// Every polynomial is stored in normalised time s = t / T on [0, 1]:
//     p(s) = c[0] + c[1] s + ... + c[D] s^D,    q(t) = p(t / T),
//     d^k q / dt^k = p^(k)(s) / T^k.
// Normalising keeps the coefficients O(boundary values) whatever T is, so the boundary
// conditions come out exact to rounding (s is exactly 0 and exactly 1 at the ends).
// `coefficients_in_time()` gives the textbook a_k = c_k / T^k.
//
// Out-of-range policy (all polynomial trajectories in runtime::traj):
//   * before t = 0 and after t = T the trajectory is continued as a straight line with the
//     boundary velocity and zero acceleration: q = q(0) + qd(0) t for t < 0 and
//     q = q(T) + qd(T) (t - T) for t > T.  For a rest-to-rest trajectory that is "hold the
//     start / hold the end".  Position and velocity stay continuous (the velocity really is
//     the derivative of the position); the acceleration drops to zero, so it jumps if the
//     boundary acceleration is not zero.
//   * NaN t is treated as t = 0.
//   * an invalid trajectory (T <= 0 or not finite, or a non-finite boundary value) has
//     valid() == false and samples as the constant end position with zero velocity and
//     acceleration (a step to the goal; nothing is thrown).
//
// Evaluation is noexcept, allocation-free and branch-light; construction is noexcept too.

#include <array>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <utility>

namespace runtime::traj {

// Position, velocity and acceleration of one joint.
struct Sample {
  double q = 0.0;
  double qd = 0.0;
  double qdd = 0.0;
};

// Position, velocity and acceleration of N joints.
template <int N>
struct JointSample {
  static_assert(N > 0, "at least one joint");
  std::array<double, N> q{};
  std::array<double, N> qd{};
  std::array<double, N> qdd{};
};

namespace detail {

inline bool all_finite(std::initializer_list<double> values) noexcept {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// k-th derivative (in s) of sum c[i] s^i, by Horner on the differentiated coefficients.
template <std::size_t K>
constexpr double poly_derivative(const std::array<double, K>& c, int k, double s) noexcept {
  if (k < 0 || static_cast<std::size_t>(k) >= K) return 0.0;
  double acc = 0.0;
  for (std::size_t i = K; i-- > static_cast<std::size_t>(k);) {
    double factor = 1.0;  // i! / (i - k)!
    for (int j = 0; j < k; ++j) factor *= static_cast<double>(i - static_cast<std::size_t>(j));
    acc = acc * s + factor * c[i];
  }
  return acc;
}

// Solves the 4x4 system A x = b by Gaussian elimination with partial pivoting.  The matrices
// used here (Hermite boundary rows) are well conditioned and nonsingular.
inline std::array<double, 4> solve4(std::array<std::array<double, 4>, 4> a,
                                    std::array<double, 4> b) noexcept {
  constexpr int kN = 4;
  for (int col = 0; col < kN; ++col) {
    int pivot = col;
    for (int r = col + 1; r < kN; ++r) {
      if (std::fabs(a[r][col]) > std::fabs(a[pivot][col])) pivot = r;
    }
    if (pivot != col) {
      std::swap(a[pivot], a[col]);
      std::swap(b[pivot], b[col]);
    }
    for (int r = col + 1; r < kN; ++r) {
      const double f = a[r][col] / a[col][col];
      for (int k = col; k < kN; ++k) a[r][k] -= f * a[col][k];
      b[r] -= f * b[col];
    }
  }
  std::array<double, 4> x{};
  for (int r = kN - 1; r >= 0; --r) {
    double acc = b[r];
    for (int k = r + 1; k < kN; ++k) acc -= a[r][k] * x[k];
    x[r] = acc / a[r][r];
  }
  return x;
}

}  // namespace detail

// A polynomial of degree `Degree` over [0, T] in normalised time, with the out-of-range
// policy described at the top of this file.  Build one with the make_* functions.
template <int Degree>
class Polynomial {
 public:
  static_assert(Degree >= 1, "degree >= 1");
  static constexpr int kDegree = Degree;
  using Coefficients = std::array<double, Degree + 1>;

  // Invalid, samples as zero.
  constexpr Polynomial() noexcept = default;

  // Normalised coefficients c (p(s) = sum c_k s^k) over duration `duration`.
  constexpr Polynomial(const Coefficients& c, double duration) noexcept
      : c_(c), duration_(duration), inv_duration_(1.0 / duration), valid_(true) {}

  // The invalid-trajectory stand-in: constant `q_end`.
  static constexpr Polynomial invalid(double q_end) noexcept {
    Polynomial p;
    p.c_[0] = q_end;
    return p;
  }

  bool valid() const noexcept { return valid_; }
  double duration() const noexcept { return duration_; }
  const Coefficients& coefficients() const noexcept { return c_; }

  // a_k with q(t) = sum a_k t^k on [0, T] (the textbook form).
  Coefficients coefficients_in_time() const noexcept {
    Coefficients a{};
    if (!valid_) {
      a[0] = c_[0];
      return a;
    }
    double scale = 1.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      a[k] = c_[k] * scale;
      scale *= inv_duration_;
    }
    return a;
  }

  // k-th time derivative of the polynomial itself at t clamped to [0, T] (k = 3: jerk,
  // k = 4: snap).  No out-of-range extension: this is the segment's own value.
  double derivative(int k, double t) const noexcept {
    if (!valid_) return k == 0 ? c_[0] : 0.0;
    const double s = clamp_s(t);
    double scale = 1.0;
    for (int j = 0; j < k; ++j) scale *= inv_duration_;
    return detail::poly_derivative(c_, k, s) * scale;
  }

  Sample sample(double t) const noexcept {
    if (!valid_) return Sample{c_[0], 0.0, 0.0};
    if (std::isnan(t)) t = 0.0;
    if (t < 0.0) {
      const double v0 = c_[1] * inv_duration_;
      return Sample{c_[0] + v0 * t, v0, 0.0};
    }
    if (t > duration_) {
      const Sample end = eval(1.0);
      return Sample{end.q + end.qd * (t - duration_), end.qd, 0.0};
    }
    return eval(t / duration_);  // t / T is exactly 1 at t == T
  }

 private:
  double clamp_s(double t) const noexcept {
    if (!(t > 0.0)) return 0.0;  // also NaN
    if (t >= duration_) return 1.0;
    return t / duration_;
  }

  Sample eval(double s) const noexcept {
    return Sample{detail::poly_derivative(c_, 0, s),
                  detail::poly_derivative(c_, 1, s) * inv_duration_,
                  detail::poly_derivative(c_, 2, s) * inv_duration_ * inv_duration_};
  }

  Coefficients c_{};
  double duration_ = 0.0;
  double inv_duration_ = 0.0;
  bool valid_ = false;
};

// N independent joints sharing one duration.
template <int Degree, int N>
class JointPolynomial {
 public:
  static_assert(N > 0, "at least one joint");
  static constexpr int kJoints = N;

  constexpr JointPolynomial() noexcept = default;
  explicit constexpr JointPolynomial(const std::array<Polynomial<Degree>, N>& joints) noexcept
      : joints_(joints) {}

  bool valid() const noexcept {
    for (const auto& j : joints_) {
      if (!j.valid()) return false;
    }
    return true;
  }
  double duration() const noexcept { return joints_[0].duration(); }
  const Polynomial<Degree>& joint(int i) const noexcept {
    return joints_[static_cast<std::size_t>(i)];
  }

  JointSample<N> sample(double t) const noexcept {
    JointSample<N> out;
    for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
      const Sample s = joints_[i].sample(t);
      out.q[i] = s.q;
      out.qd[i] = s.qd;
      out.qdd[i] = s.qdd;
    }
    return out;
  }

 private:
  std::array<Polynomial<Degree>, N> joints_{};
};

using Cubic = Polynomial<3>;
template <int N>
using JointCubic = JointPolynomial<3, N>;

// Cubic with boundary velocities: q(0) = q0, qd(0) = qd0, q(T) = qf, qd(T) = qdf.
inline Cubic make_cubic(double q0, double qd0, double qf, double qdf, double duration) noexcept {
  if (!(duration > 0.0) || !detail::all_finite({q0, qd0, qf, qdf, duration})) {
    return Cubic::invalid(qf);
  }
  const double h = qf - q0;
  const double v0 = qd0 * duration;  // velocities in normalised time
  const double vf = qdf * duration;
  return Cubic({q0, v0, 3.0 * h - 2.0 * v0 - vf, -2.0 * h + v0 + vf}, duration);
}

// Rest-to-rest cubic (Craig): a0 = q0, a1 = 0, a2 = 3 (qf - q0) / T^2, a3 = -2 (qf - q0) / T^3.
inline Cubic make_cubic(double q0, double qf, double duration) noexcept {
  if (!(duration > 0.0) || !detail::all_finite({q0, qf, duration})) return Cubic::invalid(qf);
  const double h = qf - q0;
  return Cubic({q0, 0.0, 3.0 * h, -2.0 * h}, duration);
}

template <int N>
JointCubic<N> make_joint_cubic(const std::array<double, N>& q0, const std::array<double, N>& qf,
                               double duration) noexcept {
  std::array<Cubic, N> j;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) j[i] = make_cubic(q0[i], qf[i], duration);
  return JointCubic<N>(j);
}

template <int N>
JointCubic<N> make_joint_cubic(const std::array<double, N>& q0, const std::array<double, N>& qd0,
                               const std::array<double, N>& qf, const std::array<double, N>& qdf,
                               double duration) noexcept {
  std::array<Cubic, N> j;
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i) {
    j[i] = make_cubic(q0[i], qd0[i], qf[i], qdf[i], duration);
  }
  return JointCubic<N>(j);
}

}  // namespace runtime::traj
