#pragma once
// s² + c² → 1 inside sums: two terms of one sum that are the same product except for sin(x)²
// in one and cos(x)² in the other (same sign, same constant factor) are replaced by that common
// product, wherever the pair sits in a larger sum (k·X·s² + k·X·c² + Y → k·X + Y). Only
// products with no other user are taken apart. Run fold_constants afterwards.

#include "gendyn/ir/graph.hpp"

namespace gendyn::passes {

ir::Kernel pythagorean(const ir::Kernel& in);

}  // namespace gendyn::passes
