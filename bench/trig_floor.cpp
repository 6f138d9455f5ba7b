// Separate translation unit, so the calls stay out of line as the kernels' calls do.
#include "trig_floor.hpp"

#include <cmath>

#include "report_rrr_final_model.hpp"  // the generated sin_cos(), the same text in every model header

namespace gendyn_bench {

template <int N>
void trig_floor(const double* q, double* sc) noexcept {
#pragma GCC unroll 8
  for (int j = 0; j < N; ++j) {
    const report_rrr_final::SinCos r = report_rrr_final::sin_cos(q[j]);
    sc[2 * j] = r.s;
    sc[2 * j + 1] = r.c;
  }
}

template <int N>
void trig_floor_std(const double* q, double* sc) noexcept {
#pragma GCC unroll 8
  for (int j = 0; j < N; ++j) {
    sc[2 * j] = std::sin(q[j]);
    sc[2 * j + 1] = std::cos(q[j]);
  }
}

template void trig_floor<1>(const double*, double*) noexcept;
template void trig_floor<2>(const double*, double*) noexcept;
template void trig_floor<3>(const double*, double*) noexcept;
template void trig_floor<4>(const double*, double*) noexcept;
template void trig_floor<5>(const double*, double*) noexcept;
template void trig_floor<6>(const double*, double*) noexcept;
template void trig_floor_std<1>(const double*, double*) noexcept;
template void trig_floor_std<2>(const double*, double*) noexcept;
template void trig_floor_std<3>(const double*, double*) noexcept;
template void trig_floor_std<4>(const double*, double*) noexcept;
template void trig_floor_std<5>(const double*, double*) noexcept;
template void trig_floor_std<6>(const double*, double*) noexcept;

}  // namespace gendyn_bench
