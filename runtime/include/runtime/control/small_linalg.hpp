#pragma once
// Fixed-size dense helpers for the task-space laws and the IK: row-major std::array matrices,
// no allocation. Kept tiny on purpose; the sizes are 3, 6 and kDof.

#include <array>
#include <cmath>
#include <cstddef>

#include "runtime/plant/forward_dynamics.hpp"

namespace runtime::control::linalg {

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

// Smallest eigenvalue of a symmetric N×N matrix (row-major) by cyclic Jacobi rotations: a
// fixed number of sweeps, so it always returns (accurate to rounding for the sizes used here).
template <std::size_t N>
double min_eigenvalue_symmetric(std::array<double, N * N> A) noexcept {
  for (int sweep = 0; sweep < 30; ++sweep) {
    double off = 0, diag = 0;
    for (std::size_t i = 0; i < N; ++i) {
      diag += A[i * N + i] * A[i * N + i];
      for (std::size_t j = i + 1; j < N; ++j) off += A[i * N + j] * A[i * N + j];
    }
    if (off <= 1e-30 * diag || off == 0.0) break;
    for (std::size_t p = 0; p < N; ++p)
      for (std::size_t q = p + 1; q < N; ++q) {
        const double apq = A[p * N + q];
        if (apq == 0.0) continue;
        const double theta = (A[q * N + q] - A[p * N + p]) / (2.0 * apq);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (std::size_t k = 0; k < N; ++k) {  // columns p, q
          const double akp = A[k * N + p], akq = A[k * N + q];
          A[k * N + p] = c * akp - s * akq;
          A[k * N + q] = s * akp + c * akq;
        }
        for (std::size_t k = 0; k < N; ++k) {  // rows p, q
          const double apk = A[p * N + k], aqk = A[q * N + k];
          A[p * N + k] = c * apk - s * aqk;
          A[q * N + k] = s * apk + c * aqk;
        }
      }
  }
  double m = A[0];
  for (std::size_t i = 1; i < N; ++i) m = std::fmin(m, A[i * N + i]);
  return m;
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
  if (!runtime::plant::cholesky_solve<static_cast<int>(R)>(AAt, y.data())) return false;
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

}  // namespace runtime::control::linalg
