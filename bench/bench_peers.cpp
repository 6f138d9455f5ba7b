// bench_peers: gendyn's final kernels against peer libraries, all timed in one run, on the
// UR3-class arm (models/ur3.yaml, 6 DOF) and on its first three joints (bench/ur3_3dof.yaml):
//   gendyn   generated ur3_final / ur3_3dof_final kernels; forward dynamics =
//            runtime::plant::ForwardDynamics (generated `dynamics` + fixed-size Cholesky)
//   kdl      orocos KDL (Debian liborocos-kdl 1.5.1): ChainIdSolver_RNE, ChainDynParam,
//            ChainFdSolver_RNE, chain from tests/support/kdl_chain.hpp (peers_kdl.cpp)
//   mujoco   MuJoCo (Debian libmujoco 2.2.2) on gendyn's MJCF export (peers_mujoco.cpp)
//   rne      the project's numeric recursive Newton-Euler (rne.cpp), inverse dynamics only
// Operations: inverse_dynamics, mass_matrix, gravity, forward_dynamics. 256 random states per
// model are made before timing (fixed seed), every iteration takes the next one. The forward
// dynamics torques are the generated inverse dynamics of the same states, so every peer's q̈ must
// come back to the drawn q̈. Before timing all outputs are compared with gendyn's (relative
// difference <= 1e-9, else exit status 1). The summary gives ns per call and ratios to gendyn.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "gendyn/model/load.hpp"
#include "peers_glue.hpp"
#include "rne.hpp"
#include "runtime/plant/forward_dynamics.hpp"

#include "ur3_3dof_final.hpp"
#include "ur3_3dof_final_dynamics.hpp"
#include "ur3_3dof_final_inverse_dynamics.hpp"
#include "ur3_final.hpp"
#include "ur3_final_dynamics.hpp"
#include "ur3_final_inverse_dynamics.hpp"

namespace gendyn_bench {
namespace {

constexpr std::size_t kStates = 256;  // power of two: cycled with a mask
constexpr std::uint64_t kSeed = 0x7065657273ull;
constexpr double kAgreement = 1e-9;

constexpr PeerOp kOps[] = {PeerOp::kInverseDynamics, PeerOp::kMassMatrix, PeerOp::kGravity, PeerOp::kForwardDynamics};
const char* op_name(PeerOp op) {
  switch (op) {
    case PeerOp::kInverseDynamics: return "inverse_dynamics";
    case PeerOp::kMassMatrix: return "mass_matrix";
    case PeerOp::kGravity: return "gravity";
    case PeerOp::kForwardDynamics: return "forward_dynamics";
  }
  return "?";
}
constexpr const char* kImpls[] = {"gendyn", "kdl", "mujoco", "rne"};

std::string bench_name(const std::string& model, PeerOp op, const char* impl) {
  return std::string("peer/") + model + "/" + op_name(op) + "/" + impl;
}

// Revolute joints only (both models): q in [-pi, pi], qd in [-2, 2], qdd in [-5, 5]; tau is
// filled in later from the generated inverse dynamics.
struct States {
  int dof = 0;
  std::vector<double> q, qd, qdd, tau;
  PeerStates view() const { return {kStates, q.data(), qd.data(), qdd.data(), tau.data()}; }
};

template <class K>
States make_states(std::uint64_t seed) {
  constexpr int n = K::kDof;
  Random rng(seed);
  States s;
  s.dof = n;
  for (std::size_t k = 0; k < kStates; ++k)
    for (int j = 0; j < n; ++j) {
      s.q.push_back(rng.uniform(-std::numbers::pi, std::numbers::pi));
      s.qd.push_back(rng.uniform(-2.0, 2.0));
      s.qdd.push_back(rng.uniform(-5.0, 5.0));
    }
  s.tau.resize(s.q.size());
  const typename K::Params p{};
  for (std::size_t k = 0; k < kStates; ++k)
    K::inverse_dynamics(&s.q[k * n], &s.qd[k * n], &s.qdd[k * n], &s.tau[k * n], p);
  return s;
}

// gendyn, one operation at state i (output into out). Forward dynamics is the generated
// forward_dynamics kernel (M and the bias factored in the kernel, or the articulated-body
// algorithm, whichever is cheaper); a model without one goes through the runtime's preallocated
// helper: generated `dynamics` (M, V, G, F) + in-place fixed-size Cholesky.
template <class K>
struct Gendyn {
  static constexpr int n = K::kDof;
  typename K::Params p{};
  runtime::plant::ForwardDynamics<K> fd;

