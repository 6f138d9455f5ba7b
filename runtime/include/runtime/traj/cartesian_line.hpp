#pragma once
// Straight-line Cartesian move of the tool origin, p(t) = p0 + s(t)(p1 − p0) with a rest-to-rest
// quintic s: 0 → 1 over the duration, turned into joint space each cycle:
//   q   = IK(p(t))  in closed form when the model has it (gendyn's inverse_kinematics kernel: the
//                   solution nearest the previous cycle's q, so the arm never jumps branch), else
//                   (or when the closed form reports no solution) by damped least squares,
//                   warm-started from the previous cycle's q
//   q̇   = J⁻¹ ṗ              (DLS with small damping, so bounded near singularities)
//   q̈   = J⁻¹ (p̈ − J̇ q̇)
// On arms with ≥ 6 joints the IK is full pose and the orientation is held at the start pose's
// (ω = 0); otherwise it is position-only. sample() is noexcept and allocation free; it is not
// const (it carries the warm start), so sample the cycles in order.

#include <algorithm>
#include <array>
#include <cstddef>

#include <type_traits>

#include "runtime/control/closed_form_ik.hpp"
#include "runtime/control/ik.hpp"
#include "runtime/math/small_linalg.hpp"
#include "runtime/math/tool_kinematics.hpp"
#include "runtime/traj/quintic.hpp"

namespace runtime::traj {

// True for a generated model with closed-form inverse kinematics.
template <class Model>
constexpr bool has_closed_form_ik() noexcept {
  if constexpr (requires { Model::kHasInverseKinematics; }) return Model::kHasInverseKinematics;
  return false;
}

template <class Model>
class CartesianLine {
  static constexpr bool kClosedForm = has_closed_form_ik<Model>();
  struct NoClosedForm {};
  using ClosedSolver = std::conditional_t<kClosedForm, control::ClosedFormIk<Model>, NoClosedForm>;

 public:
  static constexpr int kDof = Model::kDof;
  static constexpr std::size_t kN = static_cast<std::size_t>(kDof);
  static constexpr std::size_t kTask = control::InverseKinematics<Model>::kTask;
  using Vec = std::array<double, kN>;
  using Vec3 = math::Vec3;
  using Params = typename Model::Params;

  struct Point {
    JointSample<kDof> joint;        // q, q̇, q̈ for the servo
    Vec3 x{}, xd{}, xdd{};          // the Cartesian reference
    control::IkResult ik;           // how the IK went on this cycle (converged: the closed form's solution)
    control::ClosedFormResult closed_form;  // the closed form's outcome (kInvalid when not used)
  };

  // From the tool pose at q_start to p_end in `duration` seconds.
  CartesianLine(const Vec& q_start, const Vec3& p_end, double duration, control::IkOptions ik = {},
                Params p = {}, double rate_damping = 1e-4) noexcept
      : p_(p), ik_(ik, p), closed_(make_closed(ik, p)), q_(q_start), p1_(p_end), s_(make_quintic(0.0, 1.0, duration)), lambda_(rate_damping) {
    kin_.pose(q_start.data(), p_, target_.p, &target_.R);  // R held for full-pose arms
    p0_ = target_.p;
  }

  const Vec3& start() const noexcept { return p0_; }
  const Vec3& end() const noexcept { return p1_; }
  double duration() const noexcept { return s_.duration(); }

  Point sample(double t) noexcept {
    Point pt;
    const Sample s = s_.sample(t);
    for (std::size_t i = 0; i < 3; ++i) {
      const double d = p1_[i] - p0_[i];
      pt.x[i] = p0_[i] + s.q * d;
      pt.xd[i] = s.qd * d;
      pt.xdd[i] = s.qdd * d;
    }
    target_.p = pt.x;
    bool solved = false;
    if constexpr (kClosedForm) {
      pt.closed_form = closed_.solve(target_, q_);
      solved = pt.closed_form.status == control::ClosedFormStatus::kOk || pt.closed_form.status == control::ClosedFormStatus::kSingular;
      if (solved) pt.ik = {control::IkStatus::kConverged, 0, pt.closed_form.residual};
    }
    if (!solved) pt.ik = ik_.solve(target_, q_);  // q_ stays finite whatever the outcome
    pt.joint.q = q_;
    const auto J = math::top_rows<kTask, kN>(kin_.jacobian(q_.data(), p_));
    std::array<double, kTask> v{};
    for (std::size_t i = 0; i < 3; ++i) v[i] = pt.xd[i];
    if (!math::dls_solve<kTask, kN>(J, v, lambda_, pt.joint.qd)) pt.joint.qd.fill(0.0);
    Model::jacobian_dot(q_.data(), pt.joint.qd.data(), Jd_.data(), Jdqd_.data(), p_);
    std::array<double, kTask> a{};
    for (std::size_t i = 0; i < kTask; ++i) a[i] = (i < 3 ? pt.xdd[i] : 0.0) - Jdqd_[i];
    if (!math::dls_solve<kTask, kN>(J, a, lambda_, pt.joint.qdd)) pt.joint.qdd.fill(0.0);
    return pt;
  }

 private:
  Params p_;
  static ClosedSolver make_closed(const control::IkOptions& ik, const Params& p) noexcept {
    if constexpr (kClosedForm) {
      typename ClosedSolver::Options o;
      o.tolerance = std::max(1e-8, ik.tolerance);
      return ClosedSolver(o, p);
    } else {
      (void)ik, (void)p;
      return {};
    }
  }

  control::InverseKinematics<Model> ik_;
  ClosedSolver closed_;
  math::ToolKinematics<Model> kin_;
  Vec q_;
  Vec3 p0_{}, p1_;
  control::IkTarget target_;
  Quintic s_;
  double lambda_;
  std::array<double, 6 * kN> Jd_{};
  std::array<double, 6> Jdqd_{};
};

}  // namespace runtime::traj
