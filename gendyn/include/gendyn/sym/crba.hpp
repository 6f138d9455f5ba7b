#pragma once
// Composite rigid body algorithm: the joint-space mass matrix M column by column from the
// composite inertia of the subtree beyond each joint, propagated inward like a force. Cheaper
// than one Newton–Euler pass per column because the composite inertias are shared by every
// column. Links are folded into their parents tip to base (on a serial chain the subtree beyond
// joint i is links i..n); a column has entries only for joint i and its ancestors, the others
// are structurally zero (joints on different branches of a tree) and cost nothing.

#include <utility>
#include <vector>

#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/spatial.hpp"

namespace gendyn::sym {

// The composite bodies of `chain`: each link's step X_i (its parent's F -> F_i), the body of the
// subtree beyond joint i in F_i about its origin, and the whole robot's in the base frame about its
// origin (with `base`, the floating base's own body, when there is one).
struct Composites {
  std::vector<Frame> X;
  std::vector<Body> c;
  Body total;
};
Composites composites(const std::vector<ChainLink>& chain, const Body* base);

// The wrench (F_i axes, about its origin) that a unit acceleration of joint i needs from the
// subtree beyond it, whose composite body is `c`; the same numbers are the momentum a unit velocity
// of joint i gives that subtree: (f, n).
std::pair<V3, V3> unit_momentum(const ChainLink& link, const Body& c);

// The rigid-body mass matrix of `chain` (n x n, symmetric; links in topological order, see
// ChainLink); rotor inertia is not included.
GiNaC::matrix crba(const std::vector<ChainLink>& chain);

// With a floating base whose own body is `base` (base frame, about its origin): (6 + n) x (6 + n),
// the base's six coordinates (v; ω, base axes) first. Its 6 x 6 block is the whole robot's
// composite inertia about the base origin, [[m E, −[h]×], [[h]×, I]]; the block of base row and
// joint column j is the wrench at the base that joint j's unit acceleration needs.
GiNaC::matrix crba(const std::vector<ChainLink>& chain, const Body& base);

}  // namespace gendyn::sym
