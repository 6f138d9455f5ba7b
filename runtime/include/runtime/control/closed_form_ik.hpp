#pragma once
// Closed-form inverse kinematics on a generated model: the generator's candidates
// (Model::inverse_kinematics, derived from the chain by gendyn, see gendyn/sym/ik.hpp), checked,
// enumerated, and the one nearest the current configuration chosen, as the source reports
// recommend for continuous motion.
//
// For every candidate: revolute angles are moved by whole turns to the representative nearest
// the current q that lies within the limits; the candidate is kept only if its forward
// kinematics reproduces the target (position within `tolerance` metres, and for arms of four or
// more joints every rotation entry within `tolerance`), which removes the spurious roots that
// squared lengths admit and the clamped ones of an unreachable target; duplicates are merged.
// A finite candidate that misses although its branch reaches the target (the kernel's reach[k] is
// not negative) is polished by damped least squares (at most `polish_iterations`,
// InverseKinematics): at a singular target the closed form's pivot vanishes and a joint the
// target leaves free (e.g. wrist_3 with the wrist axes aligned) comes out arbitrary, so later
// joints miss; a few Newton steps from there land on a true solution. Branches that cannot reach
// are never polished, so a generic solve costs the kernel and one forward kinematics per
// candidate.
// Outcomes, reported rather than returned as NaNs:
//   kOk           q = the kept solution nearest the current configuration (joint-space distance);
//   kSingular     the same q, but the task Jacobian there is (nearly) rank deficient: its smallest
//                 singular value is below `singular_tolerance`, so near this pose some direction
//                 cannot be moved in and the solutions merge (stretched elbow, wrist on the base
//                 axis, aligned wrist axes);
//   kOutOfLimits  the target is reachable only outside the joint limits (q unchanged);
//   kUnreachable  no candidate reaches the target: outside the workspace (q unchanged);
//   kInvalid      non-finite target or current q (q unchanged).
// Fixed workspace, no allocation, noexcept.

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <span>

#include "runtime/control/ik.hpp"
#include "runtime/math/small_linalg.hpp"
#include "runtime/math/tool_kinematics.hpp"

namespace runtime::control {

enum class ClosedFormStatus { kOk, kSingular, kOutOfLimits, kUnreachable, kInvalid };

inline const char* to_string(ClosedFormStatus s) noexcept {
  switch (s) {
    case ClosedFormStatus::kOk: return "ok";
    case ClosedFormStatus::kSingular: return "singular";
    case ClosedFormStatus::kOutOfLimits: return "out_of_limits";
    case ClosedFormStatus::kUnreachable: return "unreachable";
    case ClosedFormStatus::kInvalid: return "invalid";
  }
  return "?";
}

template <std::size_t N>
struct ClosedFormOptions {
  double tolerance = 1e-8;           // on the forward-kinematics check (m, and rotation entries)
  double singular_tolerance = 1e-6;  // smallest singular value of the task Jacobian
  int polish_iterations = 30;        // per missing candidate (0: no polishing)
  std::array<double, N> q_min, q_max;
  ClosedFormOptions() noexcept {
    q_min.fill(-std::numeric_limits<double>::infinity());
    q_max.fill(std::numeric_limits<double>::infinity());
  }
};

struct ClosedFormResult {
  ClosedFormStatus status = ClosedFormStatus::kInvalid;
  int solutions = 0;        // distinct solutions within the limits (solutions() lists them)
  int chosen = -1;          // index of q among them
  double sigma_min = 0.0;   // smallest singular value of the task Jacobian at q
  double residual = INFINITY;  // forward-kinematics error of q
  int polished = 0;         // candidates that needed polishing to become solutions
};

template <class Model>
class ClosedFormIk {
  static_assert(Model::kHasInverseKinematics, "the model has no closed-form inverse kinematics (gendyn says why); use InverseKinematics");

 public:
  static constexpr int kDof = Model::kDof;
  static constexpr std::size_t kN = static_cast<std::size_t>(kDof);
  static constexpr std::size_t kCandidates = static_cast<std::size_t>(Model::kIkSolutions);
  static constexpr bool kPositionOnly = Model::kIkPositionOnly;
  static constexpr std::size_t kTask = kPositionOnly ? 3 : 6;
  using Vec = std::array<double, kN>;
  using Params = typename Model::Params;
  using Options = ClosedFormOptions<kN>;

  explicit ClosedFormIk(Options options = {}, Params p = {}) noexcept
      : opt_(options), p_(p), polish_(IkOptions{options.polish_iterations, 0.1 * options.tolerance, 1e-4, 0.5}, p) {}

  const Options& options() const noexcept { return opt_; }

