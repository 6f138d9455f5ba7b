#include "gendyn/sym/lower.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "gendyn/kernels/registry.hpp"
#include "gendyn/sym/trig_reduce.hpp"

namespace gendyn::sym {

using GiNaC::ex;

namespace detail {

// GiNaC orders the terms of a sum by hash values that include memory addresses (of its type
// descriptors) and symbol serial numbers, and more than the order follows from it: a sum that is a
// factor of a product, or the base of an integer power, is stored with its *first* term's
// coefficient positive (GiNaC's mul::eval and power::eval), so one run holds k*(a - b) where another
// holds -k*(b - a). The lowering takes that choice back out: every sum is lowered with the sign
// that makes most of its terms positive (on a tie: its structurally least term, by
// Graph::structural_less, which does not depend on GiNaC), and the sign it took out travels up as a
// flag into the product, power or sum that uses it; where a negative sum is needed as it is, it is
// the free negation of the one node. The IR is then the same in every run, process and build,
// whatever order GiNaC used, and a sum and its negation share their work.
class Lowerer {
 public:
  Lowerer(const Derivation& d, ir::Graph& g, const ExNodeMap* bound = nullptr) : g_(g), bound_(bound) {
    for (const auto& [s, info] : d.symbols) table_.emplace(s, &info);
  }

  ir::NodeId operator()(const ex& e) { return materialize(signed_node(e)); }

 private:
  // The value of an expression as ±node: node is sign-canonical, negative says which.
  struct Signed {
    ir::NodeId node;
    bool negative = false;
  };

  ir::Graph& g_;
  const ExNodeMap* bound_;
  std::unordered_map<ex, const SymbolInfo*, std::hash<ex>, GiNaC::ex_is_equal> table_;
  std::unordered_map<ex, Signed, std::hash<ex>, GiNaC::ex_is_equal> memo_;

  bool plain_const(ir::NodeId id) const { return g_.node(id).op == ir::Op::kConst && g_.label(id).empty(); }

  // -x in the shape GiNaC gives it: a product's numeric coefficient negated (dropped when it
  // becomes 1), a sum's terms negated, else a product with -1.
  ir::NodeId negate(ir::NodeId id) {
    const ir::Node n = g_.node(id);  // a copy: building nodes may reallocate the node table
    if (plain_const(id)) return g_.constant(-n.value);
    if (n.op == ir::Op::kNeg) return n.args[0];
    if (n.op == ir::Op::kAdd) {
      std::vector<ir::NodeId> terms;
      for (ir::NodeId a : n.args) terms.push_back(negate(a));
      return g_.add(std::move(terms));
    }
    if (n.op == ir::Op::kMul) {
      std::vector<ir::NodeId> f = n.args;
      auto c = std::find_if(f.begin(), f.end(), [&](ir::NodeId a) { return plain_const(a); });
      if (c == f.end()) {
        f.push_back(g_.constant(-1));
      } else if (g_.node(*c).value == -1.0) {
        f.erase(c);
      } else {
        *c = g_.constant(-g_.node(*c).value);
      }
      return g_.mul(std::move(f));
    }
    return g_.mul({id, g_.constant(-1)});
  }

  // The value itself: a negative sum as the negation of its (shared) node, anything else negated
  // in GiNaC's shape.
  ir::NodeId materialize(const Signed& s) {
    if (!s.negative) return s.node;
    return g_.node(s.node).op == ir::Op::kAdd ? g_.neg(s.node) : negate(s.node);
  }

  Signed signed_node(const ex& e) {
    auto it = memo_.find(e);
    if (it != memo_.end()) return it->second;
    Signed r = go(e);
    memo_.emplace(e, r);
    return r;
  }

