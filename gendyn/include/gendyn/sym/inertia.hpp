#pragma once
// Link inertial data in the joint frames. The model gives each link's mass, centre of mass and
// inertia in link frame i; the recursions want them in F_i (the frame right after joint i's
// motion, frame i = F_i · post_i) about F_i's origin, as (m, h = m·c, I), which is linear in the
// inertial parameters and so also serves --symbolic=inertial (identification, adaptive control):
// there the ten parameters per link, about the link-frame origin, are runtime inputs and are
// moved into F_i the same way. The reflected rotor inertia N² J_m of each joint's motor is kept
// beside, as it only adds to M's diagonal.

#include <vector>

#include "gendyn/sym/frames.hpp"
#include "gendyn/sym/quantities.hpp"
#include "gendyn/sym/spatial.hpp"

namespace gendyn::sym {

struct LinkInertia {
  std::vector<Body> body;         // per link, in F_i about its origin
  std::vector<GiNaC::ex> rotor;  // per joint: N² J_m (0 without a motor)
};

// Every link of t.model() moved into its joint frame through g.post. With `symbolic`, the
// parameters are runtime parameters m_i, mx_i … Izz_i (link-frame origin and axes) whose
// defaults are the model's values.
LinkInertia link_inertia(SymbolTable& t, const ChainGeometry& g, bool symbolic);

// The floating base's body (t.model().base_link) in the base frame about its origin; with
// `symbolic`, as runtime parameters m_0, mx_0 … Izz_0 (the base link's frame is the base frame).
Body base_body(SymbolTable& t, bool symbolic = false);

// Joint i's reflected rotor inertia N² J_m (0 without a motor or with J_m = 0).
GiNaC::ex rotor_term(SymbolTable& t, std::size_t i);

// The chain as the recursive algorithms see it: per joint the step F_{i-1} -> F_i (joint_step)
// and the link's inertia from `in`.
std::vector<ChainLink> chain_links(const ChainGeometry& g, const LinkInertia& in);

}  // namespace gendyn::sym
