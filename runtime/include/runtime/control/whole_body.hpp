#pragma once
// A whole-body controller for a floating-base robot on point contacts (issue 16), on the generated
// kernels: each cycle it reads M (mass_matrix), the bias h (bias, or inverse_dynamics at zero
// acceleration when the model has no bias kernel), the stance feet's Jacobians (frame_jacobians),
// the centroidal momentum matrix A_G with Ȧ_G q̇ (centroidal_momentum) and the centre of mass,
// and solves one dense QP over the accelerations q̈ and the contact forces f (world axes, ground
// on foot):
//
//   min  Σ_k w_k |A_k q̈ − b_k|² + w_f |f|² + w_a |q̈|²     the tasks: CoM acceleration (A_G's linear rows
//                                                          over the mass), angular-momentum damping
//                                                          (A_G's angular rows), base orientation, posture
//   s.t. (M q̈ + h)_base = (J_cᵀ f)_base                    the six unactuated rows
//        J_i q̈ + J̇_i q̇ = 0 (stance),  f_i = 0 (swing)      the stance feet do not accelerate
//        f_z ≥ f_min, |f_x|, |f_y| ≤ μ/√2 f_z              the pyramid inscribed in the cone μ
//        |τ_j| ≤ τ_max, τ_j = (M q̈ + h − J_cᵀ f)_j          the actuators' limit (optional)
//
// and returns τ = (0, joint rows of M q̈ + h − J_cᵀ f). The QP is solved by a primal–dual
// interior-point method (Mehrotra's predictor–corrector) on fixed-size arrays: every iteration one
// LU factorisation (partial pivoting) of the KKT matrix [H + Cᵀ(Z/S)C, Eᵀ; E, 0], at most
// kMaxIterations of them; a QP it cannot solve (infeasible, not converged, not finite) is reported
// in Output::status, never thrown. The feet's drift terms J̇_i q̇ come from the caller (the
// generated frame_jacobians_dot gives every frame's).
// No allocation; the workspace is the controller's.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include "runtime/math/cholesky.hpp"
#include "runtime/math/quaternion.hpp"

namespace runtime::control {

enum class WbcStatus { kOk, kNotConverged, kSingular, kNotFinite };

inline const char* to_string(WbcStatus s) noexcept {
  switch (s) {
    case WbcStatus::kOk: return "ok";
    case WbcStatus::kNotConverged: return "the QP did not converge (infeasible or too many iterations)";
    case WbcStatus::kSingular: return "the KKT matrix was singular";
    case WbcStatus::kNotFinite: return "a non-finite input or iterate";
  }
  return "?";
}

// min ½ xᵀHx + gᵀx  s.t.  E x = e,  C x ≤ d, by a primal–dual interior-point method. H must be
// positive semidefinite, positive definite on E's null space, and E of full row rank (else kSingular).
template <int N, int ME, int MI>
class DenseQp {
 public:
  static constexpr std::size_t kN = N, kME = ME, kMI = MI;
  static constexpr int kMaxIterations = 60;
  std::array<double, kN * kN> H{};
  std::array<double, kN> g{};
  std::array<double, kME * kN> E{};
  std::array<double, kME> e{};
  std::array<double, kMI * kN> C{};
  std::array<double, kMI> d{};

  std::array<double, kN> x{};
  std::array<double, kME> y{};
  std::array<double, kMI> z{}, s{};
  int iterations = 0;
  // On the residuals and on sᵀz / MI, relative to the data's size. The equalities hold to rounding
  // from the first step on (each Newton step keeps them); tighter than 1e-9 the KKT matrix, whose
  // Z/S terms grow as 1/μ, loses more digits than a step gains.
  double tolerance = 1e-9;

