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
  ir::Kernel update_params;     // p.d[k]: parameter-only work hoisted out of the others (may be empty)
  std::vector<ir::Kernel*> all() { return {&transforms, &dynamics, &inverse_dynamics, &mass_matrix, &gravity}; }
};

struct LowerOptions {
  // Lower the fully expanded sum-of-products form of every output (the source report's raw,
  // unsimplified kernels) instead of the shared DAG. Exponential in the number of joints.
  bool expand = false;
  // Then trig-reduce every expanded output (see trig_reduce.hpp): the report's Mathematica stage.
  // Requires expand.
  bool trig_reduce = false;
};

KernelSet lower(const Derivation& d, const LowerOptions& opt = {});

// Lowers one GiNaC expression into `g` (exposed for tests).
ir::NodeId lower_expr(const Derivation& d, const GiNaC::ex& e, ir::Graph& g);

}  // namespace gendyn::sym
