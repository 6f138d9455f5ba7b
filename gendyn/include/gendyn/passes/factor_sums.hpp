#pragma once
// Factoring common products out of sums. In a sum of products whose products have no other
// user, a factor shared by several terms is pulled out (a·x + a·y + b → a·(x + y) + b),
// greedily taking the factor shared by most terms first and recursing into both parts, which is
// a multivariate Horner scheme. Products that other expressions also use are left whole, since
// splitting them would not remove them. Saves one multiplication per extra occurrence; a round
// is kept only if it lowers passes::cost. Run fold_constants afterwards.

#include "gendyn/ir/graph.hpp"

namespace gendyn::passes {

ir::Kernel factor_sums(const ir::Kernel& in);

}  // namespace gendyn::passes