  Signed go(const ex& e) {
    using namespace GiNaC;
    if (is_a<numeric>(e)) {
      const numeric& n = ex_to<numeric>(e);
      if (!n.is_real()) throw std::domain_error("lower: complex number in a kernel");
      const double v = n.to_double();
      return {g_.constant(std::abs(v)), v < 0};
    }
    if (is_a<constant>(e)) return {g_.constant(ex_to<numeric>(e.evalf()).to_double(), "pi")};
    if (is_a<symbol>(e)) {
      if (bound_) {
        auto b = bound_->find(e);
        if (b != bound_->end()) return {b->second};
      }
      auto it = table_.find(e);
      if (it == table_.end()) throw std::logic_error("lower: unknown symbol " + ex_to<symbol>(e).get_name());
      const SymbolInfo& info = *it->second;
      if (info.kind == SymbolInfo::Kind::kInput) return {g_.input(info.input)};
      return {g_.constant(info.value, info.label, info.note)};
    }
    if (is_a<add>(e)) {
      std::vector<Signed> terms;
      for (std::size_t i = 0; i < e.nops(); ++i) terms.push_back(signed_node(e.op(i)));
      // The sign that makes most terms positive; on a tie, the least term (by structure; among
      // equal ones, a positive one).
      const Signed* lead = &terms[0];
      for (const Signed& t : terms) {
        const int c = g_.structural_compare(t.node, lead->node);
        if (c < 0 || (c == 0 && lead->negative && !t.negative)) lead = &t;
      }
      const auto negative = std::count_if(terms.begin(), terms.end(), [](const Signed& t) { return t.negative; });
      const auto positive = static_cast<std::ptrdiff_t>(terms.size()) - negative;
      const bool flip = negative != positive ? negative > positive : lead->negative;
      std::vector<ir::NodeId> args;
      for (const Signed& t : terms) args.push_back(t.negative != flip ? negate(t.node) : t.node);
      return {g_.add(std::move(args)), flip};
    }
    if (is_a<mul>(e)) {
      std::vector<ir::NodeId> args;
      bool negative = false;
      for (std::size_t i = 0; i < e.nops(); ++i) {
        const Signed f = signed_node(e.op(i));
        negative = negative != f.negative;
        if (!(plain_const(f.node) && g_.node(f.node).value == 1.0)) args.push_back(f.node);  // a coefficient of ±1
      }
      return {g_.mul(std::move(args)), negative};
    }
    if (is_a<power>(e)) {
      ex expo = e.op(1);
      if (is_a<numeric>(expo)) {
        const numeric& k = ex_to<numeric>(expo);
        if (k.is_integer()) {
          const Signed base = signed_node(e.op(0));
          const int n = k.to_int();
          const bool negative = base.negative && n % 2 != 0;
          if (n < 0) return {g_.div(g_.constant(1), n == -1 ? base.node : g_.pow(base.node, -n)), negative};
          return {g_.pow(base.node, n), negative};
        }
        const ir::NodeId base = (*this)(e.op(0));
        if (k == numeric(1, 2)) return {g_.sqrt(base)};
        if (k == numeric(-1, 2)) return {g_.div(g_.constant(1), g_.sqrt(base))};
      }
      throw std::domain_error("lower: unsupported power in a kernel");
    }
    if (is_ex_the_function(e, sin)) return {g_.sin((*this)(e.op(0)))};
    if (is_ex_the_function(e, cos)) return {g_.cos((*this)(e.op(0)))};
    if (is_ex_the_function(e, tan)) {
      ir::NodeId a = (*this)(e.op(0));
      return {g_.div(g_.sin(a), g_.cos(a))};
    }
    throw std::domain_error("lower: unsupported expression in a kernel");
  }
};

}  // namespace detail

namespace {

using detail::Lowerer;

ir::NodeId friction_node(const FrictionEx& f, ir::NodeId x, Lowerer& low, ir::Graph& g) {
  ir::NodeId vp = low(f.viscous_pos), vn = low(f.viscous_neg), cp = low(f.coulomb_pos), cn = low(f.coulomb_neg);
  ir::NodeId pos = g.add({g.mul({vp, x}), cp});
  ir::NodeId negv = g.add({g.mul({vn, x}), cn});
  const FrictionEdges e = friction_edges(g, x, f.has_band ? std::optional(low(f.band_velocity)) : std::nullopt);
  return g.select(e.above, pos, g.select(e.below, negv, f.has_band ? g.mul({low(f.band_slope), x}) : g.constant(0)));
}

}  // namespace

FrictionEdges friction_edges(ir::Graph& g, ir::NodeId x, std::optional<ir::NodeId> band_velocity) {
  if (!band_velocity) return {x, g.neg(x)};
  // −v_b of a constant band is a constant that still says whose band it is ("-T1.band_velocity"),
  // made here: fold's −(constant) is a plain number.
  ir::NodeId minus_vb = g.neg(*band_velocity);
  const ir::Node& vb = g.node(*band_velocity);
  if (vb.op == ir::Op::kConst && !g.label(*band_velocity).empty()) {
    auto negated = [](const std::string& l) {
      return l.find_first_of("+-*/ ") == std::string::npos ? "-" + l : "-(" + l + ")";
    };
    minus_vb = g.constant(-vb.value, negated(g.label(*band_velocity)), negated(g.note(*band_velocity)));
  }
  return {g.add({x, minus_vb}), g.add({g.neg(x), minus_vb})};
}

ir::NodeId lower_friction(const Derivation& d, int joint, ir::Graph& g) {
  const FrictionEx& f = d.friction[static_cast<std::size_t>(joint)];
  if (!f.present) return g.constant(0);
  Lowerer low(d, g);
  return friction_node(f, low(d.qd[static_cast<std::size_t>(joint)]), low, g);
}

ir::NodeId lower_expr(const Derivation& d, const GiNaC::ex& e, ir::Graph& g) { return Lowerer(d, g)(e); }
ir::NodeId lower_expr(const Derivation& d, const GiNaC::ex& e, ir::Graph& g, const ExNodeMap& bound) { return Lowerer(d, g, &bound)(e); }

KernelBuilder::KernelBuilder(const Derivation& d, const LowerOptions& opt, ir::Kernel& k)
    : d_(d), opt_(opt), k_(k), low_(std::make_unique<Lowerer>(d, k.graph)) {}

KernelBuilder::~KernelBuilder() = default;

int KernelBuilder::dof() const { return d_.dof; }

ir::NodeId KernelBuilder::operator()(const GiNaC::ex& e) {
  if (!opt_.expand) return (*low_)(e);
  return (*low_)(opt_.trig_reduce ? trig_reduce(e, d_.q) : e.expand());
}

ir::NodeId KernelBuilder::friction(int joint) {
  const FrictionEx& f = d_.friction[static_cast<std::size_t>(joint)];
  if (!f.present) return k_.graph.constant(0);
  return friction_node(f, (*low_)(d_.qd[static_cast<std::size_t>(joint)]), *low_, k_.graph);
}

ir::NodeId KernelBuilder::tau(int joint) {
  return k_.graph.add({(*this)(d_.tau[static_cast<std::size_t>(joint)]), friction(joint)});
}

std::vector<ir::NodeId> KernelBuilder::mass_matrix() {
  const auto n = static_cast<unsigned>(d_.dof);
  std::vector<ir::NodeId> M;
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) M.push_back((*this)(d_.M(i, j)));
  return M;
}

