// bench_placement_K (K = 0..7): Solo-12's and the humanoid's kernels and the numeric tree baseline,
// the same object code in every K, linked with filler functions of other sizes before and between
// the kernel libraries (placement_filler.cpp), so that it lands at eight different layouts. A large flat kernel is
// bound by the bytes of code the core fetches, and how fast they come depends on where they lie
// (bench/README.md: the humanoid's mass matrix 327 ns in one layout, 503 in another), so one
// program's figure is one layout's; bench/placement.sh runs the eight and gives each kernel's median,
// fastest and slowest. Each figure: 256 random states (unit quaternions) in turn, the fastest of
// 5 rounds of 15 x 2048 calls after 0.3 s of warm-up, ns per call; the numeric baseline likewise.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include "gendyn/model/load.hpp"
#include "floating_models.hpp"
#include "rne_tree.hpp"

namespace {

constexpr int kStates = 256;

template <int Nq, int Nv>
struct States {
  std::vector<double> q = std::vector<double>(kStates * Nq), qd = std::vector<double>(kStates * Nv),
                      qdd = std::vector<double>(kStates * Nv), out = std::vector<double>(Nv * Nv);
  States() {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int s = 0; s < kStates; ++s) {
      double* x = &q[static_cast<std::size_t>(s * Nq)];
      for (int i = 0; i < Nq; ++i) x[i] = u(rng);
      const double n = std::sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]);
      for (int i = 3; i < 7; ++i) x[i] /= n;
      for (int i = 0; i < Nv; ++i) qd[static_cast<std::size_t>(s * Nv + i)] = u(rng), qdd[static_cast<std::size_t>(s * Nv + i)] = u(rng);
    }
  }
};

// The fastest of `rounds` rounds of 15 x 8 x kStates calls of call(state), ns per call.
template <class F>
double fastest(F call, int rounds = 5) {
  double best = 1e300;
  for (int r = 0; r < rounds * 15; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int it = 0; it < 8; ++it)
      for (int s = 0; s < kStates; ++s) {
        call(s);
        asm volatile("" ::: "memory");
      }
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count() / (8 * kStates));
  }
  return best;
}

template <class Kernels>
void run() {
  constexpr int Nq = Kernels::kNq, Nv = Kernels::kNv;
  static States<Nq, Nv> st;
  const auto num = std::make_unique<gendyn_bench::NumericTree>(gendyn::model::load_model(Kernels::kYaml));
  auto q = [](int s) { return &st.q[static_cast<std::size_t>(s * Nq)]; };
  auto qd = [](int s) { return &st.qd[static_cast<std::size_t>(s * Nv)]; };
  auto qdd = [](int s) { return &st.qdd[static_cast<std::size_t>(s * Nv)]; };
  double* out = st.out.data();
  const auto w0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - w0 < std::chrono::milliseconds(300)) fastest([&](int s) { Kernels::forward_dynamics(q(s), qd(s), qdd(s), out); }, 1);
  const double g[4] = {fastest([&](int s) { Kernels::inverse_dynamics(q(s), qd(s), qdd(s), out); }),
                       fastest([&](int s) { Kernels::mass_matrix(q(s), out); }),
                       fastest([&](int s) { Kernels::bias(q(s), qd(s), out); }),
                       fastest([&](int s) { Kernels::forward_dynamics(q(s), qd(s), qdd(s), out); })};
  const double n[4] = {fastest([&](int s) { num->inverse_dynamics(q(s), qd(s), qdd(s), out); }),
                       fastest([&](int s) { num->mass_matrix(q(s), out); }),
                       fastest([&](int s) { num->bias(q(s), qd(s), out); }),
                       fastest([&](int s) { num->forward_dynamics(q(s), qd(s), qdd(s), out); })};
  const char* ops[4] = {"inverse_dynamics", "mass_matrix", "bias", "forward_dynamics"};
  for (int k = 0; k < 4; ++k) std::printf("%s %s %.1f %.1f\n", Kernels::kName, ops[k], g[k], n[k]);
}


}  // namespace

// The fillers (placement_filler.cpp), referred to so that the linker takes each where it stands.
extern "C" void gendyn_placement_filler_a() noexcept;
extern "C" void gendyn_placement_filler_b() noexcept;
extern "C" void gendyn_placement_filler_c() noexcept;

int main() {
  void (*volatile fillers[])() noexcept = {gendyn_placement_filler_a, gendyn_placement_filler_b, gendyn_placement_filler_c};
  (void)fillers;
  std::printf("# model operation gendyn_ns numeric_ns\n");
  run<gendyn_bench::Solo12>();
  run<gendyn_bench::Humanoid>();
}
