#pragma once
// Operation counting on the DAG: every reachable node counts once, however often it is used.
// An n-ary sum or product counts n − 1; subtraction counts as an addition; negation is free;
// x^n counts n − 1 multiplications (the emitter writes repeated products); a select counts as
// one "other" (a comparison). An operation on a pair (ir/lanes.hpp) counts in both lanes, and
// `paired` says how much of that the second lanes did (in add/mul units, a division 4): no
// instruction of their own. `shuffles` counts the moves between lanes: packing two values that are
// not both constants, taking the second lane, a non-constant scalar operand of a pair operation.

#include <string>

#include "gendyn/ir/graph.hpp"

namespace gendyn::passes {

struct OpCount {
  long add = 0, mul = 0, div = 0, sin = 0, cos = 0, sqrt = 0, other = 0;
  long paired = 0, shuffles = 0;
  bool operator==(const OpCount&) const = default;
};

OpCount count_ops(const ir::Kernel& k);

// The one cost rule: what a kernel costs to run, in additions/multiplications, a library call
// (sin, cos, sqrt) counted as 8 and a division as 4, a conservative share of what they take on
// current x86 (so the trig pass may trade sin(q + c) for a product and a sum). Every choice
// between two forms of a kernel uses it and nothing else: the pipeline's rule that no pass adds
// work (run_pass), fold's choice of form, factor's rounds, and the driver's choice between the
// model as written and regrouped, between forward-dynamics formulations and between the two
// passivity regressors. The second lanes of pairs cost nothing, each shuffle 1.
long cost(const OpCount& c);
long cost(const ir::Kernel& k);

}  // namespace gendyn::passes