  WbcStatus solve() noexcept {
    const double scale = 1.0 + std::max({max_abs(H), max_abs(g), max_abs(E), max_abs(e), max_abs(C), max_abs(d)});
    if (!std::isfinite(scale)) return WbcStatus::kNotFinite;
    // Start: the equality-constrained minimiser (no inequalities), slacks pushed to at least 1.
    x.fill(0), y.fill(0), z.fill(0), s.fill(1);
    if (!factor()) return WbcStatus::kSingular;
    residuals();
    for (std::size_t i = 0; i < kMI; ++i) rc_[i] = 0;
    for (std::size_t i = 0; i < kMI; ++i) ri_[i] = 0;  // the slacks are not fixed yet
    direction();
    for (std::size_t i = 0; i < kN; ++i) x[i] += dx_[i];
    for (std::size_t i = 0; i < kME; ++i) y[i] += dy_[i];
    for (std::size_t i = 0; i < kMI; ++i) {
      double r = d[i];
      for (std::size_t k = 0; k < kN; ++k) r -= C[i * kN + k] * x[k];
      s[i] = std::max(r, 1.0);
      z[i] = 1.0;
    }
    for (iterations = 0; iterations < kMaxIterations; ++iterations) {
      residuals();
      double mu = 0;
      for (std::size_t i = 0; i < kMI; ++i) mu += s[i] * z[i];
      mu /= static_cast<double>(kMI > 0 ? kMI : 1);
      const double worst = std::max({max_abs(rd_), max_abs(re_), max_abs(ri_)});
      // Iterates running away: no feasible point (the multipliers of an infeasible QP grow without bound).
      if (!(std::max(max_abs(x), max_abs(z)) < 1e12 * scale)) return WbcStatus::kNotConverged;
      if (!std::isfinite(worst) || !std::isfinite(mu)) return WbcStatus::kNotFinite;
      if (worst <= tolerance * scale && mu <= tolerance * scale) return WbcStatus::kOk;
      if (!factor()) return WbcStatus::kSingular;
      // Predictor: the affine direction (no centring).
      for (std::size_t i = 0; i < kMI; ++i) rc_[i] = s[i] * z[i];
      direction();
      const double a_aff = step_length(1.0);
      double mu_aff = 0;
      for (std::size_t i = 0; i < kMI; ++i) mu_aff += (s[i] + a_aff * ds_[i]) * (z[i] + a_aff * dz_[i]);
      mu_aff /= static_cast<double>(kMI > 0 ? kMI : 1);
      const double sigma = mu > 0 ? std::pow(std::clamp(mu_aff / mu, 0.0, 1.0), 3) : 0.0;
      // Corrector: centred, with the predictor's second-order term. The centring target stays at a
      // tenth of the tolerance: pushing μ further only makes the KKT matrix (its Z/S terms grow as
      // 1/μ) lose digits, and at a degenerate solution (forces on the friction pyramid's edge) the
      // residuals then grew past the tolerance again, from 2.9e-9 to 3e-7, as μ went to 1e-15.
      const double target = std::max(sigma * mu, 0.1 * tolerance * scale);
      for (std::size_t i = 0; i < kMI; ++i) rc_[i] = s[i] * z[i] + ds_[i] * dz_[i] - target;
      direction();
      const double a = std::min(1.0, 0.995 * step_length(1.0 / 0.995));
      for (std::size_t i = 0; i < kN; ++i) x[i] += a * dx_[i];
      for (std::size_t i = 0; i < kME; ++i) y[i] += a * dy_[i];
      for (std::size_t i = 0; i < kMI; ++i) s[i] += a * ds_[i], z[i] += a * dz_[i];
    }
    return WbcStatus::kNotConverged;
  }

 private:
  static constexpr std::size_t kK = kN + kME;
  std::array<double, kK * kK> K_{};   // the KKT matrix's LU factors
  std::array<std::size_t, kK> perm_{};
  std::array<double, kN> rd_{}, dx_{};
  std::array<double, kME> re_{}, dy_{};
  std::array<double, kMI> ri_{}, rc_{}, ds_{}, dz_{};

  template <std::size_t K>
  static double max_abs(const std::array<double, K>& a) noexcept {
    double m = 0;
    for (double v : a) m = std::max(m, std::abs(v));
    return std::isfinite(m) ? m : std::numeric_limits<double>::infinity();
  }

