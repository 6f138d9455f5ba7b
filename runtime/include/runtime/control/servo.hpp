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
//
// A floating base (Model::kFloatingBase, q of kNq = kDof + 1 entries with the base's quaternion):
// e = q_d ⊖ q, the configuration difference of math/configuration.hpp (the base's position and
// rotation errors in its own axes, then the joints'), and τ's first six rows are the wrench the
// law asks of the base, which no actuator gives: a robot on its feet gets it from its contacts
// (control/whole_body.hpp); zero gains on the base make pd and pd_gravity joint servos. A
// configuration whose quaternion is not of unit norm (math::valid) never reaches a kernel: the
// command is NaN, so that the safety monitor latches its safe state on it as on any non-finite
// command (its own check of the measured quaternion, kInvalidConfiguration, comes first), and
// invalid_input() says why.

#include <algorithm>
#include <array>
#include <limits>

#include "runtime/control/gains.hpp"
#include "runtime/math/configuration.hpp"

namespace runtime::control {

// A desired point: q of NQ entries (a floating base's kNq), its velocity and acceleration of N.
template <int N, int NQ = N>
struct Desired {
  std::array<double, NQ> q{};
  std::array<double, N> qd{}, qdd{};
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
  static constexpr int kDof = Model::kDof, kNq = Model::kNq;
  using Vec = std::array<double, kDof>;
  using Config = std::array<double, kNq>;
  using Params = typename Model::Params;

  Servo(Law law, Gains<kDof> gains, Params p = {}, Vec torque_limit = {}) : law_(law), gains_(gains), p_(p), limit_(torque_limit) {}

  void set_law(Law law) noexcept { law_ = law; }
  const Params& params() const noexcept { return p_; }
  // The last torque() was refused its input (floating base: q or q_d not a valid configuration).
  bool invalid_input() const noexcept { return invalid_; }

  Vec torque(const Config& q, const Vec& qd, const Desired<kDof, kNq>& d) noexcept {
    Vec tau{};
    if constexpr (math::floating_base<Model>()) {
      invalid_ = !math::valid<Model>(q) || !math::valid<Model>(d.q);
      if (invalid_) {
        tau.fill(std::numeric_limits<double>::quiet_NaN());
        return tau;
      }
    }
    Vec fb = math::difference<Model>(q, d.q);
    for (std::size_t i = 0; i < static_cast<std::size_t>(kDof); ++i) fb[i] = gains_.kp[i] * fb[i] + gains_.kv[i] * (d.qd[i] - qd[i]);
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
  bool invalid_ = false;
};

}  // namespace runtime::control
