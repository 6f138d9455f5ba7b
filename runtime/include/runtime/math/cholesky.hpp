#pragma once
// Cholesky factorisation and solve of a small symmetric positive definite matrix, fixed size and
// in place (row-major std::array, no allocation): the one implementation behind the plant's
// forward dynamics (M q̈ = τ − h), the adaptive law's M̂⁻¹, the damped least squares of the IK and
// task-space laws, and the smallest-eigenvalue estimate. Factor and substitution are separate so
// that one factor can serve several right-hand sides (inverse iteration).

#include <array>
#include <cmath>
#include <cstddef>

namespace runtime::math {

// A := L, the lower Cholesky factor of A = L Lᵀ (the strict upper triangle is left as it was).
// False if A is not positive definite — a pivot ≤ 0 or NaN, e.g. from a NaN sensor value — and A
// is then unusable.
template <std::size_t N>
bool cholesky_factor(std::array<double, N * N>& A) noexcept {
  for (std::size_t j = 0; j < N; ++j) {
    double d = A[j * N + j];
    for (std::size_t k = 0; k < j; ++k) d -= A[j * N + k] * A[j * N + k];
    if (!(d > 0.0)) return false;
    const double ljj = std::sqrt(d);
    A[j * N + j] = ljj;
    for (std::size_t i = j + 1; i < N; ++i) {
      double s = A[i * N + j];
      for (std::size_t k = 0; k < j; ++k) s -= A[i * N + k] * A[j * N + k];
      A[i * N + j] = s / ljj;
    }
  }
  return true;
}

// b := (L Lᵀ)⁻¹ b, L from cholesky_factor: L y = b, then Lᵀ x = y.
template <std::size_t N>
void cholesky_substitute(const std::array<double, N * N>& L, double* b) noexcept {
  for (std::size_t i = 0; i < N; ++i) {
    double s = b[i];
    for (std::size_t k = 0; k < i; ++k) s -= L[i * N + k] * b[k];
    b[i] = s / L[i * N + i];
  }
  for (std::size_t i = N; i-- > 0;) {
    double s = b[i];
    for (std::size_t k = i + 1; k < N; ++k) s -= L[k * N + i] * b[k];
    b[i] = s / L[i * N + i];
  }
}

// Solves A x = b: A is overwritten by its factor, b (N values) by x. False if A is not positive
// definite; b is then untouched.
template <std::size_t N>
bool cholesky_solve(std::array<double, N * N>& A, double* b) noexcept {
  if (!cholesky_factor<N>(A)) return false;
  cholesky_substitute<N>(A, b);
  return true;
}

}  // namespace runtime::math
