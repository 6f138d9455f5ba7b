#pragma once
// Bottom-up rebuilding of a kernel into a fresh graph: the common skeleton of every pass.

#include <functional>

#include "gendyn/ir/graph.hpp"

namespace gendyn::ir {

// Context handed to a rewrite rule for one original node.
struct RewriteCtx {
  const Kernel& in;                 // the kernel being rewritten
  Graph& out;                       // the graph being built
  NodeId orig;                      // the original node
  const std::vector<NodeId>& args;  // its operands, already rewritten (ids in `out`)
  const std::vector<int>& uses;     // use counts in `in`
};

// Calls `rule` on every reachable node, operands first; the rule returns the node's id in the
// new graph. Inputs and constants are copied before the rule sees them (with labels).
Kernel rebuild(const Kernel& in, const std::function<NodeId(const RewriteCtx&)>& rule);

// Default rule: the same operation on the rewritten operands.
NodeId copy_node(const RewriteCtx& c);

}  // namespace gendyn::ir
