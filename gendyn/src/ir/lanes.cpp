#include "gendyn/ir/lanes.hpp"

#include <array>
#include <stdexcept>

namespace gendyn::ir {

std::vector<char> paired_nodes(const Graph& g, const std::vector<NodeId>& order) {
  std::vector<char> pair(g.size(), 0);
  for (NodeId id : order) {
    const Node& n = g.node(id);
    if (n.op == Op::kPack) pair[id] = 1;
    else if (n.op != Op::kLane)
      for (NodeId a : n.args) pair[id] |= pair[a];
  }
  return pair;
}

bool has_lanes(const Kernel& k) {
  for (NodeId id : topo_order(k))
    if (k.graph.node(id).op == Op::kPack) return true;
  return false;
}

Kernel unlift(const Kernel& k) {
  if (!has_lanes(k)) return k;
  const Graph& g = k.graph;
  Kernel out;
  out.name = k.name;
  for (const Input& in : g.inputs()) out.graph.input(in);
  std::vector<std::array<NodeId, 2>> map(g.size());
  const std::vector<NodeId> order = topo_order(k);
  const std::vector<char> pair = paired_nodes(g, order);
  for (NodeId id : order) {
    const Node& n = g.node(id);
    if (n.op == Op::kConst) {
      const NodeId c = out.graph.constant(n.value, g.label(id), g.note(id));
      map[id] = {c, c};
    } else if (n.op == Op::kInput) {
      const NodeId c = out.graph.input(g.inputs()[static_cast<std::size_t>(n.ival)]);
      map[id] = {c, c};
    } else if (n.op == Op::kPack) {
      map[id] = {map[n.args[0]][0], map[n.args[1]][0]};
    } else if (n.op == Op::kLane) {
      const NodeId c = map[n.args[0]][static_cast<std::size_t>(n.ival)];
      map[id] = {c, c};
    } else {
      for (std::size_t lane = 0; lane < (pair[id] ? 2u : 1u); ++lane) {
        std::vector<NodeId> args;
        for (NodeId a : n.args) args.push_back(map[a][lane]);
        map[id][lane] = out.graph.make(n.op, std::move(args), n.ival, n.value);
      }
      if (!pair[id]) map[id][1] = map[id][0];
    }
  }
  for (const Output& o : k.outputs) {
    if (pair[o.node]) throw std::logic_error("ir: an output is a pair");
    out.outputs.push_back({o.array, o.index, map[o.node][0]});
  }
  return canonicalize(out);
}

}  // namespace gendyn::ir
