#pragma once
// Adaptive control on the base parameters β of the generated regressor (τ_id = Y β), SHV ch. 8.
// Both laws start from an estimate β̂₀, adapt β̂ every cycle and expose it; with Γ = 0 each is its
// non-adaptive counterpart on the fixed model β̂₀.
//
// AdaptivePassivity (Slotine–Li 1987, SHV §8.5.3):
//   q̃ = q − q_d,  q̇_r = q̇_d − Λ q̃,  q̈_r = q̈_d − Λ q̃̇,  s = q̇ − q̇_r
//   τ = Y_p(q, q̇, q̇_r, q̈_r) β̂ − K s,          β̂̇ = −Γ Y_pᵀ s
// Y_p is `regressor_passivity`. Closed loop M ṡ + C s + K s = Y_p β̃ (β̃ = β̂ − β), and
// V = ½ sᵀM s + ½ β̃ᵀΓ⁻¹β̃ has V̇ = −sᵀK s: s → 0, hence q̃ → 0, with no acceleration measurement
// and no inverse of M̂.
//
// AdaptiveInverseDynamics (adaptive computed torque, Craig 1987 / SHV §8.4.2):
//   a = q̈_d − Kv q̃̇ − Kp q̃,  τ = Y(q, q̇, a) β̂ = M̂ a + ĥ
//   closed loop  q̃̈ + Kv q̃̇ + Kp q̃ = M̂⁻¹ Y(q, q̇, q̈) β̃
//   β̂̇ = −Γ Y(q, q̇, q̈)ᵀ M̂(q)⁻¹ y,   y_i = q̃̇_i + c_i q̃_i
// y is Bᵀ P e for the Lyapunov function eᵀP e + β̃ᵀΓ⁻¹β̃ with P = [Kp + c Kv, c; c, 1] per joint,
// which is positive definite with AᵀP + PA = −diag(2 c Kp, 2 (Kv − c)) < 0 iff 0 < c < Kv.
// The law needs the joint acceleration q̈. Here it is the backward difference of the measured
// velocity, (q̇_k − q̇_{k−1})/Δt: the mean acceleration over the last cycle, under the torque held
// over it. So the update made at cycle k is the one for cycle k−1 (its q, q̇, q̃, q̃̇ and M̂), one
// cycle late; on hardware that difference amplifies velocity noise by 1/Δt and wants filtering or
// the box below. M̂ column j is Y(q, 0, e_j) β̂ − Y(q, 0, 0) β̂: the regressor is affine in q̈, and
// at the same q̇ (= 0) the friction and Coriolis columns cancel exactly, whatever the friction law.
// If M̂ is not positive definite (β̂ far from physical) the update is skipped that cycle and
// counted (skipped_updates()).
//
// Both: β̂ is integrated by explicit Euler with the cycle's Δt (β̂_{k+1} = β̂_k + Δt β̂̇_k, the
// torque of cycle k uses β̂_k). Two optional robustness modifications, both off by default:
//   - box projection: after each step β̂_i is clipped to [lower_i, upper_i]. With Γ diagonal and
//     the true β inside the box, clipping never increases β̃ᵀΓ⁻¹β̃, so the proofs above still hold;
//     it bounds β̂ under noise, unmodelled dynamics or non-exciting trajectories. It also guards
//     the sampled update: explicit Euler is only stable while Δt Γ ‖Y‖² stays well below the
//     arm's inertia, and a large s (a step far off the path) breaks that at Γ that track well
//     on the path (tests/runtime/test_adaptive.cpp shows the runaway and the box stopping it).
//   - σ-modification (leakage): β̂̇ gains the term −Γ σ (β̂ − β̂₀), a pull towards the prior; bounded
//     β̂ without knowing a box, at the price of a residual error ∝ σ.
// A torque limit saturates the command but not the update, which assumes the law's torque was
// applied: keep the limit out of reach in normal operation or freeze Γ while saturated.
// Noexcept, allocation free, no I/O.

#include <array>
#include <cmath>
#include <cstddef>

#include "runtime/control/gains.hpp"
#include "runtime/control/passivity.hpp"
#include "runtime/control/servo.hpp"
#include "runtime/math/small_linalg.hpp"

