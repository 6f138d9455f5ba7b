// sym::trig_reduce (the report's Mathematica-style algebraic simplification, for the bench's alg
// variant): same values, no products or powers of trig functions of the angles left, the textbook
// identities, idempotence, and the option end to end through lowering and generate().
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>

#include "gendyn/driver.hpp"
#include "gendyn/model/load.hpp"
#include "gendyn/passes/pipeline.hpp"
#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/lower.hpp"
#include "gendyn/sym/trig_reduce.hpp"
#include "support/kernel_table.hpp"

using namespace gendyn;
using GiNaC::ex;

namespace {

bool has_angle(const ex& e, const std::vector<GiNaC::symbol>& q) {
  for (const auto& s : q)
    if (e.has(s)) return true;
  return false;
}

bool is_angle_trig(const ex& e, const std::vector<GiNaC::symbol>& q) {
  using namespace GiNaC;
  return (is_ex_the_function(e, sin) || is_ex_the_function(e, cos)) && has_angle(e.op(0), q);
}

// No product of two trig functions of the angles, no power of one, no trig inside a trig argument.
bool reduced(const ex& e, const std::vector<GiNaC::symbol>& q) {
  using namespace GiNaC;
  if (is_a<power>(e) && is_angle_trig(e.op(0), q)) return false;
  if (is_a<mul>(e)) {
    int trig = 0;
    for (std::size_t i = 0; i < e.nops(); ++i) trig += is_angle_trig(e.op(i), q) ? 1 : 0;
    if (trig > 1) return false;
  }
  if (is_angle_trig(e, q)) {
    ex a = e.op(0);
    for (std::size_t i = 0; i < a.nops(); ++i)
      if (!reduced(a.op(i), q) || is_angle_trig(a.op(i), q)) return false;
    return !is_angle_trig(a, q);
  }
  for (std::size_t i = 0; i < e.nops(); ++i)
    if (!reduced(e.op(i), q)) return false;
  return true;
}

// The expanded outputs whose reduction is checked: M, tau and G.
std::vector<ex> expanded_outputs(const sym::Derivation& d) {
  std::vector<ex> out;
  const auto n = static_cast<unsigned>(d.dof);
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) out.push_back(d.M(i, j).expand());
  for (const ex& e : d.tau) out.push_back(e.expand());
  for (const ex& e : d.G) out.push_back(e.expand());
  return out;
}

// Random values per input (keyed by access string), parameters at their defaults.
struct RandomInputs {
  std::map<std::string, double> params;
  std::map<std::string, double> x;
  std::mt19937_64 rng{2026};
  std::uniform_real_distribution<double> u{-3.2, 3.2};
  explicit RandomInputs(const sym::Derivation& d) : params(d.params.begin(), d.params.end()) {}
  void next() {
    for (auto& [k, v] : x) v = u(rng);
  }
  double operator()(const ir::Input& in) {
    if (in.kind == ir::InputKind::kParam) return params.at(in.name);
    auto it = x.find(in.access);
    if (it == x.end()) it = x.emplace(in.access, u(rng)).first;
    return it->second;
  }
};

}  // namespace

TEST_CASE("trig_reduce: the textbook identities", "[trig_reduce]") {
  GiNaC::symbol a("a"), b("b"), c("c"), k("k");
  const std::vector<GiNaC::symbol> q{a, b};
  using GiNaC::cos;
  using GiNaC::sin;
  auto same = [](const ex& x, const ex& y) { return (x - y).expand().is_zero(); };
  CHECK(same(sym::trig_reduce(sin(a) * cos(a), q), sin(2 * a) / 2));
  CHECK(same(sym::trig_reduce(pow(cos(a), 2), q), (1 + cos(2 * a)) / 2));
  CHECK(same(sym::trig_reduce(pow(sin(a), 2), q), (1 - cos(2 * a)) / 2));
  CHECK(same(sym::trig_reduce(sin(a) * sin(b), q), (cos(a - b) - cos(a + b)) / 2));
  CHECK(same(sym::trig_reduce(pow(sin(a), 2) + pow(cos(a), 2), q), 1));
  // Coefficients stay, trig of non-angles is a coefficient, arguments are canonical.
  CHECK(same(sym::trig_reduce(k * sin(c) * sin(b) * cos(b), q), k * sin(c) * sin(2 * b) / 2));
  CHECK(same(sym::trig_reduce(sin(b - a), q), -sin(a - b)));
  CHECK(same(sym::trig_reduce(cos(b - a) * k, q), k * cos(a - b)));
  // Right-angle offsets are absorbed; other offsets are kept.
  CHECK(same(sym::trig_reduce(sin(a + GiNaC::Pi / 2), q), cos(a)));
  CHECK(same(sym::trig_reduce(sin(a + GiNaC::Pi / 2) * cos(a + GiNaC::Pi / 2), q), -sin(2 * a) / 2));
  CHECK(same(sym::trig_reduce(sin(a + c) * cos(a + c), q), sin(2 * a + 2 * c) / 2));
  CHECK_THROWS_AS(sym::trig_reduce(1 / cos(a), q), std::domain_error);
  CHECK_THROWS_AS(sym::trig_reduce(sin(a * b), q), std::domain_error);
}

