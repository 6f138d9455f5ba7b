#pragma once
// Solo-12 and the humanoid's generated kernels behind one type each, so that bench_floating and
// bench_placement can be templates over them. The including target defines
// GENDYN_BENCH_{SOLO12,HUMANOID}_{URDF,YAML}.

#include "humanoid_final.hpp"
#include "solo12_final.hpp"

namespace gendyn_bench {

// One model: its generated namespace behind a type, so that Bench can be a template over it.
#define GENDYN_BENCH_FLOATING_MODEL(TYPE, NS, NAME, URDF, YAML)                              \
  struct TYPE {                                                                              \
    static constexpr const char* kName = NAME;                                               \
    static constexpr const char* kUrdf = URDF;                                               \
    static constexpr const char* kYaml = YAML;                                               \
    static constexpr int kNq = NS::kNq, kNv = NS::kDof;                                      \
    static constexpr const auto& kJointNames = NS::kJointNames;                              \
    static void inverse_dynamics(const double* q, const double* qd, const double* qdd,       \
                                 double* tau) noexcept {                                     \
      NS::inverse_dynamics(q, qd, qdd, tau);                                                 \
    }                                                                                        \
    static void mass_matrix(const double* q, double* M) noexcept { NS::mass_matrix(q, M); }  \
    static void bias(const double* q, const double* qd, double* h) noexcept { NS::bias(q, qd, h); } \
    static void forward_dynamics(const double* q, const double* qd, const double* tau,       \
                                 double* qdd) noexcept {                                     \
      NS::forward_dynamics(q, qd, tau, qdd);                                                 \
    }                                                                                        \
  }
GENDYN_BENCH_FLOATING_MODEL(Solo12, solo12_final, "solo12", GENDYN_BENCH_SOLO12_URDF, GENDYN_BENCH_SOLO12_YAML);
GENDYN_BENCH_FLOATING_MODEL(Humanoid, humanoid_final, "humanoid", GENDYN_BENCH_HUMANOID_URDF, GENDYN_BENCH_HUMANOID_YAML);
#undef GENDYN_BENCH_FLOATING_MODEL

}  // namespace gendyn_bench