  // q: the current configuration on entry; the chosen solution on return (kOk, kSingular).
  ClosedFormResult solve(const IkTarget& target, Vec& q) noexcept {
    ClosedFormResult r;
    count_ = 0;
    if (!math::all_finite(target.p) || !math::all_finite(target.R) || !math::all_finite(q)) return r;
    std::array<double, 16> T{target.R[0], target.R[1], target.R[2], target.p[0], target.R[3], target.R[4], target.R[5], target.p[1],
                             target.R[6], target.R[7], target.R[8], target.p[2], 0.0, 0.0, 0.0, 1.0};
    Model::inverse_kinematics(T.data(), candidates_.data(), reach_.data(), p_);
    bool outside_limits = false;
    for (std::size_t k = 0; k < kCandidates; ++k) {
      Vec c;
      for (std::size_t j = 0; j < kN; ++j) c[j] = candidates_[k * kN + j];
      if (!math::all_finite(c)) continue;
      if (error(c, target) > opt_.tolerance) {
        if (opt_.polish_iterations <= 0 || !(reach_[k] > -1e-9)) continue;
        polish_.solve(target, c);
        if (!math::all_finite(c) || error(c, target) > opt_.tolerance) continue;
        ++r.polished;
      }
      if (!place(c, q)) {
        outside_limits = true;
        continue;
      }
      bool duplicate = false;
      for (std::size_t i = 0; i < count_ && !duplicate; ++i) duplicate = distance(solutions_[i], c) < 1e-7;
      if (!duplicate) solutions_[count_++] = c;
    }
    r.solutions = static_cast<int>(count_);
    if (count_ == 0) {
      r.status = outside_limits ? ClosedFormStatus::kOutOfLimits : ClosedFormStatus::kUnreachable;
      return r;
    }
    std::size_t best = 0;
    for (std::size_t i = 1; i < count_; ++i)
      if (distance(solutions_[i], q) < distance(solutions_[best], q)) best = i;
    q = solutions_[best];
    r.chosen = static_cast<int>(best);
    r.residual = error(q, target);
    r.sigma_min = sigma_min(q);
    r.status = r.sigma_min < opt_.singular_tolerance ? ClosedFormStatus::kSingular : ClosedFormStatus::kOk;
    return r;
  }

  // The distinct solutions within the limits found by the last solve().
  std::span<const Vec> solutions() const noexcept { return {solutions_.data(), count_}; }

  // Smallest singular value of the task Jacobian (position rows, or all six) at q (inverse
  // iteration on JᵀJ: exact near a singularity, an upper bound far from one).
  double sigma_min(const Vec& q) noexcept {
    const auto& J = kin_.jacobian(q.data(), p_);
    std::array<double, kN * kN> JtJ{};
    for (std::size_t i = 0; i < kN; ++i)
      for (std::size_t j = 0; j < kN; ++j)
        for (std::size_t r = 0; r < kTask; ++r) JtJ[i * kN + j] += J[r * kN + i] * J[r * kN + j];
    return std::sqrt(std::fmax(0.0, math::min_eigenvalue_psd<kN>(JtJ)));
  }

  // Forward-kinematics error: position distance, and (arms of four or more joints) the largest
  // rotation-entry difference.
  double error(const Vec& q, const IkTarget& target) noexcept {
    math::Vec3 pos;
    math::Mat3 R;
    kin_.pose(q.data(), p_, pos, kPositionOnly ? nullptr : &R);
    const double dx = pos[0] - target.p[0], dy = pos[1] - target.p[1], dz = pos[2] - target.p[2];
    double e = std::sqrt(dx * dx + dy * dy + dz * dz);
    if constexpr (!kPositionOnly)
      for (std::size_t i = 0; i < 9; ++i) e = std::fmax(e, std::fabs(R[i] - target.R[i]));
    return e;
  }

 private:
  // Revolute angles: the whole-turn representative nearest the current q within the limits.
  bool place(Vec& c, const Vec& q) const noexcept {
    constexpr double kTurn = 2.0 * std::numbers::pi;
    for (std::size_t j = 0; j < kN; ++j) {
      const double lo = opt_.q_min[j], hi = opt_.q_max[j];
      if (!Model::kPrismatic[j]) {
        double a = c[j] + kTurn * std::round((q[j] - c[j]) / kTurn);
        if (a > hi) a -= kTurn * std::ceil((a - hi) / kTurn);
        if (a < lo) a += kTurn * std::ceil((lo - a) / kTurn);
        c[j] = a;
      }
      if (c[j] < lo - 1e-12 || c[j] > hi + 1e-12) return false;
    }
    return true;
  }

  static double distance(const Vec& a, const Vec& b) noexcept {
    double s = 0;
    for (std::size_t j = 0; j < kN; ++j) s += (a[j] - b[j]) * (a[j] - b[j]);
    return std::sqrt(s);
  }

  Options opt_;
  Params p_;
  InverseKinematics<Model> polish_;
  math::ToolKinematics<Model> kin_;
  std::array<double, kCandidates * kN> candidates_{};
  std::array<double, kCandidates> reach_{};
  std::array<Vec, kCandidates> solutions_{};
  std::size_t count_ = 0;
};

}  // namespace runtime::control