TEST_CASE("trig_reduce keeps the value of M, tau and G, leaves no trig products and is idempotent", "[trig_reduce]") {
  for (const char* name : {"report_rrr", "puma3_simplified"}) {
    INFO(name);
    auto model = model::load_model(gendyn_test::model_table(name).yaml_path);
    sym::DeriveOptions dopt;
    dopt.regroup = false;
    sym::Derivation d = sym::derive(model, dopt);
    std::vector<ex> outs = expanded_outputs(d);
    ir::Kernel k;
    std::vector<ex> reduced_outs;
    long trig_calls = 0;
    for (const ex& e : outs) {
      ex r = sym::trig_reduce(e, d.q);
      CHECK(reduced(r, d.q));
      CHECK((sym::trig_reduce(r, d.q) - r).is_zero());  // idempotent (same canonical form)
      k.outputs.push_back({"e", static_cast<int>(k.outputs.size()), sym::lower_expr(d, e, k.graph)});
      k.outputs.push_back({"r", static_cast<int>(k.outputs.size()), sym::lower_expr(d, r, k.graph)});
      trig_calls += static_cast<long>(r.nops());
    }
    CHECK(trig_calls > 0);
    RandomInputs in(d);
    double worst = 0;
    for (int s = 0; s < 1000; ++s) {
      in.next();
      std::vector<double> y = ir::evaluate(k, [&](const ir::Input& i) { return in(i); });
      for (std::size_t j = 0; j + 1 < y.size(); j += 2)
        worst = std::max(worst, std::abs(y[j] - y[j + 1]) / std::max(1.0, std::abs(y[j])));
    }
    CHECK(worst < 1e-12);
  }
}

TEST_CASE("trig_reduce through lowering and generate(): kernels with the default kernels' values", "[trig_reduce][options]") {
  for (const char* name : {"report_rrr", "puma3_simplified"}) {
    INFO(name);
    auto model = model::load_model(gendyn_test::model_table(name).yaml_path);
    sym::DeriveOptions dopt;
    dopt.regroup = false;
    sym::Derivation d = sym::derive(model, dopt);
    sym::LowerOptions lo;
    lo.expand = lo.trig_reduce = true;
    kernels::KernelSet alg = sym::lower(d, lo), def = sym::lower(d);
    auto fold = passes::parse_pipeline("fold"), pipeline = passes::parse_pipeline(passes::kDefaultPipeline);
    auto a = alg.all(), b = def.all();
    RandomInputs in(d);
    for (std::size_t i = 0; i < a.size(); ++i) {
      INFO(a[i]->name);
      ir::Kernel ka = passes::run_pipeline(*a[i], fold), kb = passes::run_pipeline(*b[i], pipeline);
      double worst = 0;
      for (int s = 0; s < 200; ++s) {
        in.next();
        auto ya = ir::evaluate(ka, [&](const ir::Input& x) { return in(x); });
        auto yb = ir::evaluate(kb, [&](const ir::Input& x) { return in(x); });
        REQUIRE(ya.size() == yb.size());
        for (std::size_t j = 0; j < ya.size(); ++j) worst = std::max(worst, std::abs(ya[j] - yb[j]) / std::max(1.0, std::abs(yb[j])));
      }
      CHECK(worst < 1e-12);
    }
    sym::LowerOptions bad;
    bad.trig_reduce = true;
    CHECK_THROWS_AS(sym::lower(d, bad), std::invalid_argument);
  }
  // Through the driver: it runs, says so in the banner, and calls multiple-angle trig.
  auto model = model::load_model(gendyn_test::model_table("report_rrr").yaml_path);
  GenerateOptions opt;
  opt.trig_reduce = true;
  opt.tree = true;
  opt.regroup = false;
  opt.passes = "fold";
  GenerateResult r = generate(model, opt);
  bool banner = false, multiple_angle = false;
  for (const auto& f : r.files) {
    banner = banner || f.content.find("expand,trig_reduce,fold") != std::string::npos;
    multiple_angle = multiple_angle || f.content.find("std::sin(q[1]*2.0") != std::string::npos ||
                     f.content.find("std::sin(2.0*q[1]") != std::string::npos;
  }
  CHECK(banner);
  CHECK(multiple_angle);
}
