#pragma once
// Regrouping of the inertial parameters into base parameters (Khalil & Kleinfinger's rule,
// derived here from invariance): beyond a revolute joint j, the part of link j that looks the
// same at every angle q_j (its mass, the first moment along z_j and the inertia
// diag(Iyy, Iyy, 0)) has a kinetic and potential energy that do not depend on q_j or q̇_j, so it
// can ride on link j-1 instead; beyond a prismatic joint the rotational inertia alone can. The
// Lagrangian is unchanged for every motion of the base, so M, V, G, F and τ are exactly the
// same, while link j's Newton–Euler terms lose the mass, m·a and three inertia entries.

#include "gendyn/sym/frames.hpp"
#include "gendyn/sym/inertia.hpp"

namespace gendyn::sym {

// Regroups `in` (link inertia in the joint frames of `g`) in place, tip to base so that
// regrouped parts move on. The rotor terms are left alone. A joint on the base regroups onto
// `base`, the floating base's body (base frame, about its origin), when there is one; on a fixed
// base its part has nothing to ride on and stays.
void regroup(LinkInertia& in, const ChainGeometry& g, Body* base = nullptr);

}  // namespace gendyn::sym
