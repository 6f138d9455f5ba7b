#include "gendyn/passes/pythagorean.hpp"

#include <algorithm>
#include <map>

#include "gendyn/ir/rewrite.hpp"
#include "sum_terms.hpp"

namespace gendyn::passes {
namespace {

using ir::Graph;
using ir::NodeId;
using ir::Op;

using Term = detail::SumTerm;

// Removes two copies of `f` from the multiset; false if there are fewer.
bool remove_square(std::vector<NodeId>& fs, NodeId f) {
  auto first = std::find(fs.begin(), fs.end(), f);
  if (first == fs.end()) return false;
  auto second = std::find(first + 1, fs.end(), f);
  if (second == fs.end()) return false;
  fs.erase(second);
  fs.erase(first);
  return true;
}

}  // namespace

ir::Kernel pythagorean(const ir::Kernel& in) {
  ir::Kernel out = ir::rebuild(in, [&](const ir::RewriteCtx& c) {
    const ir::Node& orig = in.graph.node(c.orig);
    if (orig.op != Op::kAdd) return ir::copy_node(c);
    Graph& g = c.out;
    std::vector<Term> terms = detail::sum_terms(c, true);
    // Index the sin² terms by (sign, argument, rest); match cos² terms against them.
    std::map<std::tuple<bool, NodeId, std::vector<NodeId>>, std::size_t> sin_terms;
    for (std::size_t i = 0; i < terms.size(); ++i) {
      for (NodeId f : terms[i].factors) {
        if (g.node(f).op != Op::kSin) continue;
        std::vector<NodeId> rest = terms[i].factors;
        if (remove_square(rest, f)) sin_terms.emplace(std::make_tuple(terms[i].negative, g.node(f).args[0], rest), i);
        break;
      }
    }
    std::vector<char> gone(terms.size(), 0);
    std::vector<NodeId> merged;
    bool changed = false;
    for (std::size_t j = 0; j < terms.size(); ++j) {
      if (gone[j]) continue;
      for (NodeId f : terms[j].factors) {
        if (g.node(f).op != Op::kCos) continue;
        std::vector<NodeId> rest = terms[j].factors;
        if (!remove_square(rest, f)) break;
        auto it = sin_terms.find(std::make_tuple(terms[j].negative, g.node(f).args[0], rest));
        if (it != sin_terms.end() && !gone[it->second] && it->second != j) {
          gone[it->second] = gone[j] = 1;
          NodeId p = rest.empty() ? g.constant(1) : g.mul(rest);
          merged.push_back(terms[j].negative ? g.neg(p) : p);
          changed = true;
        }
        break;
      }
    }
    if (!changed) return ir::copy_node(c);
    std::vector<NodeId> args;
    for (std::size_t i = 0; i < terms.size(); ++i)
      if (!gone[i]) args.push_back(terms[i].node);
    args.insert(args.end(), merged.begin(), merged.end());
    return g.add(args);
  });
  return out;
}

}  // namespace gendyn::passes
