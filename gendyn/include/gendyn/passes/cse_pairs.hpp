#pragma once
// Common-subexpression elimination across the operands of sums and products. Hash-consing
// already shares equal whole subexpressions; this finds what is shared only in part: a pair of
// operands that occurs in several sums (or several products) of the kernel — x + y inside
// x + y + z and x + y + w — becomes one node used by all of them. Greedy: the most frequent pair
// first (ties broken structurally, so the result is deterministic), repeated until no pair
// occurs twice. Each extraction of a pair found k times saves k − 1 operations. The pair counts
// are kept up to date as lists change (only the lists an extraction touches are recounted) and
// the best pair comes from a heap, so a large kernel is not recounted whole per extraction.

#include "gendyn/ir/graph.hpp"

namespace gendyn::passes {

ir::Kernel cse_pairs(const ir::Kernel& in);

}  // namespace gendyn::passes