  void residuals() noexcept {
    for (std::size_t i = 0; i < kN; ++i) {
      double r = g[i];
      for (std::size_t k = 0; k < kN; ++k) r += H[i * kN + k] * x[k];
      rd_[i] = r;
    }
    for (std::size_t j = 0; j < kME; ++j) {
      double r = -e[j];
      for (std::size_t k = 0; k < kN; ++k) {
        r += E[j * kN + k] * x[k];
        rd_[k] += E[j * kN + k] * y[j];
      }
      re_[j] = r;
    }
    for (std::size_t j = 0; j < kMI; ++j) {
      double r = s[j] - d[j];
      for (std::size_t k = 0; k < kN; ++k) {
        r += C[j * kN + k] * x[k];
        rd_[k] += C[j * kN + k] * z[j];
      }
      ri_[j] = r;
    }
  }

  // K = [H + Cᵀ(Z/S)C, Eᵀ; E, 0], LU-factored with partial pivoting: symmetric but indefinite, and
  // nearly singular in its H block where only a small regularisation holds a direction (a Schur
  // complement through H⁻¹ would lose those digits).
  bool factor() noexcept {
    K_.fill(0);
    for (std::size_t r = 0; r < kN; ++r)
      for (std::size_t c = 0; c < kN; ++c) K_[r * kK + c] = H[r * kN + c];
    for (std::size_t j = 0; j < kMI; ++j) {
      const double w = z[j] / s[j];
      if (w == 0) continue;
      const double* c = C.data() + j * kN;
      for (std::size_t r = 0; r < kN; ++r) {
        if (c[r] == 0) continue;
        for (std::size_t k = 0; k < kN; ++k) K_[r * kK + k] += w * c[r] * c[k];
      }
    }
    for (std::size_t j = 0; j < kME; ++j)
      for (std::size_t k = 0; k < kN; ++k) K_[(kN + j) * kK + k] = K_[k * kK + kN + j] = E[j * kN + k];
    for (std::size_t col = 0; col < kK; ++col) {
      std::size_t p = col;
      for (std::size_t r = col + 1; r < kK; ++r)
        if (std::abs(K_[r * kK + col]) > std::abs(K_[p * kK + col])) p = r;
      const double pivot = K_[p * kK + col];
      if (!(std::abs(pivot) > 0) || !std::isfinite(pivot)) return false;
      perm_[col] = p;
      if (p != col)
        for (std::size_t k = 0; k < kK; ++k) std::swap(K_[col * kK + k], K_[p * kK + k]);
      for (std::size_t r = col + 1; r < kK; ++r) {
        const double l = K_[r * kK + col] / pivot;
        K_[r * kK + col] = l;
        if (l == 0) continue;
        for (std::size_t k = col + 1; k < kK; ++k) K_[r * kK + k] -= l * K_[col * kK + k];
      }
    }
    return true;
  }

  // The Newton direction for the complementarity residual rc_ (s∘z − target), K factored.
  void direction() noexcept {
    std::array<double, kMI> t;
    for (std::size_t i = 0; i < kMI; ++i) t[i] = (-rc_[i] + z[i] * ri_[i]) / s[i];
    std::array<double, kK> b;
    for (std::size_t k = 0; k < kN; ++k) b[k] = -rd_[k];
    for (std::size_t i = 0; i < kMI; ++i)
      if (t[i] != 0)
        for (std::size_t k = 0; k < kN; ++k) b[k] -= C[i * kN + k] * t[i];
    for (std::size_t j = 0; j < kME; ++j) b[kN + j] = -re_[j];
    // P b first (the multipliers were swapped with their rows), then L and U.
    for (std::size_t col = 0; col < kK; ++col) std::swap(b[col], b[perm_[col]]);
    for (std::size_t col = 0; col < kK; ++col)
      for (std::size_t r = col + 1; r < kK; ++r) b[r] -= K_[r * kK + col] * b[col];
    for (std::size_t r = kK; r-- > 0;) {
      double v = b[r];
      for (std::size_t k = r + 1; k < kK; ++k) v -= K_[r * kK + k] * b[k];
      b[r] = v / K_[r * kK + r];
    }
    for (std::size_t k = 0; k < kN; ++k) dx_[k] = b[k];
    for (std::size_t j = 0; j < kME; ++j) dy_[j] = b[kN + j];
    for (std::size_t i = 0; i < kMI; ++i) {
      double cdx = 0;
      for (std::size_t k = 0; k < kN; ++k) cdx += C[i * kN + k] * dx_[k];
      ds_[i] = -ri_[i] - cdx;
      dz_[i] = t[i] + z[i] / s[i] * cdx;
    }
  }

