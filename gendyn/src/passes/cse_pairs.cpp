#include "gendyn/passes/cse_pairs.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <optional>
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

// The pairs of one operand list, each once (a pair that occurs twice in a list counts once).
void unique_pairs(const std::vector<NodeId>& a, std::vector<std::uint64_t>& out) {
  out.clear();
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = i + 1; j < a.size(); ++j) out.push_back(pair_key(a[i], a[j]));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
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
  // Per operation kind, in how many lists each unordered operand pair occurs, kept up to date as
  // lists change (only the lists an extraction touches are recounted), and the lists each operand
  // occurs in (entries may be stale: checked when used).
  std::unordered_map<std::uint64_t, int> count[2];
  std::unordered_map<NodeId, std::vector<NodeId>> occurs;
  auto kind_of = [&](NodeId list) { return g.node(list).op == Op::kAdd ? 0 : 1; };
  // The candidates, best first: most frequent; among equally frequent ones, by a hash of the
  // pair's structure and, should two pairs share it, by their structure (kind, then the operands
  // in structural order): never by node ids or the hash table's iteration order. Entries are
  // pushed whenever a count changes to 2 or more and dropped when popped stale (its count has
  // changed since).
  struct Candidate {
    int count;
    std::uint64_t hash;
    int kind;
    std::uint64_t key;
  };
  auto ordered = [&](std::uint64_t k) {
    NodeId a = static_cast<NodeId>(k >> 32), b = static_cast<NodeId>(k & 0xffffffffu);
    return g.structural_less(b, a) ? std::pair{b, a} : std::pair{a, b};
  };
  auto worse = [&](const Candidate& x, const Candidate& y) {  // x after y
    if (x.count != y.count) return x.count < y.count;
    if (x.hash != y.hash) return x.hash > y.hash;
    if (x.kind != y.kind) return x.kind > y.kind;
    if (x.key == y.key) return false;
    const auto [a, b] = ordered(x.key);
    const auto [c, d] = ordered(y.key);
    if (int r = g.structural_compare(a, c)) return r > 0;
    return g.structural_compare(b, d) > 0;
  };
  std::vector<Candidate> heap;
  auto push = [&](int kind, std::uint64_t k, int c) {
    if (c < 2) return;
    NodeId a = static_cast<NodeId>(k >> 32), b = static_cast<NodeId>(k & 0xffffffffu);
    std::uint64_t ha = g.shash(a), hb = g.shash(b);
    std::uint64_t h = (std::min(ha, hb) * 0x9E3779B97F4A7C15ull) ^ std::max(ha, hb) ^ static_cast<std::uint64_t>(kind);
    heap.push_back({c, h, kind, k});
    std::push_heap(heap.begin(), heap.end(), worse);
  };
  std::vector<std::uint64_t> pairs;
  auto count_list = [&](NodeId id, const std::vector<NodeId>& list, int delta) {
    if (list.size() < 3) return;  // a binary operation has nothing left to share
    const int kind = kind_of(id);
    unique_pairs(list, pairs);
    for (std::uint64_t k : pairs) {
      int& c = count[kind][k];
      c += delta;
      push(kind, k, c);
    }
  };
  for (const auto& [id, list] : lists) {
    count_list(id, list, +1);
    for (NodeId x : list) occurs[x].push_back(id);
  }
  for (;;) {
    std::optional<Candidate> best;
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), worse);
      const Candidate c = heap.back();
      heap.pop_back();
      auto it = count[c.kind].find(c.key);
      if (it != count[c.kind].end() && it->second == c.count) {
        best = c;
        break;
      }
    }
    if (!best) break;
    const auto [a, b] = ordered(best->key);
    Op op = best->kind == 0 ? Op::kAdd : Op::kMul;
    std::vector<NodeId> ab{a, b};
    NodeId pair = g.make(op, ab);
    // Every list of that kind holding both operands (each once: occurs may repeat a list).
    std::vector<NodeId> touched = occurs[a];
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    for (NodeId id : touched) {
      std::vector<NodeId>& list = lists.at(id);
      if (list.size() < 3 || g.node(id).op != op) continue;
      std::vector<NodeId> next = list;
      if (!take_pair(next, a, b)) continue;
      next.push_back(pair);
      count_list(id, list, -1);
      list = std::move(next);
      count_list(id, list, +1);
      occurs[pair].push_back(id);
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
