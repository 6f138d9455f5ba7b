#include "gendyn/passes/pair_lanes.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <tuple>
#include <unordered_map>

#include "gendyn/ir/lanes.hpp"
#include "gendyn/passes/count_ops.hpp"

namespace gendyn::passes {
namespace {

using ir::NodeId;
using ir::Op;

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
  return h * 0xBF58476D1CE4E5B9ull;
}

class Pairing {
 public:
  explicit Pairing(const ir::Kernel& k) : k_(k), g_(k.graph) {}

  ir::Kernel run() {
    const std::vector<NodeId> order = ir::topo_order(k_);
    bool mirrored = false;
    for (const ir::Input& in : g_.inputs()) {
      if (in.kind == ir::InputKind::kParam) return k_;  // hoist_params works on scalars
      mirrored |= in.mirror >= 0;
    }
    if (!mirrored) return k_;
    shapes(order);
    out_.name = k_.name;
    for (const ir::Input& in : g_.inputs()) out_.graph.input(in);
    scalar_.assign(g_.size(), kNone);
    lane_of_.assign(g_.size(), Lane{});
    twin_.assign(g_.size(), kNone);
    // Outputs whose shapes mirror each other, each with the first one after it that mirrors it.
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> by_shape;
    for (std::size_t i = 0; i < k_.outputs.size(); ++i)
      if (sided_[k_.outputs[i].node]) by_shape[shape_[k_.outputs[i].node]].push_back(i);
    std::vector<std::optional<NodeId>> stored(k_.outputs.size());
    std::unordered_map<std::uint64_t, std::size_t> cursor;
    for (std::size_t i = 0; i < k_.outputs.size(); ++i) {
      const NodeId a = k_.outputs[i].node;
      if (stored[i] || !sided_[a]) continue;
      auto it = by_shape.find(mirror_[a]);
      if (it == by_shape.end()) continue;
      std::size_t& c = cursor[mirror_[a]];
      while (c < it->second.size() && (it->second[c] <= i || stored[it->second[c]] || k_.outputs[it->second[c]].node == a)) ++c;
      if (c == it->second.size()) continue;
      std::size_t left = i, right = it->second[c];
      if (first_[k_.outputs[right].node] < first_[a]) std::swap(left, right);
      const auto lanes = seed(k_.outputs[left].node, k_.outputs[right].node);
      if (!lanes) continue;  // nothing shared: the scalars as they are
      stored[left] = lanes->first;
      stored[right] = lanes->second;
    }
    for (std::size_t i = 0; i < k_.outputs.size(); ++i) {
      const ir::Output& o = k_.outputs[i];
      out_.outputs.push_back({o.array, o.index, stored[i] ? *stored[i] : scalar(o.node)});
    }
    return ir::canonicalize(out_);
  }

 private:
  static constexpr NodeId kNone = ~NodeId{0};
  const ir::Kernel& k_;
  const ir::Graph& g_;
  // Each node's shape (its structure with constants abstracted and negations dropped, inputs by
  // their mirrored pair and side) and the shape of its mirror image (the sides swapped).
  std::vector<std::uint64_t> shape_, mirror_;
  // The same with each constant's magnitude: twins whose constants also agree (exact mirrors) are
  // matched first, so that a node meets the same twin in every sum it is in.
  std::vector<std::uint64_t> exact_, exact_mirror_;
  std::vector<char> sided_;  // depends on an input that has a mirror
  // Per node, the first of its mirrored inputs (the lowest index; kNone: none): a pair of outputs
  // puts the one with the lower first input in lane 0, so that every pair has its limbs in the
  // same lanes (the left leg's joints come first in q, so lane 0 is the left leg's).
  std::vector<int> first_;
  ir::Kernel out_;
  std::vector<NodeId> scalar_;                                  // each node's scalar copy in out_
  std::map<std::tuple<NodeId, NodeId, int>, NodeId> lifted_;    // (a, b, sign) -> the pair {a, sign*b}
  // The first pair each node went into: its lane there and the lane's sign. Where the node is also
  // needed as a scalar, it is taken from that lane rather than computed again.
  struct Lane {
    NodeId pair = kNone;
    int lane = 0, sign = 1;
  };
  std::vector<Lane> lane_of_;
  std::vector<NodeId> twin_;           // the first twin each node was lifted with
  std::vector<signed char> pair_out_;  // is_pair()'s memo

