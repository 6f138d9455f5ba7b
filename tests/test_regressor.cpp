// The regressor and its base parameters, for every shipped model: Y β reproduces the numeric
// reference's inverse dynamics; the full regressor, built here column by column from the reference
// alone (τ is linear in the inertial, rotor and friction parameters), equals Y K, so every full
// parameter vector maps to the same τ through base_parameters(); Slotine–Li's regressor reproduces
// M q̈_r + C q̇_r + G + F through the same β; and β is minimal: Y has full
// column rank over many states while the reference's full regressor has no larger rank.

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "gendyn/model/load.hpp"
#include "reference/numeric_rnea.hpp"
#include "support/full_params.hpp"
#include "support/kernel_table.hpp"
#include "support/rank.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
namespace ref = gendyn_test::ref;

constexpr std::uint64_t kSeed = 0x72656772ULL;  // "regr"
constexpr double kTol = 1e-9;

// Joint velocities that visit every friction branch: per joint, in turn positive, negative and
// inside the friction band (uniform random states almost never fall inside a narrow band).
VectorXd branch_qd(const ref::RefArm& arm, ref::StateSampler& s, int state) {
  VectorXd qd = s.qd();
  for (int i = 0; i < arm.dof; ++i) {
    const ref::RefFriction& f = arm.joints[static_cast<std::size_t>(i)].friction;
    const double vb = f.present && f.has_band ? f.band_velocity : 0.0;
    const double mag = vb + 0.05 + std::abs(qd(i));
    const int mode = (state + i) % 3;
    qd(i) = mode == 0 ? mag : mode == 1 ? -mag : (vb > 0 ? s.uniform(-0.9, 0.9) * vb : qd(i));
  }
  return qd;
}

// A reference arm with the full parameter vector π (names as in kFullParamNames).
struct ParamArm {
  const ref::RefArm& nominal;
  std::vector<std::string> names;

  ref::RefArm with(const std::vector<double>& pi) const {
    ref::RefArm arm = nominal;
    const auto n = static_cast<std::size_t>(arm.dof);
    gendyn_test::BodyParams b(n);
    for (std::size_t k = 0; k < names.size(); ++k) {
      const auto [kind, number] = gendyn_test::parse_full_param(names[k]);
      const std::size_t i = number - 1;
      const double v = pi[k];
      if (b.set(kind, i, v)) continue;
      if (!gendyn_test::set_joint_param(kind, v, arm.joints[i].rotor_inertia_reflected, arm.joints[i].friction))
        FAIL("unknown full parameter " << names[k]);
    }
    for (std::size_t i = 0; i < n; ++i) {
      ref::RefLink& l = arm.links[i];
      l.mass = b.m[i];
      l.com = b.m[i] != 0 ? Vector3d(b.h[i] / b.m[i]) : Vector3d::Zero();  // a massless link has no first moment
      // About the centre of mass: I_o − m (cᵀc E − c cᵀ).
      l.inertia_com = b.io[i] - b.m[i] * (l.com.squaredNorm() * Matrix3d::Identity() - l.com * l.com.transpose());
    }
    return arm;
  }
};

}  // namespace