  template <PeerOp op>
  bool run(const States& s, std::size_t i, double* out) noexcept {
    const double* q = &s.q[i * n];
    if constexpr (op == PeerOp::kInverseDynamics) K::inverse_dynamics(q, &s.qd[i * n], &s.qdd[i * n], out, p);
    if constexpr (op == PeerOp::kMassMatrix) K::mass_matrix(q, out, p);
    if constexpr (op == PeerOp::kGravity) K::gravity(q, out, p);
    if constexpr (op == PeerOp::kForwardDynamics) {
      if constexpr (K::kHasForwardDynamics) K::forward_dynamics(q, &s.qd[i * n], &s.tau[i * n], out, p);
      else return fd(q, &s.qd[i * n], &s.tau[i * n], p, out);
    }
    return true;
  }
  bool run(PeerOp op, const States& s, std::size_t i, double* out) noexcept {
    switch (op) {
      case PeerOp::kInverseDynamics: return run<PeerOp::kInverseDynamics>(s, i, out);
      case PeerOp::kMassMatrix: return run<PeerOp::kMassMatrix>(s, i, out);
      case PeerOp::kGravity: return run<PeerOp::kGravity>(s, i, out);
      case PeerOp::kForwardDynamics: return run<PeerOp::kForwardDynamics>(s, i, out);
    }
    return false;
  }
};

// A peer (KdlPeer or MujocoPeer), one operation at state i; its result stays inside the peer.
template <class P>
int run_peer(P& peer, PeerOp op, std::size_t i) {
  switch (op) {
    case PeerOp::kInverseDynamics: return peer.inverse_dynamics(i);
    case PeerOp::kMassMatrix: return peer.mass_matrix(i);
    case PeerOp::kGravity: return peer.gravity(i);
    case PeerOp::kForwardDynamics: return peer.forward_dynamics(i);
  }
  return -1;
}

// |a - b| relative to max(1, |b|), largest over n entries.
double max_rel_diff(const double* a, const double* b, std::size_t n) {
  double m = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double d = std::abs(a[k] - b[k]) / std::max(1.0, std::abs(b[k]));
    m = std::max(m, std::isnan(d) ? INFINITY : d);
  }
  return m;
}

// Everything for one model: its states, gendyn, the two peers and the numeric RNE.
template <class K>
struct ModelBench {
  static constexpr int n = K::kDof;
  std::string name;
  States s;
  Gendyn<K> gendyn;
  std::unique_ptr<KdlPeer> kdl;
  std::unique_ptr<MujocoPeer> mujoco;
  std::unique_ptr<NumericRne<n>> rne;

  ModelBench(std::string model_name, const gendyn::model::RobotModel& model, std::uint64_t seed)
      : name(std::move(model_name)), s(make_states<K>(seed)) {
    kdl = std::make_unique<KdlPeer>(model, s.view());
    mujoco = std::make_unique<MujocoPeer>(model, s.view());
    rne = std::make_unique<NumericRne<n>>(model);
  }

