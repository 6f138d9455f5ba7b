// bench_derived: ns per call of the kernels beyond M, V, G, F (issue 6) for the final variant of
// report_rrr, puma3_simplified and ur3, each beside that model's inverse dynamics in the same run,
// and beside the obvious way to get the same result from the core kernels:
//   forward_dynamics            vs  mass_matrix + inverse_dynamics(q, qd, 0) + Cholesky solve
//   inverse_dynamics_derivatives vs central differences of inverse_dynamics (4n + 0 calls)
//   forward_dynamics_derivatives vs central differences of forward_dynamics (4n calls) and M⁻¹
//   inverse_kinematics (the closed-form kernel's candidates; ClosedFormIk::solve, which checks
//   each by forward kinematics and picks the nearest) vs damped least squares from a seed 0.05 rad
//   off in every joint (InverseKinematics::solve, the numerical fallback)
// The goal is forward dynamics at most 2x inverse dynamics on the UR3-class arm; the
// summary prints that ratio. Before timing, the fused and the assembled results are checked to
// agree (the program fails if they do not).

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "puma3_simplified_final.hpp"
#include "report_rrr_final.hpp"
#include "runtime/control/closed_form_ik.hpp"
#include "runtime/control/ik.hpp"
#include "runtime/math/cholesky.hpp"
#include "ur3_final.hpp"

