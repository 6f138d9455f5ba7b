#pragma once
// PD passivity-based control (Slotine–Li, non-adaptive), Spong–Hutchinson–Vidyasagar §8.5:
//
//   q̃ = q − q_d,  q̇_r = q̇_d − Λ q̃,  q̈_r = q̈_d − Λ q̃̇,  s = q̇ − q̇_r = q̃̇ + Λ q̃
//   τ = M(q) q̈_r + C(q, q̇) q̇_r + G(q) + F(q̇) − K s
//
// Unlike computed torque it does not invert the dynamics onto a double integrator; it uses
// Ṁ − 2C skew-symmetric so that V = ½ sᵀM s + q̃ᵀΛK q̃ decreases, which is why C must be the
// Christoffel C of the generated `coriolis` kernel (any other factorisation of V breaks the proof).
// F(q̇) is the model's own friction term at the measured velocity (the F output of `dynamics`,
// zero for frictionless models); it is compensated as measured, not along q̇_r, because the
// friction law (Coulomb band, asymmetric viscous) is not linear in velocity.
// Noexcept, allocation free, no I/O.

#include <array>
#include <cstddef>

#include "runtime/control/servo.hpp"

namespace runtime::control {

template <int N>
struct PassivityGains {
  std::array<double, N> lambda{};  // Λ (1/s): the sliding surface s = q̃̇ + Λ q̃ decays at this rate
  std::array<double, N> k{};       // K (N·m·s/rad): damping on s
};

// The same Λ and K on every joint. Near the desired path each joint behaves like
// m_ii q̃̈ + (K + m_ii Λ) q̃̇ + K Λ q̃ = 0, i.e. the PD gains Kp = KΛ, Kv = K + m_ii Λ.
template <int N>
PassivityGains<N> passivity_gains(double lambda, double k) noexcept {
  PassivityGains<N> g;
  g.lambda.fill(lambda);
  g.k.fill(k);
  return g;
}

template <class Model>
class PassivityPd {
 public:
  static constexpr int kDof = Model::kDof;
  static constexpr std::size_t kN = static_cast<std::size_t>(kDof);
  using Vec = std::array<double, kN>;
  using Params = typename Model::Params;

  PassivityPd(PassivityGains<kDof> gains, Params p = {}, Vec torque_limit = {}) noexcept
      : gains_(gains), p_(p), limit_(torque_limit) {}

  const Params& params() const noexcept { return p_; }
  // s of the last call, for logging (its norm is the law's Lyapunov-relevant error).
  const Vec& sliding() const noexcept { return s_; }

  Vec torque(const Vec& q, const Vec& qd, const Desired<kDof>& d) noexcept {
    static constexpr double kZero3[3] = {0, 0, 0};
    Model::dynamics(q.data(), qd.data(), kZero3, kZero3, kZero3, M_.data(), V_.data(), G_.data(), F_.data(), p_);
    Model::coriolis(q.data(), qd.data(), C_.data(), p_);
    Vec qr_d{}, qr_dd{};
    for (std::size_t i = 0; i < kN; ++i) {
      const double e = q[i] - d.q[i], ed = qd[i] - d.qd[i];
      qr_d[i] = d.qd[i] - gains_.lambda[i] * e;
      qr_dd[i] = d.qdd[i] - gains_.lambda[i] * ed;
      s_[i] = qd[i] - qr_d[i];
    }
    Vec tau{};
    for (std::size_t i = 0; i < kN; ++i) {
      double t = G_[i] + F_[i] - gains_.k[i] * s_[i];
      for (std::size_t j = 0; j < kN; ++j) t += M_[i * kN + j] * qr_dd[j] + C_[i * kN + j] * qr_d[j];
      tau[i] = t;
    }
    saturate<kDof>(tau, limit_);
    return tau;
  }

 private:
  PassivityGains<kDof> gains_;
  Params p_;
  Vec limit_;
  std::array<double, kN * kN> M_{}, C_{};
  Vec V_{}, G_{}, F_{}, s_{};
};

}  // namespace runtime::control
