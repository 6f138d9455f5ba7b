#pragma once
// Private helper of the sum-rewriting passes (factor, pythag): a sum's operands as signed
// products of factors. A product is taken apart only when nothing else uses it (splitting a
// shared product would not remove it); otherwise the whole term is one factor.

#include <algorithm>
#include <vector>

#include "gendyn/ir/rewrite.hpp"

namespace gendyn::passes::detail {

struct SumTerm {
  ir::NodeId node = 0;               // the operand as it is (in the new graph)
  bool negative = false;
  std::vector<ir::NodeId> factors;  // multiset, in structural order (Graph::structural_less)
};

// `squares_as_pairs`: x^2 contributes x twice (so x·x and x^2 look alike).
inline std::vector<SumTerm> sum_terms(const ir::RewriteCtx& c, bool squares_as_pairs) {
  const ir::Graph& g = c.out;
  const ir::Node& orig = c.in.graph.node(c.orig);
  std::vector<SumTerm> terms;
  for (std::size_t i = 0; i < c.args.size(); ++i) {
    SumTerm t;
    t.node = c.args[i];
    ir::NodeId a = c.args[i], oa = orig.args[i];
    if (g.node(a).op == ir::Op::kNeg) {
      t.negative = true;
      a = g.node(a).args[0];
      if (c.in.graph.node(oa).op == ir::Op::kNeg) oa = c.in.graph.node(oa).args[0];
    }
    bool split = g.node(a).op == ir::Op::kMul && c.uses[oa] == 1 && c.uses[orig.args[i]] == 1;
    std::vector<ir::NodeId> raw = split ? g.node(a).args : std::vector<ir::NodeId>{a};
    for (ir::NodeId f : raw) {
      if (squares_as_pairs && g.node(f).op == ir::Op::kPow && g.node(f).ival == 2) {
        t.factors.push_back(g.node(f).args[0]);
        t.factors.push_back(g.node(f).args[0]);
      } else {
        t.factors.push_back(f);
      }
    }
    std::sort(t.factors.begin(), t.factors.end(), [&](ir::NodeId x, ir::NodeId y) { return g.structural_less(x, y); });
    terms.push_back(std::move(t));
  }
  return terms;
}

}  // namespace gendyn::passes::detail
