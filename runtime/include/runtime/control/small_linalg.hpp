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
