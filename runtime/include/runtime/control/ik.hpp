#pragma once
// Numerical inverse kinematics on a generated model: damped least squares (Levenberg–Marquardt)
// on the generated tool Jacobian and forward kinematics.
//
//   e = (p_d − p(q))                        position-only task, arms with ≤ 5 joints (3 rows)
//   e = (p_d − p(q); log(R_d R(q)ᵀ))         full pose, arms with ≥ 6 joints (6 rows, base axes)
//   Δq = Jᵀ (J Jᵀ + μ² I)⁻¹ e,   |Δq| ≤ max_step
// A step is kept only if it lowers ‖e‖ (then μ shrinks toward `lambda`); otherwise μ grows ×10.
// A target out of reach (or only reachable through a singularity) ends at the closest pose,
// where no step helps: that is reported as kUnreachable. q is always finite: every iterate is
// checked and a rejected one never replaces q. Fixed workspace, no allocation, noexcept.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "runtime/math/small_linalg.hpp"
#include "runtime/math/tool_kinematics.hpp"

namespace runtime::control {

enum class IkStatus {
  kConverged,      // ‖e‖ ≤ tolerance
  kMaxIterations,  // still improving when the iteration cap was hit
  kUnreachable,    // stuck above tolerance: out of reach, or a singularity blocks the way
  kInvalid,        // non-finite target or seed (q left as given)
};

inline const char* to_string(IkStatus s) noexcept {
  switch (s) {
    case IkStatus::kConverged: return "converged";
    case IkStatus::kMaxIterations: return "max_iterations";
    case IkStatus::kUnreachable: return "unreachable";
    case IkStatus::kInvalid: return "invalid";
  }
  return "?";
}

struct IkOptions {
  int max_iterations = 100;
  double tolerance = 1e-10;  // on ‖e‖ (m, and rad for the orientation rows)
  double lambda = 1e-4;      // smallest damping μ
  double max_step = 0.5;     // largest ‖Δq‖ per iteration (rad / m)
};

struct IkResult {
  IkStatus status = IkStatus::kInvalid;
  int iterations = 0;
  double residual = INFINITY;  // ‖e‖ at the returned q
};

struct IkTarget {
  math::Vec3 p{};
  math::Mat3 R{1, 0, 0, 0, 1, 0, 0, 0, 1};  // used by the full-pose task only
};

namespace detail {

// ω with exp([ω]×) = Re (rotation vector), robust near 0 and π.
inline math::Vec3 rotation_log(const math::Mat3& Re) noexcept {
  const double c = std::clamp(0.5 * (Re[0] + Re[4] + Re[8] - 1.0), -1.0, 1.0);
  const double theta = std::acos(c);
  const math::Vec3 v{Re[7] - Re[5], Re[2] - Re[6], Re[3] - Re[1]};  // 2 sin θ · axis
  const double s = std::sin(theta);
  if (s > 1e-6) {
    const double k = theta / (2.0 * s);
    return {k * v[0], k * v[1], k * v[2]};
  }
  if (c > 0) return {0.5 * v[0], 0.5 * v[1], 0.5 * v[2]};  // θ ≈ 0
  // θ ≈ π: axis from the diagonal of (Re + I)/2 = a aᵀ, signs from the largest component.
  std::size_t m = 0;
  for (std::size_t i = 1; i < 3; ++i)
    if (Re[i * 4] > Re[m * 4]) m = i;
  math::Vec3 a{};
  a[m] = std::sqrt(std::max(0.0, 0.5 * (Re[m * 4] + 1.0)));
  for (std::size_t i = 0; i < 3; ++i)
    if (i != m) a[i] = 0.5 * (Re[i * 3 + m] + Re[m * 3 + i]) / (2.0 * a[m]);
  const double n = math::norm(a);
  return {theta * a[0] / n, theta * a[1] / n, theta * a[2] / n};
}

}  // namespace detail

template <class Model>
class InverseKinematics {
 public:
  static constexpr int kDof = Model::kDof;
  static constexpr std::size_t kN = static_cast<std::size_t>(kDof);
  static constexpr std::size_t kTask = kDof >= 6 ? 6 : 3;  // full pose only when it can be met
  using Vec = std::array<double, kN>;
  using Params = typename Model::Params;

  explicit InverseKinematics(IkOptions options = {}, Params p = {}) noexcept : opt_(options), p_(p) {}

  const IkOptions& options() const noexcept { return opt_; }

  // Task error e(q) for the target (position rows first).
  std::array<double, kTask> error(const Vec& q, const IkTarget& target) noexcept {
    std::array<double, kTask> e{};
    math::Vec3 pos;
    math::Mat3 R;
    kin_.pose(q.data(), p_, pos, kTask == 6 ? &R : nullptr);
    for (std::size_t i = 0; i < 3; ++i) e[i] = target.p[i] - pos[i];
    if constexpr (kTask == 6) {
      math::Mat3 Re{};  // R_d Rᵀ
      for (std::size_t i = 0; i < 3; ++i)
        for (std::size_t j = 0; j < 3; ++j)
          for (std::size_t k = 0; k < 3; ++k) Re[i * 3 + j] += target.R[i * 3 + k] * R[j * 3 + k];
      const math::Vec3 w = detail::rotation_log(Re);
      for (std::size_t i = 0; i < 3; ++i) e[3 + i] = w[i];
    }
    return e;
  }

  // q: the seed on entry (warm start), the best solution found on return.
  IkResult solve(const IkTarget& target, Vec& q) noexcept {
    IkResult r;
    if (!math::all_finite(target.p) || !math::all_finite(target.R) || !math::all_finite(q)) return r;
    auto e = error(q, target);
    r.residual = math::norm(e);
    double mu = opt_.lambda;
    for (r.iterations = 0; r.iterations < opt_.max_iterations; ++r.iterations) {
      if (r.residual <= opt_.tolerance) {
        r.status = IkStatus::kConverged;
        return r;
      }
      const auto J = math::top_rows<kTask, kN>(kin_.jacobian(q.data(), p_));
      Vec dq{};
      if (!math::dls_solve<kTask, kN>(J, e, mu, dq)) {
        mu *= 10;
        if (mu > kMaxDamping) break;
        continue;
      }
      const double step = math::norm(dq);
      if (step > opt_.max_step)
        for (auto& v : dq) v *= opt_.max_step / step;
      Vec qn = q;
      for (std::size_t i = 0; i < kN; ++i) qn[i] += dq[i];
      const auto en = error(qn, target);
      const double rn = math::norm(en);
      if (std::isfinite(rn) && math::all_finite(qn) && rn < r.residual) {
        const bool stalled = r.residual - rn < 1e-12 * (1.0 + r.residual) && step < 1e-9;
        q = qn;
        e = en;
        r.residual = rn;
        mu = std::max(opt_.lambda, 0.3 * mu);
        if (stalled) break;
      } else {
        mu *= 10;
        if (mu > kMaxDamping) break;  // no direction lowers the error any more
      }
    }
    if (r.residual <= opt_.tolerance) r.status = IkStatus::kConverged;
    else r.status = r.iterations < opt_.max_iterations ? IkStatus::kUnreachable : IkStatus::kMaxIterations;
    return r;
  }

 private:
  static constexpr double kMaxDamping = 1e6;
  IkOptions opt_;
  Params p_;
  math::ToolKinematics<Model> kin_;
};

}  // namespace runtime::control
