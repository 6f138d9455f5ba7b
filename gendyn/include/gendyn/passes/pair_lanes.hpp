#pragma once
// Superword pairing of mirrored limbs. A humanoid's left and right legs (a quadruped's left and
// right legs, a torso's two arms) compute the same expressions on other joints and with other
// constants: the same shape, mirrored. This pass finds those pairs of subexpressions and computes
// each pair as one 2-lane vector operation (ir/lanes.hpp), with the two limbs' joints and
// constants packed side by side: the mass matrix's left-leg entry and its right-leg twin come
// from one chain of vector multiplications and additions, and each lane is stored to its own
// place. Which inputs mirror which comes from the model (ir::Input::mirror, model::mirrored_joints).
// Shapes are compared up to constants and signs (x − y in one limb, x + y in the other): a sign
// that differs is carried by a constant factor where the product has one, else by a negated
// operand where the pair is packed, else by one vector multiplication by {1, −1}. Pairs are found
// top-down from outputs whose shapes mirror each other (and from the two halves of a sum that
// gathers both limbs, as the base rows do); where the shapes stop matching, the two scalars are
// packed. Its cost counts a pair's operation once (it is one instruction); the report's counts
// stay those of both lanes. It runs before `factor`, whose choices would part the twins (their
// constants break its ties differently), and before `cse`: both then work on pairs as on scalars. A kernel without mirrored inputs, or with symbolic parameters (whose hoisting
// works on scalars), is returned as it is.

#include "gendyn/ir/graph.hpp"

namespace gendyn::passes {

ir::Kernel pair_lanes(const ir::Kernel& in);

}  // namespace gendyn::passes
