#pragma once
// Task-space interaction control of the tool position (3-D, base axes) on a generated model,
// Siciliano–Sciavicco–Villani–Oriolo ch. 9. Both laws are inverse dynamics in task space: they
// choose a tool acceleration a_x, map it to joints with the translational Jacobian J (top three
// rows of the generated J; square for 3-DOF arms) and J̇q̇, and cancel the measured contact force:
//
//   q̈* = J⁻¹(a_x − J̇q̇)   (damped least squares, λ small: bounded near singularities)
//   τ  = τ_id(q, q̇, q̈*) − Jᵀ f_ext
//
// f_ext is the force the environment exerts on the tool (a wrist force sensor's reading, base
// axes), so the arm obeys M q̈ + n = τ + Jᵀ f_ext. Gains are diagonal (per base axis).
//
// Impedance:  a_x = ẍ_d + Md⁻¹(Dd (ẋ_d − ẋ) + Kd (x_d − x) + f_ext)
//   => Md (ẍ − ẍ_d) + Dd (ẋ − ẋ_d) + Kd (x − x_d) = f_ext: the tool is a mass-spring-damper
//   about x_d; at rest against an obstacle f_ext = Kd (x − x_d).
//
// Parallel force/position (Chiaverini–Sciavicco):  h = −f_ext (force applied to the
//   environment),  f̃ = f_d − h,  x_F = Kf f̃ + Ki ∫f̃ dt,
//   a_x = ẍ_d + Md⁻¹(Dd (ẋ_d − ẋ) + Kp (x_d + x_F − x))
//   The force loop's integral dominates the position loop: in contact, ∫f̃ can only settle when
//   f̃ = 0 along the constraint normal, while along free directions (f_d = 0 there) x → x_d.
//   f_d should point along the constraint normal (into the surface); a tangential f_d cannot be
//   met and would wind the integral up.
// Noexcept, allocation free, no I/O.

#include <array>
#include <cstddef>

#include "runtime/control/servo.hpp"
#include "runtime/math/small_linalg.hpp"
#include "runtime/math/tool_kinematics.hpp"

namespace runtime::control {

struct TaskDesired {
  math::Vec3 x{}, xd{}, xdd{};
};

struct ImpedanceGains {
  math::Vec3 md{1, 1, 1};        // desired apparent mass (kg)
  math::Vec3 dd{40, 40, 40};     // damping (N·s/m)
  math::Vec3 kd{400, 400, 400};  // stiffness (N/m)
};

struct ParallelGains {
  math::Vec3 md{1, 1, 1};        // desired apparent mass (kg)
  math::Vec3 dd{40, 40, 40};     // damping (N·s/m)
  math::Vec3 kp{400, 400, 400};  // position stiffness (N/m)
  math::Vec3 kf{0, 0, 0};        // force proportional compliance (m/N)
  math::Vec3 ki{1e-3, 1e-3, 1e-3};  // force integral compliance (m/(N·s))
};

namespace detail {

// Shared task-space inverse-dynamics core: state x, ẋ and the torque for a tool acceleration.
template <class Model>
class TaskSpaceCore {
 public:
  static constexpr std::size_t kN = static_cast<std::size_t>(Model::kDof);
  using Vec = std::array<double, kN>;
  using Params = typename Model::Params;

  explicit TaskSpaceCore(Params p, double lambda) noexcept : p_(p), lambda_(lambda) {}

  // Updates x, ẋ, J, J̇q̇ at (q, q̇).
  void measure(const Vec& q, const Vec& qd) noexcept {
    x_ = kin_.position(q.data(), p_);
    J_ = math::top_rows<3, kN>(kin_.jacobian(q.data(), p_));
    Model::jacobian_dot(q.data(), qd.data(), Jd_.data(), Jdqd_.data(), p_);
    xd_ = math::mul<3, kN>(J_, qd);
  }
  // τ = τ_id(q, q̇, J⁻¹(a_x − J̇q̇)) − Jᵀ f_ext; needs measure(q, q̇) first.
  Vec torque(const Vec& q, const Vec& qd, const math::Vec3& ax, const math::Vec3& f_ext) noexcept {
    math::Vec3 rhs;
    for (std::size_t i = 0; i < 3; ++i) rhs[i] = ax[i] - Jdqd_[i];
    Vec qdd{};
    if (!math::dls_solve<3, kN>(J_, rhs, lambda_, qdd)) qdd.fill(0.0);
    Vec tau{};
    Model::inverse_dynamics(q.data(), qd.data(), qdd.data(), tau.data(), p_);
    const Vec jf = math::mul_t<3, kN>(J_, f_ext);
    for (std::size_t i = 0; i < kN; ++i) tau[i] -= jf[i];
    return tau;
  }
  const math::Vec3& x() const noexcept { return x_; }
  const math::Vec3& xd() const noexcept { return xd_; }
  const Params& params() const noexcept { return p_; }

