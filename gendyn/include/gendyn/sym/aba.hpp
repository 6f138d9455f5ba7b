#pragma once
// Featherstone's articulated-body algorithm built as IR nodes: the O(n) alternative to forming M
// and factoring it, for the forward-dynamics kernel. Spatial quantities are (ω; v) in each joint
// frame F_i at its origin; the articulated inertias are 6×6 node matrices whose structural zeros
// the passes remove. Reflected rotor inertia adds to each joint's scalar pivot D_i, exactly as it
// adds to M's diagonal in the other formulation. On a kinematic tree each articulated body is
// handed to its parent link, so the branches meet where they join; a floating base is the root
// body of six degrees of freedom, whose 6×6 articulated inertia is solved (LDLᵀ) for its
// acceleration before the joints' (Featherstone, RBDA §7.3 and §9.3).

#include <vector>

#include "gendyn/ir/graph.hpp"
#include "gendyn/sym/derive.hpp"

namespace gendyn::sym {

// q̈ (nv entries, the floating base's six first) for net generalised forces `applied` (τ minus
// friction), velocities from `d`, gravity as a base acceleration; no tool wrench. Nodes are built
// in `g`.
std::vector<ir::NodeId> articulated_body(const Derivation& d, ir::Graph& g, const std::vector<ir::NodeId>& applied);

}  // namespace gendyn::sym