// τ is an input of the IR only: no GiNaC expression uses it. It is indexed as q̇ is (with a
// floating base, q has one coordinate more), so its name and mirror are q̇'s.
ir::NodeId KernelBuilder::input(ir::InputKind kind, int joint) {
  const auto u = static_cast<std::size_t>(joint);
  const bool velocity = kind == ir::InputKind::kQd || kind == ir::InputKind::kTau;
  const GiNaC::symbol& s = velocity ? d_.qd[u] : d_.q[u];
  for (const auto& [sym, info] : d_.symbols)
    if (sym.is_equal(s)) {
      if (kind != ir::InputKind::kTau) return k_.graph.input(info.input);
      const std::string& qd_name = info.input.name;  // "qd_" + the coordinate's name
      return k_.graph.input({ir::InputKind::kTau, joint, "tau_" + qd_name.substr(qd_name.rfind("qd_", 0) == 0 ? 3 : 0),
                             "tau[" + std::to_string(joint) + "]", info.input.mirror});
    }
  throw std::logic_error("lower: missing joint input");
}

void KernelBuilder::output(const std::string& array, int index, ir::NodeId node) { k_.outputs.push_back({array, index, node}); }

kernels::KernelSet lower(const Derivation& d, const LowerOptions& opt) {
  if (opt.trig_reduce && !opt.expand) throw std::invalid_argument("lower: trig_reduce requires expand");
  kernels::KernelSet ks;
  for (const kernels::KernelSpec& s : kernels::kernel_registry()) {
    if (!s.lower) continue;  // built by the driver
    const char* chosen_as = s.alternative_of ? s.alternative_of : s.selected_with ? s.selected_with : s.name;
    if (!s.core && !opt.kernels.count(chosen_as)) continue;
    if (s.independent_joints && d.coupled) continue;
    if (s.chain_only && d.tree) continue;
    if (s.fixed_base_only && d.floating) continue;
    ir::Kernel& k = ks[s.name];
    k.name = s.name;
    KernelBuilder b(d, opt, k);
    s.lower(b);
  }
  return ks;
}

}  // namespace gendyn::sym