 private:
  Params p_;
  double lambda_;
  math::ToolKinematics<Model> kin_;
  std::array<double, 3 * kN> J_{};
  std::array<double, 6 * kN> Jd_{};
  std::array<double, 6> Jdqd_{};
  math::Vec3 x_{}, xd_{};
};

}  // namespace detail

template <class Model>
class ImpedanceControl {
 public:
  static constexpr int kDof = Model::kDof;
  using Vec = std::array<double, static_cast<std::size_t>(kDof)>;
  using Params = typename Model::Params;

  // lambda: DLS damping of the joint-acceleration map (0 = exact inverse; keep small).
  explicit ImpedanceControl(ImpedanceGains gains, Params p = {}, Vec torque_limit = {}, double lambda = 1e-3) noexcept
      : gains_(gains), core_(p, lambda), limit_(torque_limit) {}

  Vec torque(const Vec& q, const Vec& qd, const TaskDesired& d, const math::Vec3& f_ext) noexcept {
    core_.measure(q, qd);
    math::Vec3 ax;
    for (std::size_t i = 0; i < 3; ++i)
      ax[i] = d.xdd[i] + (gains_.dd[i] * (d.xd[i] - core_.xd()[i]) + gains_.kd[i] * (d.x[i] - core_.x()[i]) + f_ext[i]) / gains_.md[i];
    Vec tau = core_.torque(q, qd, ax, f_ext);
    saturate<kDof>(tau, limit_);
    return tau;
  }
  const math::Vec3& x() const noexcept { return core_.x(); }  // tool position at the last call

 private:
  ImpedanceGains gains_;
  detail::TaskSpaceCore<Model> core_;
  Vec limit_;
};

template <class Model>
class ParallelForcePosition {
 public:
  static constexpr int kDof = Model::kDof;
  using Vec = std::array<double, static_cast<std::size_t>(kDof)>;
  using Params = typename Model::Params;

  // dt: the servo period, for the force integral.
  ParallelForcePosition(ParallelGains gains, double dt, Params p = {}, Vec torque_limit = {}, double lambda = 1e-3) noexcept
      : gains_(gains), dt_(dt), core_(p, lambda), limit_(torque_limit) {}

  void reset() noexcept { integral_ = {}; }

  // f_d: force the tool should apply to the environment; f_ext: measured force on the tool.
  Vec torque(const Vec& q, const Vec& qd, const TaskDesired& d, const math::Vec3& f_d, const math::Vec3& f_ext) noexcept {
    core_.measure(q, qd);
    math::Vec3 ax;
    for (std::size_t i = 0; i < 3; ++i) {
      const double ft = f_d[i] + f_ext[i];  // f_d − h with h = −f_ext
      integral_[i] += ft * dt_;
      x_f_[i] = gains_.kf[i] * ft + gains_.ki[i] * integral_[i];
      ax[i] = d.xdd[i] + (gains_.dd[i] * (d.xd[i] - core_.xd()[i]) + gains_.kp[i] * (d.x[i] + x_f_[i] - core_.x()[i])) / gains_.md[i];
    }
    Vec tau = core_.torque(q, qd, ax, f_ext);
    saturate<kDof>(tau, limit_);
    return tau;
  }
  const math::Vec3& x() const noexcept { return core_.x(); }
  const math::Vec3& x_f() const noexcept { return x_f_; }  // the force loop's position offset

 private:
  ParallelGains gains_;
  double dt_;
  detail::TaskSpaceCore<Model> core_;
  Vec limit_;
  math::Vec3 integral_{}, x_f_{};
};

}  // namespace runtime::control