  void shapes(const std::vector<NodeId>& order) {
    shape_.assign(g_.size(), 0);
    mirror_.assign(g_.size(), 0);
    exact_.assign(g_.size(), 0);
    exact_mirror_.assign(g_.size(), 0);
    sided_.assign(g_.size(), 0);
    first_.assign(g_.size(), std::numeric_limits<int>::max());
    std::vector<std::uint64_t> a;
    for (NodeId id : order) {
      const ir::Node& n = g_.node(id);
      if (n.op == Op::kConst) {
        shape_[id] = mirror_[id] = 1;
        exact_[id] = exact_mirror_[id] = mix(1, std::bit_cast<std::uint64_t>(std::fabs(n.value)));
        continue;
      }
      if (n.op == Op::kInput) {
        const ir::Input& in = g_.inputs()[static_cast<std::size_t>(n.ival)];
        const std::uint64_t kind = static_cast<std::uint64_t>(in.kind);
        if (in.mirror < 0) {
          shape_[id] = mirror_[id] = mix(mix(2, kind), static_cast<std::uint64_t>(in.index));
        } else {
          const std::uint64_t low = static_cast<std::uint64_t>(std::min(in.index, in.mirror)), side = in.index < in.mirror ? 1 : 2;
          shape_[id] = mix(mix(mix(3, kind), low), side);
          mirror_[id] = mix(mix(mix(3, kind), low), 3 - side);
          sided_[id] = 1;
          first_[id] = in.index;
        }
        exact_[id] = shape_[id];
        exact_mirror_[id] = mirror_[id];
        continue;
      }
      if (n.op == Op::kNeg) {
        shape_[id] = shape_[n.args[0]];
        mirror_[id] = mirror_[n.args[0]];
        exact_[id] = exact_[n.args[0]];
        exact_mirror_[id] = exact_mirror_[n.args[0]];
        sided_[id] = sided_[n.args[0]];
        first_[id] = first_[n.args[0]];
        continue;
      }
      for (NodeId x : n.args) {
        sided_[id] |= sided_[x];
        first_[id] = std::min(first_[id], first_[x]);
      }
      // The op, then the operands' hashes from `from` (sorted where their order does not matter).
      auto hash = [&](const std::vector<std::uint64_t>& from) {
        a.clear();
        for (NodeId x : n.args) a.push_back(from[x]);
        if (n.op == Op::kAdd || n.op == Op::kMul) std::sort(a.begin(), a.end());
        std::uint64_t h = mix(mix(4, static_cast<std::uint64_t>(n.op)), static_cast<std::uint64_t>(static_cast<std::uint32_t>(n.ival)));
        for (std::uint64_t v : a) h = mix(h, v);
        return h;
      };
      shape_[id] = hash(shape_);
      mirror_[id] = hash(mirror_);
      exact_[id] = hash(exact_);
      exact_mirror_[id] = hash(exact_mirror_);
    }
  }

  // b's operands in the order that mirrors a's: each of a's with an unused one of b's whose shape
  // mirrors it, preferring in turn the twin it already has, one that mirrors it exactly, any;
  // nothing if some operand has no twin.
  std::optional<std::vector<NodeId>> twins(const ir::Node& a, const ir::Node& b) const {
    std::vector<NodeId> r(a.args.size(), kNone);
    std::vector<char> used(b.args.size(), 0);
    for (int round = 0; round < 3; ++round)
      for (std::size_t i = 0; i < a.args.size(); ++i) {
        const NodeId x = a.args[i];
        if (r[i] != kNone) continue;
        for (std::size_t j = 0; j < b.args.size(); ++j) {
          const NodeId y = b.args[j];
          if (used[j] || shape_[y] != mirror_[x]) continue;
          if (round == 0 && !(twin_[x] == y)) continue;
          if (round == 1 && exact_[y] != exact_mirror_[x]) continue;
          used[j] = 1;
          r[i] = y;
          break;
        }
      }
    for (NodeId y : r)
      if (y == kNone) return std::nullopt;
    return r;
  }

