#pragma once
// Servo laws over a generated model (Model = NAME::Kernels). Each takes the measured state and
// the desired trajectory point and writes a torque command; all are noexcept and allocation
// free. Controllers never touch I/O: the loop reads sensors and writes actuators around them.
//
//   pd               τ = Kp e + Kv ė
//   pd_gravity       τ = Kp e + Kv ė + G(q)
//   pd_feedforward   τ = τ_id(q_d, q̇_d, q̈_d) + Kp e + Kv ė           (model on the desired path)
//   computed_torque  τ = τ_id(q, q̇, q̈_d + Kv ė + Kp e)                (inverse-dynamics inner loop)
// where e = q_d − q and τ_id is the generated inverse dynamics (M q̈ + V + G + friction), so
// friction compensation with the model's friction law (the CRS lab's) is part of τ_id. Every law
// saturates the result to ±limit when a limit is given.

#include <algorithm>
#include <array>

#include "runtime/control/gains.hpp"

namespace runtime::control {

template <int N>
struct Desired {
  std::array<double, N> q{}, qd{}, qdd{};
};

template <int N>
void saturate(std::array<double, N>& tau, const std::array<double, N>& limit) noexcept {
  for (std::size_t i = 0; i < static_cast<std::size_t>(N); ++i)
    if (limit[i] > 0) tau[i] = std::clamp(tau[i], -limit[i], limit[i]);
}

enum class Law { kPd, kPdGravity, kPdFeedforward, kComputedTorque };

template <class Model>
class Servo {
 public:
  static constexpr int kDof = Model::kDof;
  // A floating base (q has its quaternion: nq = nv + 1) is not yet a plant or servo of the runtime.
  static_assert(Model::kNq == Model::kDof, "runtime: floating-base models (kNq != kDof) are not supported yet");
  using Vec = std::array<double, kDof>;
  using Params = typename Model::Params;

  Servo(Law law, Gains<kDof> gains, Params p = {}, Vec torque_limit = {}) : law_(law), gains_(gains), p_(p), limit_(torque_limit) {}

  void set_law(Law law) noexcept { law_ = law; }
  const Params& params() const noexcept { return p_; }

  Vec torque(const Vec& q, const Vec& qd, const Desired<kDof>& d) noexcept {
    Vec tau{}, fb{};
    for (std::size_t i = 0; i < static_cast<std::size_t>(kDof); ++i)
      fb[i] = gains_.kp[i] * (d.q[i] - q[i]) + gains_.kv[i] * (d.qd[i] - qd[i]);
    switch (law_) {
      case Law::kPd: tau = fb; break;
      case Law::kPdGravity:
        Model::gravity(q.data(), tau.data(), p_);
        for (std::size_t i = 0; i < static_cast<std::size_t>(kDof); ++i) tau[i] += fb[i];
        break;
      case Law::kPdFeedforward:
        Model::inverse_dynamics(d.q.data(), d.qd.data(), d.qdd.data(), tau.data(), p_);
        for (std::size_t i = 0; i < static_cast<std::size_t>(kDof); ++i) tau[i] += fb[i];
        break;
      case Law::kComputedTorque: {
        Vec a{};
        for (std::size_t i = 0; i < static_cast<std::size_t>(kDof); ++i) a[i] = d.qdd[i] + fb[i];
        Model::inverse_dynamics(q.data(), qd.data(), a.data(), tau.data(), p_);
        break;
      }
    }
    saturate<kDof>(tau, limit_);
    return tau;
  }

 private:
  Law law_;
  Gains<kDof> gains_;
  Params p_;
  Vec limit_;
};

}  // namespace runtime::control
