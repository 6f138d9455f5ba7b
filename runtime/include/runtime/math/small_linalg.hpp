#pragma once
// Fixed-size dense helpers for the task-space laws, the IK and the adaptive laws: row-major
// std::array matrices, no allocation. Kept tiny on purpose; the sizes are 3, 6 and kDof. In math/
// beside the Cholesky solve it builds on, which the plant shares (control/ and plant/ may not
// include each other).

#include <array>
#include <cmath>
#include <cstddef>

#include "runtime/math/cholesky.hpp"

namespace runtime::math {

template <std::size_t N>
using Vec = std::array<double, N>;

template <std::size_t N>
double dot(const Vec<N>& a, const Vec<N>& b) noexcept {
  double s = 0;
  for (std::size_t i = 0; i < N; ++i) s += a[i] * b[i];
  return s;
}

template <std::size_t N>
double norm(const Vec<N>& a) noexcept { return std::sqrt(dot(a, a)); }

template <std::size_t N>
bool all_finite(const Vec<N>& a) noexcept {
  for (double v : a)
    if (!std::isfinite(v)) return false;
  return true;
}

// y = A x, A is R×C row-major.
template <std::size_t R, std::size_t C>
Vec<R> mul(const std::array<double, R * C>& A, const Vec<C>& x) noexcept {
  Vec<R> y{};
  for (std::size_t i = 0; i < R; ++i)
    for (std::size_t j = 0; j < C; ++j) y[i] += A[i * C + j] * x[j];
  return y;
}

// y = Aᵀ x, A is R×C row-major.
template <std::size_t R, std::size_t C>
Vec<C> mul_t(const std::array<double, R * C>& A, const Vec<R>& x) noexcept {
  Vec<C> y{};
  for (std::size_t i = 0; i < R; ++i)
    for (std::size_t j = 0; j < C; ++j) y[j] += A[i * C + j] * x[i];
  return y;
}

// Smallest eigenvalue of a symmetric positive semi-definite N×N matrix (row-major): Cholesky,
// then `iterations` steps of inverse iteration and the Rayleigh quotient. The quotient approaches
// the smallest eigenvalue from above, at the rate of its ratio to the next one, so it is exact to
// rounding precisely where it matters (near a singular matrix) and an upper bound elsewhere.
// 0 when a pivot is not positive (A singular to rounding).
template <std::size_t N>
double min_eigenvalue_psd(const std::array<double, N * N>& A, int iterations = 3) noexcept {
  std::array<double, N * N> L = A;
  if (!cholesky_factor<N>(L)) return 0.0;
  Vec<N> x;
  for (std::size_t i = 0; i < N; ++i) x[i] = 1.0 + 0.37 * static_cast<double>(i);  // not orthogonal to any axis
  for (int it = 0; it < iterations; ++it) {
    cholesky_substitute<N>(L, x.data());  // x := A⁻¹ x
    const double nx = norm(x);
    if (!(nx > 0.0) || !std::isfinite(nx)) return 0.0;
    for (double& v : x) v /= nx;
  }
  double q = 0;
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = 0; j < N; ++j) q += x[i] * A[i * N + j] * x[j];
  return q;
}

// Damped least squares: x = Aᵀ (A Aᵀ + λ² I)⁻¹ b for A (R×C). With λ = 0 and A square and
// regular this is A⁻¹ b; with λ > 0 it stays bounded through singularities (it minimises
// ‖A x − b‖² + λ²‖x‖²). False (x untouched) if A Aᵀ + λ² I is not positive definite.
template <std::size_t R, std::size_t C>
bool dls_solve(const std::array<double, R * C>& A, const Vec<R>& b, double lambda, Vec<C>& x) noexcept {
  std::array<double, R * R> AAt{};
  for (std::size_t i = 0; i < R; ++i)
    for (std::size_t k = 0; k <= i; ++k) {
      double s = 0;
      for (std::size_t j = 0; j < C; ++j) s += A[i * C + j] * A[k * C + j];
      AAt[i * R + k] = s;
      AAt[k * R + i] = s;
    }
  for (std::size_t i = 0; i < R; ++i) AAt[i * R + i] += lambda * lambda;
  Vec<R> y = b;
  if (!cholesky_solve<R>(AAt, y.data())) return false;
  Vec<C> out = mul_t<R, C>(A, y);
  if (!all_finite(out)) return false;
  x = out;
  return true;
}

// The first R rows of a row-major (≥R)×C matrix.
template <std::size_t R, std::size_t C, std::size_t M>
std::array<double, R * C> top_rows(const std::array<double, M>& A) noexcept {
  static_assert(R * C <= M && M % C == 0);
  std::array<double, R * C> out{};
  for (std::size_t i = 0; i < R * C; ++i) out[i] = A[i];
  return out;
}

}  // namespace runtime::math
