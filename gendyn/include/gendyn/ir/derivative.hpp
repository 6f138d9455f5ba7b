#pragma once
// Forward-mode differentiation on the DAG. Differentiating GiNaC's nested Newton–Euler
// expressions re-walks every shared subtree at each use (no memo), which explodes at 6 DOF; here
// each node's tangent is built once, so the cost is linear in the graph. Used for J̇ (tangent
// q → q̇), the Christoffel symbols (∂M/∂q_k) and the linearisation kernels (∂τ/∂q, ∂τ/∂q̇).

#include <functional>
#include <vector>

#include "gendyn/ir/graph.hpp"

namespace gendyn::ir {

// Builds, in `g`, the directional derivative of every root: each input node's tangent is
// `seed(input)` (a node of `g`; return g.constant(0) for inputs held fixed). Returns the tangent
// of each root. A select's tangent is the select of its branches' tangents (the condition is
// piecewise constant).
std::vector<NodeId> derivative(Graph& g, const std::vector<NodeId>& roots, const std::function<NodeId(const Input&)>& seed);

// The seed of the partial derivative along input (kind, index): 1 for that input, 0 for the others.
std::function<NodeId(const Input&)> unit_seed(Graph& g, InputKind kind, int index);

// Replaces input nodes: rebuilds the part of `g` reachable from `roots` with each input node
// mapped by `replace(input)` (return the input's own node to keep it). Returns the new roots.
std::vector<NodeId> substitute(Graph& g, const std::vector<NodeId>& roots, const std::function<NodeId(const Input&, NodeId)>& replace);

}  // namespace gendyn::ir