  // The longest step in (0, cap] that keeps s and z positive.
  double step_length(double cap) const noexcept {
    double a = cap;
    for (std::size_t i = 0; i < kMI; ++i) {
      if (ds_[i] < 0) a = std::min(a, -s[i] / ds_[i]);
      if (dz_[i] < 0) a = std::min(a, -z[i] / dz_[i]);
    }
    return a;
  }
};

struct WbcGains {
  double com_kp = 400.0, com_kd = 40.0;            // 1/s², 1/s: the CoM's acceleration from its error
  double orientation_kp = 400.0, orientation_kd = 40.0;
  double posture_kp = 100.0, posture_kd = 20.0;    // the joints, where the feet leave them free
  double momentum_kd = 10.0;                        // 1/s: damps the angular momentum about the CoM
  double w_com = 1.0, w_orientation = 1.0, w_momentum = 1e-4, w_posture = 1e-5;
  double w_force = 1e-4, w_acceleration = 1e-6;   // regularisation: spread the internal forces, no stray q̈
  double mu = 0.5;      // the friction coefficient the forces must respect (below the ground's)
  double f_min = 0.5;   // N, the least normal force of a stance foot
  double tau_max = std::numeric_limits<double>::infinity();  // the joints' limit (N m); ∞: none
};

template <class Model, int kContacts>
class WholeBodyController {
 public:
  static_assert(Model::kFloatingBase, "WholeBodyController: a model generated with --base floating");
  static_assert(Model::kHasFrameJacobians && Model::kHasCenterOfMass && Model::kHasCentroidalMomentum,
                "WholeBodyController: the frame_jacobians, center_of_mass and centroidal_momentum kernels");
  static constexpr int kNq = Model::kNq, kDof = Model::kDof, kJoints = kDof - 6, kFrames = Model::kFrames;
  static constexpr int kForces = 3 * kContacts, kX = kDof + kForces;
  static constexpr int kEq = 6 + kForces, kIneq = 5 * kContacts + 2 * kJoints;
  using Params = typename Model::Params;
  using Config = std::array<double, static_cast<std::size_t>(kNq)>;
  using Vec = std::array<double, static_cast<std::size_t>(kDof)>;
  using V3 = std::array<double, 3>;
  using Qp = DenseQp<kX, kEq, kIneq>;

  struct Reference {
    V3 com{}, com_velocity{}, com_acceleration{};  // world
    std::array<double, 4> orientation{0, 0, 0, 1};  // the base's, (x, y, z, w), base -> world
    V3 angular_velocity{}, angular_acceleration{};  // the base's, world axes
    std::array<double, static_cast<std::size_t>(kJoints)> posture{};
  };
  struct Input {
    Config q{};
    Vec qd{};
    std::array<bool, kContacts> stance{};
    std::array<V3, kContacts> drift{};  // J̇_i q̇ of each foot (world axes, linear)
  };
  struct Output {
    WbcStatus status = WbcStatus::kNotConverged;
    int iterations = 0;
    Vec tau{};   // zero on the base's six rows
    Vec qdd{};
    std::array<V3, kContacts> force{};  // ground on foot, world axes
    V3 com{}, com_velocity{};
    double mass = 0;
  };

  WholeBodyController(const std::array<int, kContacts>& frames, WbcGains gains, Params p = {}) noexcept
      : frames_(frames), k_(gains), p_(p) {}
  WbcGains& gains() noexcept { return k_; }

