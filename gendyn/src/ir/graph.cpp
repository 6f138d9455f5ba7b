#include "gendyn/ir/graph.hpp"

#include "gendyn/ir/lanes.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace gendyn::ir {

const char* op_name(Op op) {
  switch (op) {
    case Op::kConst: return "const";
    case Op::kInput: return "input";
    case Op::kAdd: return "add";
    case Op::kMul: return "mul";
    case Op::kNeg: return "neg";
    case Op::kDiv: return "div";
    case Op::kPow: return "pow";
    case Op::kSin: return "sin";
    case Op::kCos: return "cos";
    case Op::kSqrt: return "sqrt";
    case Op::kSelect: return "select";
    case Op::kAtan2: return "atan2";
    case Op::kPack: return "pack";
    case Op::kLane: return "lane";
  }
  return "?";
}

std::size_t Graph::KeyHash::operator()(const Key& k) const {
  std::uint64_t h = static_cast<std::uint64_t>(k.op) * 0x9E3779B97F4A7C15ull;
  h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.ival)) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2);
  h ^= k.bits + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
  for (NodeId a : k.args) h ^= a + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
  return static_cast<std::size_t>(h);
}

std::uint64_t Graph::structural_hash(const Node& n, const std::string& label) const {
  auto mix = [](std::uint64_t h, std::uint64_t v) {
    h ^= v + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    return h * 0xBF58476D1CE4E5B9ull;
  };
  std::uint64_t h = mix(0x243F6A8885A308D3ull, static_cast<std::uint64_t>(n.op));
  h = mix(h, std::bit_cast<std::uint64_t>(n.value));
  if (n.op == Op::kInput) {
    for (char c : inputs_[static_cast<std::size_t>(n.ival)].access) h = mix(h, static_cast<unsigned char>(c));
  } else {
    h = mix(h, static_cast<std::uint64_t>(static_cast<std::uint32_t>(n.ival)));
  }
  for (char c : label) h = mix(h, static_cast<unsigned char>(c));
  for (NodeId a : n.args) h = mix(h, shash_[a]);
  return h;
}

NodeId Graph::make(Op op, std::vector<NodeId> args, std::int32_t ival, double value) {
  if (value == 0.0) value = 0.0;  // -0.0 and 0.0 are one constant
  if (op == Op::kAdd || op == Op::kMul) {
    // Commutative: one canonical operand order, by structure rather than by id, so that a+b and
    // b+a are one node and the order never depends on how (or in which order) they were built.
    std::sort(args.begin(), args.end(), [&](NodeId a, NodeId b) { return structural_less(a, b); });
  }
  Key key{op, ival, std::bit_cast<std::uint64_t>(value), args};
  auto it = index_.find(key);
  if (it != index_.end()) return it->second;
  NodeId id = static_cast<NodeId>(nodes_.size());
  nodes_.push_back(Node{op, ival, value, std::move(args)});
  shash_.push_back(structural_hash(nodes_.back(), ""));
  index_.emplace(std::move(key), id);
  return id;
}

int Graph::structural_compare(NodeId a, NodeId b) const {
  if (a == b) return 0;
  if (shash_[a] != shash_[b]) return shash_[a] < shash_[b] ? -1 : 1;
  // A hash collision (or two equal structures built apart): compare the structure itself.
  const Node &x = nodes_[a], &y = nodes_[b];
  auto cmp = [](auto u, auto v) { return u < v ? -1 : (v < u ? 1 : 0); };
  if (int c = cmp(x.op, y.op)) return c;
  if (x.op == Op::kInput) return inputs_[static_cast<std::size_t>(x.ival)].access.compare(inputs_[static_cast<std::size_t>(y.ival)].access);
  if (int c = cmp(x.ival, y.ival)) return c;
  if (int c = cmp(std::bit_cast<std::uint64_t>(x.value), std::bit_cast<std::uint64_t>(y.value))) return c;
  if (int c = label(a).compare(label(b))) return c;
  if (int c = cmp(x.args.size(), y.args.size())) return c;
  for (std::size_t i = 0; i < x.args.size(); ++i)
    if (int c = structural_compare(x.args[i], y.args[i])) return c;
  return 0;
}