  // Every output of every implementation against gendyn's at every state; forward dynamics also
  // against the drawn qdd. Prints one line per (operation, implementation); false if any is off.
  bool check() {
    bool ok = true;
    constexpr std::size_t kMax = n * n;
    for (PeerOp op : kOps) {
      const std::size_t len = op == PeerOp::kMassMatrix ? kMax : n;
      double worst_kdl = 0, worst_mj = 0, worst_rne = 0, worst_gendyn_fd = 0;
      int status = 0, rows = 0;
      for (std::size_t i = 0; i < kStates; ++i) {
        double ref[kMax], out[kMax];
        if (!gendyn.run(op, s, i, ref)) status |= 1;
        if (op == PeerOp::kForwardDynamics) worst_gendyn_fd = std::max(worst_gendyn_fd, max_rel_diff(ref, &s.qdd[i * n], n));
        if (run_peer(*kdl, op, i) != 0) status |= 2;
        kdl->result(op, out);
        worst_kdl = std::max(worst_kdl, max_rel_diff(out, ref, len));
        run_peer(*mujoco, op, i);
        rows = std::max(rows, mujoco->constraint_rows());
        mujoco->result(op, out);
        worst_mj = std::max(worst_mj, max_rel_diff(out, ref, len));
        if (op == PeerOp::kInverseDynamics) {
          rne->inverse_dynamics(&s.q[i * n], &s.qd[i * n], &s.qdd[i * n], out);
          worst_rne = std::max(worst_rne, max_rel_diff(out, ref, len));
        }
      }
      std::printf("  %-9s %-17s kdl %.2e  mujoco %.2e", name.c_str(), op_name(op), worst_kdl, worst_mj);
      if (op == PeerOp::kInverseDynamics) std::printf("  rne %.2e", worst_rne);
      if (op == PeerOp::kForwardDynamics) std::printf("  gendyn vs drawn qdd %.2e", worst_gendyn_fd);
      std::printf("\n");
      if (status & 1) std::printf("    gendyn: mass matrix not positive definite\n");
      if (status & 2) std::printf("    kdl: a solver returned an error\n");
      if (rows) std::printf("    mujoco: %d active constraint rows\n", rows);
      ok = ok && status == 0 && rows == 0 && worst_kdl <= kAgreement && worst_mj <= kAgreement &&
           worst_rne <= kAgreement && worst_gendyn_fd <= kAgreement;
    }
    return ok;
  }

  template <PeerOp op>
  void add_gendyn() {
    Gendyn<K>* g = &gendyn;
    const States* sp = &s;
    add(bench_name(name, op, "gendyn"), [g, sp](benchmark::State& st) {
      double buf[n * n] = {};
      double* out = buf;
      std::size_t i = 0;
      for (auto _ : st) {
        benchmark::DoNotOptimize(g->template run<op>(*sp, i, out));
        benchmark::DoNotOptimize(out);
        benchmark::ClobberMemory();
        i = (i + 1) & (kStates - 1);
      }
      st.SetItemsProcessed(st.iterations());
    });
  }

  template <class P>
  static void add_peer(const std::string& bname, P* peer, PeerOp op) {
    add(bname, [peer, op](benchmark::State& st) {
      std::size_t i = 0;
      for (auto _ : st) {
        benchmark::DoNotOptimize(run_peer(*peer, op, i));
        benchmark::ClobberMemory();
        i = (i + 1) & (kStates - 1);
      }
      st.SetItemsProcessed(st.iterations());
    });
  }

  // Registration interleaved by operation, so that compared figures are measured close together.
  void register_all() {
    for (PeerOp op : kOps) {
      switch (op) {
        case PeerOp::kInverseDynamics: add_gendyn<PeerOp::kInverseDynamics>(); break;
        case PeerOp::kMassMatrix: add_gendyn<PeerOp::kMassMatrix>(); break;
        case PeerOp::kGravity: add_gendyn<PeerOp::kGravity>(); break;
        case PeerOp::kForwardDynamics: add_gendyn<PeerOp::kForwardDynamics>(); break;
      }
      add_peer(bench_name(name, op, "kdl"), kdl.get(), op);
      add_peer(bench_name(name, op, "mujoco"), mujoco.get(), op);
      if (op == PeerOp::kInverseDynamics) {
        const NumericRne<n>* r = rne.get();
        const States* sp = &s;
        add(bench_name(name, op, "rne"), [r, sp](benchmark::State& st) {
          double tau[n];
          double* o = tau;
          std::size_t i = 0;
          for (auto _ : st) {
            r->inverse_dynamics(&sp->q[i * n], &sp->qd[i * n], &sp->qdd[i * n], o);
            benchmark::DoNotOptimize(o);
            benchmark::ClobberMemory();
            i = (i + 1) & (kStates - 1);
          }
          st.SetItemsProcessed(st.iterations());
        });
      }
    }
  }
};

}  // namespace
}  // namespace gendyn_bench

