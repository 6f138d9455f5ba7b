// The simplified-PUMA report's adaptive controllers on the simulated arm (RK4, 1 kHz): adaptive
// passivity-based control (Slotine–Li) and adaptive inverse dynamics (adaptive computed torque),
// each started from a base-parameter estimate of half the true β and run 20 s on a persistently
// exciting multi-sine, against the same law with that estimate frozen.
// Writes errors.csv (scripts/plot_examples.py plots it): max joint error, and the torque prediction
// error max_i |Y(q_d, q̇_d, q̈_d)(β̂ − β)|_i of the estimate on the desired path.
//
//   adaptive_controllers [OUTPUT_DIR]
// Exit status 0 only if every outcome check (printed) passes.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "puma3_simplified.hpp"
#include "runtime/control/adaptive.hpp"
#include "runtime/plant/sim_plant.hpp"

namespace {

using Model = puma3_simplified::Kernels;
constexpr int kDof = Model::kDof;
constexpr int kP = Model::kNumBaseParams;
constexpr std::size_t kN = static_cast<std::size_t>(kDof);
constexpr std::size_t kPs = static_cast<std::size_t>(kP);
using Vec = std::array<double, kN>;
using Beta = std::array<double, kPs>;
using runtime::control::Desired;
constexpr double kDt = 1e-3, kDuration = 20.0;
constexpr int kSteps = 20000;

using Trace = std::vector<double>;

// Two sines per joint at incommensurate frequencies: excites all 16 base parameters.
Desired<kDof> multisine(double t) {
  static constexpr double c[3] = {0.2, 0.6, -0.8}, a1[3] = {0.8, 0.5, 0.6}, w1[3] = {1.1, 1.7, 2.3};
  static constexpr double a2[3] = {0.3, 0.3, 0.4}, w2[3] = {3.1, 2.9, 4.3};
  Desired<kDof> d;
  for (std::size_t i = 0; i < kN; ++i) {
    d.q[i] = c[i] + a1[i] * std::sin(w1[i] * t) + a2[i] * std::sin(w2[i] * t);
    d.qd[i] = a1[i] * w1[i] * std::cos(w1[i] * t) + a2[i] * w2[i] * std::cos(w2[i] * t);
    d.qdd[i] = -a1[i] * w1[i] * w1[i] * std::sin(w1[i] * t) - a2[i] * w2[i] * w2[i] * std::sin(w2[i] * t);
  }
  return d;
}

struct Run {
  Trace err, pred;  // max joint error (rad), torque prediction error (N·m)
  double beta_dev = 0;  // max_i,t |β̂_i − β_i|
  bool ok = true;
};

template <class Ctl>
Run run(Ctl& ctl, const Beta& beta) {
  runtime::plant::SimulatedPlant<Model> arm(runtime::plant::Integrator::kRk4);
  const auto d0 = multisine(0);
  arm.reset({d0.q[0] + 0.1, d0.q[1] - 0.1, d0.q[2] + 0.1}, d0.qd);
  Run r;
  r.err.assign(kSteps, NAN);
  r.pred.assign(kSteps, NAN);
  std::array<double, kN * kPs> Y{};
  for (int k = 0; k < kSteps; ++k) {
    const auto u = static_cast<std::size_t>(k);
    const auto d = multisine(k * kDt);
    double e = 0, p = 0;
    for (std::size_t i = 0; i < kN; ++i) e = std::max(e, std::abs(d.q[i] - arm.q()[i]));
    Model::regressor(d.q.data(), d.qd.data(), d.qdd.data(), Y.data(), {});
    const Beta& b = ctl.estimate();
    for (std::size_t i = 0; i < kN; ++i) {
      double s = 0;
      for (std::size_t j = 0; j < kPs; ++j) s += Y[i * kPs + j] * (b[j] - beta[j]);
      p = std::max(p, std::abs(s));
    }
    for (std::size_t j = 0; j < kPs; ++j) r.beta_dev = std::max(r.beta_dev, std::abs(b[j] - beta[j]));
    r.err[u] = e;
    r.pred[u] = p;
    if (!arm.step(ctl.torque(arm.q(), arm.qd(), d), kDt)) {
      r.ok = false;
      break;
    }
  }
  return r;
}

// Max over [from, to) seconds.
double window_max(const Trace& v, double from, double to) {
  double m = 0;
  for (std::size_t k = static_cast<std::size_t>(from / kDt); k < std::min(v.size(), static_cast<std::size_t>(to / kDt)); ++k)
    m = std::isfinite(v[k]) ? std::max(m, v[k]) : INFINITY;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : "adaptive_controllers";
  std::filesystem::create_directories(dir);
  using namespace runtime::control;
  bool ok = true;
  auto check = [&](bool pass, const char* what) {
    std::printf("  %s: %s\n", pass ? "ok  " : "FAIL", what);
    ok = ok && pass;
  };

  Beta beta{}, b0{};
  for (std::size_t j = 0; j < kPs; ++j) {
    beta[j] = puma3_simplified::kBaseParamDefaults[j];
    b0[j] = 0.5 * beta[j];
  }

  // Adaptive passivity: Λ = 10, K = 40, Γ = 5 I, no projection.
  const auto pg = passivity_gains<kDof>(10.0, 40.0);
  AdaptivePassivity<Model> ap(pg, adaptation<kP>(5.0), b0, kDt), ap_frozen(pg, adaptation<kP>(0.0), b0, kDt);
  const Run a_pb = run(ap, beta), f_pb = run(ap_frozen, beta);

  // Adaptive inverse dynamics: Kp = 100, Kv = 20, y = q̃̇ + 5 q̃, Γ = 5 I, β̂ boxed to β̂₀ ± (2|β̂₀| + 0.3).
  const auto ig = critically_damped<kDof>(10.0);
  const Vec c{5.0, 5.0, 5.0};
  auto id_adapt = [&](double gamma) {
    auto a = adaptation<kP>(gamma);
    Beta rad{};
    for (std::size_t j = 0; j < kPs; ++j) rad[j] = 2 * std::abs(b0[j]) + 0.3;
    set_box<kP>(a, b0, rad);
    return a;
  };
  AdaptiveInverseDynamics<Model> aid(ig, c, id_adapt(5.0), b0, kDt), aid_frozen(ig, c, id_adapt(0.0), b0, kDt);
  const Run a_id = run(aid, beta), f_id = run(aid_frozen, beta);

  const double end = kDuration, last = kDuration - 1.0;
  std::printf("adaptive passivity: error first s %.3e, last s %.3e rad (frozen %.3e); tau prediction %.3e -> %.3e N m "
              "(frozen %.3e); max |beta_hat - beta| %.3f\n",
              window_max(a_pb.err, 0, 1), window_max(a_pb.err, last, end), window_max(f_pb.err, last, end), window_max(a_pb.pred, 0, 1),
              window_max(a_pb.pred, last, end), window_max(f_pb.pred, last, end), a_pb.beta_dev);
  std::printf("adaptive inverse dynamics: error first s %.3e, last s %.3e rad (frozen %.3e); tau prediction %.3e -> %.3e N m "
              "(frozen %.3e); max |beta_hat - beta| %.3f; skipped updates %ld\n",
              window_max(a_id.err, 0, 1), window_max(a_id.err, last, end), window_max(f_id.err, last, end), window_max(a_id.pred, 0, 1),
              window_max(a_id.pred, last, end), window_max(f_id.pred, last, end), a_id.beta_dev, aid.skipped_updates());
  check(a_pb.ok && f_pb.ok && a_id.ok && f_id.ok, "all runs finite");
  check(window_max(a_pb.err, last, end) < 0.05 * window_max(f_pb.err, last, end), "adaptive passivity: final error < 5% of frozen");
  // Against the frozen estimate's: the first second's is inflated by the estimate's transient.
  check(window_max(a_pb.pred, last, end) < 0.05 * window_max(f_pb.pred, last, end),
        "adaptive passivity: tau prediction error < 5% of the frozen estimate's");
  check(window_max(a_id.err, last, end) < 0.1 * window_max(f_id.err, last, end), "adaptive ID: final error < 10% of frozen");
  check(a_pb.beta_dev < 5.0 && a_id.beta_dev < 5.0, "estimates bounded (|beta_hat - beta| < 5)");

  std::vector<double> t(kSteps);
  for (int k = 0; k < kSteps; ++k) t[static_cast<std::size_t>(k)] = k * kDt;
  std::FILE* f = std::fopen((dir / "errors.csv").c_str(), "w");
  if (!f) return 2;
  std::fprintf(f, "t,passivity_adaptive,passivity_frozen,id_adaptive,id_frozen,pred_passivity_adaptive,pred_passivity_frozen,"
                  "pred_id_adaptive,pred_id_frozen\n");
  for (std::size_t k = 0; k < t.size(); ++k)
    std::fprintf(f, "%.3f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", t[k], a_pb.err[k], f_pb.err[k], a_id.err[k], f_id.err[k], a_pb.pred[k],
                 f_pb.pred[k], a_id.pred[k], f_id.pred[k]);
  std::fclose(f);
  return ok ? 0 : 1;
}
