#include "gendyn/sym/lower.hpp"

#include "gendyn/ir/derivative.hpp"
#include "gendyn/ir/linear_solve.hpp"
#include "gendyn/sym/aba.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "gendyn/sym/trig_reduce.hpp"

namespace gendyn::sym {
namespace {

using GiNaC::ex;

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

namespace {

// Tangent seed: 1 for input (kind, index), 0 for every other input.
std::function<ir::NodeId(const ir::Input&)> unit_seed(ir::Graph& g, ir::InputKind kind, int index) {
  return [&g, kind, index](const ir::Input& in) { return g.constant(in.kind == kind && in.index == index ? 1 : 0); };
}

}  // namespace

std::vector<ir::NodeId> christoffel_coriolis(ir::Graph& g, const std::vector<ir::NodeId>& M, const std::vector<ir::NodeId>& qd) {
  const std::size_t n = qd.size();
  std::vector<std::vector<ir::NodeId>> dM;  // dM[i][r*n+c] = ∂M_rc/∂q_i
  for (std::size_t i = 0; i < n; ++i)
    dM.push_back(ir::derivative(g, M, unit_seed(g, ir::InputKind::kQ, static_cast<int>(i))));
  auto at = [n](std::size_t r, std::size_t c) { return r * n + c; };
  const ir::NodeId half = g.constant(0.5);
  std::vector<ir::NodeId> C;
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < n; ++c) {
      std::vector<ir::NodeId> terms;
      for (std::size_t i = 0; i < n; ++i) {
        ir::NodeId gamma = g.add({dM[i][at(r, c)], dM[c][at(r, i)], g.neg(dM[r][at(i, c)])});
        terms.push_back(g.mul({half, gamma, qd[i]}));
      }
      C.push_back(g.add(terms));
    }
  return C;
}

const ir::Kernel* KernelSet::find(const std::string& name) const {
  for (ir::Kernel* k : const_cast<KernelSet*>(this)->all())
    if (k->name == name) return k;
  return nullptr;
}

namespace {

// The IR input for joint i's q, q̇ or applied force τ (τ is an input of the IR only: no GiNaC
// expression uses it).
ir::Input joint_input(const Derivation& d, ir::InputKind kind, int i) {
  const auto u = static_cast<std::size_t>(i);
  const GiNaC::symbol& s = kind == ir::InputKind::kQd ? d.qd[u] : d.q[u];
  for (const auto& [sym, info] : d.symbols)
    if (sym.is_equal(s)) {
      if (kind != ir::InputKind::kTau) return info.input;
      return {ir::InputKind::kTau, i, "tau_" + info.input.name, "tau[" + std::to_string(i) + "]"};
    }
  throw std::logic_error("lower: missing joint input");
}

}  // namespace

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
  // τ_i of inverse dynamics: the rigid bodies and rotors, plus joint i's friction.
  auto tau_friction = [&](ir::Kernel& k, Lowerer& low, int i) {
    return k.graph.add({low(X(d.tau[static_cast<std::size_t>(i)])), friction(k, low, i)});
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
    for (int i = 0; i < n; ++i) k.outputs.push_back({"tau", i, tau_friction(k, low, i)});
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
  auto wanted = [&](const char* name) { return opt.kernels.count(name) > 0; };
  auto jacobian = [&](ir::Kernel& k, const char* name, const GiNaC::matrix& J) {
    k.name = name;
    Lowerer low(d, k.graph);
    for (unsigned r = 0; r < 6; ++r)
      for (unsigned c = 0; c < un; ++c) k.outputs.push_back({"J", static_cast<int>(r * un + c), low(X(J(r, c)))});
  };
  if (wanted("jacobian")) jacobian(ks.jacobian, "jacobian", d.J);
  if (wanted("jacobian_tool")) jacobian(ks.jacobian_tool, "jacobian_tool", d.J_tool);
  if (wanted("frame_jacobians")) {
    ir::Kernel& k = ks.frame_jacobians;
    k.name = "frame_jacobians";
    Lowerer low(d, k.graph);
    int idx = 0;
    for (const GiNaC::matrix& J : d.J_frames)
      for (unsigned r = 0; r < 6; ++r)
        for (unsigned c = 0; c < un; ++c) k.outputs.push_back({"J", idx++, low(X(J(r, c)))});
  }
  if (wanted("frame_jacobians_local")) {
    // Block k in frame k's axes: (R_kᵀ v; R_kᵀ ω), R_k from the transform list.
    ir::Kernel& k = ks.frame_jacobians_local;
    k.name = "frame_jacobians_local";
    ir::Graph& g = k.graph;
    Lowerer low(d, g);
    int idx = 0;
    for (std::size_t f = 0; f < d.J_frames.size(); ++f) {
      const GiNaC::matrix& J = d.J_frames[f];
      const GiNaC::matrix& T = d.transforms[f];
      for (unsigned r = 0; r < 6; ++r)
        for (unsigned c = 0; c < un; ++c) {
          const unsigned b = r < 3 ? 0 : 3, rr = r - b;
          std::vector<ir::NodeId> terms;
          for (unsigned m = 0; m < 3; ++m) terms.push_back(g.mul({low(X(T(m, rr))), low(X(J(b + m, c)))}));
          k.outputs.push_back({"J", idx++, g.add(std::move(terms))});
        }
    }
  }
  if (wanted("jacobian_dot")) {
    // J̇ = Σ_k ∂J/∂q_k q̇_k: one forward-mode pass with tangent q → q̇.
    ir::Kernel& k = ks.jacobian_dot;
    k.name = "jacobian_dot";
    ir::Graph& g = k.graph;
    Lowerer low(d, g);
    std::vector<ir::NodeId> J;
    for (unsigned r = 0; r < 6; ++r)
      for (unsigned c = 0; c < un; ++c) J.push_back(low(X(d.J(r, c))));
    std::vector<ir::NodeId> qd;
    for (int i = 0; i < n; ++i) qd.push_back(g.input(joint_input(d, ir::InputKind::kQd, i)));
    std::vector<ir::NodeId> Jd = ir::derivative(g, J, [&](const ir::Input& in) {
      return in.kind == ir::InputKind::kQ ? qd[static_cast<std::size_t>(in.index)] : g.constant(0);
    });
    for (std::size_t i = 0; i < Jd.size(); ++i) k.outputs.push_back({"Jd", static_cast<int>(i), Jd[i]});
    for (unsigned r = 0; r < 6; ++r) {
      std::vector<ir::NodeId> terms;
      for (unsigned c = 0; c < un; ++c) terms.push_back(g.mul({Jd[r * un + c], qd[c]}));
      k.outputs.push_back({"Jdqd", static_cast<int>(r), g.add(terms)});
    }
  }
  auto lower_M = [&](Lowerer& low) {
    std::vector<ir::NodeId> M;
    for (unsigned i = 0; i < un; ++i)
      for (unsigned j = 0; j < un; ++j) M.push_back(low(X(d.M(i, j))));
    return M;
  };
  if (wanted("coriolis")) {
    ir::Kernel& k = ks.coriolis;
    k.name = "coriolis";
    Lowerer low(d, k.graph);
    std::vector<ir::NodeId> qd;
    for (int i = 0; i < n; ++i) qd.push_back(k.graph.input(joint_input(d, ir::InputKind::kQd, i)));
    std::vector<ir::NodeId> C = christoffel_coriolis(k.graph, lower_M(low), qd);
    for (std::size_t i = 0; i < C.size(); ++i) k.outputs.push_back({"C", static_cast<int>(i), C[i]});
  }
  // τ(q, q̇, q̈) with friction, the bias (q̈ = 0) and q̈ = M⁻¹(τ_in − bias), built in `g`.
  struct Fd {
    std::vector<ir::NodeId> tau, bias, qdd, M;
    ir::Ldlt f;
  };
  auto forward = [&](ir::Kernel& k, Lowerer& low) {
    ir::Graph& g = k.graph;
    Fd r;
    for (int i = 0; i < n; ++i) r.tau.push_back(tau_friction(k, low, i));
    r.bias = ir::substitute(g, r.tau, [&](const ir::Input& in, ir::NodeId self) {
      return in.kind == ir::InputKind::kQdd ? g.constant(0) : self;
    });
    r.M = lower_M(low);
    r.f = ir::ldlt_factor(g, r.M, n);
    std::vector<ir::NodeId> rhs;
    for (int i = 0; i < n; ++i)
      rhs.push_back(g.add({g.input(joint_input(d, ir::InputKind::kTau, i)), g.neg(r.bias[static_cast<std::size_t>(i)])}));
    r.qdd = ir::ldlt_solve(g, r.f, rhs);
    return r;
  };
  if (wanted("forward_dynamics")) {
    ir::Kernel& k = ks.forward_dynamics;
    k.name = "forward_dynamics";
    Lowerer low(d, k.graph);
    Fd f = forward(k, low);
    for (int i = 0; i < n; ++i) k.outputs.push_back({"qdd", i, f.qdd[static_cast<std::size_t>(i)]});
  }
  if (wanted("forward_dynamics") && !d.coupled) {  // the articulated-body algorithm needs independent joints
    ir::Kernel& a = ks.forward_dynamics_aba;
    a.name = "forward_dynamics_aba";
    Lowerer la(d, a.graph);
    std::vector<ir::NodeId> applied;
    for (int i = 0; i < n; ++i)
      applied.push_back(a.graph.add({a.graph.input(joint_input(d, ir::InputKind::kTau, i)), a.graph.neg(friction(a, la, i))}));
    std::vector<ir::NodeId> qdd = articulated_body(d, a.graph, applied);
    for (int i = 0; i < n; ++i) a.outputs.push_back({"qdd", i, qdd[static_cast<std::size_t>(i)]});
  }
  // ∂τ/∂q and ∂τ/∂q̇ (row-major: [i*n + j] = ∂τ_i/∂x_j) of the nodes `tau` at fixed q̈.
  auto tau_jacobians = [&](ir::Graph& g, const std::vector<ir::NodeId>& tau) {
    std::vector<std::vector<ir::NodeId>> dq, dqd;  // per column j
    for (int j = 0; j < n; ++j) {
      dq.push_back(ir::derivative(g, tau, unit_seed(g, ir::InputKind::kQ, j)));
      dqd.push_back(ir::derivative(g, tau, unit_seed(g, ir::InputKind::kQd, j)));
    }
    return std::pair{dq, dqd};
  };
  if (wanted("inverse_dynamics_derivatives")) {
    ir::Kernel& k = ks.inverse_dynamics_derivatives;
    k.name = "inverse_dynamics_derivatives";
    ir::Graph& g = k.graph;
    Lowerer low(d, g);
    std::vector<ir::NodeId> tau;
    for (int i = 0; i < n; ++i) tau.push_back(tau_friction(k, low, i));
    auto [dq, dqd] = tau_jacobians(g, tau);
    for (unsigned i = 0; i < un; ++i)
      for (unsigned j = 0; j < un; ++j) k.outputs.push_back({"dtau_dq", static_cast<int>(i * un + j), dq[j][i]});
    for (unsigned i = 0; i < un; ++i)
      for (unsigned j = 0; j < un; ++j) k.outputs.push_back({"dtau_dqd", static_cast<int>(i * un + j), dqd[j][i]});
  }
  if (wanted("forward_dynamics_derivatives")) {
    // From τ(q, q̇, q̈(q, q̇, τ)) = τ_in: ∂q̈/∂x = −M⁻¹ ∂τ/∂x at the forward-dynamics q̈, and ∂q̈/∂τ = M⁻¹.
    ir::Kernel& k = ks.forward_dynamics_derivatives;
    k.name = "forward_dynamics_derivatives";
    ir::Graph& g = k.graph;
    Lowerer low(d, g);
    Fd f = forward(k, low);
    auto [dq, dqd] = tau_jacobians(g, f.tau);
    auto at_qdd = [&](const std::vector<ir::NodeId>& v) {
      return ir::substitute(g, v, [&](const ir::Input& in, ir::NodeId self) {
        return in.kind == ir::InputKind::kQdd ? f.qdd[static_cast<std::size_t>(in.index)] : self;
      });
    };
    auto neg_all = [&](std::vector<ir::NodeId> v) {
      for (ir::NodeId& x : v) x = g.neg(x);
      return v;
    };
    for (int i = 0; i < n; ++i) k.outputs.push_back({"qdd", i, f.qdd[static_cast<std::size_t>(i)]});
    std::vector<std::vector<ir::NodeId>> xq, xqd, minv;
    for (int j = 0; j < n; ++j) {
      auto uj = static_cast<std::size_t>(j);
      xq.push_back(ir::ldlt_solve(g, f.f, neg_all(at_qdd(dq[uj]))));
      xqd.push_back(ir::ldlt_solve(g, f.f, neg_all(at_qdd(dqd[uj]))));
      std::vector<ir::NodeId> e;
      for (int i = 0; i < n; ++i) e.push_back(g.constant(i == j ? 1 : 0));
      minv.push_back(ir::ldlt_solve(g, f.f, e));
    }
    auto put = [&](const char* name, const std::vector<std::vector<ir::NodeId>>& cols) {
      for (unsigned i = 0; i < un; ++i)
        for (unsigned j = 0; j < un; ++j) k.outputs.push_back({name, static_cast<int>(i * un + j), cols[j][i]});
    };
    put("dqdd_dq", xq);
    put("dqdd_dqd", xqd);
    put("Minv", minv);
  }
  return ks;
}

}  // namespace gendyn::sym
