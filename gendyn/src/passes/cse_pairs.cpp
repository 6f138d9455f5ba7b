#include "gendyn/passes/cse_pairs.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <unordered_map>


namespace gendyn::passes {
namespace {

using ir::NodeId;
using ir::Op;

std::uint64_t pair_key(NodeId a, NodeId b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

// Removes one a and one b (a second one if a == b) from `list`; false if not both present.
bool take_pair(std::vector<NodeId>& list, NodeId a, NodeId b) {
  auto ia = std::find(list.begin(), list.end(), a);
  if (ia == list.end()) return false;
  auto ib = std::find(a == b ? ia + 1 : list.begin(), list.end(), b);
  if (ib == list.end()) return false;
  if (ia > ib) std::swap(ia, ib);
  list.erase(ib);
  list.erase(ia);
  return true;
}

}  // namespace

ir::Kernel cse_pairs(const ir::Kernel& in) {
  ir::Kernel work = in;  // extracted pairs are appended to this graph
  ir::Graph& g = work.graph;
  // Rewritten operand lists of every reachable sum and product with three or more operands.
  std::map<NodeId, std::vector<NodeId>> lists;
  for (NodeId id : ir::topo_order(in)) {
    const ir::Node& n = g.node(id);
    if ((n.op == Op::kAdd || n.op == Op::kMul) && n.args.size() >= 3) lists[id] = n.args;
  }
  for (;;) {
    // Per operation kind, in how many lists each unordered operand pair occurs.
    std::unordered_map<std::uint64_t, int> count[2];
    std::vector<std::uint64_t> seen;
    for (const auto& [id, a] : lists) {
      if (a.size() < 3) continue;  // a binary operation has nothing left to share
      int kind = g.node(id).op == Op::kAdd ? 0 : 1;
      seen.clear();
      for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = i + 1; j < a.size(); ++j) seen.push_back(pair_key(a[i], a[j]));
      std::sort(seen.begin(), seen.end());
      seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
      for (auto k : seen) ++count[kind][k];
    }
    // The most frequent pair; among equally frequent ones, by a hash of the pair's structure and,
    // should two pairs share it, by their structure (kind, then the operands in structural order):
    // never by node ids or the hash table's iteration order.
    int best_kind = -1, best_count = 1;
    std::uint64_t best = 0, best_hash = 0;
    auto ordered = [&](std::uint64_t k) {
      NodeId a = static_cast<NodeId>(k >> 32), b = static_cast<NodeId>(k & 0xffffffffu);
      return g.structural_less(b, a) ? std::pair{b, a} : std::pair{a, b};
    };
    auto structurally_before = [&](int kind, std::uint64_t k) {
      if (kind != best_kind) return kind < best_kind;
      const auto [a, b] = ordered(k);
      const auto [x, y] = ordered(best);
      if (int c = g.structural_compare(a, x)) return c < 0;
      return g.structural_compare(b, y) < 0;
    };
    for (int kind = 0; kind < 2; ++kind)
      for (const auto& [k, c] : count[kind]) {
        NodeId a = static_cast<NodeId>(k >> 32), b = static_cast<NodeId>(k & 0xffffffffu);
        std::uint64_t ha = g.shash(a), hb = g.shash(b);
        std::uint64_t h = (std::min(ha, hb) * 0x9E3779B97F4A7C15ull) ^ std::max(ha, hb) ^ static_cast<std::uint64_t>(kind);
        if (c > best_count || (c == best_count && (h < best_hash || (h == best_hash && structurally_before(kind, k))))) {
          best_kind = kind;
          best_count = c;
          best = k;
          best_hash = h;
        }
      }
    if (best_kind < 0) break;
    const auto [a, b] = ordered(best);
    Op op = best_kind == 0 ? Op::kAdd : Op::kMul;
    std::vector<NodeId> ab{a, b};
    NodeId pair = g.make(op, ab);
    for (auto& [id, list] : lists) {
      if (list.size() < 3 || g.node(id).op != op) continue;
      if (take_pair(list, a, b)) list.push_back(pair);
    }
  }
  // Rebuild a clean graph from the outputs, reading the rewritten operand lists.
  ir::Kernel out;
  out.name = in.name;
  for (const ir::Input& inp : in.graph.inputs()) out.graph.input(inp);
  std::unordered_map<NodeId, NodeId> map;
  std::function<NodeId(NodeId)> go = [&](NodeId id) -> NodeId {
    auto f = map.find(id);
    if (f != map.end()) return f->second;
    const ir::Node& n = g.node(id);
    NodeId r;
    if (n.op == Op::kConst) {
      r = out.graph.constant(n.value, g.label(id), g.note(id));
    } else if (n.op == Op::kInput) {
      r = out.graph.input(g.inputs()[static_cast<std::size_t>(n.ival)]);
    } else {
      auto ov = lists.find(id);
      std::vector<NodeId> src = ov != lists.end() ? ov->second : n.args;
      std::vector<NodeId> a;
      a.reserve(src.size());
      for (NodeId x : src) a.push_back(go(x));
      bool nary = n.op == Op::kAdd || n.op == Op::kMul;
      r = nary && a.size() == 1 ? a[0] : out.graph.make(n.op, a, n.ival, n.value);
    }
    map[id] = r;
    return r;
  };
  for (const ir::Output& o : in.outputs) out.outputs.push_back({o.array, o.index, go(o.node)});
  return out;
}

}  // namespace gendyn::passes
