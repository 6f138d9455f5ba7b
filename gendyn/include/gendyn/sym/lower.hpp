#pragma once
// Lowering of a Derivation into IR kernels: one ir::Kernel per generated function, each with
// its own hash-consed graph so that all outputs of a kernel share work.

#include <vector>

#include "gendyn/ir/graph.hpp"
#include "gendyn/sym/derive.hpp"

namespace gendyn::sym {

struct KernelSet {
  ir::Kernel transforms;        // T[16*kFrames]
  ir::Kernel dynamics;          // M, V, G, F
  ir::Kernel inverse_dynamics;  // tau
  ir::Kernel mass_matrix;       // M
  ir::Kernel gravity;           // G
  std::vector<ir::Kernel*> all() { return {&transforms, &dynamics, &inverse_dynamics, &mass_matrix, &gravity}; }
};

KernelSet lower(const Derivation& d);

// Lowers one GiNaC expression into `g` (exposed for tests).
ir::NodeId lower_expr(const Derivation& d, const GiNaC::ex& e, ir::Graph& g);

}  // namespace gendyn::sym
