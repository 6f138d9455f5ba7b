#pragma once
// A simulated free-flying robot (a model generated with --base floating, Model::kFloatingBase):
// q = (x, y, z, qx, qy, qz, qw, joints) with kNq = kDof + 1 entries, qd = (v, ω in base axes,
// joints). RK4 on the configuration's rate (ṗ = R(quat) v, quat' = ½ quat ⊗ (ω, 0), the joints'
// velocities), the accelerations from the model's generated forward_dynamics kernel; the
// quaternion is renormalised after every step so that it stays a rotation. The applied forces'
// first six entries are the wrench on the base (base axes, about its origin); zero for a robot in
// flight. Fixed-size arrays only: no allocation, no exceptions.

#include <array>
#include <cmath>
#include <cstddef>

#include "runtime/math/configuration.hpp"

namespace runtime::plant {

template <class Model>
class FloatingPlant {
 public:
  static_assert(Model::kFloatingBase, "FloatingPlant: a model generated with --base floating");
  static_assert(Model::kHasForwardDynamics, "FloatingPlant: the model's forward_dynamics kernel (--kernels)");
  static constexpr int kNq = Model::kNq, kDof = Model::kDof;
  using Params = typename Model::Params;
  using Config = std::array<double, static_cast<std::size_t>(kNq)>;
  using Vec = std::array<double, static_cast<std::size_t>(kDof)>;

  explicit FloatingPlant(Params p = {}) : p_(p) {}

  // False (state unchanged) if q is not a valid configuration (valid()).
  bool reset(const Config& q, const Vec& qd) noexcept {
    if (!valid(q)) return false;
    q_ = q;
    qd_ = qd;
    return true;
  }
  const Config& q() const noexcept { return q_; }
  const Vec& qd() const noexcept { return qd_; }

  // Finite, with a quaternion of unit norm to within `tol`: what the kernels take as a rotation.
  static bool valid(const Config& q, double tol = math::kUnitQuaternionTolerance) noexcept { return math::valid<Model>(q, tol); }

  // dq/dt at (q, qd): ṗ = R v, quat' = ½ quat ⊗ (ω, 0), the joints' velocities.
  static Config rate(const Config& q, const Vec& v) noexcept {
    const math::quat::Quat r0{q[3], q[4], q[5], q[6]};
    const math::quat::V3 pd = math::quat::rotate(r0, {v[0], v[1], v[2]});
    const math::quat::Quat qd = math::quat::multiply(r0, {v[3], v[4], v[5], 0});
    Config r{};
    for (std::size_t i = 0; i < 3; ++i) r[i] = pd[i];
    for (std::size_t i = 0; i < 4; ++i) r[3 + i] = 0.5 * qd[i];
    for (std::size_t i = 7; i < static_cast<std::size_t>(kNq); ++i) r[i] = v[i - 1];
    return r;
  }

  // Advances by dt under applied forces tau held over the step. False (state unchanged) if the
  // state or an acceleration stops being finite.
  bool step(const Vec& tau, double dt) noexcept {
    return step(tau, dt, [](const Config&, const Vec&, Vec&) noexcept {});
  }
  // The same with state-dependent forces on top: extra(q, v, tau_stage) adds to tau_stage (which
  // starts as tau) the generalised forces at each RK4 stage's state — a ground's Σ J_iᵀ f_i.
  template <class Extra>
  bool step(const Vec& tau, double dt, Extra&& extra) noexcept {
    Config k1q, k2q, k3q, k4q, qs;
    Vec k1v, k2v, k3v, k4v, vs;
    auto stage = [&](const Config& q, const Vec& v, Config& dq, Vec& dv) {
      dq = rate(q, v);
      Vec applied = tau;
      extra(q, v, applied);
      call_fd(q, v, applied, dv);
      for (double a : dv)
        if (!std::isfinite(a)) return false;
      return true;
    };
    auto shift = [](const auto& base, const auto& d, double h, auto& out) {
      for (std::size_t i = 0; i < base.size(); ++i) out[i] = base[i] + h * d[i];
    };
    if (!stage(q_, qd_, k1q, k1v)) return false;
    shift(q_, k1q, dt / 2, qs);
    shift(qd_, k1v, dt / 2, vs);
    if (!stage(qs, vs, k2q, k2v)) return false;
    shift(q_, k2q, dt / 2, qs);
    shift(qd_, k2v, dt / 2, vs);
    if (!stage(qs, vs, k3q, k3v)) return false;
    shift(q_, k3q, dt, qs);
    shift(qd_, k3v, dt, vs);
    if (!stage(qs, vs, k4q, k4v)) return false;
    Config q = q_;
    Vec v = qd_;
    for (std::size_t i = 0; i < q.size(); ++i) q[i] += dt / 6 * (k1q[i] + 2 * k2q[i] + 2 * k3q[i] + k4q[i]);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] += dt / 6 * (k1v[i] + 2 * k2v[i] + 2 * k3v[i] + k4v[i]);
    const double n = std::sqrt(q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]);
    if (!(n > 0) || !std::isfinite(n)) return false;
    for (std::size_t i = 3; i < 7; ++i) q[i] /= n;
    q_ = q;
    qd_ = v;
    return true;
  }

 private:
  Params p_;
  Config q_{0, 0, 0, 0, 0, 0, 1};
  Vec qd_{};

  void call_fd(const Config& q, const Vec& v, const Vec& tau, Vec& a) const noexcept {
    Model::forward_dynamics(q.data(), v.data(), tau.data(), a.data(), p_);
  }
};

}  // namespace runtime::plant