  NodeId strip(NodeId id) const {
    while (g_.node(id).op == Op::kNeg) id = g_.node(id).args[0];
    return id;
  }

  // The two lanes (in out_) of the pair {a, b}, each with its own sign outside the pair (a
  // negation is free where the value is stored or summed); nothing if they share nothing.
  std::optional<std::pair<NodeId, NodeId>> seed(NodeId a, NodeId b) {
    bool neg_a = false, neg_b = false;
    for (; g_.node(a).op == Op::kNeg; a = g_.node(a).args[0]) neg_a = !neg_a;
    for (; g_.node(b).op == Op::kNeg; b = g_.node(b).args[0]) neg_b = !neg_b;
    if (a == b) return std::nullopt;
    const NodeId v = lift(a, b, 1);
    if (out_.graph.node(v).op == Op::kPack || !is_pair(v)) return std::nullopt;
    const NodeId l0 = out_.graph.lane(v, 0), l1 = out_.graph.lane(v, 1);
    return std::pair{neg_a ? out_.graph.neg(l0) : l0, neg_b ? out_.graph.neg(l1) : l1};
  }

  // Whether node v of out_ is a pair (memoised; out_ only grows).
  bool is_pair(NodeId v) {
    if (v >= pair_out_.size()) pair_out_.resize(out_.graph.size(), -1);
    if (pair_out_[v] >= 0) return pair_out_[v];
    const ir::Node& n = out_.graph.node(v);
    bool r = n.op == Op::kPack;
    if (n.op != Op::kLane)
      for (NodeId x : n.args) r = r || is_pair(x);
    pair_out_[v] = r;
    return r;
  }

  NodeId pack(NodeId x, NodeId y) { return x == y ? x : out_.graph.pack(x, y); }

  // The pair {a, sign * b} in out_.
  NodeId lift(NodeId a, NodeId b, int sign) {
    if (a == b && sign > 0) return scalar(a);
    const auto key = std::make_tuple(a, b, sign);
    if (auto it = lifted_.find(key); it != lifted_.end()) return it->second;
    const ir::Node &na = g_.node(a), &nb = g_.node(b);
    NodeId r;
    if (na.op == Op::kNeg) r = out_.graph.neg(lift(na.args[0], b, -sign));
    else if (nb.op == Op::kNeg) r = lift(a, nb.args[0], -sign);
    else r = combine(a, b, sign);
    lifted_.emplace(key, r);
    if (twin_[a] == kNone && twin_[b] == kNone) {
      twin_[a] = b;
      twin_[b] = a;
    }
    if (out_.graph.node(r).op != Op::kPack && out_.graph.node(r).op != Op::kNeg) {
      if (lane_of_[a].pair == kNone) lane_of_[a] = {r, 0, 1};
      if (lane_of_[b].pair == kNone) lane_of_[b] = {r, 1, sign};
    }
    return r;
  }

