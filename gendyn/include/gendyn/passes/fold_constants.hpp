#pragma once
// Constant folding and algebraic clean-up. Evaluates operations on constants; removes ±0 and ±1;
// cancels −(−x), x·x⁻¹ and x·(a/x); pulls signs out of products, powers and quotients; merges
// numeric factors of a product and numeric terms of a sum; combines like terms (c1·x + c2·x →
// (c1+c2)·x); turns division by a constant into multiplication by its reciprocal, and a divisor
// shared by several quotients into one reciprocal and products; flattens a nested sum or product
// into its parent only when the nested one has no other user, so that shared work stays shared.
// Operands of sums and products are put in a canonical order so that equal subexpressions
// built in different orders become one node. Folded constants keep a label that names their
// symbolic origin ("m2*L2/2"). Where flattening a shared product into a constant multiple
// would cost more than the input (passes::cost), shared products are kept whole.

#include "gendyn/ir/graph.hpp"

namespace gendyn::passes {

ir::Kernel fold_constants(const ir::Kernel& in);

}  // namespace gendyn::passes
