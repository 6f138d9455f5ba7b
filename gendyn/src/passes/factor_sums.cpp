#include "gendyn/passes/factor_sums.hpp"

#include <algorithm>
#include <map>

#include "gendyn/ir/rewrite.hpp"
#include "gendyn/passes/count_ops.hpp"
#include "sum_terms.hpp"

namespace gendyn::passes {
namespace {

using ir::Graph;
using ir::NodeId;
using ir::Op;

using Term = detail::SumTerm;

class Factorer {
 public:
  explicit Factorer(Graph& g) : g_(g) {}

  NodeId build(std::vector<Term> terms) {
    // Count, per factor, how many terms contain it.
    std::map<NodeId, int> count;
    for (const Term& t : terms) {
      std::vector<NodeId> uniq = t.factors;
      uniq.erase(std::unique(uniq.begin(), uniq.end()), uniq.end());
      for (NodeId f : uniq) ++count[f];
    }
    NodeId best = 0;
    int best_count = 1;
    for (const auto& [f, c] : count) {
      bool better = c > best_count || (c == best_count && c > 1 && g_.structural_less(f, best));
      if (better) {
        best = f;
        best_count = c;
      }
    }
    if (best_count < 2) return plain_sum(terms);
    std::vector<Term> with, without;
    for (Term& t : terms) {
      auto it = std::find(t.factors.begin(), t.factors.end(), best);
      if (it == t.factors.end()) {
        without.push_back(std::move(t));
      } else {
        t.factors.erase(it);
        with.push_back(std::move(t));
      }
    }
    NodeId inner = build(std::move(with));
    NodeId factored = product({best, inner});
    if (without.empty()) return factored;
    NodeId rest = build(std::move(without));
    std::vector<NodeId> args{factored};
    if (g_.node(rest).op == Op::kAdd) args.insert(args.end(), g_.node(rest).args.begin(), g_.node(rest).args.end());
    else args.push_back(rest);
    return g_.add(args);
  }

 private:
  Graph& g_;

  NodeId product(std::vector<NodeId> f) {
    if (f.empty()) return g_.constant(1);
    std::sort(f.begin(), f.end(), [&](NodeId a, NodeId b) { return g_.structural_less(a, b); });
    return g_.mul(f);
  }

  NodeId plain_sum(const std::vector<Term>& terms) {
    std::vector<NodeId> args;
    for (const Term& t : terms) {
      NodeId p = product(t.factors);
      args.push_back(t.negative ? g_.neg(p) : p);
    }
    return g_.add(args);
  }
};

}  // namespace

namespace {

ir::Kernel factor_once(const ir::Kernel& in) {
  return ir::rebuild(in, [&](const ir::RewriteCtx& c) {
    const ir::Node& orig = in.graph.node(c.orig);
    if (orig.op != Op::kAdd) return ir::copy_node(c);
    Graph& g = c.out;
    std::vector<detail::SumTerm> terms = detail::sum_terms(c, false);
    return Factorer(g).build(std::move(terms));
  });
}

}  // namespace

// Factoring is local and a product it splits may still be needed elsewhere, so a round is kept
// only if it lowers the cost; rounds repeat while they do (so the pass is idempotent).
ir::Kernel factor_sums(const ir::Kernel& in) {
  ir::Kernel cur = in;
  long best = cost(cur);
  for (int round = 0; round < 8; ++round) {
    ir::Kernel next = factor_once(cur);
    const long c = cost(next);
    if (c >= best) break;
    cur = std::move(next);
    best = c;
  }
  return cur;
}

}  // namespace gendyn::passes
