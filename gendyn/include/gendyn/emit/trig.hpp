#pragma once
// The model header's sin_cos(): the joint angles' sines and cosines without the standard library's
// calls, one angle (sin_cos(x)) or N at once on SIMD vectors (sin_cos({x0, x1, ...})), in the
// kernels' precision. The batched kernels take their vectors' trig from the same text.

#include <string>

#include "gendyn/emit/precision.hpp"

namespace gendyn::emit {

// SinCos, sin_cos(real), SinCosN<N>, kTrigLanes, trig_detail:: and sin_cos(const real (&)[N]).
std::string sin_cos_source(const Precision& p);
// Pair, two reals as one vector, for the kernels with mirrored limbs (ir/lanes.hpp).
std::string pair_source(const Precision& p);

}  // namespace gendyn::emit
