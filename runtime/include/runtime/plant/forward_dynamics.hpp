#pragma once
// Forward dynamics θ̈ = M⁻¹(τ − V − G − F) from a generated model's kernels, with an in-place,
// fixed-size Cholesky solve (math/cholesky.hpp): no allocation, usable inside the control cycle.

#include <array>
#include <cstddef>

#include "runtime/math/cholesky.hpp"

namespace runtime::plant {

// Preallocated workspace for one model (Model = a generated NAME::Kernels binding).
template <class Model>
class ForwardDynamics {
 public:
  static constexpr int kDof = Model::kDof;
  // A floating base (q has its quaternion: nq = nv + 1) is not yet a plant or servo of the runtime.
  static_assert(Model::kNq == Model::kDof, "runtime: floating-base models (kNq != kDof) are not supported yet");
  using Params = typename Model::Params;

  // qdd = M⁻¹(τ − V − G − F) with no external wrench and a still base. False if M is not
  // positive definite at q (qdd is then left untouched).
  bool operator()(const double* q, const double* qd, const double* tau, const Params& p, double* qdd) noexcept {
    static constexpr double kZero3[3] = {0, 0, 0};
    Model::dynamics(q, qd, kZero3, kZero3, kZero3, M_.data(), V_.data(), G_.data(), F_.data(), p);
    std::array<double, kDof> rhs;
    for (int i = 0; i < kDof; ++i) rhs[static_cast<std::size_t>(i)] = tau[i] - V_[static_cast<std::size_t>(i)] - G_[static_cast<std::size_t>(i)] - F_[static_cast<std::size_t>(i)];
    if (!math::cholesky_solve<kDof>(M_, rhs.data())) return false;
    for (int i = 0; i < kDof; ++i) qdd[i] = rhs[static_cast<std::size_t>(i)];
    return true;
  }

 private:
  std::array<double, kDof * kDof> M_{};
  std::array<double, kDof> V_{}, G_{}, F_{};
};

}  // namespace runtime::plant