  NodeId combine(NodeId a, NodeId b, int sign) {
    const ir::Node &na = g_.node(a), &nb = g_.node(b);
    const bool alike = na.op == nb.op && na.args.size() == nb.args.size() && na.ival == nb.ival && shape_[b] == mirror_[a] &&
                       na.op != Op::kConst && na.op != Op::kInput;
    if (alike) {
      switch (na.op) {
        case Op::kAdd: {
          auto t = twins(na, nb);
          if (!t) break;
          if (sign < 0)  // one multiplication rather than every term's sign pushed down
            return out_.graph.mul({lift(a, b, 1), out_.graph.pack(out_.graph.constant(1), out_.graph.constant(-1))});
          std::vector<NodeId> args;
          for (std::size_t i = 0; i < na.args.size(); ++i) args.push_back(lift(na.args[i], (*t)[i], 1));
          return out_.graph.add(std::move(args));
        }
        case Op::kMul: {
          auto t = twins(na, nb);
          if (!t) break;
          // The sign goes to a constant factor if there is one (a pair of constants costs nothing).
          std::size_t carrier = 0;
          for (std::size_t i = 0; i < na.args.size(); ++i)
            if (g_.node(strip(na.args[i])).op == Op::kConst && g_.node(strip((*t)[i])).op == Op::kConst) {
              carrier = i;
              break;
            }
          std::vector<NodeId> args;
          for (std::size_t i = 0; i < na.args.size(); ++i) args.push_back(lift(na.args[i], (*t)[i], i == carrier ? sign : 1));
          return out_.graph.mul(std::move(args));
        }
        case Op::kDiv: return out_.graph.div(lift(na.args[0], nb.args[0], sign), lift(na.args[1], nb.args[1], 1));
        case Op::kPow:
          if (sign > 0) return out_.graph.pow(lift(na.args[0], nb.args[0], 1), na.ival);
          break;
        default: break;
      }
    }
    const NodeId y = scalar(b);
    return pack(scalar(a), sign > 0 ? y : negated(y));
  }

  NodeId negated(NodeId y) {
    const ir::Node& n = out_.graph.node(y);
    if (n.op == Op::kConst && out_.graph.label(y).empty()) return out_.graph.constant(-n.value);
    if (n.op == Op::kNeg) return n.args[0];
    return out_.graph.neg(y);
  }

  // A sum's operands that mirror each other (x + y, x from the left leg, y from the right, as in
  // the base rows of M) become the two lanes of one pair.
  bool worth_pairing(NodeId x) const {
    const Op op = g_.node(strip(x)).op;
    return sided_[x] && (op == Op::kAdd || op == Op::kMul || op == Op::kDiv);
  }

  NodeId scalar(NodeId id) {
    if (scalar_[id] != kNone) return scalar_[id];
    const ir::Node& n = g_.node(id);
    NodeId r;
    if (const Lane& l = lane_of_[id]; l.pair != kNone) {
      r = out_.graph.lane(l.pair, l.lane);
      if (l.sign < 0) r = out_.graph.neg(r);
    } else if (n.op == Op::kConst) {
      r = out_.graph.constant(n.value, g_.label(id), g_.note(id));
    } else if (n.op == Op::kInput) {
      r = out_.graph.input(g_.inputs()[static_cast<std::size_t>(n.ival)]);
    } else {
      std::vector<NodeId> args;
      if (n.op == Op::kAdd && sided_[id]) {
        std::vector<char> done(n.args.size(), 0);
        for (std::size_t i = 0; i < n.args.size(); ++i) {
          if (done[i]) continue;
          const NodeId x = n.args[i];
          std::size_t j = i + 1;
          if (worth_pairing(x))
            while (j < n.args.size() && (done[j] || n.args[j] == x || shape_[n.args[j]] != mirror_[x])) ++j;
          if (worth_pairing(x) && j < n.args.size()) {
            const bool swap = first_[n.args[j]] < first_[x];
            if (const auto lanes = swap ? seed(n.args[j], x) : seed(x, n.args[j])) {
              done[j] = 1;
              args.push_back(lanes->first);
              args.push_back(lanes->second);
              continue;
            }
          }
          args.push_back(scalar(x));
        }
      } else {
        for (NodeId a : n.args) args.push_back(scalar(a));
      }
      r = out_.graph.make(n.op, std::move(args), n.ival, n.value);
    }
    scalar_[id] = r;
    return r;
  }
};

}  // namespace

ir::Kernel pair_lanes(const ir::Kernel& in) {
  if (ir::has_lanes(in)) return in;
  // Where the twins' shapes part early, the packing costs more than the pairs save.
  ir::Kernel out = Pairing(in).run();
  return cost(out) < cost(in) ? out : in;
}

}  // namespace gendyn::passes
