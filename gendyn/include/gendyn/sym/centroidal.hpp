#pragma once
// Centre of mass and centroidal momentum (Orin and Goswami's centroidal momentum matrix), from the
// composite bodies the CRBA builds: a unit velocity of joint i gives the subtree beyond it the
// momentum I_i^c S_i (crba.hpp's unit_momentum, in F_i about its origin), so column i of A_G is that
// momentum seen from the centre of mass, and column i of the centre of mass's Jacobian its linear
// part over the total mass. A floating base's six columns are the whole robot's composite inertia
// times the unit twists. Nothing is differentiated and no per-link Jacobian is built: the columns
// share the CRBA's subexpressions.

#include <vector>

#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/spatial.hpp"

namespace gendyn::sym {

struct Centroidal {
  V3 com;               // the centre of mass, base frame
  GiNaC::matrix J_com;  // 3 x (6 + n) with a floating base, else 3 x n: its velocity = J_com qd, base axes
  // 6 x (the same): (linear momentum; angular momentum about the centre of mass) = A qd, base axes.
  GiNaC::matrix A;
};

// For the links of `chain` (topological order) and, with a floating base, its body `base` (base
// frame, about its origin).
Centroidal centroidal(const std::vector<ChainLink>& chain, const Body* base);

}  // namespace gendyn::sym
