#include "gendyn/sym/lower.hpp"

#include <stdexcept>
#include <unordered_map>

#include "gendyn/sym/trig_reduce.hpp"

namespace gendyn::sym {
namespace {

using GiNaC::ex;

class Lowerer {
 public:
  Lowerer(const Derivation& d, ir::Graph& g) : d_(d), g_(g) {
    for (const auto& [s, info] : d.symbols) table_.emplace(s, &info);
  }

  ir::NodeId operator()(const ex& e) {
    auto it = memo_.find(e);
    if (it != memo_.end()) return it->second;
    ir::NodeId r = go(e);
    memo_.emplace(e, r);
    return r;
  }

 private:
  const Derivation& d_;
  ir::Graph& g_;
  std::unordered_map<ex, const SymbolInfo*, std::hash<ex>, GiNaC::ex_is_equal> table_;
  std::unordered_map<ex, ir::NodeId, std::hash<ex>, GiNaC::ex_is_equal> memo_;

  ir::NodeId go(const ex& e) {
    using namespace GiNaC;
    if (is_a<numeric>(e)) {
      const numeric& n = ex_to<numeric>(e);
      if (!n.is_real()) throw std::domain_error("lower: complex number in a kernel");
      return g_.constant(n.to_double());
    }
    if (is_a<constant>(e)) return g_.constant(ex_to<numeric>(e.evalf()).to_double(), "pi");
    if (is_a<symbol>(e)) {
      auto it = table_.find(e);
      if (it == table_.end()) throw std::logic_error("lower: unknown symbol " + ex_to<symbol>(e).get_name());
      const SymbolInfo& info = *it->second;
      if (info.kind == SymbolInfo::Kind::kInput) return g_.input(info.input);
      return g_.constant(info.value, info.label);
    }
    if (is_a<add>(e)) {
      std::vector<ir::NodeId> args;
      for (std::size_t i = 0; i < e.nops(); ++i) args.push_back((*this)(e.op(i)));
      return g_.add(std::move(args));
    }
    if (is_a<mul>(e)) {
      std::vector<ir::NodeId> args;
      for (std::size_t i = 0; i < e.nops(); ++i) args.push_back((*this)(e.op(i)));
      return g_.mul(std::move(args));
    }
    if (is_a<power>(e)) {
      ir::NodeId base = (*this)(e.op(0));
      ex expo = e.op(1);
      if (is_a<numeric>(expo)) {
        const numeric& k = ex_to<numeric>(expo);
        if (k.is_integer()) {
          int n = k.to_int();
          if (n < 0) return g_.div(g_.constant(1), n == -1 ? base : g_.pow(base, -n));
          return g_.pow(base, n);
        }
        if (k == numeric(1, 2)) return g_.sqrt(base);
        if (k == numeric(-1, 2)) return g_.div(g_.constant(1), g_.sqrt(base));
      }
      throw std::domain_error("lower: unsupported power in a kernel");
    }
    if (is_ex_the_function(e, sin)) return g_.sin((*this)(e.op(0)));
    if (is_ex_the_function(e, cos)) return g_.cos((*this)(e.op(0)));
    if (is_ex_the_function(e, tan)) {
      ir::NodeId a = (*this)(e.op(0));
      return g_.div(g_.sin(a), g_.cos(a));
    }
    throw std::domain_error("lower: unsupported expression in a kernel");
  }
};

ir::NodeId friction_node(const FrictionEx& f, ir::NodeId x, Lowerer& low, ir::Graph& g) {
  ir::NodeId vp = low(f.viscous_pos), vn = low(f.viscous_neg), cp = low(f.coulomb_pos), cn = low(f.coulomb_neg);
  ir::NodeId pos = g.add({g.mul({vp, x}), cp});
  ir::NodeId negv = g.add({g.mul({vn, x}), cn});
  if (f.has_band) {
    ir::NodeId vb = low(f.band_velocity), k = low(f.band_slope);
    // q̇ > v_b, q̇ < −v_b (i.e. −v_b − q̇ > 0), otherwise the band.
    return g.select(g.add({x, g.neg(vb)}), pos, g.select(g.add({g.neg(x), g.neg(vb)}), negv, g.mul({k, x})));
  }
  return g.select(x, pos, g.select(g.neg(x), negv, g.constant(0)));
}

}  // namespace

ir::NodeId lower_expr(const Derivation& d, const GiNaC::ex& e, ir::Graph& g) { return Lowerer(d, g)(e); }

KernelSet lower(const Derivation& d, const LowerOptions& opt) {
  if (opt.trig_reduce && !opt.expand) throw std::invalid_argument("lower: trig_reduce requires expand");
  KernelSet ks;
  auto X = [&](const GiNaC::ex& e) {
    if (!opt.expand) return e;
    return opt.trig_reduce ? trig_reduce(e, d.q) : e.expand();
  };
  const int n = d.dof;
  const auto un = static_cast<unsigned>(n);
  {
    ir::Kernel& k = ks.transforms;
    k.name = "transforms";
    Lowerer low(d, k.graph);
    int idx = 0;
    for (const auto& T : d.transforms)
      for (unsigned r = 0; r < 4; ++r)
        for (unsigned c = 0; c < 4; ++c) k.outputs.push_back({"T", idx++, low(X(T(r, c)))});
  }
  auto add_M = [&](ir::Kernel& k, Lowerer& low) {
    for (unsigned i = 0; i < un; ++i)
      for (unsigned j = 0; j < un; ++j) k.outputs.push_back({"M", static_cast<int>(i * un + j), low(X(d.M(i, j)))});
  };
  auto friction = [&](ir::Kernel& k, Lowerer& low, int i) -> ir::NodeId {
    const FrictionEx& f = d.friction[static_cast<std::size_t>(i)];
    if (!f.present) return k.graph.constant(0);
    return friction_node(f, low(d.qd[static_cast<std::size_t>(i)]), low, k.graph);
  };
  {
    ir::Kernel& k = ks.dynamics;
    k.name = "dynamics";
    Lowerer low(d, k.graph);
    add_M(k, low);
    for (int i = 0; i < n; ++i) k.outputs.push_back({"V", i, low(X(d.V[static_cast<std::size_t>(i)]))});
    for (int i = 0; i < n; ++i) k.outputs.push_back({"G", i, low(X(d.G[static_cast<std::size_t>(i)]))});
    for (int i = 0; i < n; ++i) {
      auto u = static_cast<std::size_t>(i);
      ir::NodeId F = k.graph.add({friction(k, low, i), low(X(d.F_wrench[u])), low(X(d.F_base[u]))});
      k.outputs.push_back({"F", i, F});
    }
  }
  {
    ir::Kernel& k = ks.inverse_dynamics;
    k.name = "inverse_dynamics";
    Lowerer low(d, k.graph);
    for (int i = 0; i < n; ++i)
      k.outputs.push_back({"tau", i, k.graph.add({low(X(d.tau[static_cast<std::size_t>(i)])), friction(k, low, i)})});
  }
  {
    ir::Kernel& k = ks.mass_matrix;
    k.name = "mass_matrix";
    Lowerer low(d, k.graph);
    add_M(k, low);
  }
  {
    ir::Kernel& k = ks.gravity;
    k.name = "gravity";
    Lowerer low(d, k.graph);
    for (int i = 0; i < n; ++i) k.outputs.push_back({"G", i, low(X(d.G[static_cast<std::size_t>(i)]))});
  }
  return ks;
}

}  // namespace gendyn::sym
