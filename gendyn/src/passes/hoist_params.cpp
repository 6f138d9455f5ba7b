#include "gendyn/passes/hoist_params.hpp"

#include <map>

#include "gendyn/ir/rewrite.hpp"

namespace gendyn::passes {

ir::Kernel hoist_params(const std::vector<ir::Kernel*>& kernels) {
  using ir::NodeId;
  using ir::Op;
  ir::Kernel update;
  update.name = "update_params";
  std::map<NodeId, int> slot;  // update-graph node -> index in p.d
  for (ir::Kernel* k : kernels) {
    const ir::Graph& g = k->graph;
    std::vector<NodeId> order = ir::topo_order(*k);
    enum : char { kOther = 0, kParamOnly = 1, kConstant = 2 };
    std::vector<char> kind(g.size(), kOther);
    for (NodeId id : order) {
      const ir::Node& n = g.node(id);
      if (n.op == Op::kConst) {
        kind[id] = kConstant;
      } else if (n.op == Op::kInput) {
        kind[id] = g.inputs()[static_cast<std::size_t>(n.ival)].kind == ir::InputKind::kParam ? kParamOnly : kOther;
      } else {
        bool all = true, any = false;
        for (NodeId a : n.args) {
          all = all && kind[a] != kOther;
          any = any || kind[a] == kParamOnly;
        }
        kind[id] = all && any ? kParamOnly : kOther;
      }
    }
    // Roots: parameter-only operations used by something that is not parameter-only.
    std::vector<char> root(g.size(), 0);
    auto is_op = [&](NodeId id) { return kind[id] == kParamOnly && g.node(id).op != Op::kInput; };
    for (NodeId id : order)
      if (kind[id] == kOther)
        for (NodeId a : g.node(id).args) root[a] = root[a] || is_op(a);
    for (const auto& o : k->outputs) root[o.node] = root[o.node] || is_op(o.node);
    std::map<NodeId, int> local;  // kernel node -> slot
    for (NodeId id : order) {
      if (!root[id]) continue;
      NodeId u = ir::copy_into(g, {id}, update.graph)[0];
      auto it = slot.find(u);
      if (it == slot.end()) {
        it = slot.emplace(u, static_cast<int>(slot.size())).first;
        update.outputs.push_back({"p.d", it->second, u});
      }
      local[id] = it->second;
    }
    if (local.empty()) continue;
    *k = ir::rebuild(*k, [&](const ir::RewriteCtx& c) {
      auto it = local.find(c.orig);
      if (it == local.end()) return ir::copy_node(c);
      std::string i = std::to_string(it->second);
      return c.out.input(ir::Input{ir::InputKind::kParam, it->second, "d" + i, "p.d[" + i + "]"});
    });
  }
  return update;
}

}  // namespace gendyn::passes
