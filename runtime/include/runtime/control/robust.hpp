#pragma once
// Robust inverse dynamics (Spong–Hutchinson–Vidyasagar §8.4.1): computed torque on the nominal
// model with an outer-loop term that absorbs bounded model error.
//
//   q̃ = q − q_d,  e = (q̃, q̃̇),  A = [0 I; −Kp −Kd],  Aᵀ P + P A = −Q,  Q = diag(q_p I, q_v I)
//   w = Bᵀ P e   (B = [0; I]; per joint w_i = p12_i q̃_i + p22_i q̃̇_i)
//   δa = −ρ w/‖w‖ if ‖w‖ > ε,   −ρ w/ε otherwise          (boundary layer: no chattering)
//   a  = q̈_d − Kp q̃ − Kd q̃̇ + δa,   τ = M̂(q) a + Ĉ(q,q̇) q̇ + Ĝ(q) + F̂(q̇)   (= τ_id(q, q̇, a))
//
// ρ (rad/s²) must bound the acceleration-level uncertainty ‖η‖, η = M⁻¹(M̃ a + Ñ) + M⁻¹ d for
// model error M̃, Ñ and disturbance torque d; then ‖w‖ is driven into the layer ‖w‖ ≤ ε and the
// tracking error is ultimately bounded, shrinking with ε (smaller ε, tighter but stiffer). With
// ρ = 0 the law is computed torque. Kp, Kd diagonal, so P is block diagonal and solved per joint
// in closed form. Q sets the direction of w: with Spong's Q = I, w ≈ (q̃ + (Kp/Kd) q̃̇)/(2Kp)
// leans on velocity and the robust term barely stiffens the position loop; q_p ≫ q_v gives
// w ∝ q̃ + q̃̇/Kd, a faster surface. Inside the layer δa is the linear gain ρ/ε on w, so ρ/ε·p22
// (the added velocity gain) must stay well below 2/Δt for the sampled loop.
// Noexcept, allocation free, no I/O.

#include <array>
#include <cmath>
#include <cstddef>

#include "runtime/control/gains.hpp"
#include "runtime/control/servo.hpp"

namespace runtime::control {

struct RobustParams {
  double rho = 0.0;      // ρ: bound on the acceleration uncertainty (rad/s²)
  double epsilon = 0.1;  // ε: boundary-layer width on ‖w‖ (> 0, in the units of w)
  double q_position = 1.0;  // Q's position block weight q_p (> 0)
  double q_velocity = 1.0;  // Q's velocity block weight q_v (> 0)
};

template <class Model>
class RobustInverseDynamics {
 public:
  static constexpr int kDof = Model::kDof;
  static constexpr std::size_t kN = static_cast<std::size_t>(kDof);
  using Vec = std::array<double, kN>;
  using Params = typename Model::Params;

  RobustInverseDynamics(Gains<kDof> gains, RobustParams robust, Params p = {}, Vec torque_limit = {}) noexcept
      : gains_(gains), robust_(robust), p_(p), limit_(torque_limit) {
    // Per joint 2×2 Lyapunov equation with Q_i = diag(q_p, q_v):
    // p12 = q_p/(2 kp), p22 = (2 p12 + q_v)/(2 kd)  (p11 = kp p22 + kd p12 is not needed for w).
    // Gains must be positive for A to be Hurwitz; non-positive ones fall back to 1.
    for (std::size_t i = 0; i < kN; ++i) {
      const double kp = gains_.kp[i] > 0 ? gains_.kp[i] : 1.0, kd = gains_.kv[i] > 0 ? gains_.kv[i] : 1.0;
      p12_[i] = robust_.q_position / (2.0 * kp);
      p22_[i] = (2.0 * p12_[i] + robust_.q_velocity) / (2.0 * kd);
    }
    if (!(robust_.epsilon > 0)) robust_.epsilon = 1e-6;
  }

  const Params& params() const noexcept { return p_; }
  const Vec& w() const noexcept { return w_; }  // Bᵀ P e of the last call

  Vec torque(const Vec& q, const Vec& qd, const Desired<kDof>& d) noexcept {
    Vec a{};
    double wn = 0;
    for (std::size_t i = 0; i < kN; ++i) {
      const double e = q[i] - d.q[i], ed = qd[i] - d.qd[i];
      w_[i] = p12_[i] * e + p22_[i] * ed;
      wn += w_[i] * w_[i];
      a[i] = d.qdd[i] - gains_.kp[i] * e - gains_.kv[i] * ed;
    }
    wn = std::sqrt(wn);
    const double scale = robust_.rho / (wn > robust_.epsilon ? wn : robust_.epsilon);
    for (std::size_t i = 0; i < kN; ++i) a[i] -= scale * w_[i];
    Vec tau{};
    Model::inverse_dynamics(q.data(), qd.data(), a.data(), tau.data(), p_);
    saturate<kDof>(tau, limit_);
    return tau;
  }

 private:
  Gains<kDof> gains_;
  RobustParams robust_;
  Params p_;
  Vec limit_, p12_{}, p22_{}, w_{};
};

}  // namespace runtime::control
