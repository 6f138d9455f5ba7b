#pragma once
// Forward dynamics θ̈ = M⁻¹(τ − V − G − F) from a generated model's kernels, with an in-place,
// fixed-size Cholesky solve: no allocation, usable inside the control cycle.

#include <array>
#include <cmath>

namespace runtime::plant {

// Solves A x = b for symmetric positive definite A (row-major N×N, overwritten by its Cholesky
// factor); b is overwritten by x. Returns false (and leaves b unusable) if A is not positive
// definite, e.g. because a sensor value was NaN.
template <int N>
bool cholesky_solve(std::array<double, N * N>& A, double* b) noexcept {
  for (int j = 0; j < N; ++j) {
    double d = A[j * N + j];
    for (int k = 0; k < j; ++k) d -= A[j * N + k] * A[j * N + k];
    if (!(d > 0.0)) return false;
    const double ljj = std::sqrt(d);
    A[j * N + j] = ljj;
    for (int i = j + 1; i < N; ++i) {
      double s = A[i * N + j];
      for (int k = 0; k < j; ++k) s -= A[i * N + k] * A[j * N + k];
      A[i * N + j] = s / ljj;
    }
  }
  for (int i = 0; i < N; ++i) {  // L y = b
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= A[i * N + k] * b[k];
    b[i] = s / A[i * N + i];
  }
  for (int i = N - 1; i >= 0; --i) {  // Lᵀ x = y
    double s = b[i];
    for (int k = i + 1; k < N; ++k) s -= A[k * N + i] * b[k];
    b[i] = s / A[i * N + i];
  }
  return true;
}

// Preallocated workspace for one model (Model = a generated NAME::Kernels binding).
template <class Model>
class ForwardDynamics {
 public:
  static constexpr int kDof = Model::kDof;
  using Params = typename Model::Params;

  // qdd = M⁻¹(τ − V − G − F) with no external wrench and a still base. False if M is not
  // positive definite at q (qdd is then left untouched).
  bool operator()(const double* q, const double* qd, const double* tau, const Params& p, double* qdd) noexcept {
    static constexpr double kZero3[3] = {0, 0, 0};
    Model::dynamics(q, qd, kZero3, kZero3, kZero3, M_.data(), V_.data(), G_.data(), F_.data(), p);
    std::array<double, kDof> rhs;
    for (int i = 0; i < kDof; ++i) rhs[static_cast<std::size_t>(i)] = tau[i] - V_[static_cast<std::size_t>(i)] - G_[static_cast<std::size_t>(i)] - F_[static_cast<std::size_t>(i)];
    if (!cholesky_solve<kDof>(M_, rhs.data())) return false;
    for (int i = 0; i < kDof; ++i) qdd[i] = rhs[static_cast<std::size_t>(i)];
    return true;
  }

 private:
  std::array<double, kDof * kDof> M_{};
  std::array<double, kDof> V_{}, G_{}, F_{};
};

}  // namespace runtime::plant
