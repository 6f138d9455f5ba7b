#pragma once
// Unrolled LDLᵀ factorisation and solve built as graph nodes, for kernels that need M⁻¹ (forward
// dynamics, its derivatives): no loop, no allocation, one reciprocal per pivot, and the passes
// see straight through it (a zero entry of M removes its whole chain of work).

#include <vector>

#include "gendyn/ir/graph.hpp"

namespace gendyn::ir {

// The factors of a symmetric positive definite n×n matrix A (row-major node ids): unit lower
// triangular L (row-major, diagonal and upper part unused) and the reciprocals of D's entries.
struct Ldlt {
  int n = 0;
  bool sparse = false;        // the factors are of the reversed matrix, structural zeros skipped
  std::vector<NodeId> L;      // n*n
  std::vector<NodeId> inv_d;  // n
};

// `sparse` (A of a kinematic tree, parents before children): factor in reverse order, leaves first
// (Featherstone's LTDL: no fill-in between branches), and skip the terms of structurally zero
// entries (constant 0 nodes), so their work is never built; the passes would remove it, at the
// cost of building it first (n³/6 nodes for a dense n). ldlt_solve undoes the order.
Ldlt ldlt_factor(Graph& g, const std::vector<NodeId>& A, int n, bool sparse = false);

// x = A⁻¹ b for one right-hand side.
std::vector<NodeId> ldlt_solve(Graph& g, const Ldlt& f, const std::vector<NodeId>& b);

}  // namespace gendyn::ir
