// The adaptive laws on the simulated simplified PUMA (RK4, 1 kHz): the plant is the true model,
// the controller starts from a base-parameter estimate β̂₀ = 0.5 β or 1.5 β on a persistently
// exciting multi-sine (20 s). Tracking must converge and beat the same law with β̂₀ frozen, β̂
// must stay bounded, the passivity law's torque prediction Y β̂ must approach Y β, and no call
// may allocate. With Γ = 0 and the true β the laws reduce to their non-adaptive counterparts.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "alloc_count.hpp"
#include "puma3_simplified.hpp"
#include "runtime/control/adaptive.hpp"
#include "runtime/control/passivity.hpp"
#include "runtime/control/servo.hpp"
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
constexpr double kDt = 1e-3;

Beta true_beta() {
  Beta b{};
  for (std::size_t j = 0; j < kPs; ++j) b[j] = puma3_simplified::kBaseParamDefaults[j];
  return b;
}

Beta scaled(const Beta& b, double k) {
  Beta r = b;
  for (double& v : r) v *= k;
  return r;
}

// Two sines per joint at incommensurate frequencies: persistently exciting for all 16 base
// parameters of this arm over a few seconds.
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

struct Outcome {
  double e_first = 0, e_last = 0;  // max |q − q_d| over the first / last second
  double p_first = 0, p_last = 0;  // max |Y_p (β̂ − β)| over the first / last second (passivity only)
  double dev = 0;                  // max over the run and components of |β̂_i − β_i| / (|β_i| + 1)
  bool finite = true;
};

struct Scenario {
  bool hold = false;            // hold q_d(1 s) from t = 0: a ~0.8 rad step from the path's initial state
  double q_noise = 0, qd_noise = 0;  // white measurement noise (σ, rad and rad/s) on what the law sees
};

// Starts 0.1 rad off the path at the path's velocity, runs for `duration` seconds.
template <class Ctl>
Outcome run(Ctl& ctl, double duration, Scenario sc = {}) {
  const Beta beta = true_beta();
  runtime::plant::SimulatedPlant<Model> arm(runtime::plant::Integrator::kRk4);
  const auto d0 = multisine(0);
  arm.reset({d0.q[0] + 0.1, d0.q[1] - 0.1, d0.q[2] + 0.1}, d0.qd);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  Outcome o;
  const int steps = static_cast<int>(duration / kDt);
  for (int k = 0; k < steps; ++k) {
    const double t = k * kDt;
    auto d = multisine(t);
    if (sc.hold) d = {multisine(1.0).q, {}, {}};
    double e = 0;
    for (std::size_t i = 0; i < kN; ++i) e = std::max(e, std::abs(arm.q()[i] - d.q[i]));
    Vec q = arm.q(), qd = arm.qd();
    for (std::size_t i = 0; i < kN; ++i) {
      q[i] += sc.q_noise * noise(rng);
      qd[i] += sc.qd_noise * noise(rng);
    }
    const Beta b_used = ctl.estimate();  // the estimate this cycle's torque is computed with
    const Vec tau = ctl.torque(q, qd, d);
    double p = 0;
    if constexpr (requires { ctl.regressor(); }) {
      const auto& Y = ctl.regressor();
      for (std::size_t i = 0; i < kN; ++i) {
        double r = 0;
        for (std::size_t j = 0; j < kPs; ++j) r += Y[i * kPs + j] * (b_used[j] - beta[j]);
        p = std::max(p, std::abs(r));
      }
    }
    for (std::size_t j = 0; j < kPs; ++j) o.dev = std::max(o.dev, std::abs(b_used[j] - beta[j]) / (std::abs(beta[j]) + 1));
    if (t < 1.0) {
      o.e_first = std::max(o.e_first, e);
      o.p_first = std::max(o.p_first, p);
    }
    if (t >= duration - 1.0) {
      o.e_last = std::max(o.e_last, e);
      o.p_last = std::max(o.p_last, p);
    }
    if (!std::isfinite(e) || !arm.step(tau, kDt)) {
      o.finite = false;
      break;
    }
  }
  return o;
}

const auto kPassivityGains = runtime::control::passivity_gains<kDof>(10.0, 40.0);
const auto kIdGains = runtime::control::critically_damped<kDof>(10.0);
constexpr Vec kC{5.0, 5.0, 5.0};  // y = q̃̇ + 5 q̃ (0 < c < Kv = 20)

