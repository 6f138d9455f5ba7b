#pragma once
// Operation counting on the DAG: every reachable node counts once, however often it is used.
// An n-ary sum or product counts n − 1; subtraction counts as an addition; negation is free;
// x^n counts n − 1 multiplications (the emitter writes repeated products); a select counts as
// one "other" (a comparison).

#include <string>

#include "gendyn/ir/graph.hpp"

namespace gendyn::passes {

struct OpCount {
  long add = 0, mul = 0, div = 0, sin = 0, cos = 0, sqrt = 0, other = 0;
  bool operator==(const OpCount&) const = default;
  long total() const { return add + mul + div + sin + cos + sqrt + other; }
  // Rough cost in additions/multiplications: a library call (sin, cos, sqrt) as 8 and a division
  // as 4, a conservative share of what they take on current x86. Used where a pass trades a call
  // for arithmetic (the trig pass removes sin(q + c) at the price of a product and a sum).
  long weighted() const { return add + mul + 4 * div + 8 * (sin + cos + sqrt) + other; }
};

OpCount count_ops(const ir::Kernel& k);

}  // namespace gendyn::passes