namespace runtime::control {

template <int P>
struct AdaptationParams {
  std::array<double, P> gamma{};  // diagonal of Γ (> 0 adapts, 0 freezes that component)
  double sigma = 0.0;             // leakage σ towards β̂₀ (0: none)
  std::array<double, P> lower{}, upper{};  // box for β̂ (used when lower_i < upper_i)
};

template <int P>
AdaptationParams<P> adaptation(double gamma, double sigma = 0.0) noexcept {
  AdaptationParams<P> a;
  a.gamma.fill(gamma);
  a.sigma = sigma;
  return a;
}

// The box center_i ± radius_i (e.g. β̂₀ ± what the prior may be off by); it must contain β.
template <int P>
void set_box(AdaptationParams<P>& a, const std::array<double, P>& center, const std::array<double, P>& radius) noexcept {
  for (std::size_t i = 0; i < static_cast<std::size_t>(P); ++i) {
    a.lower[i] = center[i] - radius[i];
    a.upper[i] = center[i] + radius[i];
  }
}

namespace detail {

// β̂ += Δt (Γ (−g) − Γ σ (β̂ − β̂₀)), then the box: the shared Euler step of both laws.
template <int P>
void adapt_step(std::array<double, P>& beta, const std::array<double, P>& g, const std::array<double, P>& beta0,
                const AdaptationParams<P>& a, double dt) noexcept {
  for (std::size_t i = 0; i < static_cast<std::size_t>(P); ++i) {
    beta[i] -= dt * a.gamma[i] * (g[i] + a.sigma * (beta[i] - beta0[i]));
    if (a.lower[i] < a.upper[i]) beta[i] = beta[i] < a.lower[i] ? a.lower[i] : (beta[i] > a.upper[i] ? a.upper[i] : beta[i]);
  }
}

}  // namespace detail

template <class Model>
class AdaptivePassivity {
 public:
  static constexpr int kDof = Model::kDof;
  static constexpr int kNumBase = Model::kNumBaseParams;
  static constexpr std::size_t kN = static_cast<std::size_t>(kDof);
  static constexpr std::size_t kP = static_cast<std::size_t>(kNumBase);
  using Vec = std::array<double, kN>;
  using Beta = std::array<double, kP>;
  using Params = typename Model::Params;

  // dt: the servo period the estimate is integrated with (torque(q, qd, d, dt) overrides it).
  AdaptivePassivity(PassivityGains<kDof> gains, AdaptationParams<kNumBase> adapt, const Beta& beta0, double dt, Params p = {},
                    Vec torque_limit = {}) noexcept
      : gains_(gains), adapt_(adapt), beta0_(beta0), beta_(beta0), dt_(dt), p_(p), limit_(torque_limit) {}

  const Beta& estimate() const noexcept { return beta_; }
  const Vec& sliding() const noexcept { return s_; }
  // Y_p of the last call: Y_p β̂ is the model part of the torque, Y_p β the true one.
  const std::array<double, kN * kP>& regressor() const noexcept { return Y_; }

  Vec torque(const Vec& q, const Vec& qd, const Desired<kDof>& d) noexcept { return torque(q, qd, d, dt_); }

  Vec torque(const Vec& q, const Vec& qd, const Desired<kDof>& d, double dt) noexcept {
    Vec qr_d{}, qr_dd{};
    for (std::size_t i = 0; i < kN; ++i) {
      const double e = q[i] - d.q[i], ed = qd[i] - d.qd[i];
      qr_d[i] = d.qd[i] - gains_.lambda[i] * e;
      qr_dd[i] = d.qdd[i] - gains_.lambda[i] * ed;
      s_[i] = qd[i] - qr_d[i];
    }
    Model::regressor_passivity(q.data(), qd.data(), qr_d.data(), qr_dd.data(), Y_.data(), p_);
    Vec tau{};
    for (std::size_t i = 0; i < kN; ++i) {
      double t = -gains_.k[i] * s_[i];
      for (std::size_t j = 0; j < kP; ++j) t += Y_[i * kP + j] * beta_[j];
      tau[i] = t;
    }
    // The update uses the unsaturated law's s; saturation is the loop's business.
    const Beta g = math::mul_t<kN, kP>(Y_, s_);
    detail::adapt_step<kNumBase>(beta_, g, beta0_, adapt_, dt);
    saturate<kDof>(tau, limit_);
    return tau;
  }

 private:
  PassivityGains<kDof> gains_;
  AdaptationParams<kNumBase> adapt_;
  Beta beta0_, beta_;
  double dt_;
  Params p_;
  Vec limit_;
  std::array<double, kN * kP> Y_{};
  Vec s_{};
};

template <class Model>
class AdaptiveInverseDynamics {
 public:
  static constexpr int kDof = Model::kDof;
  static constexpr int kNumBase = Model::kNumBaseParams;
  static constexpr std::size_t kN = static_cast<std::size_t>(kDof);
  static constexpr std::size_t kP = static_cast<std::size_t>(kNumBase);
  using Vec = std::array<double, kN>;
  using Beta = std::array<double, kP>;
  using Params = typename Model::Params;
  using Regressor = std::array<double, kN * kP>;

