#pragma once
// A simulated arm: integrates the generated forward dynamics under a commanded torque. The
// integrator is selectable: the source report's Euler (q̇ += q̈Δt, q += q̇Δt + ½q̈Δt²),
// semi-implicit (symplectic) Euler, or classical RK4.

#include <array>

#include "runtime/plant/forward_dynamics.hpp"

namespace runtime::plant {

enum class Integrator { kEuler, kSemiImplicitEuler, kRk4 };

template <class Model>
class SimulatedPlant {
 public:
  static constexpr int kDof = Model::kDof;
  // A floating base (q has its quaternion: nq = nv + 1) is not yet a plant or servo of the runtime.
  static_assert(Model::kNq == Model::kDof, "runtime: floating-base models (kNq != kDof) are not supported yet");
  using Params = typename Model::Params;
  using Vec = std::array<double, kDof>;

  explicit SimulatedPlant(Integrator integrator = Integrator::kRk4, Params p = {}) : integrator_(integrator), p_(p) {}

  void reset(const Vec& q, const Vec& qd) noexcept {
    q_ = q;
    qd_ = qd;
  }
  const Vec& q() const noexcept { return q_; }
  const Vec& qd() const noexcept { return qd_; }
  const Params& params() const noexcept { return p_; }

  // Advances by dt under torque tau held constant over the step. False if the dynamics could not
  // be solved (state unchanged).
  bool step(const Vec& tau, double dt) noexcept {
    Vec a{};
    switch (integrator_) {
      case Integrator::kEuler:
        if (!fd_(q_.data(), qd_.data(), tau.data(), p_, a.data())) return false;
        for (int i = 0; i < kDof; ++i) {
          auto u = static_cast<std::size_t>(i);
          q_[u] += qd_[u] * dt + 0.5 * a[u] * dt * dt;
          qd_[u] += a[u] * dt;
        }
        return true;
      case Integrator::kSemiImplicitEuler:
        if (!fd_(q_.data(), qd_.data(), tau.data(), p_, a.data())) return false;
        for (int i = 0; i < kDof; ++i) {
          auto u = static_cast<std::size_t>(i);
          qd_[u] += a[u] * dt;
          q_[u] += qd_[u] * dt;
        }
        return true;
      case Integrator::kRk4: return rk4(tau, dt);
    }
    return false;
  }

 private:
  Integrator integrator_;
  Params p_;
  Vec q_{}, qd_{};
  ForwardDynamics<Model> fd_;

  bool rk4(const Vec& tau, double dt) noexcept {
    Vec k1q, k1v, k2q, k2v, k3q, k3v, k4q, k4v, qs, vs;
    auto stage = [&](const Vec& q, const Vec& v, Vec& dq, Vec& dv) {
      dq = v;
      return fd_(q.data(), v.data(), tau.data(), p_, dv.data());
    };
    auto shifted = [&](const Vec& base, const Vec& d, double h, Vec& out) {
      for (std::size_t i = 0; i < static_cast<std::size_t>(kDof); ++i) out[i] = base[i] + h * d[i];
    };
    if (!stage(q_, qd_, k1q, k1v)) return false;
    shifted(q_, k1q, dt / 2, qs);
    shifted(qd_, k1v, dt / 2, vs);
    if (!stage(qs, vs, k2q, k2v)) return false;
    shifted(q_, k2q, dt / 2, qs);
    shifted(qd_, k2v, dt / 2, vs);
    if (!stage(qs, vs, k3q, k3v)) return false;
    shifted(q_, k3q, dt, qs);
    shifted(qd_, k3v, dt, vs);
    if (!stage(qs, vs, k4q, k4v)) return false;
    for (std::size_t i = 0; i < static_cast<std::size_t>(kDof); ++i) {
      q_[i] += dt / 6 * (k1q[i] + 2 * k2q[i] + 2 * k3q[i] + k4q[i]);
      qd_[i] += dt / 6 * (k1v[i] + 2 * k2v[i] + 2 * k3v[i] + k4v[i]);
    }
    return true;
  }
};

}  // namespace runtime::plant
