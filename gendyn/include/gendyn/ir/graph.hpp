#pragma once
// gendyn's own expression DAG. Nodes are hash-consed: building the same operation on the same
// operands twice returns the same node, so structurally equal subexpressions are shared by
// construction and every consumer (passes, counting, emission) sees a DAG, never a tree.
// Commutative operands (Add, Mul) are kept in one canonical order (by structure: structural hash,
// ties broken by a full structural comparison), so the graph never depends on the order its
// builder happened to use.

#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

namespace gendyn::ir {

using NodeId = std::uint32_t;

enum class Op : std::uint8_t {
  kConst,   // value
  kInput,   // ival = index into Graph::inputs()
  kAdd,     // n-ary sum
  kMul,     // n-ary product
  kNeg,     // -a
  kDiv,     // a / b
  kPow,     // a ^ ival (integer exponent)
  kSin,
  kCos,
  kSqrt,
  kSelect,  // a > 0 ? b : c
  kAtan2,   // atan2(a, b): the angle of the point (b, a), in (-pi, pi]
  // Two lanes (ir/lanes.hpp, passes/pair_lanes.hpp): the values of two mirrored limbs side by side.
  kPack,    // {a, b}: two scalars as one pair; every operation with a pair operand is a pair
  kLane,    // lane ival (0 or 1) of the pair a
};

const char* op_name(Op op);

struct Node {
  Op op = Op::kConst;
  std::int32_t ival = 0;
  double value = 0.0;
  std::vector<NodeId> args;
};

// kQdRef: a reference velocity (passivity-based control); kTarget: an entry of a target pose
// (inverse kinematics, index r*4 + c of the 4x4).
enum class InputKind : std::uint8_t { kQ, kQd, kQdd, kBaseAcc, kForce, kMoment, kParam, kTau, kQdRef, kTarget };

struct Input {
  InputKind kind = InputKind::kQ;
  int index = 0;       // array index (joint or xyz), unused for params
  std::string name;    // short readable name: q1, qd1, base_acc_x, p.m3 ...
  std::string access;  // C++ expression that reads it: q[0], p.m3
  // The index of the same coordinate of the mirrored limb in the same array (-1: none): the left
  // and right legs' joints of a humanoid (sym::derive finds them by the tree's shape); passes/pair_lanes.hpp uses it.
  int mirror = -1;
};

class Graph {
 public:
  // `note` is for readers only (the comment beside the constant); it never changes which node
  // a constant is, and the first note given for a node is kept.
  NodeId constant(double v, const std::string& label = "", const std::string& note = "");
  NodeId input(const Input& in);  // deduplicated by access string
  NodeId add(std::vector<NodeId> args);
  NodeId mul(std::vector<NodeId> args);
  NodeId neg(NodeId a);
  NodeId div(NodeId a, NodeId b);
  NodeId pow(NodeId a, int exponent);
  NodeId sin(NodeId a);
  NodeId cos(NodeId a);
  NodeId sqrt(NodeId a);
  NodeId select(NodeId cond, NodeId if_pos, NodeId otherwise);
  NodeId atan2(NodeId y, NodeId x);
  NodeId pack(NodeId a, NodeId b);
  NodeId lane(NodeId pair, int which);
  NodeId make(Op op, std::vector<NodeId> args, std::int32_t ival = 0, double value = 0.0);

  const Node& node(NodeId id) const { return nodes_[id]; }
  // Structural hash: equal for equal expressions in any graph, whatever their ids. Passes order
  // commutative operands by it, so the order survives rebuilding (idempotence, determinism).
  std::uint64_t shash(NodeId id) const { return shash_[id]; }
  // A total order on nodes by structure alone: by structural hash, and where two differ in
  // structure but share a hash, by op, integer, value, label (an input: its access string) and
  // operands in turn. 0 only for structurally equal nodes (in one graph: the same node). Every
  // decision that must not depend on the order nodes were made in (operand order, pass
  // tie-breaks) uses it rather than node ids.
  int structural_compare(NodeId a, NodeId b) const;
  bool structural_less(NodeId a, NodeId b) const { return structural_compare(a, b) < 0; }
  std::size_t size() const { return nodes_.size(); }
  const std::vector<Input>& inputs() const { return inputs_; }
  // Symbolic origin of a constant ("m2*L2^2"), empty if none is known. Constants with equal
  // values but different origins are different nodes, so every origin survives to the output.
  const std::string& label(NodeId id) const;
  // What to print beside a constant: its note if it has one, else its label.
  const std::string& note(NodeId id) const;
  bool is_const(NodeId id, double v) const {
    return nodes_[id].op == Op::kConst && nodes_[id].value == v;
  }

 private:
  struct Key {
    Op op;
    std::int32_t ival;
    std::uint64_t bits;
    std::vector<NodeId> args;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const;
  };
  std::uint64_t structural_hash(const Node& n, const std::string& label) const;
  std::vector<Node> nodes_;
  std::vector<std::uint64_t> shash_;
  std::vector<Input> inputs_;
  std::unordered_map<Key, NodeId, KeyHash> index_;
  std::unordered_map<NodeId, std::string> labels_;
  std::unordered_map<NodeId, std::string> notes_;
  std::unordered_map<std::string, NodeId> labelled_;  // "<bits>:<label>" -> constant
};

// One output slot of a kernel: `array[index] = node`.
struct Output {
  std::string array;
  int index = 0;
  NodeId node = 0;
};

// A kernel is a DAG plus the outputs it must write; passes map Kernel -> Kernel.
struct Kernel {
  std::string name;
  Graph graph;
  std::vector<Output> outputs;
};

// Nodes reachable from the outputs, each once, operands before users (deterministic order:
// depth-first from the outputs in output order).
std::vector<NodeId> topo_order(const Kernel& k);
// Number of uses of every reachable node by other reachable nodes and by outputs.
std::vector<int> use_counts(const Kernel& k);

// Evaluates every output; `input_value` gives the value of graph input i.
std::vector<double> evaluate(const Kernel& k, const std::function<double(const Input&)>& input_value);

// The kernel rebuilt with ids that depend on its structure only: inputs sorted (kind, index,
// access), then every reachable node in topo_order. Two kernels with equal structure and outputs
// become identical, whatever order their builders made nodes in (the lowering follows GiNaC's
// term order, which follows memory addresses).
Kernel canonicalize(const Kernel& k);

// Copies the part of `from` reachable from `roots` into `to`; returns the new ids of the roots.
std::vector<NodeId> copy_into(const Graph& from, const std::vector<NodeId>& roots, Graph& to);

}  // namespace gendyn::ir