NodeId Graph::constant(double v, const std::string& label, const std::string& note) {
  if (!std::isfinite(v)) throw std::domain_error("ir: non-finite constant");
  if (v == 0.0) v = 0.0;
  if (label.empty()) return make(Op::kConst, {}, 0, v);
  std::string key = std::to_string(std::bit_cast<std::uint64_t>(v)) + ":" + label;
  auto it = labelled_.find(key);
  if (it != labelled_.end()) return it->second;
  // A labelled constant is a node of its own (ival = 1 keeps it apart from the plain one).
  NodeId id = static_cast<NodeId>(nodes_.size());
  nodes_.push_back(Node{Op::kConst, 1, v, {}});
  shash_.push_back(structural_hash(nodes_.back(), label));
  labels_[id] = label;
  if (!note.empty() && note != label) notes_[id] = note;
  labelled_.emplace(std::move(key), id);
  return id;
}

NodeId Graph::input(const Input& in) {
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].access == in.access) return make(Op::kInput, {}, static_cast<std::int32_t>(i));
  inputs_.push_back(in);
  return make(Op::kInput, {}, static_cast<std::int32_t>(inputs_.size() - 1));
}

NodeId Graph::add(std::vector<NodeId> args) {
  if (args.empty()) return constant(0);
  if (args.size() == 1) return args[0];
  return make(Op::kAdd, std::move(args));
}
NodeId Graph::mul(std::vector<NodeId> args) {
  if (args.empty()) return constant(1);
  if (args.size() == 1) return args[0];
  return make(Op::kMul, std::move(args));
}
NodeId Graph::neg(NodeId a) { return make(Op::kNeg, {a}); }
NodeId Graph::div(NodeId a, NodeId b) { return make(Op::kDiv, {a, b}); }
NodeId Graph::pow(NodeId a, int e) { return make(Op::kPow, {a}, e); }
NodeId Graph::sin(NodeId a) { return make(Op::kSin, {a}); }
NodeId Graph::cos(NodeId a) { return make(Op::kCos, {a}); }
NodeId Graph::sqrt(NodeId a) { return make(Op::kSqrt, {a}); }
NodeId Graph::select(NodeId c, NodeId a, NodeId b) { return make(Op::kSelect, {c, a, b}); }
NodeId Graph::atan2(NodeId y, NodeId x) { return make(Op::kAtan2, {y, x}); }
NodeId Graph::pack(NodeId a, NodeId b) { return make(Op::kPack, {a, b}); }
NodeId Graph::lane(NodeId pair, int which) { return make(Op::kLane, {pair}, which); }

const std::string& Graph::label(NodeId id) const {
  static const std::string kEmpty;
  auto it = labels_.find(id);
  return it == labels_.end() ? kEmpty : it->second;
}

const std::string& Graph::note(NodeId id) const {
  auto it = notes_.find(id);
  return it == notes_.end() ? label(id) : it->second;
}

std::vector<NodeId> topo_order(const Kernel& k) {
  const Graph& g = k.graph;
  std::vector<char> seen(g.size(), 0);
  std::vector<NodeId> order;
  // Iterative DFS so deep DAGs cannot overflow the stack.
  std::vector<std::pair<NodeId, std::size_t>> stack;
  for (const Output& o : k.outputs) {
    if (seen[o.node]) continue;
    stack.push_back({o.node, 0});
    seen[o.node] = 1;
    while (!stack.empty()) {
      auto& [id, next] = stack.back();
      const Node& n = g.node(id);
      if (next < n.args.size()) {
        NodeId a = n.args[next++];
        if (!seen[a]) {
          seen[a] = 1;
          stack.push_back({a, 0});
        }
      } else {
        order.push_back(id);
        stack.pop_back();
      }
    }
  }
  return order;
}

