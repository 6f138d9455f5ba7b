// The regressor and its base parameters on the shipped trees, planar and floating bases, against
// the tree reference (reference/numeric_tree.hpp) alone: Y β reproduces its inverse dynamics
// (the base wrench rows too), and Slotine–Li's regressor its M q̈_r + C q̇_r + G + F with the
// generated C; its full regressor, built column by column by changing one
// parameter of its bodies at a time (τ is linear in them), equals Y K, so every full parameter
// vector maps to the same τ through base_parameters(); and β is minimal: Y has full column rank
// over many states while the reference's full regressor has no larger rank.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "gendyn/model/load.hpp"
#include "reference/numeric_tree.hpp"
#include "support/full_params.hpp"
#include "support/kernel_table.hpp"
#include "support/rank.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
namespace ref = gendyn_test::ref;

constexpr std::uint64_t kSeed = 0x74726567ULL;  // "treg"
constexpr double kTol = 1e-9;

// The reference tree with the full parameter vector π (names as in kFullParamNames: suffix 0 the
// floating base's body, k the k-th link / joint).
ref::RefTree with_params(const ref::RefTree& nominal, const char* const* names, const std::vector<double>& pi) {
  ref::RefTree t = nominal;
  gendyn_test::BodyParams b(t.links.size() + 1);
  for (std::size_t k = 0; k < pi.size(); ++k) {
    const auto [kind, i] = gendyn_test::parse_full_param(names[k]);  // body i (0: the base)
    const double v = pi[k];
    if (b.set(kind, i, v)) continue;
    ref::TreeJoint& j = t.joints[static_cast<std::size_t>(t.independent[i - 1])];
    if (!gendyn_test::set_joint_param(kind, v, j.rotor, j.friction)) FAIL("unknown full parameter " << names[k]);
  }
  if (t.floating) t.base = ref::body_from_parameters(b.m[0], b.h[0], b.io[0]);
  for (std::size_t l = 0; l < t.links.size(); ++l) t.links[l] = ref::body_from_parameters(b.m[l + 1], b.h[l + 1], b.io[l + 1]);
  return t;
}

}  // namespace

