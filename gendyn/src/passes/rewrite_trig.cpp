#include "gendyn/passes/rewrite_trig.hpp"

#include <cmath>
#include <functional>
#include <numbers>

#include "gendyn/ir/rewrite.hpp"

namespace gendyn::passes {
namespace {

using ir::Graph;
using ir::NodeId;
using ir::Op;

// Joint angles whose own sine or cosine the kernel uses (q_i, not only q_i + c).
using DirectSet = std::vector<char>;

// sin (want_sin) or cos of `x`, where x is a rewritten node.
NodeId trig_of(Graph& g, NodeId x, bool want_sin, const DirectSet& direct) {
  const ir::Node& n = g.node(x);
  if (n.op == Op::kNeg) {
    NodeId s = trig_of(g, n.args[0], want_sin, direct);
    return want_sin ? g.neg(s) : s;
  }
  if (n.op == Op::kAdd) {
    // Split off the constant part c of the angle: x = r + c.
    double c = 0;
    std::vector<NodeId> rest;
    NodeId cnode = 0;
    for (NodeId a : n.args) {
      if (g.node(a).op == Op::kConst) {
        c += g.node(a).value;
        cnode = a;
      } else {
        rest.push_back(a);
      }
    }
    if (c != 0.0 && !rest.empty()) {
      NodeId r = rest.size() == 1 ? rest[0] : g.add(rest);
      double k = std::round(c / (std::numbers::pi / 2));
      if (std::abs(c - k * std::numbers::pi / 2) < 1e-12) {
        int q = static_cast<int>(((static_cast<long long>(k) % 4) + 4) % 4);
        // sin(r + qπ/2): sin, cos, −sin, −cos; cos(r + qπ/2): cos, −sin, −cos, sin.
        bool use_sin = want_sin ? (q % 2 == 0) : (q % 2 == 1);
        bool negative = want_sin ? (q >= 2) : (q == 1 || q == 2);
        NodeId t = trig_of(g, r, use_sin, direct);
        return negative ? g.neg(t) : t;
      }
      // sin(q + c) = sq·cos c + cq·sin c pays when sq and cq are needed anyway; for an angle
      // that only ever appears shifted, one call of the shifted angle is cheaper.
      const ir::Node& rn = g.node(r);
      if (rn.op == Op::kInput && !direct[static_cast<std::size_t>(rn.ival)]) return want_sin ? g.sin(x) : g.cos(x);
      std::string lbl = g.label(cnode);
      const std::string& note = g.note(cnode);
      NodeId cc = g.constant(std::cos(c), lbl.empty() ? "" : "cos(" + lbl + ")", lbl.empty() ? "" : "cos(" + note + ")");
      NodeId sc = g.constant(std::sin(c), lbl.empty() ? "" : "sin(" + lbl + ")", lbl.empty() ? "" : "sin(" + note + ")");
      NodeId sr = trig_of(g, r, true, direct), cr = trig_of(g, r, false, direct);
      if (want_sin) return g.add({g.mul({sr, cc}), g.mul({cr, sc})});
      return g.add({g.mul({cr, cc}), g.neg(g.mul({sr, sc}))});
    }
  }
  if (n.op == Op::kAdd && n.args.size() >= 2) {
    // sin/cos of a sum of angles from the sin/cos of its parts (the per-joint values):
    // sin(a + b) = sa·cb + ca·sb, cos(a + b) = ca·cb − sa·sb.
    NodeId a = n.args[0];
    std::vector<NodeId> rest(n.args.begin() + 1, n.args.end());
    NodeId b = rest.size() == 1 ? rest[0] : g.add(rest);
    NodeId sa = trig_of(g, a, true, direct), ca = trig_of(g, a, false, direct), sb = trig_of(g, b, true, direct),
           cb = trig_of(g, b, false, direct);
    if (want_sin) return g.add({g.mul({sa, cb}), g.mul({ca, sb})});
    return g.add({g.mul({ca, cb}), g.neg(g.mul({sa, sb}))});
  }
  if (n.op == Op::kMul && n.args.size() == 2 &&
      (g.node(n.args[0]).op == Op::kConst) != (g.node(n.args[1]).op == Op::kConst)) {
    // Multiple angles k·x, k = 2..4: sin 2x = 2·s·c, cos 2x = 2c² − 1, and k·x = (k−1)·x + x.
    bool first = g.node(n.args[0]).op == Op::kConst;
    double k = g.node(n.args[first ? 0 : 1]).value;
    NodeId x1 = n.args[first ? 1 : 0];
    if (k == 2.0) {
      NodeId sx = trig_of(g, x1, true, direct), cx = trig_of(g, x1, false, direct);
      if (want_sin) return g.mul({g.constant(2), sx, cx});
      return g.add({g.mul({g.constant(2), cx, cx}), g.constant(-1)});
    }
    if (k == 3.0 || k == 4.0) {
      NodeId lower = g.mul({g.constant(k - 1), x1});
      NodeId sl = trig_of(g, lower, true, direct), cl = trig_of(g, lower, false, direct);
      NodeId sx = trig_of(g, x1, true, direct), cx = trig_of(g, x1, false, direct);
      if (want_sin) return g.add({g.mul({sl, cx}), g.mul({cl, sx})});
      return g.add({g.mul({cl, cx}), g.neg(g.mul({sl, sx}))});
    }
  }
  return want_sin ? g.sin(x) : g.cos(x);
}

}  // namespace

ir::Kernel rewrite_trig(const ir::Kernel& in) {
  // Inputs keep their indices in the rebuilt graph (rebuild copies them first, in order).
  // An angle is needed unshifted when it is a trig argument itself or a term of one that this
  // pass splits into per-angle parts (q1 + q2, 2·q1).
  DirectSet direct(in.graph.inputs().size() + 1, 0);
  std::function<void(NodeId)> mark = [&](NodeId a) {
    const ir::Node& n = in.graph.node(a);
    if (n.op == Op::kInput) {
      direct[static_cast<std::size_t>(n.ival)] = 1;
    } else if (n.op == Op::kNeg) {
      mark(n.args[0]);
    } else if (n.op == Op::kMul) {
      for (NodeId x : n.args) mark(x);
    } else if (n.op == Op::kAdd) {
      std::vector<NodeId> vars;
      for (NodeId x : n.args)
        if (in.graph.node(x).op != Op::kConst) vars.push_back(x);
      if (vars.size() >= 2 || (vars.size() == 1 && in.graph.node(vars[0]).op != Op::kInput))
        for (NodeId x : vars) mark(x);
    }
  };
  for (NodeId id : ir::topo_order(in)) {
    const ir::Node& n = in.graph.node(id);
    if (n.op == Op::kSin || n.op == Op::kCos) mark(n.args[0]);
  }
  return ir::rebuild(in, [&](const ir::RewriteCtx& c) {
    Op op = in.graph.node(c.orig).op;
    if (op == Op::kSin) return trig_of(c.out, c.args[0], true, direct);
    if (op == Op::kCos) return trig_of(c.out, c.args[0], false, direct);
    return ir::copy_node(c);
  });
}

}  // namespace gendyn::passes