int main(int argc, char** argv) {
  using namespace gendyn_bench;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  std::unique_ptr<ModelBench<ur3_final::Kernels>> ur3;
  std::unique_ptr<ModelBench<ur3_3dof_final::Kernels>> ur3_3dof;
  try {
    ur3 = std::make_unique<ModelBench<ur3_final::Kernels>>(
        "ur3", gendyn::model::load_model(GENDYN_BENCH_UR3_YAML), kSeed);
    ur3_3dof = std::make_unique<ModelBench<ur3_3dof_final::Kernels>>(
        "ur3_3dof", gendyn::model::load_model(GENDYN_BENCH_UR3_3DOF_YAML), kSeed + 1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_peers: cannot set up the peers: %s\n", e.what());
    return 1;
  }

  std::printf("peers: KDL %s and MuJoCo %s (Debian packages, built for SSE2 only); gendyn and rne built "
#if defined(__AVX2__)
              "with AVX2 enabled (GENDYN_BENCH_NATIVE)"
#else
              "for baseline x86-64 (SSE2)"
#endif
              "\n",
              KdlPeer::version().c_str(), MujocoPeer::version().c_str());
  std::printf("agreement over %zu random states (max |x - x_gendyn| / max(1, |x_gendyn|)):\n", kStates);
  const bool ok = ur3->check() & ur3_3dof->check();
  if (!ok) {
    std::fprintf(stderr, "bench_peers: a peer disagrees with gendyn beyond %.0e\n", kAgreement);
    return 1;
  }
  std::printf("\n");

  ur3->register_all();
  ur3_3dof->register_all();

  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  std::printf("\nsummary: ns per call (real time), ratios = peer / gendyn (how many times gendyn is faster)\n");
  std::printf("KDL %s and MuJoCo %s are Debian's SSE2-only builds\n", KdlPeer::version().c_str(),
              MujocoPeer::version().c_str());
  std::printf("%-9s %-17s %9s %9s %9s %9s %10s %10s %10s\n", "model", "operation", "gendyn", "kdl", "mujoco", "rne",
              "kdl/gen", "mujoco/gen", "rne/gen");
  for (const char* model : {"ur3", "ur3_3dof"}) {
    for (PeerOp op : kOps) {
      double t[4];
      for (int k = 0; k < 4; ++k) t[k] = reporter.ns(bench_name(model, op, kImpls[k]));
      if (std::isnan(t[0]) && std::isnan(t[1]) && std::isnan(t[2]) && std::isnan(t[3])) continue;
      std::printf("%-9s %-17s %9s %9s %9s %9s %10s %10s %10s\n", model, op_name(op), fmt(t[0]).c_str(),
                  fmt(t[1]).c_str(), fmt(t[2]).c_str(), fmt(t[3]).c_str(), fmt(ratio(t[1], t[0]), "%.1f").c_str(),
                  fmt(ratio(t[2], t[0]), "%.1f").c_str(), fmt(ratio(t[3], t[0]), "%.2f").c_str());
    }
  }
  std::printf("\ngoal (reported, not asserted): inverse dynamics >= 10x faster than KDL and than MuJoCo\n");
  for (const char* model : {"ur3", "ur3_3dof"}) {
    const double g = reporter.ns(bench_name(model, PeerOp::kInverseDynamics, "gendyn"));
    for (const char* peer : {"kdl", "mujoco"}) {
      const double r = ratio(reporter.ns(bench_name(model, PeerOp::kInverseDynamics, peer)), g);
      if (std::isnan(r)) continue;
      std::printf("  %-9s vs %-7s %6.1fx  %s\n", model, peer, r, r >= 10 ? "met" : "not met");
    }
  }
  return 0;
}