TEST_CASE("regressor: Y beta = tau, Y K is the full regressor, beta is minimal", "[kernels][regressor]") {
  for (const auto& table : gendyn_test::all_models()) {
    DYNAMIC_SECTION("model " << table.name) {
      REQUIRE(table.has("regressor"));
      const auto model = gendyn::model::load_model(table.yaml_path);
      const ref::RefArm arm(model);
      const int n = arm.dof, nb = table.num_base_params, P = table.num_full_params;
      REQUIRE(nb > 0);
      REQUIRE(nb <= P);
      ParamArm pa{arm, {table.full_param_names, table.full_param_names + P}};
      const std::vector<double> pi0(table.full_param_defaults, table.full_param_defaults + P);
      // The full parameter vector rebuilds the nominal arm.
      ref::StateSampler sampler(arm, kSeed);
      {
        const VectorXd q = sampler.q(), qd = sampler.qd(), qdd = sampler.qdd();
        CHECK(ref::rel_error(ref::inverse_dynamics(pa.with(pi0), q, qd, qdd), ref::inverse_dynamics(arm, q, qd, qdd)) < kTol);
      }
      // β for the nominal arm, and β = K π for another π.
      std::vector<double> beta(static_cast<std::size_t>(nb));
      table.base_parameters(pi0.data(), beta.data());
      for (int b = 0; b < nb; ++b) CHECK(beta[static_cast<std::size_t>(b)] == Approx(table.base_param_defaults[b]).margin(1e-12));
      const int states = 3 * P / n + 3;
      MatrixXd w_base(states * n, nb), w_full(states * n, P);
      double worst_tau = 0, worst_full = 0, worst_sl = 0;
      for (int s = 0; s < states; ++s) {
        const VectorXd q = sampler.q(), qd = branch_qd(arm, sampler, s), qdd = sampler.qdd();
        std::vector<double> y(static_cast<std::size_t>(n * nb), std::numeric_limits<double>::quiet_NaN());
        table["regressor"](q.data(), qd.data(), qdd.data(), y.data());
        const MatrixXd Y = ref::from_row_major(y.data(), n, nb);
        const VectorXd tau = ref::inverse_dynamics(arm, q, qd, qdd);
        worst_tau = std::max(worst_tau, ref::rel_error(Y * Eigen::Map<const VectorXd>(beta.data(), nb), tau));
        // The reference's full regressor, column k = τ(π1 + e_k) − τ(π1) (exact: τ is linear in π),
        // about π1 = π0 with every mass raised by 1 so that no link is massless.
        std::vector<double> pi1 = pi0;
        for (int k = 0; k < P; ++k)
          if (pa.names[static_cast<std::size_t>(k)].rfind("m_", 0) == 0) pi1[static_cast<std::size_t>(k)] += 1.0;
        const VectorXd tau1 = ref::inverse_dynamics(pa.with(pi1), q, qd, qdd);
        MatrixXd Yf(n, P);
        for (int k = 0; k < P; ++k) {
          std::vector<double> pk = pi1;
          pk[static_cast<std::size_t>(k)] += 1.0;
          Yf.col(k) = ref::inverse_dynamics(pa.with(pk), q, qd, qdd) - tau1;
        }
        // Y K: column k of the full regressor through base_parameters(e_k).
        MatrixXd YK(n, P);
        for (int k = 0; k < P; ++k) {
          std::vector<double> e(static_cast<std::size_t>(P), 0.0), bk(static_cast<std::size_t>(nb));
          e[static_cast<std::size_t>(k)] = 1.0;
          table.base_parameters(e.data(), bk.data());
          YK.col(k) = Y * Eigen::Map<const VectorXd>(bk.data(), nb);
        }
        worst_full = std::max(worst_full, ref::rel_error(YK, Yf));
        // Slotine–Li's regressor: M q̈_r + C(q, q̇) q̇_r + G + F(q̇) with reference M, G and friction
        // and the generated C (checked against Ṁ and the reference's V elsewhere).
        const VectorXd v = sampler.qd(), a = sampler.qdd();
        table["regressor_passivity"](q.data(), qd.data(), v.data(), a.data(), y.data());
        std::vector<double> c(static_cast<std::size_t>(n * n));
        table["coriolis"](q.data(), qd.data(), c.data());
        const VectorXd tau_sl = ref::mass_matrix(arm, q) * a + ref::from_row_major(c.data(), n, n) * v + ref::gravity(arm, q) + ref::friction(arm, qd);
        worst_sl = std::max(worst_sl, ref::rel_error(ref::from_row_major(y.data(), n, nb) * Eigen::Map<const VectorXd>(beta.data(), nb), tau_sl));
        w_base.middleRows(s * n, n) = Y;
        w_full.middleRows(s * n, n) = Yf;
      }
      INFO("worst |Y beta - tau| " << worst_tau << ", |Y K - Y_full| " << worst_full << ", passivity regressor " << worst_sl);
      CHECK(worst_tau < kTol);
      CHECK(worst_sl < kTol);
      CHECK(worst_full < 1e-7);  // the reference's columns are differences of O(1) torques
      CHECK(gendyn_test::numerical_rank(w_base) == nb);
      CHECK(gendyn_test::numerical_rank(w_full) == nb);
    }
  }
}