  // One cycle. On failure out.tau is zero and out.status says why.
  void update(const Input& in, const Reference& ref, Output& out) noexcept {
    out = Output{};
    for (double v : in.q)
      if (!std::isfinite(v)) return void(out.status = WbcStatus::kNotFinite);
    for (double v : in.qd)
      if (!std::isfinite(v)) return void(out.status = WbcStatus::kNotFinite);
    Model::mass_matrix(in.q.data(), M_.data(), p_);
    if constexpr (Model::kHasBias) {
      Model::bias(in.q.data(), in.qd.data(), h_.data(), p_);
    } else {
      const Vec zero{};
      Model::inverse_dynamics(in.q.data(), in.qd.data(), zero.data(), h_.data(), p_);
    }
    Model::frame_jacobians(in.q.data(), J_.data(), p_);
    Model::center_of_mass(in.q.data(), out.com.data(), Jcom_.data(), p_);
    Model::centroidal_momentum(in.q.data(), in.qd.data(), A_.data(), Adqd_.data(), p_);
    const double m = std::hypot(A_[0], A_[n()], A_[2 * n()]);  // A_G's linear rows: m R on the base's v
    out.mass = m;
    for (std::size_t r = 0; r < 3; ++r) out.com_velocity[r] = row_dot(A_.data() + r * n(), in.qd) / m;

    qp_.H.fill(0), qp_.g.fill(0), qp_.E.fill(0), qp_.e.fill(0), qp_.C.fill(0), qp_.d.fill(0);
    // CoM: c̈ = (A_lin q̈ + Ȧ_lin q̇) / m.
    for (std::size_t r = 0; r < 3; ++r) {
      const double cdd = ref.com_acceleration[r] + k_.com_kp * (ref.com[r] - out.com[r]) +
                         k_.com_kd * (ref.com_velocity[r] - out.com_velocity[r]);
      std::array<double, kDofU> a;
      for (std::size_t k = 0; k < n(); ++k) a[k] = A_[r * n() + k] / m;
      add_task(a, cdd - Adqd_[r] / m, k_.w_com);
    }
    // Angular momentum about the CoM: k̇ = −K k.
    for (std::size_t r = 3; r < 6; ++r) {
      std::array<double, kDofU> a;
      for (std::size_t k = 0; k < n(); ++k) a[k] = A_[r * n() + k];
      add_task(a, -k_.momentum_kd * row_dot(a.data(), in.qd) - Adqd_[r], k_.w_momentum);
    }
    // Base orientation: ω̇ (base axes, q̈[3..5]) from the rotation error log(Rᵀ R_ref).
    {
      const math::quat::Quat base{in.q[3], in.q[4], in.q[5], in.q[6]};
      const math::quat::M3 R = math::quat::rotation(base);
      const V3 err = rotation_error(in.q, ref.orientation);
      for (std::size_t r = 0; r < 3; ++r) {
        double wref = 0, aref = 0;  // the references in base axes: Rᵀ ω
        for (std::size_t c = 0; c < 3; ++c) wref += R[c][r] * ref.angular_velocity[c], aref += R[c][r] * ref.angular_acceleration[c];
        std::array<double, kDofU> a{};
        a[3 + r] = 1;
        add_task(a, aref + k_.orientation_kp * err[r] + k_.orientation_kd * (wref - in.qd[3 + r]), k_.w_orientation);
      }
    }
    // Posture.
    for (std::size_t j = 0; j < static_cast<std::size_t>(kJoints); ++j) {
      std::array<double, kDofU> a{};
      a[6 + j] = 1;
      add_task(a, k_.posture_kp * (ref.posture[j] - in.q[7 + j]) - k_.posture_kd * in.qd[6 + j], k_.w_posture);
    }
    for (std::size_t i = 0; i < n(); ++i) qp_.H[i * kXU + i] += k_.w_acceleration;
    add_force_regularisation();

    // Equalities: the base rows, then per foot its acceleration (stance) or its force (swing).
    for (std::size_t r = 0; r < 6; ++r) {
      for (std::size_t k = 0; k < n(); ++k) qp_.E[r * kXU + k] = M_[r * n() + k];
      for (int i = 0; i < kContacts; ++i)
        for (std::size_t a = 0; a < 3; ++a) qp_.E[r * kXU + force_col(i, a)] = -jac(i)[a * n() + r];
      qp_.e[r] = -h_[r];
    }
    for (int i = 0; i < kContacts; ++i)
      for (std::size_t a = 0; a < 3; ++a) {
        const std::size_t r = 6 + 3 * static_cast<std::size_t>(i) + a;
        if (in.stance[static_cast<std::size_t>(i)]) {
          for (std::size_t k = 0; k < n(); ++k) qp_.E[r * kXU + k] = jac(i)[a * n() + k];
          qp_.e[r] = -in.drift[static_cast<std::size_t>(i)][a];
        } else {
          qp_.E[r * kXU + force_col(i, a)] = 1;
        }
      }
    // Inequalities: the friction pyramids of the stance feet (rows left 0 ≤ 1 for swing feet).
    const double mu = k_.mu / std::sqrt(2.0);
    for (int i = 0; i < kContacts; ++i) {
      double* c = qp_.C.data() + 5 * static_cast<std::size_t>(i) * kXU;
      double* d = qp_.d.data() + 5 * static_cast<std::size_t>(i);
      for (int r = 0; r < 5; ++r) d[r] = 1;
      if (!in.stance[static_cast<std::size_t>(i)]) continue;
      const std::size_t fx = force_col(i, 0), fy = force_col(i, 1), fz = force_col(i, 2);
      c[fz] = -1, d[0] = -k_.f_min;
      c[kXU + fx] = 1, c[kXU + fz] = -mu, d[1] = 0;
      c[2 * kXU + fx] = -1, c[2 * kXU + fz] = -mu, d[2] = 0;
      c[3 * kXU + fy] = 1, c[3 * kXU + fz] = -mu, d[3] = 0;
      c[4 * kXU + fy] = -1, c[4 * kXU + fz] = -mu, d[4] = 0;
    }
    // The joints' limits, ±(M q̈ − J_cᵀ f)_j ≤ τ_max ∓ h_j (rows left 0 ≤ 1 without a limit).
    for (std::size_t j = 0; j < static_cast<std::size_t>(kJoints); ++j) {
      const std::size_t r0 = 5 * static_cast<std::size_t>(kContacts) + 2 * j, row = 6 + j;
      qp_.d[r0] = qp_.d[r0 + 1] = 1;
      if (!std::isfinite(k_.tau_max)) continue;
      for (int sgn = 0; sgn < 2; ++sgn) {
        const double s = sgn == 0 ? 1.0 : -1.0;
        double* c = qp_.C.data() + (r0 + static_cast<std::size_t>(sgn)) * kXU;
        for (std::size_t k = 0; k < n(); ++k) c[k] = s * M_[row * n() + k];
        for (int i = 0; i < kContacts; ++i)
          for (std::size_t a = 0; a < 3; ++a) c[force_col(i, a)] = -s * jac(i)[a * n() + row];
        qp_.d[r0 + static_cast<std::size_t>(sgn)] = k_.tau_max - s * h_[row];
      }
    }

    out.status = qp_.solve();
    out.iterations = qp_.iterations;
    if (out.status != WbcStatus::kOk) return;
    for (std::size_t k = 0; k < n(); ++k) out.qdd[k] = qp_.x[k];
    for (int i = 0; i < kContacts; ++i)
      for (std::size_t a = 0; a < 3; ++a) out.force[static_cast<std::size_t>(i)][a] = qp_.x[force_col(i, a)];
    // τ = M q̈ + h − J_cᵀ f on the joints' rows (the base's rows are zero by the QP's equalities).
    for (std::size_t r = 6; r < n(); ++r) {
      double t = h_[r] + row_dot(M_.data() + r * n(), out.qdd);
      for (int i = 0; i < kContacts; ++i)
        for (std::size_t a = 0; a < 3; ++a) t -= jac(i)[a * n() + r] * out.force[static_cast<std::size_t>(i)][a];
      out.tau[r] = t;
    }
  }

