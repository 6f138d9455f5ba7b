#pragma once
// Specialisation for symbolic parameters: every subexpression that depends only on runtime
// parameters (never on q, q̇, q̈ or the wrench) is computed once, by a separate update_params()
// step, instead of in every control cycle. The largest such subexpressions of all kernels are
// collected into one kernel (outputs p.d[0..N-1], deduplicated across kernels by hash-consing)
// and each kernel reads them back as inputs p.d[k].

#include <vector>

#include "gendyn/ir/graph.hpp"

namespace gendyn::passes {

// Rewrites `kernels` in place; returns the update kernel (named "update_params").
ir::Kernel hoist_params(const std::vector<ir::Kernel*>& kernels);

}  // namespace gendyn::passes