namespace {

using gendyn_bench::add;
using gendyn_bench::fmt;
using gendyn_bench::ratio;

constexpr int kStates = 64;  // cycled through, so branch prediction cannot learn one state

template <class K>
struct States {
  static constexpr int n = K::kDof;
  std::vector<std::array<double, n>> q, qd, qdd, tau;
  std::vector<std::array<double, 16>> pose;  // the tool pose at q: the IK targets
  explicit States(std::uint64_t seed) {
    gendyn_bench::Random r(seed);
    for (int s = 0; s < kStates; ++s) {
      std::array<double, n> a{}, b{}, c{};
      for (int i = 0; i < n; ++i) {
        a[static_cast<std::size_t>(i)] = r.uniform(-2.5, 2.5);
        b[static_cast<std::size_t>(i)] = r.uniform(-1.5, 1.5);
        c[static_cast<std::size_t>(i)] = r.uniform(-3, 3);
      }
      q.push_back(a);
      qd.push_back(b);
      qdd.push_back(c);
      std::array<double, n> t{};
      K::inverse_dynamics(a.data(), b.data(), c.data(), t.data(), typename K::Params{});
      tau.push_back(t);
      std::array<double, 16 * K::kFrames> T{};
      K::transforms(a.data(), T.data(), typename K::Params{});
      std::array<double, 16> tool{};
      for (std::size_t i = 0; i < 16; ++i) tool[i] = T[16 * K::kToolFrame + i];
      pose.push_back(tool);
    }
  }
};

// q̈ from the core kernels: M, the bias τ(q, q̇, 0), and a Cholesky solve.
template <class K>
void assembled_forward(const double* q, const double* qd, const double* tau, double* qdd) noexcept {
  constexpr int n = K::kDof;
  std::array<double, n * n> M{};
  std::array<double, n> zero{}, bias{};
  const typename K::Params p{};
  K::mass_matrix(q, M.data(), p);
  K::inverse_dynamics(q, qd, zero.data(), bias.data(), p);
  for (int i = 0; i < n; ++i) qdd[i] = tau[i] - bias[static_cast<std::size_t>(i)];
  runtime::math::cholesky_solve<n>(M, qdd);
}

constexpr double kFdStep = 1e-6;

// ∂f/∂q and ∂f/∂q̇ (row-major) of f(q, q̇, x, out) by central differences: 4n calls of f.
template <int n, class F>
void central_differences(const F& f, const double* q, const double* qd, const double* x, double* dq, double* dqd) noexcept {
  std::array<double, n> y{}, fp{}, fm{};
  for (int j = 0; j < n; ++j) {
    for (int which = 0; which < 2; ++which) {
      const double* base = which == 0 ? q : qd;
      for (int i = 0; i < n; ++i) y[static_cast<std::size_t>(i)] = base[i];
      y[static_cast<std::size_t>(j)] += kFdStep;
      which == 0 ? f(y.data(), qd, x, fp.data()) : f(q, y.data(), x, fp.data());
      y[static_cast<std::size_t>(j)] -= 2 * kFdStep;
      which == 0 ? f(y.data(), qd, x, fm.data()) : f(q, y.data(), x, fm.data());
      double* out = which == 0 ? dq : dqd;
      for (int i = 0; i < n; ++i) out[i * n + j] = (fp[static_cast<std::size_t>(i)] - fm[static_cast<std::size_t>(i)]) / (2 * kFdStep);
    }
  }
}

template <class K>
void fd_id_derivatives(const double* q, const double* qd, const double* qdd, double* dq, double* dqd) noexcept {
  central_differences<K::kDof>([](const double* a, const double* b, const double* c, double* o) {
    K::inverse_dynamics(a, b, c, o, typename K::Params{});
  }, q, qd, qdd, dq, dqd);
}

template <class K>
void fd_fd_derivatives(const double* q, const double* qd, const double* tau, double* dq, double* dqd) noexcept {
  central_differences<K::kDof>([](const double* a, const double* b, const double* c, double* o) {
    K::forward_dynamics(a, b, c, o, typename K::Params{});
  }, q, qd, tau, dq, dqd);
}

const char* const kRows[] = {"inverse_dynamics",  "forward_dynamics",         "forward_assembled",
                             "jacobian",          "jacobian_tool",            "frame_jacobians",
                             "frame_jacobians_local", "jacobian_dot",         "coriolis",
                             "id_derivatives",    "id_derivatives_fd",        "fd_derivatives",
                             "fd_derivatives_fd", "regressor",                "regressor_passivity",
                             "ik_kernel",         "ik_closed_form",           "ik_dls"};

template <class K>
void register_model(const std::string& name, std::uint64_t seed) {
  constexpr int n = K::kDof;
  auto* s = new States<K>(seed);  // lives for the program
  // The fused and assembled results agree (else the comparison means nothing).
  {
    std::array<double, n> a{}, b{};
    double worst = 0;
    for (int k = 0; k < kStates; ++k) {
      K::forward_dynamics(s->q[k].data(), s->qd[k].data(), s->tau[k].data(), a.data(), typename K::Params{});
      assembled_forward<K>(s->q[k].data(), s->qd[k].data(), s->tau[k].data(), b.data());
      for (int i = 0; i < n; ++i) {
        worst = std::max(worst, std::abs(a[static_cast<std::size_t>(i)] - s->qdd[k][static_cast<std::size_t>(i)]));
        worst = std::max(worst, std::abs(b[static_cast<std::size_t>(i)] - s->qdd[k][static_cast<std::size_t>(i)]));
      }
    }
    if (!(worst < 1e-8)) {
      std::fprintf(stderr, "%s: forward dynamics disagree with inverse dynamics (%g)\n", name.c_str(), worst);
      std::exit(1);
    }
  }
  const typename K::Params p{};
  auto reg = [&](const char* row, auto body) {
    add(name + "/" + row, [s, body](benchmark::State& st) {
      int k = 0;
      for (auto _ : st) {
        body(*s, k);
        k = (k + 1) % kStates;
      }
      st.SetItemsProcessed(st.iterations());
    });
  };
  reg("inverse_dynamics", [p](States<K>& s, int k) {
    std::array<double, n> t;
    K::inverse_dynamics(s.q[k].data(), s.qd[k].data(), s.qdd[k].data(), t.data(), p);
    benchmark::DoNotOptimize(t);
  });
  reg("forward_dynamics", [p](States<K>& s, int k) {
    std::array<double, n> a;
    K::forward_dynamics(s.q[k].data(), s.qd[k].data(), s.tau[k].data(), a.data(), p);
    benchmark::DoNotOptimize(a);
  });
  reg("forward_assembled", [](States<K>& s, int k) {
    std::array<double, n> a;
    assembled_forward<K>(s.q[k].data(), s.qd[k].data(), s.tau[k].data(), a.data());
    benchmark::DoNotOptimize(a);
  });
  reg("jacobian", [p](States<K>& s, int k) {
    std::array<double, 6 * n> J;
    K::jacobian(s.q[k].data(), J.data(), p);
    benchmark::DoNotOptimize(J);
  });
  reg("jacobian_tool", [p](States<K>& s, int k) {
    std::array<double, 6 * n> J;
    K::jacobian_tool(s.q[k].data(), J.data(), p);
    benchmark::DoNotOptimize(J);
  });
  reg("frame_jacobians", [p](States<K>& s, int k) {
    std::array<double, 6 * n * K::kFrames> J;
    K::frame_jacobians(s.q[k].data(), J.data(), p);
    benchmark::DoNotOptimize(J);
  });
  reg("frame_jacobians_local", [p](States<K>& s, int k) {
    std::array<double, 6 * n * K::kFrames> J;
    K::frame_jacobians_local(s.q[k].data(), J.data(), p);
    benchmark::DoNotOptimize(J);
  });
  reg("jacobian_dot", [p](States<K>& s, int k) {
    std::array<double, 6 * n> Jd;
    std::array<double, 6> Jdqd;
    K::jacobian_dot(s.q[k].data(), s.qd[k].data(), Jd.data(), Jdqd.data(), p);
    benchmark::DoNotOptimize(Jd);
    benchmark::DoNotOptimize(Jdqd);
  });
  reg("coriolis", [p](States<K>& s, int k) {
    std::array<double, n * n> C;
    K::coriolis(s.q[k].data(), s.qd[k].data(), C.data(), p);
    benchmark::DoNotOptimize(C);
  });
  reg("id_derivatives", [p](States<K>& s, int k) {
    std::array<double, n * n> a, b;
    K::inverse_dynamics_derivatives(s.q[k].data(), s.qd[k].data(), s.qdd[k].data(), a.data(), b.data(), p);
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
  });
  reg("id_derivatives_fd", [](States<K>& s, int k) {
    std::array<double, n * n> a, b;
    fd_id_derivatives<K>(s.q[k].data(), s.qd[k].data(), s.qdd[k].data(), a.data(), b.data());
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
  });
  reg("fd_derivatives", [p](States<K>& s, int k) {
    std::array<double, n> qdd;
    std::array<double, n * n> a, b, mi;
    K::forward_dynamics_derivatives(s.q[k].data(), s.qd[k].data(), s.tau[k].data(), qdd.data(), a.data(), b.data(), mi.data(), p);
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    benchmark::DoNotOptimize(mi);
  });
  reg("fd_derivatives_fd", [](States<K>& s, int k) {
    std::array<double, n * n> a, b;
    fd_fd_derivatives<K>(s.q[k].data(), s.qd[k].data(), s.tau[k].data(), a.data(), b.data());
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
  });
  reg("regressor", [p](States<K>& s, int k) {
    std::array<double, n * K::kNumBaseParams> Y;
    K::regressor(s.q[k].data(), s.qd[k].data(), s.qdd[k].data(), Y.data(), p);
    benchmark::DoNotOptimize(Y);
  });
  reg("ik_kernel", [p](States<K>& s, int k) {
    std::array<double, K::kIkSolutions * n> sol;
    std::array<double, K::kIkSolutions> reach;
    K::inverse_kinematics(s.pose[k].data(), sol.data(), reach.data(), p);
    benchmark::DoNotOptimize(sol);
    benchmark::DoNotOptimize(reach);
  });
  auto target_of = [](const std::array<double, 16>& T) {
    runtime::control::IkTarget t;
    t.p = {T[3], T[7], T[11]};
    t.R = {T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]};
    return t;
  };
  auto* closed = new runtime::control::ClosedFormIk<K>();
  reg("ik_closed_form", [closed, target_of](States<K>& s, int k) {
    std::array<double, n> q = s.q[k];
    for (double& v : q) v += 0.05;
    benchmark::DoNotOptimize(closed->solve(target_of(s.pose[k]), q));
    benchmark::DoNotOptimize(q);
  });
  auto* dls = new runtime::control::InverseKinematics<K>();
  reg("ik_dls", [dls, target_of](States<K>& s, int k) {
    std::array<double, n> q = s.q[k];
    for (double& v : q) v += 0.05;
    benchmark::DoNotOptimize(dls->solve(target_of(s.pose[k]), q));
    benchmark::DoNotOptimize(q);
  });
  reg("regressor_passivity", [p](States<K>& s, int k) {
    std::array<double, n * K::kNumBaseParams> Y;
    K::regressor_passivity(s.q[k].data(), s.qd[k].data(), s.qd[k].data(), s.qdd[k].data(), Y.data(), p);
    benchmark::DoNotOptimize(Y);
  });
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  register_model<report_rrr_final::Kernels>("report_rrr", 1);
  register_model<puma3_simplified_final::Kernels>("puma3_simplified", 2);
  register_model<ur3_final::Kernels>("ur3", 3);
  gendyn_bench::CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  std::printf("\nsummary: ns per call (real time) and ratio to the same model's inverse_dynamics in this run\n");
  std::printf("%-22s %18s %18s %18s\n", "kernel", "report_rrr", "puma3_simplified", "ur3");
  for (const char* row : kRows) {
    std::printf("%-22s", row);
    for (const char* m : {"report_rrr", "puma3_simplified", "ur3"}) {
      const double v = reporter.ns(std::string(m) + "/" + row), id = reporter.ns(std::string(m) + "/inverse_dynamics");
      std::printf(" %9s (%5sx)", fmt(v).c_str(), fmt(ratio(v, id), "%.2f").c_str());
    }
    std::printf("\n");
  }
  const double fd = reporter.ns("ur3/forward_dynamics"), id = reporter.ns("ur3/inverse_dynamics");
  std::printf("\nur3 forward_dynamics / inverse_dynamics = %s (goal <= 2)\n", fmt(ratio(fd, id), "%.2f").c_str());
  return 0;
}
