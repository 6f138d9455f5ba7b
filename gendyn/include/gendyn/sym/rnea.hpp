#pragma once
// Recursive Newton–Euler in the joint frames (Craig's outward/inward recursion, link i's data
// in F_i about its origin): velocities and accelerations outward from the base, then each link's
// force and moment inward, with the tool wrench entering at the tip. On a tree each link starts
// from its parent's motion and hands its force to its parent, which sums its children's. One function serves every
// split of τ = M q̈ + V + G + F: V is it at (q̇, 0), G at base acceleration −g, the wrench and
// base-acceleration terms with everything else zero, τ with all of q̇, q̈ and −g.

#include <vector>

#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/spatial.hpp"

namespace gendyn::sym {

// The joint forces of `chain` (no rotor inertia; links in topological order, see ChainLink) for
// joint velocities qd and accelerations qdd, base linear acceleration a0 (base frame; gravity
// enters as −g) and the wrench (f_tip, n_tip) the tool exerts on its environment, in the tool
// frame about its origin. The tool hangs from link `tip_link` (-1: the last one); `tip` is that
// link's frame -> the tool frame, seen from the link's F (post · tool).
Vec rnea(const std::vector<ChainLink>& chain, const Frame& tip, const Vec& qd, const Vec& qdd, const V3& a0, const V3& f_tip,
         const V3& n_tip, int tip_link = -1);

// How the base moves, in base axes: its angular velocity w and acceleration wd, and its origin's
// linear acceleration a (the classical one, d²p/dt² seen in base axes, gravity entering as −g).
// A floating base is a body of its own (`body`, about the base origin): then the result leads
// with the six rows of the wrench (f; n) the base needs, in base axes about its origin.
struct BaseMotion {
  V3 w{0, 0, 0}, wd{0, 0, 0}, a{0, 0, 0};
  const Body* body = nullptr;
};

// The same for a moving base: 6 + n rows with a base body, else n.
Vec rnea(const std::vector<ChainLink>& chain, const Frame& tip, const Vec& qd, const Vec& qdd, const BaseMotion& base, const V3& f_tip,
         const V3& n_tip, int tip_link = -1);

}  // namespace gendyn::sym
