#pragma once
// Composite rigid body algorithm: the joint-space mass matrix M column by column from the
// composite inertia of the subtree beyond each joint, propagated inward like a force. Cheaper
// than one Newton–Euler pass per column because the composite inertias are shared by every
// column. Links are folded into their parents tip to base (on a serial chain the subtree beyond
// joint i is links i..n); a column has entries only for joint i and its ancestors, the others
// are structurally zero (joints on different branches of a tree) and cost nothing.

#include <vector>

#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/spatial.hpp"

namespace gendyn::sym {

// The rigid-body mass matrix of `chain` (n x n, symmetric; links in topological order, see
// ChainLink); rotor inertia is not included.
GiNaC::matrix crba(const std::vector<ChainLink>& chain);

// With a floating base whose own body is `base` (base frame, about its origin): (6 + n) x (6 + n),
// the base's six coordinates (v; ω, base axes) first. Its 6 x 6 block is the whole robot's
// composite inertia about the base origin, [[m E, −[h]×], [[h]×, I]]; the block of base row and
// joint column j is the wrench at the base that joint j's unit acceleration needs.
GiNaC::matrix crba(const std::vector<ChainLink>& chain, const Body& base);

}  // namespace gendyn::sym
