#include "gendyn/passes/hoist_params.hpp"

#include <map>
#include <optional>

#include "gendyn/ir/rewrite.hpp"

namespace gendyn::passes {

namespace {

using ir::NodeId;
using ir::Op;

// Whether a node depends on parameters only (constants count as neutral), memoised per graph.
class ParamOnly {
 public:
  explicit ParamOnly(const ir::Graph& g) : g_(g) {}
  // 0: depends on a joint input; 1: parameters (and constants) only; 2: constant.
  int kind(NodeId id) {
    if (id < memo_.size() && memo_[id] >= 0) return memo_[id];
    const ir::Node& n = g_.node(id);
    int k;
    if (n.op == Op::kConst) k = 2;
    else if (n.op == Op::kInput) k = g_.inputs()[static_cast<std::size_t>(n.ival)].kind == ir::InputKind::kParam ? 1 : 0;
    else {
      bool all = true, any = false;
      for (NodeId a : n.args) {
        int ka = kind(a);
        all = all && ka != 0;
        any = any || ka == 1;
      }
      k = all ? (any ? 1 : 2) : 0;
    }
    if (memo_.size() <= id) memo_.resize(id + 1, -1);
    memo_[id] = static_cast<signed char>(k);
    return k;
  }

 private:
  const ir::Graph& g_;
  std::vector<signed char> memo_;
};

// In a sum or product that mixes joint-dependent and parameter-only operands, gather the
// parameter-only ones (with constants) into one operand, so that it can be hoisted whole.
ir::Kernel group_param_operands(const ir::Kernel& in) {
  // One memo for the whole rebuild (the graph being built only grows, and its nodes never
  // change): a memo per node made this quadratic, minutes on a 100k-node derivative kernel.
  std::optional<ParamOnly> memo;
  return ir::rebuild(in, [&](const ir::RewriteCtx& c) {
    const ir::Node& n = in.graph.node(c.orig);
    if (n.op != Op::kAdd && n.op != Op::kMul) return ir::copy_node(c);
    if (!memo) memo.emplace(c.out);
    ParamOnly& po = *memo;
    std::vector<NodeId> fixed, other;
    bool any_param = false;
    for (NodeId a : c.args) {
      int k = po.kind(a);
      (k == 0 ? other : fixed).push_back(a);
      any_param = any_param || k == 1;
    }
    if (other.empty() || fixed.size() < 2 || !any_param) return ir::copy_node(c);
    NodeId group = c.out.make(n.op, fixed);
    other.insert(other.begin(), group);
    return c.out.make(n.op, other);
  });
}

}  // namespace

ir::Kernel hoist_params(const std::vector<ir::Kernel*>& kernels) {
  ir::Kernel update;
  update.name = "update_params";
  std::map<NodeId, int> slot;  // update-graph node -> index in p.d
  for (ir::Kernel* k : kernels) {
    *k = group_param_operands(*k);
    const ir::Graph& g = k->graph;
    std::vector<NodeId> order = ir::topo_order(*k);
    ParamOnly po(g);
    constexpr int kOther = 0, kParamOnly = 1;
    std::vector<int> kind(g.size(), kOther);
    for (NodeId id : order) kind[id] = po.kind(id);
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