std::vector<int> use_counts(const Kernel& k) {
  std::vector<int> uses(k.graph.size(), 0);
  for (NodeId id : topo_order(k))
    for (NodeId a : k.graph.node(id).args) ++uses[a];
  for (const Output& o : k.outputs) ++uses[o.node];
  return uses;
}

std::vector<double> evaluate(const Kernel& k, const std::function<double(const Input&)>& input_value) {
  if (has_lanes(k)) return evaluate(unlift(k), input_value);
  const Graph& g = k.graph;
  std::vector<double> v(g.size(), 0.0);
  for (NodeId id : topo_order(k)) {
    const Node& n = g.node(id);
    auto a = [&](std::size_t i) { return v[n.args[i]]; };
    double r = 0;
    switch (n.op) {
      case Op::kConst: r = n.value; break;
      case Op::kInput: r = input_value(g.inputs()[static_cast<std::size_t>(n.ival)]); break;
      case Op::kAdd: for (NodeId x : n.args) r += v[x]; break;
      case Op::kMul: r = 1; for (NodeId x : n.args) r *= v[x]; break;
      case Op::kNeg: r = -a(0); break;
      case Op::kDiv: r = a(0) / a(1); break;
      case Op::kPow: r = std::pow(a(0), n.ival); break;
      case Op::kSin: r = std::sin(a(0)); break;
      case Op::kCos: r = std::cos(a(0)); break;
      case Op::kSqrt: r = std::sqrt(a(0)); break;
      case Op::kSelect: r = a(0) > 0 ? a(1) : a(2); break;
      case Op::kAtan2: r = std::atan2(a(0), a(1)); break;
      case Op::kPack: case Op::kLane: break;  // unlifted above
    }
    v[id] = r;
  }
  std::vector<double> out;
  out.reserve(k.outputs.size());
  for (const Output& o : k.outputs) out.push_back(v[o.node]);
  return out;
}

Kernel canonicalize(const Kernel& k) {
  const Graph& g = k.graph;
  Kernel out;
  out.name = k.name;
  std::vector<Input> inputs = g.inputs();
  std::sort(inputs.begin(), inputs.end(), [](const Input& a, const Input& b) {
    if (a.kind != b.kind) return a.kind < b.kind;
    if (a.index != b.index) return a.index < b.index;
    return a.access < b.access;
  });
  for (const Input& in : inputs) out.graph.input(in);
  std::vector<NodeId> map(g.size(), 0);
  for (NodeId id : topo_order(k)) {
    const Node& n = g.node(id);
    if (n.op == Op::kConst) {
      map[id] = out.graph.constant(n.value, g.label(id), g.note(id));
    } else if (n.op == Op::kInput) {
      map[id] = out.graph.input(g.inputs()[static_cast<std::size_t>(n.ival)]);
    } else {
      std::vector<NodeId> args;
      args.reserve(n.args.size());
      for (NodeId a : n.args) args.push_back(map[a]);
      map[id] = out.graph.make(n.op, std::move(args), n.ival, n.value);
    }
  }
  for (const Output& o : k.outputs) out.outputs.push_back({o.array, o.index, map[o.node]});
  return out;
}

std::vector<NodeId> copy_into(const Graph& from, const std::vector<NodeId>& roots, Graph& to) {
  std::unordered_map<NodeId, NodeId> map;
  std::vector<NodeId> result;
  std::function<NodeId(NodeId)> go = [&](NodeId id) -> NodeId {
    auto it = map.find(id);
    if (it != map.end()) return it->second;
    const Node& n = from.node(id);
    NodeId r;
    if (n.op == Op::kConst) {
      r = to.constant(n.value, from.label(id), from.note(id));
    } else if (n.op == Op::kInput) {
      r = to.input(from.inputs()[static_cast<std::size_t>(n.ival)]);
    } else {
      std::vector<NodeId> args;
      args.reserve(n.args.size());
      for (NodeId a : n.args) args.push_back(go(a));
      r = to.make(n.op, std::move(args), n.ival, n.value);
    }
    map[id] = r;
    return r;
  };
  for (NodeId r : roots) result.push_back(go(r));
  return result;
}

}  // namespace gendyn::ir