// β̂ boxed to β̂₀ ± (2|β̂₀_i| + 0.3), which holds the true β for both priors tested. The adaptive
// computed torque always uses it (without it M̂ can lose definiteness in the transient).
runtime::control::AdaptationParams<kP> boxed(const Beta& b0, double gamma) {
  auto a = runtime::control::adaptation<kP>(gamma);
  Beta r{};
  for (std::size_t j = 0; j < kPs; ++j) r[j] = 2 * std::abs(b0[j]) + 0.3;
  runtime::control::set_box<kP>(a, b0, r);
  return a;
}

}  // namespace

TEST_CASE("adaptive passivity: tracking and torque prediction converge, estimate bounded", "[adaptive]") {
  using runtime::control::AdaptivePassivity;
  const double prior = GENERATE(0.5, 1.5);
  CAPTURE(prior);
  const Beta b0 = scaled(true_beta(), prior);
  AdaptivePassivity<Model> adaptive(kPassivityGains, runtime::control::adaptation<kP>(5.0), b0, kDt);
  AdaptivePassivity<Model> frozen(kPassivityGains, runtime::control::adaptation<kP>(0.0), b0, kDt);
  const Outcome a = run(adaptive, 20.0), f = run(frozen, 20.0);
  CAPTURE(a.e_first, a.e_last, f.e_last, a.p_first, a.p_last, f.p_last, a.dev);
  REQUIRE(a.finite);
  REQUIRE(f.finite);
  // Measured (0.5 β / 1.5 β): e 0.1 → 3.8e-4 / 1.2e-3 rad (frozen 3.3e-2 / 3.0e-2);
  // |Y_p β̃| 66 / 63 → 0.22 / 0.55 N·m (frozen 14 / 13); dev 2.56 / 2.62 (the transient's peak).
  CHECK(a.e_last < 0.02 * a.e_first);
  CHECK(a.e_last < 0.05 * f.e_last);
  CHECK(a.p_last < 0.02 * a.p_first);
  CHECK(a.p_last < 0.05 * f.p_last);
  CHECK(a.dev < 3.0);  // each |β̂_i − β_i| < 3 (|β_i| + 1) over the 20 s
}

TEST_CASE("adaptive inverse dynamics: tracking converges, estimate bounded", "[adaptive]") {
  using runtime::control::AdaptiveInverseDynamics;
  const double prior = GENERATE(0.5, 1.5);
  CAPTURE(prior);
  const Beta b0 = scaled(true_beta(), prior);
  AdaptiveInverseDynamics<Model> adaptive(kIdGains, kC, boxed(b0, 5.0), b0, kDt);
  AdaptiveInverseDynamics<Model> frozen(kIdGains, kC, boxed(b0, 0.0), b0, kDt);
  const Outcome a = run(adaptive, 20.0), f = run(frozen, 20.0);
  CAPTURE(a.e_first, a.e_last, f.e_last, a.dev, adaptive.skipped_updates());
  REQUIRE(a.finite);
  REQUIRE(f.finite);
  // Measured (0.5 β / 1.5 β): e 0.1 → 1.8e-3 / 2.0e-3 rad (frozen 9.0e-2 / 2.8e-2); dev 0.46 / 0.57.
  CHECK(adaptive.skipped_updates() == 0);
  CHECK(a.e_last < 0.05 * a.e_first);
  CHECK(a.e_last < 0.1 * f.e_last);
  CHECK(a.dev < 2.0);
}

