#include "gendyn/ir/rewrite.hpp"

namespace gendyn::ir {

NodeId copy_node(const RewriteCtx& c) {
  const Node& n = c.in.graph.node(c.orig);
  return c.out.make(n.op, c.args, n.ival, n.value);
}

Kernel rebuild(const Kernel& in, const std::function<NodeId(const RewriteCtx&)>& rule) {
  Kernel out;
  out.name = in.name;
  // Inputs keep their order so that generated code reads them in the same order.
  for (const Input& inp : in.graph.inputs()) out.graph.input(inp);
  std::vector<int> uses = use_counts(in);
  std::vector<NodeId> map(in.graph.size(), 0);
  std::vector<NodeId> args;
  for (NodeId id : topo_order(in)) {
    const Node& n = in.graph.node(id);
    if (n.op == Op::kConst) {
      map[id] = out.graph.constant(n.value, in.graph.label(id), in.graph.note(id));
      continue;
    }
    if (n.op == Op::kInput) {
      map[id] = out.graph.input(in.graph.inputs()[static_cast<std::size_t>(n.ival)]);
      continue;
    }
    args.clear();
    for (NodeId a : n.args) args.push_back(map[a]);
    RewriteCtx ctx{in, out.graph, id, args, uses};
    map[id] = rule(ctx);
  }
  for (const Output& o : in.outputs) out.outputs.push_back({o.array, o.index, map[o.node]});
  return out;
}

}  // namespace gendyn::ir
