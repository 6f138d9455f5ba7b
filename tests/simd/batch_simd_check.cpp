// UR3's batched kernels and its single-state kernels built together for one instruction set
// (tests/CMakeLists.txt: SSE2, AVX2, AVX-512): kLanes is that set's double width, and every batched
// kernel over n = 1 ... 67 states equals the single-state kernel state by state (the same
// statements; only the compiler's fused multiply-adds may differ). Exit 77: this CPU lacks the set.
// check_batch_packed.cmake then reads this program's code for packed arithmetic.
// With GENDYN_FLOAT, the same for UR3's float kernels (ur3_f, --precision float): twice the lanes,
// 1e-5 of the output's scale, and the vector sin_cos() within 2 ulp of the exact values below 512.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

#include "support/batch_layout.hpp"
#ifdef GENDYN_FLOAT
#include "ur3_f.hpp"
namespace model = ur3_f;
using Real = float;
constexpr double kTolerance = 1e-5;
#else
#include "ur3.hpp"
namespace model = ur3;
using Real = double;
constexpr double kTolerance = 1e-12;
#endif

namespace {

// The vector sin_cos() of 13 angles (three vectors and a rest at AVX-512's width) against the
// exact values: the largest error in ulp.
double float_trig_ulps() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-511.0f, 511.0f);
  double worst = 0;
  for (int rep = 0; rep < 20000; ++rep) {
    Real x[13];
    for (Real& v : x) v = u(rng);
    const auto r = model::sin_cos(x);
    for (int i = 0; i < 13; ++i)
      for (const auto& [got, want] : {std::pair<double, double>{r.s[i], std::sin(static_cast<double>(x[i]))},
                                      std::pair<double, double>{r.c[i], std::cos(static_cast<double>(x[i]))}}) {
        const double step = std::ldexp(1.0, std::ilogb(static_cast<float>(want)) - (sizeof(Real) == 4 ? 23 : 52));
        worst = std::max(worst, std::fabs(got - want) / step);
      }
  }
  return worst;
}

}  // namespace

int main() {
#if GENDYN_EXPECT_LANES == 8
  if (!__builtin_cpu_supports("avx512f")) return std::puts("no AVX-512F on this CPU: skipped"), 77;
#elif GENDYN_EXPECT_LANES == 4
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) return std::puts("no AVX2/FMA on this CPU: skipped"), 77;
#endif
  constexpr std::size_t kExpected = GENDYN_EXPECT_LANES * (sizeof(Real) == 4 ? 2 : 1);  // the set's double width
  if (model::batch::kLanes != kExpected) {
    std::printf("batch::kLanes is %zu, expected %zu\n", model::batch::kLanes, kExpected);
    return 1;
  }
  if (sizeof(Real) == 4) {
    const double ulps = float_trig_ulps();
    std::printf("float sin_cos on vectors of %zu: largest error %.3f ulp\n", model::kTrigLanes, ulps);
    if (!(ulps <= 2.0)) return 1;
  }
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  double worst = 0;
  for (int k = 0; k < model::kNumKernels; ++k) {
    const model::KernelInfo& one = model::kKernelTable[k];
    for (std::size_t n = 1; n <= 67; ++n) {
      const std::size_t rows = model::batch::padded(n);
      std::vector<std::vector<Real>> in, out;
      std::vector<std::size_t> entries;
      for (int a = 0; a < one.num_args; ++a) {
        std::size_t e = 1;
        for (int d = 0; d < one.args[a].rank; ++d) e *= static_cast<std::size_t>(one.args[a].shape[d]);
        entries.push_back(e);
        std::vector<Real> v(e * rows);
        for (Real& x : v) x = static_cast<Real>(u(rng));
        (one.args[a].output ? out : in).push_back(std::move(v));
      }
      std::vector<const Real*> ip;
      std::vector<Real*> op;
      for (auto& v : in) ip.push_back(v.data());
      for (auto& v : out) op.push_back(v.data());
      model::batch::kKernelTable[k].call(n, ip.data(), op.data(), model::Params{});
      std::vector<std::vector<double>> batch;  // the outputs in double, for batch_difference
      for (const auto& v : out) batch.emplace_back(v.begin(), v.end());
      for (std::size_t i = 0; i < n; ++i) {
        std::vector<std::vector<Real>> si, so;
        for (int a = 0, ii = 0; a < one.num_args; ++a) {
          if (one.args[a].output) {
            so.emplace_back(entries[static_cast<std::size_t>(a)]);
            continue;
          }
          const std::vector<Real>& all = in[static_cast<std::size_t>(ii++)];
          si.emplace_back(entries[static_cast<std::size_t>(a)]);
          for (std::size_t e = 0; e < si.back().size(); ++e) si.back()[e] = all[e * rows + i];
        }
        std::vector<const Real*> sip;
        std::vector<Real*> sop;
        for (auto& v : si) sip.push_back(v.data());
        for (auto& v : so) sop.push_back(v.data());
        one.call(sip.data(), sop.data(), model::Params{});
        std::vector<std::vector<double>> single;
        for (const auto& v : so) single.emplace_back(v.begin(), v.end());
        const gendyn_test::BatchDifference d = gendyn_test::batch_difference(single, batch, rows, i);
        worst = std::max(worst, d.error);
        if (!(d.error <= kTolerance)) {
          std::printf("batch::%s n %zu state %zu output %zu entry %zu: %.17g, single-state %.17g\n", one.name, n, i, d.output, d.entry,
                      batch[d.output][d.entry * rows + i], single[d.output][d.entry]);
          return 1;
        }
      }
    }
  }
  std::printf("batch on %zu lanes: %d kernels, n = 1 ... 67, largest difference %.3g of the output's scale\n", model::batch::kLanes,
              model::kNumKernels, worst);
  return 0;
}
