#pragma once
// Trigonometric rewriting, so that each joint angle needs one sin/cos pair and nothing else. sin
// and cos of an angle plus a constant: a right-angle phase shift becomes a sign and a swap
// (sin(θ+90°) → cos θ, as in the source report's Appendix A), any other constant c becomes
// sin θ·cos c + cos θ·sin c with folded constants. Sums of angles are built from their parts
// (sin(θ2+θ3) = s2·c3 + c2·s3); multiple angles from the single one (sin 2θ → 2 sinθ cosθ,
// cos 2θ → 2cos²θ − 1, and 3θ, 4θ by the sum rule) — the report's rewrite that made its kernels
// fast again. Odd/even symmetry: sin(−x) → −sin x, cos(−x) → cos x. Shared parts are shared nodes.
// Run fold_constants afterwards.

#include "gendyn/ir/graph.hpp"

namespace gendyn::passes {

ir::Kernel rewrite_trig(const ir::Kernel& in);

}  // namespace gendyn::passes
