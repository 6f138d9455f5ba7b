// The model header's vector sin_cos() built for one instruction set (GENDYN_SIMD_FLAGS in
// tests/CMakeLists.txt: SSE2, AVX2, AVX-512): its lane count, and every lane within 2 ulp of the
// C library at N = 1 … 17, 32 and 35 angles (the loop over four or more whole vectors and the
// rests done one at a time included), next to multiples of π/4 and with large and non-finite
// angles in any lane. A program of its own per instruction set, so that no inline function is
// compiled two ways in one program. Exit 77: this CPU lacks the set.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <utility>

#include "ur3_model.hpp"

namespace {

double ulps(double got, double want) {
  if (got == want || (std::isnan(got) && std::isnan(want))) return 0;
  const double step = std::fabs(std::nextafter(want, std::numeric_limits<double>::infinity()) - want);
  return std::fabs(got - want) / step;
}

struct Worst {
  double ulp = 0, abs = 0;
  int cases = 0;
};

template <std::size_t N>
void check(const double (&x)[N], Worst& w) {
  const ur3::SinCosN<N> r = ur3::sin_cos(x);
  for (std::size_t i = 0; i < N; ++i) {
    const double s = std::sin(x[i]), c = std::cos(x[i]);
    w.ulp = std::max({w.ulp, ulps(r.s[i], s), ulps(r.c[i], c)});
    if (std::isfinite(x[i])) w.abs = std::max({w.abs, std::fabs(r.s[i] - s), std::fabs(r.c[i] - c)});
    ++w.cases;
  }
}

template <std::size_t N>
void run(std::mt19937_64& rng, Worst& w) {
  double x[N];
  for (double range : {0.8, 4.0, 40.0, 1e3, 9e4}) {
    std::uniform_real_distribution<double> u(-range, range);
    for (int rep = 0; rep < 4000; ++rep) {
      for (double& v : x) v = u(rng);
      check(x, w);
    }
  }
  // Next to multiples of π/4, where the reduction and the quadrant's sign and swap change.
  for (int k = -200; k <= 200; ++k)
    for (double d = -4e-15; d <= 4e-15; d += 1e-15) {
      for (std::size_t i = 0; i < N; ++i) x[i] = (k + static_cast<int>(i)) * (M_PI / 4) + d;
      check(x, w);
    }
  // Each lane in turn large, infinite or NaN among ordinary ones: the standard library's answer.
  const double odd[] = {3e7, -1e300, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()};
  for (double o : odd)
    for (std::size_t at = 0; at < N; ++at) {
      for (std::size_t i = 0; i < N; ++i) x[i] = i == at ? o : 0.1 * static_cast<double>(i) - 0.3;
      check(x, w);
    }
}

template <std::size_t... N>
void run_all(std::mt19937_64& rng, Worst& w, std::index_sequence<N...>) {
  (run<N + 1>(rng, w), ...);
}

}  // namespace

// Probed by check_packed.cmake: the kernels' call for six angles, out of line.
extern "C" __attribute__((noinline)) void gendyn_trig_probe(const double* q, double* s, double* c) {
  const auto sc = ur3::sin_cos({q[0], q[1], q[2], q[3], q[4], q[5]});
  for (int i = 0; i < 6; ++i) {
    s[i] = sc.s[i];
    c[i] = sc.c[i];
  }
}

int main() {
#if defined(__AVX512F__)
  if (!__builtin_cpu_supports("avx512f")) return std::puts("no AVX-512F on this CPU: skipped"), 77;
#elif defined(__AVX2__)
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) return std::puts("no AVX2/FMA on this CPU: skipped"), 77;
#endif
  if (ur3::kTrigLanes != GENDYN_EXPECT_LANES) {
    std::printf("kTrigLanes is %zu, expected %d\n", ur3::kTrigLanes, GENDYN_EXPECT_LANES);
    return 1;
  }
  std::mt19937_64 rng(20261224);
  Worst w;
  run_all(rng, w, std::make_index_sequence<17>{});
  run<32>(rng, w);  // AVX-512's loop over four whole vectors, and with a rest
  run<35>(rng, w);
  double q[6] = {0.1, -2.0, 3.0, 40.0, -0.7, 1e3}, s[6], c[6];
  gendyn_trig_probe(q, s, c);
  for (int i = 0; i < 6; ++i) w.ulp = std::max({w.ulp, ulps(s[i], std::sin(q[i])), ulps(c[i], std::cos(q[i]))});
  std::printf("%zu lanes: %d sines and cosines, worst %.2f ulp, worst absolute %.2e\n", ur3::kTrigLanes, w.cases, w.ulp, w.abs);
  return w.ulp <= 2.0 && w.abs <= 4.5e-16 ? 0 : 1;
}
