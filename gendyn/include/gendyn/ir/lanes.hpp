#pragma once
// Pairs: a node's value may be two scalars side by side, one 2-lane vector (Op::kPack makes one
// from two scalars, Op::kLane takes one back; every other operation with a pair operand is a pair,
// a scalar operand counting in both lanes). passes/pair_lanes.hpp builds them for mirrored limbs,
// so that the left and right legs' mass-matrix entries are one vector operation instead of two.

#include <vector>

#include "gendyn/ir/graph.hpp"

namespace gendyn::ir {

// Per node of `g`: 1 if its value is a pair (for the nodes `order` reaches, operands first).
std::vector<char> paired_nodes(const Graph& g, const std::vector<NodeId>& order);
bool has_lanes(const Kernel& k);
// The same kernel on scalars only: every pair split into its two lanes (for the batched, tree and
// evaluated forms); a kernel without pairs as it is.
Kernel unlift(const Kernel& k);

}  // namespace gendyn::ir
