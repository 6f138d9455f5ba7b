#pragma once
// A compliant flat ground (z = height, world axes) for the point feet of a floating-base robot
// (issue 16): per foot a normal spring–damper on the penetration that pushes and never pulls, and
// Coulomb friction as a tangential spring–damper to an anchor point on the ground, its force
// limited to μ f_n: while the limit holds the foot sticks (it can only move by the spring's small
// deflection), at the limit the anchor is dragged along so that the foot slides with the force on
// the cone's rim. The feet's positions and velocities come from the model's transforms() and
// frame Jacobians (world axes on a floating base), the generalised force is Σ J_iᵀ f_i; evaluate
// it at every integrator stage (FloatingPlant::step with a callable) with the anchors held over
// the step, then commit() the anchors at the step's end state. Fixed-size arrays only: no
// allocation, no exceptions.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace runtime::plant {

struct GroundParams {
  double height = 0.0;           // m, the ground plane z = height
  double stiffness = 2e4;        // N/m, normal
  double damping = 200.0;        // N s/m, normal (the force is clipped at zero: it never pulls)
  double tangent_stiffness = 2e4;  // N/m, foot to anchor
  double tangent_damping = 200.0;  // N s/m
  double mu = 0.8;               // Coulomb friction coefficient
};

// One foot's contact: the force the ground exerts on it (world axes), and what it was computed from.
struct FootContact {
  std::array<double, 3> force{};     // N
  std::array<double, 3> position{};  // m, the foot's point
  std::array<double, 3> velocity{};  // m/s
  bool touching = false;             // penetrating the ground
  bool sliding = false;              // the tangential force is on the cone's rim
};

// The force law on one foot from its position p, velocity v and anchor a (the x, y of a are used):
// pure, for the tests' hand-computed cases. `anchor_out` is where the anchor must go for the force
// to be consistent (the anchor itself while sticking, dragged while sliding, the foot's point in
// the air, so that it touches down unstretched).
inline FootContact foot_force(const GroundParams& g, const std::array<double, 3>& p, const std::array<double, 3>& v,
                              const std::array<double, 2>& anchor, std::array<double, 2>& anchor_out) noexcept {
  FootContact c;
  c.position = p;
  c.velocity = v;
  const double depth = g.height - p[2];
  if (!(depth > 0)) {
    anchor_out = {p[0], p[1]};
    return c;
  }
  c.touching = true;
  const double fn = std::max(0.0, g.stiffness * depth - g.damping * v[2]);
  double fx = -g.tangent_stiffness * (p[0] - anchor[0]) - g.tangent_damping * v[0];
  double fy = -g.tangent_stiffness * (p[1] - anchor[1]) - g.tangent_damping * v[1];
  const double ft = std::hypot(fx, fy), limit = g.mu * fn;
  anchor_out = anchor;
  if (ft > limit) {
    c.sliding = true;
    const double s = ft > 0 ? limit / ft : 0.0;
    fx *= s, fy *= s;
    // The anchor at which the spring and damper give exactly the capped force.
    anchor_out = {p[0] + (fx + g.tangent_damping * v[0]) / g.tangent_stiffness,
                  p[1] + (fy + g.tangent_damping * v[1]) / g.tangent_stiffness};
  }
  c.force = {fx, fy, fn};
  return c;
}

template <class Model, int kFeet>
class GroundContact {
 public:
  static_assert(Model::kFloatingBase, "GroundContact: a floating-base model (world-axes poses and Jacobians)");
  static_assert(Model::kHasFrameJacobians, "GroundContact: the model's frame_jacobians kernel");
  static constexpr int kNq = Model::kNq, kDof = Model::kDof, kFrames = Model::kFrames;
  using Params = typename Model::Params;
  using Config = std::array<double, static_cast<std::size_t>(kNq)>;
  using Vec = std::array<double, static_cast<std::size_t>(kDof)>;
  using Feet = std::array<FootContact, static_cast<std::size_t>(kFeet)>;

  // frames: the feet's frame indices (Model's frame::NAME).
  GroundContact(const std::array<int, kFeet>& frames, GroundParams g, Params p = {}) noexcept
      : frames_(frames), g_(g), p_(p) {}

  const GroundParams& params() const noexcept { return g_; }
  const std::array<std::array<double, 2>, kFeet>& anchors() const noexcept { return anchors_; }

  // The feet's contacts at (q, v) with the current anchors, and tau += Σ J_iᵀ f_i.
  void apply(const Config& q, const Vec& v, Vec& tau, Feet& feet) const noexcept {
    std::array<std::array<double, 2>, kFeet> next;
    evaluate(q, v, tau, feet, next);
  }
  void apply(const Config& q, const Vec& v, Vec& tau) const noexcept {
    Feet feet;
    apply(q, v, tau, feet);
  }

  // After a step: the anchors that go with the state reached (dragged where sliding, following
  // the feet in the air). Returns the contacts there.
  const Feet& commit(const Config& q, const Vec& v) noexcept {
    Vec unused{};
    std::array<std::array<double, 2>, kFeet> next;
    evaluate(q, v, unused, last_, next);
    anchors_ = next;
    return last_;
  }
  // Anchors at the feet (a fresh touch-down), as at the start.
  void reset(const Config& q) noexcept {
    Vec zero{}, unused{};
    std::array<std::array<double, 2>, kFeet> next;
    for (auto& a : anchors_) a = {0, 0};
    evaluate(q, zero, unused, last_, next);
    for (int i = 0; i < kFeet; ++i) anchors_[ui(i)] = {last_[ui(i)].position[0], last_[ui(i)].position[1]};
    evaluate(q, zero, unused, last_, next);  // the contacts with those anchors
  }
  const Feet& last() const noexcept { return last_; }

 private:
  std::array<int, kFeet> frames_;
  GroundParams g_;
  Params p_;
  std::array<std::array<double, 2>, kFeet> anchors_{};
  Feet last_{};

  static constexpr std::size_t ui(int i) noexcept { return static_cast<std::size_t>(i); }

  void evaluate(const Config& q, const Vec& v, Vec& tau, Feet& feet,
                std::array<std::array<double, 2>, kFeet>& next) const noexcept {
    std::array<double, 16 * static_cast<std::size_t>(kFrames)> T;
    std::array<double, 6 * static_cast<std::size_t>(kDof) * static_cast<std::size_t>(kFrames)> J;
    Model::transforms(q.data(), T.data(), p_);
    Model::frame_jacobians(q.data(), J.data(), p_);
    for (int i = 0; i < kFeet; ++i) {
      const std::size_t f = ui(frames_[ui(i)]);
      const double* Ji = J.data() + f * 6 * ui(kDof);
      std::array<double, 3> p{T[16 * f + 3], T[16 * f + 7], T[16 * f + 11]}, pv{};
      for (std::size_t r = 0; r < 3; ++r)
        for (std::size_t k = 0; k < ui(kDof); ++k) pv[r] += Ji[r * ui(kDof) + k] * v[k];
      feet[ui(i)] = foot_force(g_, p, pv, anchors_[ui(i)], next[ui(i)]);
      if (!feet[ui(i)].touching) continue;
      const auto& F = feet[ui(i)].force;
      for (std::size_t k = 0; k < ui(kDof); ++k)
        tau[k] += Ji[k] * F[0] + Ji[ui(kDof) + k] * F[1] + Ji[2 * ui(kDof) + k] * F[2];
    }
  }
};

}  // namespace runtime::plant