TEST_CASE("tree regressor: Y beta = tau of the tree reference, Y K is its full regressor, beta is minimal",
          "[kernels][regressor][tree_reference]") {
  int trees = 0, floating = 0;
  for (const gendyn_test::KernelTable& table : gendyn_test::every_model()) {
    if (!table.tree && !table.floating) continue;
    ++trees;  // outside the section: counted on every pass through the loop
    floating += table.floating;
    DYNAMIC_SECTION("model " << table.name) {
      REQUIRE(table.has("regressor"));
      const auto model = gendyn::model::load_model(table.yaml_path);
      const ref::RefTree tree(model);
      const int n = tree.nv, nb = table.num_base_params, P = table.num_full_params;
      REQUIRE(n == table.dof);
      REQUIRE(nb > 0);
      REQUIRE(nb <= P);
      const std::vector<double> pi0(table.full_param_defaults, table.full_param_defaults + P);
      ref::TreeSampler sampler(tree, kSeed);
      {
        // The full parameter vector rebuilds the nominal tree.
        const VectorXd q = sampler.q(), qd = sampler.qd(), qdd = sampler.qdd();
        CHECK(ref::rel_error(ref::inverse_dynamics(with_params(tree, table.full_param_names, pi0), q, qd, qdd),
                             ref::inverse_dynamics(tree, q, qd, qdd)) < kTol);
      }
      std::vector<double> beta(static_cast<std::size_t>(nb));
      table.base_parameters(pi0.data(), beta.data());
      for (int b = 0; b < nb; ++b) CHECK(beta[static_cast<std::size_t>(b)] == Approx(table.base_param_defaults[b]).margin(1e-12));
      // π1: every mass raised by 1, so that no body is massless; the reference's full regressor
      // column k is τ(π1 + e_k) − τ(π1).
      std::vector<double> pi1 = pi0;
      for (int k = 0; k < P; ++k)
        if (std::string(table.full_param_names[k]).rfind("m_", 0) == 0) pi1[static_cast<std::size_t>(k)] += 1.0;
      std::vector<ref::RefTree> moved;
      for (int k = 0; k < P; ++k) {
        std::vector<double> pk = pi1;
        pk[static_cast<std::size_t>(k)] += 1.0;
        moved.push_back(with_params(tree, table.full_param_names, pk));
      }
      const ref::RefTree base1 = with_params(tree, table.full_param_names, pi1);
      MatrixXd K(nb, P);
      for (int k = 0; k < P; ++k) {
        std::vector<double> e(static_cast<std::size_t>(P), 0.0), bk(static_cast<std::size_t>(nb));
        e[static_cast<std::size_t>(k)] = 1.0;
        table.base_parameters(e.data(), bk.data());
        K.col(k) = Eigen::Map<const VectorXd>(bk.data(), nb);
      }
      const int states = 2 * P / n + 3;
      MatrixXd w_base(states * n, nb), w_full(states * n, P);
      double worst_tau = 0, worst_full = 0, worst_sl = 0;
      for (int s = 0; s < states; ++s) {
        const VectorXd q = sampler.q(), qd = sampler.qd(), qdd = sampler.qdd();
        std::vector<double> y(static_cast<std::size_t>(n * nb), std::numeric_limits<double>::quiet_NaN());
        table["regressor"](q.data(), qd.data(), qdd.data(), y.data());
        const MatrixXd Y = ref::from_row_major(y.data(), n, nb);
        worst_tau = std::max(worst_tau, ref::rel_error(Y * Eigen::Map<const VectorXd>(beta.data(), nb), ref::inverse_dynamics(tree, q, qd, qdd)));
        const VectorXd tau1 = ref::inverse_dynamics(base1, q, qd, qdd);
        MatrixXd Yf(n, P);
        for (int k = 0; k < P; ++k) Yf.col(k) = ref::inverse_dynamics(moved[static_cast<std::size_t>(k)], q, qd, qdd) - tau1;
        worst_full = std::max(worst_full, ref::rel_error(Y * K, Yf));
        // Slotine–Li's regressor: M q̈_r + C(q, q̇) q̇_r + G + F(q̇), the reference's M, G and friction
        // with the generated C (checked against the reference's V and Ṁ in test_tree_reference.cpp).
        const VectorXd v = sampler.qd(), a = sampler.qdd();
        table["regressor_passivity"](q.data(), qd.data(), v.data(), a.data(), y.data());
        std::vector<double> c(static_cast<std::size_t>(n * n));
        table["coriolis"](q.data(), qd.data(), c.data());
        const VectorXd tau_sl = ref::mass_matrix(tree, q) * a + ref::from_row_major(c.data(), n, n) * v + ref::gravity(tree, q) + ref::friction(tree, qd);
        worst_sl = std::max(worst_sl, ref::rel_error(ref::from_row_major(y.data(), n, nb) * Eigen::Map<const VectorXd>(beta.data(), nb), tau_sl));
        w_base.middleRows(s * n, n) = Y;
        w_full.middleRows(s * n, n) = Yf;
      }
      INFO(table.name << ": " << P << " full parameters, " << nb << " base; worst |Y beta - tau| " << worst_tau
                      << ", |Y K - Y_full| " << worst_full << ", passivity regressor " << worst_sl);
      CHECK(worst_tau < kTol);
      CHECK(worst_sl < kTol);
      CHECK(worst_full < 1e-7);  // the reference's columns are differences of O(1) forces
      CHECK(gendyn_test::numerical_rank(w_base) == nb);
      CHECK(gendyn_test::numerical_rank(w_full) == nb);
      WARN(table.name << ": " << P << " full parameters, " << nb << " base; worst |Y beta - tau| " << worst_tau
                      << ", |Y K - Y_full| " << worst_full << ", passivity regressor " << worst_sl);
    }
  }
  CHECK(trees >= 2);  // dual_ur3 and solo12 (mobile_ur3's planar base makes a chain: tests/test_regressor.cpp)
  CHECK(floating >= 1);
}
