#pragma once
// Trigonometric rewriting. sin and cos of an angle plus a constant are expanded into sin/cos of
// the angle itself: a right-angle phase shift becomes a sign and a swap (sin(θ+90°) → cos θ, as
// in the source report's Appendix A), any other constant c becomes sin θ·cos c + cos θ·sin c with
// folded constants, so each joint needs one sin/cos pair. Odd/even symmetry is applied
// (sin(−x) → −sin x, cos(−x) → cos x). Run fold_constants afterwards.

#include "gendyn/ir/graph.hpp"

namespace gendyn::passes {

ir::Kernel rewrite_trig(const ir::Kernel& in);

}  // namespace gendyn::passes
