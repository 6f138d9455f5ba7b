// UR3's batched kernels and its single-state kernels built together for one instruction set
// (tests/CMakeLists.txt: SSE2, AVX2, AVX-512): kLanes is that set's double width, and every batched
// kernel over n = 1 ... 67 states equals the single-state kernel state by state (the same
// statements; only the compiler's fused multiply-adds may differ). Exit 77: this CPU lacks the set.
// check_batch_packed.cmake then reads this program's code for packed arithmetic.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "support/batch_layout.hpp"
#include "ur3.hpp"

int main() {
#if GENDYN_EXPECT_LANES == 8
  if (!__builtin_cpu_supports("avx512f")) return std::puts("no AVX-512F on this CPU: skipped"), 77;
#elif GENDYN_EXPECT_LANES == 4
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) return std::puts("no AVX2/FMA on this CPU: skipped"), 77;
#endif
  if (ur3::batch::kLanes != GENDYN_EXPECT_LANES) {
    std::printf("batch::kLanes is %zu, expected %d\n", ur3::batch::kLanes, GENDYN_EXPECT_LANES);
    return 1;
  }
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  double worst = 0;
  for (int k = 0; k < ur3::kNumKernels; ++k) {
    const ur3::KernelInfo& one = ur3::kKernelTable[k];
    for (std::size_t n = 1; n <= 67; ++n) {
      const std::size_t rows = ur3::batch::padded(n);
      std::vector<std::vector<double>> in, out;
      std::vector<std::size_t> entries;
      for (int a = 0; a < one.num_args; ++a) {
        std::size_t e = 1;
        for (int d = 0; d < one.args[a].rank; ++d) e *= static_cast<std::size_t>(one.args[a].shape[d]);
        entries.push_back(e);
        std::vector<double> v(e * rows);
        for (double& x : v) x = u(rng);
        (one.args[a].output ? out : in).push_back(std::move(v));
      }
      std::vector<const double*> ip;
      std::vector<double*> op;
      for (auto& v : in) ip.push_back(v.data());
      for (auto& v : out) op.push_back(v.data());
      ur3::batch::kKernelTable[k].call(n, ip.data(), op.data(), ur3::Params{});
      for (std::size_t i = 0; i < n; ++i) {
        std::vector<std::vector<double>> si, so;
        for (int a = 0, ii = 0; a < one.num_args; ++a) {
          if (one.args[a].output) so.emplace_back(entries[static_cast<std::size_t>(a)]);
          else si.push_back(gendyn_test::state_of(in[static_cast<std::size_t>(ii++)], entries[static_cast<std::size_t>(a)], rows, i));
        }
        std::vector<const double*> sip;
        std::vector<double*> sop;
        for (auto& v : si) sip.push_back(v.data());
        for (auto& v : so) sop.push_back(v.data());
        one.call(sip.data(), sop.data(), ur3::Params{});
        const gendyn_test::BatchDifference d = gendyn_test::batch_difference(so, out, rows, i);
        worst = std::max(worst, d.error);
        if (!(d.error <= 1e-12)) {
          std::printf("batch::%s n %zu state %zu output %zu entry %zu: %.17g, single-state %.17g\n", one.name, n, i, d.output, d.entry,
                      out[d.output][d.entry * rows + i], so[d.output][d.entry]);
          return 1;
        }
      }
    }
  }
  std::printf("batch on %zu lanes: %d kernels, n = 1 ... 67, largest difference %.3g of the output's scale\n", ur3::batch::kLanes,
              ur3::kNumKernels, worst);
  return 0;
}