  // The rotation error as a base-axes rotation vector: log(R(q)ᵀ R(ref)).
  static V3 rotation_error(const Config& q, const std::array<double, 4>& ref) noexcept {
    return math::quat::log(math::quat::multiply(math::quat::conjugate({q[3], q[4], q[5], q[6]}), ref));
  }

  // The last QP (its data and solution), for tests and diagnostics.
  const Qp& qp() const noexcept { return qp_; }
  const std::array<double, static_cast<std::size_t>(kDof * kDof)>& mass_matrix() const noexcept { return M_; }
  const Vec& bias() const noexcept { return h_; }
  // Foot i's 3 x kDof linear Jacobian (world axes) at the last update.
  const double* foot_jacobian(int i) const noexcept { return jac(i); }

 private:
  static constexpr std::size_t kDofU = static_cast<std::size_t>(kDof), kXU = static_cast<std::size_t>(kX);
  std::array<int, kContacts> frames_;
  WbcGains k_;
  Params p_;
  std::array<double, kDofU * kDofU> M_{};
  Vec h_{};
  std::array<double, 6 * kDofU * static_cast<std::size_t>(kFrames)> J_{};
  std::array<double, 3 * kDofU> Jcom_{};
  std::array<double, 6 * kDofU> A_{};
  std::array<double, 6> Adqd_{};
  Qp qp_;

