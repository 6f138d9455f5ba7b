#pragma once
// Composite rigid body algorithm: the joint-space mass matrix M column by column from the
// composite inertia of the subtree beyond each joint, propagated inward like a force. Cheaper
// than one Newton–Euler pass per column because the composite inertias are shared by every
// column. On a serial chain the subtree beyond joint i is links i..n, folded tip to base.

#include <vector>

#include "gendyn/sym/derive.hpp"

namespace gendyn::sym {

// The rigid-body mass matrix of `chain` (n x n, symmetric); rotor inertia is not included.
GiNaC::matrix crba(const std::vector<ChainLink>& chain);

}  // namespace gendyn::sym
