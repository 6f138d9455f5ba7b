#pragma once
// The joint angles' sines and cosines and nothing else, called out of line like a kernel. Every
// output of a dynamics kernel depends on them, so no kernel that computes them can take less time
// than this; raw ÷ trig_floor is therefore the most any rewriting of the final kernel could gain
// over raw. One version uses the generated sin_cos() (as the final kernels do), one std::sin and
// std::cos (as the raw kernels do).

namespace gendyn_bench {

// sc[2j], sc[2j+1] = sin q[j], cos q[j] for j < N (N = 1 to 6 are instantiated).
template <int N>
void trig_floor(const double* q, double* sc) noexcept;
template <int N>
void trig_floor_std(const double* q, double* sc) noexcept;

}  // namespace gendyn_bench
