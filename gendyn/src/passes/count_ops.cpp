#include "gendyn/passes/count_ops.hpp"

#include <cstdlib>

#include "gendyn/ir/lanes.hpp"

namespace gendyn::passes {

OpCount count_ops(const ir::Kernel& k) {
  using ir::Op;
  auto constant = [&](ir::NodeId id) {  // a constant or its negation: a pair of them is one load
    const ir::Node& n = k.graph.node(id);
    return n.op == Op::kConst || (n.op == Op::kNeg && k.graph.node(n.args[0]).op == Op::kConst);
  };
  OpCount c;
  const std::vector<ir::NodeId> order = ir::topo_order(k);
  const std::vector<char> pair = ir::paired_nodes(k.graph, order);
  for (ir::NodeId id : order) {
    const ir::Node& n = k.graph.node(id);
    const long arity = static_cast<long>(n.args.size());
    const long lanes = pair[id] ? 2 : 1;
    if (pair[id] && n.op != Op::kPack)
      for (ir::NodeId a : n.args) c.shuffles += !pair[a] && k.graph.node(a).op != Op::kConst;
    switch (n.op) {
      case Op::kAdd: c.add += lanes * (arity - 1); c.paired += (lanes - 1) * (arity - 1); break;
      case Op::kMul: c.mul += lanes * (arity - 1); c.paired += (lanes - 1) * (arity - 1); break;
      case Op::kDiv: c.div += lanes; c.paired += 4 * (lanes - 1); break;
      case Op::kPow:
        c.mul += lanes * (std::abs(n.ival) - 1);
        c.paired += (lanes - 1) * (std::abs(n.ival) - 1 + (n.ival < 0 ? 4 : 0));
        if (n.ival < 0) c.div += lanes;
        break;
      case Op::kPack:
        c.shuffles += !constant(n.args[0]) || !constant(n.args[1]);
        break;
      case Op::kLane: c.shuffles += n.ival; break;
      case Op::kSin: c.sin += 1; break;
      case Op::kCos: c.cos += 1; break;
      case Op::kSqrt: c.sqrt += 1; break;
      case Op::kSelect: c.other += 1; break;
      case Op::kAtan2: c.other += 1; break;
      case Op::kConst: case Op::kInput: case Op::kNeg: break;
    }
  }
  return c;
}

long cost(const OpCount& c) {
  return c.add + c.mul + 4 * c.div + 8 * (c.sin + c.cos + c.sqrt) + c.other - c.paired + c.shuffles;
}
long cost(const ir::Kernel& k) { return cost(count_ops(k)); }

}  // namespace gendyn::passes
