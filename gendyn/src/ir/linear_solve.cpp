#include "gendyn/ir/linear_solve.hpp"

#include <algorithm>

namespace gendyn::ir {
namespace {

// a - Σ terms, skipping an empty sum.
NodeId minus_sum(Graph& g, NodeId a, const std::vector<NodeId>& terms) {
  if (terms.empty()) return a;
  std::vector<NodeId> s{a};
  for (NodeId t : terms) s.push_back(g.neg(t));
  return g.add(s);
}

}  // namespace

Ldlt ldlt_factor(Graph& g, const std::vector<NodeId>& A_in, int n, bool sparse) {
  Ldlt f;
  f.n = n;
  f.sparse = sparse;
  // Sparse (a tree, parents before children): factor the matrix in reverse order, leaves first,
  // as Featherstone's LTDL does, so that eliminating a joint fills in only its ancestors' entries
  // (which are not zero anyway) and the zeros between branches stay zero.
  std::vector<NodeId> A = A_in;
  if (sparse)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) A[static_cast<std::size_t>(i * n + j)] = A_in[static_cast<std::size_t>((n - 1 - i) * n + (n - 1 - j))];
  f.L.assign(static_cast<std::size_t>(n * n), g.constant(0));
  f.inv_d.assign(static_cast<std::size_t>(n), g.constant(0));
  std::vector<NodeId> d(static_cast<std::size_t>(n));
  auto at = [n](int i, int j) { return static_cast<std::size_t>(i * n + j); };
  // Column by column: D_j = A_jj - Σ_k L_jk² D_k, L_ij = (A_ij - Σ_k L_ik (L_jk D_k)) / D_j.
  std::vector<NodeId> ld(static_cast<std::size_t>(n * n));  // L_jk D_k, shared by row j's uses
  // A structurally zero L_jk (a zero of M with no fill-in, e.g. between the branches of a tree)
  // adds no term: the work it would cost is never built.
  auto zero = [&](NodeId x) { return sparse && g.is_const(x, 0.0); };
  for (int j = 0; j < n; ++j) {
    std::vector<NodeId> terms;
    for (int k = 0; k < j; ++k) {
      if (zero(f.L[at(j, k)])) continue;
      ld[at(j, k)] = g.mul({f.L[at(j, k)], d[static_cast<std::size_t>(k)]});
      terms.push_back(g.mul({f.L[at(j, k)], ld[at(j, k)]}));
    }
    d[static_cast<std::size_t>(j)] = minus_sum(g, A[at(j, j)], terms);
    f.inv_d[static_cast<std::size_t>(j)] = g.div(g.constant(1), d[static_cast<std::size_t>(j)]);
    for (int i = j + 1; i < n; ++i) {
      std::vector<NodeId> t;
      for (int k = 0; k < j; ++k)
        if (!zero(f.L[at(i, k)]) && !zero(f.L[at(j, k)])) t.push_back(g.mul({f.L[at(i, k)], ld[at(j, k)]}));
      if (t.empty() && zero(A[at(i, j)])) continue;  // stays 0: no fill-in
      f.L[at(i, j)] = g.mul({minus_sum(g, A[at(i, j)], t), f.inv_d[static_cast<std::size_t>(j)]});
    }
  }
  return f;
}

std::vector<NodeId> ldlt_solve(Graph& g, const Ldlt& f, const std::vector<NodeId>& b_in) {
  const int n = f.n;
  std::vector<NodeId> b = b_in;
  if (f.sparse) std::reverse(b.begin(), b.end());  // the factors are of the reversed matrix
  auto at = [n](int i, int j) { return static_cast<std::size_t>(i * n + j); };
  std::vector<NodeId> y(static_cast<std::size_t>(n)), x(static_cast<std::size_t>(n));
  auto zero = [&](NodeId x) { return f.sparse && g.is_const(x, 0.0); };
  for (int i = 0; i < n; ++i) {  // L y = b
    std::vector<NodeId> t;
    for (int k = 0; k < i; ++k)
      if (!zero(f.L[at(i, k)])) t.push_back(g.mul({f.L[at(i, k)], y[static_cast<std::size_t>(k)]}));
    y[static_cast<std::size_t>(i)] = minus_sum(g, b[static_cast<std::size_t>(i)], t);
  }
  for (int i = n; i-- > 0;) {  // Lᵀ x = D⁻¹ y
    std::vector<NodeId> t;
    for (int k = i + 1; k < n; ++k)
      if (!zero(f.L[at(k, i)])) t.push_back(g.mul({f.L[at(k, i)], x[static_cast<std::size_t>(k)]}));
    x[static_cast<std::size_t>(i)] = minus_sum(g, g.mul({y[static_cast<std::size_t>(i)], f.inv_d[static_cast<std::size_t>(i)]}), t);
  }
  if (f.sparse) std::reverse(x.begin(), x.end());
  return x;
}

}  // namespace gendyn::ir