  // c: the weight of q̃ in the update's filtered error y = q̃̇ + c q̃; must satisfy 0 < c < Kv
  // (out of range falls back to Kv/2). dt: the servo period (also the acceleration difference's).
  AdaptiveInverseDynamics(Gains<kDof> gains, Vec c, AdaptationParams<kNumBase> adapt, const Beta& beta0, double dt, Params p = {},
                          Vec torque_limit = {}) noexcept
      : gains_(gains), c_(c), adapt_(adapt), beta0_(beta0), beta_(beta0), dt_(dt), p_(p), limit_(torque_limit) {
    for (std::size_t i = 0; i < kN; ++i)
      if (!(c_[i] > 0 && c_[i] < gains_.kv[i])) c_[i] = 0.5 * gains_.kv[i];
  }

  const Beta& estimate() const noexcept { return beta_; }
  // Cycles whose update was skipped because M̂ was not positive definite.
  long skipped_updates() const noexcept { return skipped_; }
  // Forget the previous cycle (e.g. after a pause): the next call makes no update.
  void reset_history() noexcept { have_prev_ = false; }

  Vec torque(const Vec& q, const Vec& qd, const Desired<kDof>& d) noexcept { return torque(q, qd, d, dt_); }

  Vec torque(const Vec& q, const Vec& qd, const Desired<kDof>& d, double dt) noexcept {
    if (have_prev_ && dt > 0) update(qd, dt);
    Vec a{};
    for (std::size_t i = 0; i < kN; ++i) {
      const double e = q[i] - d.q[i], ed = qd[i] - d.qd[i];
      a[i] = d.qdd[i] - gains_.kv[i] * ed - gains_.kp[i] * e;
      y_prev_[i] = ed + c_[i] * e;
    }
    Model::regressor(q.data(), qd.data(), a.data(), Y_.data(), p_);
    Vec tau{};
    for (std::size_t i = 0; i < kN; ++i) {
      double t = 0;
      for (std::size_t j = 0; j < kP; ++j) t += Y_[i * kP + j] * beta_[j];
      tau[i] = t;
    }
    q_prev_ = q;
    qd_prev_ = qd;
    have_prev_ = true;
    saturate<kDof>(tau, limit_);
    return tau;
  }

  // M̂(q) from the estimate.
  std::array<double, kN * kN> mass_estimate(const Vec& q) noexcept {
    static constexpr Vec kZero{};
    Regressor Y0{}, Yj{};
    Model::regressor(q.data(), kZero.data(), kZero.data(), Y0.data(), p_);
    std::array<double, kN * kN> M{};
    for (std::size_t j = 0; j < kN; ++j) {
      Vec ej{};
      ej[j] = 1.0;
      Model::regressor(q.data(), kZero.data(), ej.data(), Yj.data(), p_);
      for (std::size_t i = 0; i < kN; ++i) {
        double m = 0;
        for (std::size_t k = 0; k < kP; ++k) m += (Yj[i * kP + k] - Y0[i * kP + k]) * beta_[k];
        M[i * kN + j] = m;
      }
    }
    return M;
  }

 private:
  // The update for the previous cycle, now that its mean acceleration is known.
  void update(const Vec& qd, double dt) noexcept {
    Vec qdd{};
    for (std::size_t i = 0; i < kN; ++i) qdd[i] = (qd[i] - qd_prev_[i]) / dt;
    Vec z = y_prev_;
    auto M = mass_estimate(q_prev_);
    if (!math::cholesky_solve<kN>(M, z.data())) {
      ++skipped_;
      return;
    }
    Model::regressor(q_prev_.data(), qd_prev_.data(), qdd.data(), Y_.data(), p_);
    const Beta g = math::mul_t<kN, kP>(Y_, z);
    detail::adapt_step<kNumBase>(beta_, g, beta0_, adapt_, dt);
  }

  Gains<kDof> gains_;
  Vec c_;
  AdaptationParams<kNumBase> adapt_;
  Beta beta0_, beta_;
  double dt_;
  Params p_;
  Vec limit_;
  Regressor Y_{};
  Vec q_prev_{}, qd_prev_{}, y_prev_{};
  bool have_prev_ = false;
  long skipped_ = 0;
};

}  // namespace runtime::control
