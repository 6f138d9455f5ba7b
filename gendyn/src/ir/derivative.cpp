#include "gendyn/ir/derivative.hpp"

#include <stdexcept>

namespace gendyn::ir {
namespace {

// Operands-first order of everything reachable from `roots`.
std::vector<NodeId> reachable(const Graph& g, const std::vector<NodeId>& roots) {
  std::vector<char> seen(g.size(), 0);
  std::vector<NodeId> order, stack;
  for (NodeId r : roots) {
    if (seen[r]) continue;
    stack.push_back(r);
    while (!stack.empty()) {
      NodeId id = stack.back();
      if (seen[id] == 2) {
        stack.pop_back();
        continue;
      }
      if (seen[id] == 1) {
        seen[id] = 2;
        order.push_back(id);
        stack.pop_back();
        continue;
      }
      seen[id] = 1;
      for (NodeId a : g.node(id).args)
        if (!seen[a]) stack.push_back(a);
    }
  }
  return order;
}

}  // namespace

std::vector<NodeId> derivative(Graph& g, const std::vector<NodeId>& roots, const std::function<NodeId(const Input&)>& seed) {
  const std::vector<NodeId> order = reachable(g, roots);
  const NodeId zero = g.constant(0);
  std::vector<NodeId> d(g.size(), zero);
  auto is_zero = [&](NodeId id) { return g.is_const(id, 0); };
  for (NodeId id : order) {
    const Node n = g.node(id);  // a copy: building nodes may reallocate the node table
    const auto& a = n.args;
    NodeId r = zero;
    switch (n.op) {
      case Op::kConst: break;
      case Op::kInput: r = seed(g.inputs()[static_cast<std::size_t>(n.ival)]); break;
      case Op::kAdd: {
        std::vector<NodeId> terms;
        for (NodeId x : a)
          if (!is_zero(d[x])) terms.push_back(d[x]);
        r = terms.empty() ? zero : terms.size() == 1 ? terms[0] : g.add(terms);
        break;
      }
      case Op::kMul: {
        std::vector<NodeId> terms;
        for (std::size_t i = 0; i < a.size(); ++i) {
          if (is_zero(d[a[i]])) continue;
          std::vector<NodeId> f;
          for (std::size_t j = 0; j < a.size(); ++j)
            if (j != i) f.push_back(a[j]);
          if (!g.is_const(d[a[i]], 1)) f.push_back(d[a[i]]);
          terms.push_back(f.size() == 1 ? f[0] : g.mul(f));
        }
        r = terms.empty() ? zero : terms.size() == 1 ? terms[0] : g.add(terms);
        break;
      }
      case Op::kNeg:
        if (!is_zero(d[a[0]])) r = g.neg(d[a[0]]);
        break;
      case Op::kDiv: {  // (a/b)' = (a' - (a/b) b') / b
        NodeId da = d[a[0]], db = d[a[1]];
        if (is_zero(da) && is_zero(db)) break;
        std::vector<NodeId> num;
        if (!is_zero(da)) num.push_back(da);
        if (!is_zero(db)) num.push_back(g.neg(g.mul({id, db})));
        r = g.div(num.size() == 1 ? num[0] : g.add(num), a[1]);
        break;
      }
      case Op::kPow: {
        if (is_zero(d[a[0]])) break;
        NodeId lower = n.ival == 2 ? a[0] : g.pow(a[0], n.ival - 1);
        r = g.mul({g.constant(n.ival), lower, d[a[0]]});
        break;
      }
      case Op::kSin:
        if (!is_zero(d[a[0]])) r = g.mul({g.cos(a[0]), d[a[0]]});
        break;
      case Op::kCos:
        if (!is_zero(d[a[0]])) r = g.neg(g.mul({g.sin(a[0]), d[a[0]]}));
        break;
      case Op::kSqrt:
        if (!is_zero(d[a[0]])) r = g.div(d[a[0]], g.mul({g.constant(2), id}));
        break;
      case Op::kSelect:
        if (!is_zero(d[a[1]]) || !is_zero(d[a[2]])) r = g.select(a[0], d[a[1]], d[a[2]]);
        break;
      case Op::kAtan2:  // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2)
        if (!is_zero(d[a[0]]) || !is_zero(d[a[1]]))
          r = g.div(g.add({g.mul({a[1], d[a[0]]}), g.neg(g.mul({a[0], d[a[1]]}))}), g.add({g.pow(a[0], 2), g.pow(a[1], 2)}));
        break;
      case Op::kPack:  // lane by lane
        if (!is_zero(d[a[0]]) || !is_zero(d[a[1]])) r = g.pack(d[a[0]], d[a[1]]);
        break;
      case Op::kLane:
        if (!is_zero(d[a[0]])) r = g.lane(d[a[0]], n.ival);
        break;
    }
    if (d.size() < g.size()) d.resize(g.size(), zero);
    d[id] = r;
  }
  std::vector<NodeId> out;
  for (NodeId r : roots) out.push_back(d[r]);
  return out;
}

std::vector<NodeId> substitute(Graph& g, const std::vector<NodeId>& roots, const std::function<NodeId(const Input&, NodeId)>& replace) {
  const std::vector<NodeId> order = reachable(g, roots);
  std::vector<NodeId> m(g.size());
  for (NodeId id : order) {
    const Node n = g.node(id);
    if (n.op == Op::kInput) {
      m[id] = replace(g.inputs()[static_cast<std::size_t>(n.ival)], id);
    } else if (n.op == Op::kConst) {
      m[id] = id;
    } else {
      std::vector<NodeId> args;
      for (NodeId x : n.args) args.push_back(m[x]);
      m[id] = args == n.args ? id : g.make(n.op, std::move(args), n.ival, n.value);
    }
    if (m.size() < g.size()) m.resize(g.size());
  }
  std::vector<NodeId> out;
  for (NodeId r : roots) out.push_back(m[r]);
  return out;
}

std::function<NodeId(const Input&)> unit_seed(Graph& g, InputKind kind, int index) {
  return [&g, kind, index](const Input& in) { return g.constant(in.kind == kind && in.index == index ? 1 : 0); };
}

}  // namespace gendyn::ir