  static constexpr std::size_t n() noexcept { return kDofU; }
  static constexpr std::size_t force_col(int i, std::size_t a) noexcept {
    return kDofU + 3 * static_cast<std::size_t>(i) + a;
  }
  const double* jac(int i) const noexcept { return J_.data() + static_cast<std::size_t>(frames_[static_cast<std::size_t>(i)]) * 6 * kDofU; }
  template <class V>
  static double row_dot(const double* a, const V& v) noexcept {
    double s = 0;
    for (std::size_t k = 0; k < kDofU; ++k) s += a[k] * v[k];
    return s;
  }
  // H_ff += w_f (P + ε I), P = I − Gᵀ(GGᵀ)⁻¹G the projector onto the internal forces, G (6 x kForces)
  // the map from the feet's forces to the wrench on the base (the base's columns of the Jacobians).
  // The net wrench is fixed by the base's rows given q̈, so a penalty on it would trade the tasks'
  // accelerations for smaller forces (the robot would sag); the internal forces are free, and
  // this spreads them. ε keeps H positive definite; its pull on the tasks is ε times smaller.
  void add_force_regularisation() noexcept {
    constexpr std::size_t nf = static_cast<std::size_t>(kForces);
    std::array<double, 6 * nf> G{};
    for (std::size_t r = 0; r < 6; ++r)
      for (int i = 0; i < kContacts; ++i)
        for (std::size_t a = 0; a < 3; ++a) G[r * nf + 3 * static_cast<std::size_t>(i) + a] = jac(i)[a * n() + r];
    std::array<double, 36> GG{};
    double trace = 0;
    for (std::size_t r = 0; r < 6; ++r)
      for (std::size_t c = 0; c < 6; ++c) {
        double v = 0;
        for (std::size_t k = 0; k < nf; ++k) v += G[r * nf + k] * G[c * nf + k];
        GG[r * 6 + c] = v;
        if (r == c) trace += v;
      }
    for (std::size_t r = 0; r < 6; ++r) GG[r * 6 + r] += 1e-12 * trace + 1e-300;  // fewer than two stance feet: rank < 6
    if (!math::cholesky_factor<6>(GG)) return;  // not finite: the QP reports it
    // (GGᵀ)⁻¹G column by column, then H_ff += w_f (I − Gᵀ (GGᵀ)⁻¹ G + ε I).
    std::array<double, 6 * nf> X{};
    for (std::size_t k = 0; k < nf; ++k) {
      double col[6];
      for (std::size_t r = 0; r < 6; ++r) col[r] = G[r * nf + k];
      math::cholesky_substitute<6>(GG, col);
      for (std::size_t r = 0; r < 6; ++r) X[r * nf + k] = col[r];
    }
    for (std::size_t a = 0; a < nf; ++a)
      for (std::size_t b = 0; b < nf; ++b) {
        double gx = 0;
        for (std::size_t r = 0; r < 6; ++r) gx += G[r * nf + a] * X[r * nf + b];
        qp_.H[(n() + a) * kXU + n() + b] += k_.w_force * ((a == b ? 1.0 + kNetForceShare : 0.0) - gx);
      }
  }
  static constexpr double kNetForceShare = 1e-4;  // ε

  // H += w aᵀa, g −= w b a, a on the accelerations' columns.
  void add_task(const std::array<double, kDofU>& a, double b, double w) noexcept {
    if (w == 0) return;
    for (std::size_t r = 0; r < kDofU; ++r) {
      if (a[r] == 0) continue;
      qp_.g[r] -= w * b * a[r];
      for (std::size_t c = 0; c < kDofU; ++c) qp_.H[r * kXU + c] += w * a[r] * a[c];
    }
  }
};

}  // namespace runtime::control
