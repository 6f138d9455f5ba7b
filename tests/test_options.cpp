// Generator options that change what is symbolic or present: the kernels must still be the same
// dynamics (at the nominal parameters) — checked by evaluating the IR, no compilation needed.
#include <catch2/catch.hpp>

#include <map>
#include <random>

#include "gendyn/model/load.hpp"
#include "gendyn/passes/hoist_params.hpp"
#include "gendyn/passes/pipeline.hpp"
#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/lower.hpp"
#include "reference/numeric_rnea.hpp"
#include "support/kernel_table.hpp"

using namespace gendyn;

namespace {

// Evaluates the final inverse_dynamics kernel at (q, qd, qdd) with every parameter at its default.
std::vector<double> id_at(const sym::Derivation& d, const ir::Kernel& k, const std::vector<double>& q,
                          const std::vector<double>& qd, const std::vector<double>& qdd) {
  std::map<std::string, double> params(d.params.begin(), d.params.end());
  return ir::evaluate(k, [&](const ir::Input& in) {
    auto i = static_cast<std::size_t>(in.index);
    switch (in.kind) {
      case ir::InputKind::kQ: return q[i];
      case ir::InputKind::kQd: return qd[i];
      case ir::InputKind::kQdd: return qdd[i];
      case ir::InputKind::kParam: return params.at(in.name);
      default: return 0.0;
    }
  });
}

}  // namespace

TEST_CASE("symbolic inertial parameters and dropped friction keep the dynamics", "[options]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  auto pipeline = passes::parse_pipeline(passes::kDefaultPipeline);
  for (const auto& t : gendyn_test::all_models()) {
    INFO(t.name);
    auto model = model::load_model(t.yaml_path);
    sym::DeriveOptions plain, inertial, no_fric;
    inertial.symbolic_inertial = true;
    no_fric.friction = false;
    auto d0 = sym::derive(model, plain), d1 = sym::derive(model, inertial), d2 = sym::derive(model, no_fric);
    // Every link contributes its ten parameters.
    CHECK(d1.params.size() == d0.params.size() + 10 * static_cast<std::size_t>(model.dof()));
    auto k0 = passes::run_pipeline(sym::lower(d0)["inverse_dynamics"], pipeline);
    auto k1 = passes::run_pipeline(sym::lower(d1)["inverse_dynamics"], pipeline);
    auto k2 = passes::run_pipeline(sym::lower(d2)["inverse_dynamics"], pipeline);
    gendyn_test::ref::RefArm arm(model);
    double worst_inertial = 0, worst_friction = 0;
    for (int s = 0; s < 100; ++s) {
      std::vector<double> q, qd, qdd;
      for (int i = 0; i < model.dof(); ++i) {
        q.push_back(u(rng));
        qd.push_back(u(rng) + (u(rng) > 0 ? 0.5 : -0.5));  // away from friction band edges
        qdd.push_back(u(rng));
      }
      auto a = id_at(d0, k0, q, qd, qdd), b = id_at(d1, k1, q, qd, qdd), c = id_at(d2, k2, q, qd, qdd);
      Eigen::VectorXd f = gendyn_test::ref::friction(arm, Eigen::Map<const Eigen::VectorXd>(qd.data(), model.dof()));
      for (int i = 0; i < model.dof(); ++i) {
        auto ui = static_cast<std::size_t>(i);
        worst_inertial = std::max(worst_inertial, std::abs(a[ui] - b[ui]) / std::max(1.0, std::abs(a[ui])));
        worst_friction = std::max(worst_friction, std::abs(a[ui] - c[ui] - f[i]) / std::max(1.0, std::abs(a[ui])));
      }
    }
    CHECK(worst_inertial < 1e-12);
    CHECK(worst_friction < 1e-12);
  }
}

TEST_CASE("hoisting parameter-only work into update_params keeps every kernel's value", "[options][passes]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-2, 2), pos(0.1, 3);
  auto pipeline = passes::parse_pipeline(passes::kDefaultPipeline);
  for (const char* name : {"report_rrr", "puma3_simplified", "ur3"}) {
    INFO(name);
    auto model = model::load_model(gendyn_test::model_table(name).yaml_path);
    sym::DeriveOptions opt;
    opt.symbolic_inertial = true;
    auto d = sym::derive(model, opt);
    auto ks = sym::lower(d);
    for (ir::Kernel* k : ks.all()) *k = passes::run_pipeline(*k, pipeline);
    kernels::KernelSet hoisted = ks;
    ir::Kernel update = passes::hoist_params(hoisted.all());
    CHECK_FALSE(update.outputs.empty());
    for (int s = 0; s < 50; ++s) {
      // Arbitrary parameter values, not the defaults: the hoisted terms must follow them.
      std::map<std::string, double> p;
      for (const auto& [n, v] : d.params) p[n] = v * pos(rng);
      std::vector<double> x(64);
      for (double& v : x) v = u(rng);
      auto input = [&](const ir::Input& in) {
        if (in.kind == ir::InputKind::kParam) return p.at(in.name);
        return x[static_cast<std::size_t>(in.kind) * 8 + static_cast<std::size_t>(in.index)];
      };
      std::vector<double> derived = ir::evaluate(update, input);
      auto with_derived = [&](const ir::Input& in) {
        if (in.kind == ir::InputKind::kParam && in.access.rfind("p.d[", 0) == 0) return derived[static_cast<std::size_t>(in.index)];
        return input(in);
      };
      auto a = ks.all(), b = hoisted.all();
      for (std::size_t i = 0; i < a.size(); ++i) {
        auto ya = ir::evaluate(*a[i], input), yb = ir::evaluate(*b[i], with_derived);
        for (std::size_t j = 0; j < ya.size(); ++j) CHECK(std::abs(ya[j] - yb[j]) <= 1e-12 * std::max(1.0, std::abs(ya[j])));
      }
    }
  }
}