TEST_CASE("adaptive laws: the box keeps a large step and measurement noise bounded", "[adaptive]") {
  using namespace runtime::control;
  const Beta beta = true_beta(), b0 = scaled(beta, 0.5);
  SECTION("0.8 rad step from 1.8 rad/s: unprojected Euler adaptation at Γ = 5 runs away, boxed converges") {
    // Δt Γ ‖Y_p‖² ≫ the arm's inertia while s is large: the sampled update overshoots (measured:
    // β̂ swings 54 from β, and diverges outright from a start on the path). The box stops the
    // runaway; continuous-time theory has no such limit.
    AdaptivePassivity<Model> plain(kPassivityGains, adaptation<kP>(5.0), b0, kDt), box(kPassivityGains, boxed(b0, 5.0), b0, kDt);
    const Outcome p = run(plain, 20.0, {.hold = true}), b = run(box, 20.0, {.hold = true});
    CAPTURE(p.dev, b.e_last, b.dev);
    CHECK((!p.finite || p.dev > 10.0));
    REQUIRE(b.finite);
    CHECK(b.e_last < 1e-6);
    AdaptiveInverseDynamics<Model> aid(kIdGains, kC, boxed(b0, 5.0), b0, kDt);
    const Outcome a = run(aid, 20.0, {.hold = true});
    CAPTURE(a.e_last, a.dev, aid.skipped_updates());
    REQUIRE(a.finite);
    CHECK(a.e_last < 1e-3);
  }
  SECTION("multi-sine with 1e-4 rad / 1e-3 rad/s measurement noise, 40 s") {
    const Scenario noisy{.q_noise = 1e-4, .qd_noise = 1e-3};
    AdaptivePassivity<Model> ap(kPassivityGains, boxed(b0, 5.0), b0, kDt);
    AdaptiveInverseDynamics<Model> aid(kIdGains, kC, boxed(b0, 5.0), b0, kDt);
    const Outcome a = run(ap, 40.0, noisy), b = run(aid, 40.0, noisy);
    CAPTURE(a.e_last, a.dev, b.e_last, b.dev, aid.skipped_updates());
    REQUIRE(a.finite);
    REQUIRE(b.finite);
    CHECK(a.e_last < 2e-3);
    CHECK(b.e_last < 5e-3);
    CHECK(a.dev < 3.0);
    CHECK(b.dev < 3.0);
    for (std::size_t j = 0; j < kPs; ++j) {
      const double r = 2 * std::abs(b0[j]) + 0.3;
      CHECK(std::abs(ap.estimate()[j] - b0[j]) <= r + 1e-12);
      CHECK(std::abs(aid.estimate()[j] - b0[j]) <= r + 1e-12);
    }
  }
}

TEST_CASE("adaptive laws with Γ = 0 and the true β are the non-adaptive laws", "[adaptive]") {
  using namespace runtime::control;
  const Beta beta = true_beta();
  AdaptivePassivity<Model> ap(kPassivityGains, adaptation<kP>(0.0), beta, kDt);
  PassivityPd<Model> pb(kPassivityGains);
  AdaptiveInverseDynamics<Model> aid(kIdGains, kC, adaptation<kP>(0.0), beta, kDt);
  Servo<Model> ct(Law::kComputedTorque, kIdGains);
  const Vec q{0.3, -0.4, 1.1}, qd{0.5, -0.2, 0.7};
  const auto d = multisine(0.7);
  const Vec t1 = ap.torque(q, qd, d), t2 = pb.torque(q, qd, d), t3 = aid.torque(q, qd, d), t4 = ct.torque(q, qd, d);
  std::array<double, kN * kN> M{};
  Model::mass_matrix(q.data(), M.data(), {});
  const auto Mhat = aid.mass_estimate(q);
  for (std::size_t i = 0; i < kN; ++i) {
    CHECK(t1[i] == Approx(t2[i]).margin(1e-9));
    CHECK(t3[i] == Approx(t4[i]).margin(1e-9));
    for (std::size_t j = 0; j < kN; ++j) CHECK(Mhat[i * kN + j] == Approx(M[i * kN + j]).margin(1e-12));
  }
}

TEST_CASE("adaptive laws do not allocate per cycle", "[adaptive][alloc]") {
  using namespace runtime::control;
  const Beta b0 = scaled(true_beta(), 0.5);
  AdaptivePassivity<Model> ap(kPassivityGains, adaptation<kP>(5.0, 0.01), b0, kDt);
  AdaptiveInverseDynamics<Model> aid(kIdGains, kC, boxed(b0, 5.0), b0, kDt);
  Vec q{0.1, 0.2, 0.3}, qd{0.1, -0.1, 0.2};
  double sink = 0;
  test_support::CountAllocations count;
  for (int k = 0; k < 100; ++k) {
    const auto d = multisine(k * kDt);
    const Vec a = ap.torque(q, qd, d), b = aid.torque(q, qd, d);
    sink += a[0] + b[0];
    qd[0] += 1e-3;
  }
  CHECK(count.count() == 0);
  CHECK(std::isfinite(sink));
}
