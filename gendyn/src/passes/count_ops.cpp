#include "gendyn/passes/count_ops.hpp"

#include <cstdlib>

namespace gendyn::passes {

OpCount count_ops(const ir::Kernel& k) {
  using ir::Op;
  OpCount c;
  for (ir::NodeId id : ir::topo_order(k)) {
    const ir::Node& n = k.graph.node(id);
    const long arity = static_cast<long>(n.args.size());
    switch (n.op) {
      case Op::kAdd: c.add += arity - 1; break;
      case Op::kMul: c.mul += arity - 1; break;
      case Op::kDiv: c.div += 1; break;
      case Op::kPow:
        c.mul += std::abs(n.ival) - 1;
        if (n.ival < 0) c.div += 1;
        break;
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

long cost(const OpCount& c) { return c.add + c.mul + 4 * c.div + 8 * (c.sin + c.cos + c.sqrt) + c.other; }
long cost(const ir::Kernel& k) { return cost(count_ops(k)); }

}  // namespace gendyn::passes
