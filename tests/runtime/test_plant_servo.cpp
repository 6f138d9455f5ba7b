// The simulated plant and the servo laws on generated models: the plant conserves energy in
// free motion (RK4), its forward dynamics inverts the generated inverse dynamics, and computed
// torque on an exact model tracks a trajectory far better than PD.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "puma3_simplified.hpp"
#include "reference/numeric_rnea.hpp"
#include "gendyn/model/load.hpp"
#include "runtime/control/servo.hpp"
#include "runtime/plant/sim_plant.hpp"
#include "ur3.hpp"

using runtime::control::Desired;
using runtime::control::Law;
using runtime::plant::Integrator;

namespace {

template <class Model>
double energy(const gendyn_test::ref::RefArm& arm, const std::array<double, Model::kDof>& q, const std::array<double, Model::kDof>& qd) {
  Eigen::VectorXd Q = Eigen::Map<const Eigen::VectorXd>(q.data(), Model::kDof), QD = Eigen::Map<const Eigen::VectorXd>(qd.data(), Model::kDof);
  return gendyn_test::ref::kinetic_energy(arm, Q, QD) + gendyn_test::ref::potential_energy(arm, Q);
}

}  // namespace

TEST_CASE("forward dynamics inverts the generated inverse dynamics", "[plant]") {
  using Model = ur3::Kernels;
  runtime::plant::ForwardDynamics<Model> fd;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int s = 0; s < 200; ++s) {
    std::array<double, 6> q, qd, qdd, tau, back;
    for (int i = 0; i < 6; ++i) {
      q[static_cast<std::size_t>(i)] = u(rng);
      qd[static_cast<std::size_t>(i)] = u(rng);
      qdd[static_cast<std::size_t>(i)] = u(rng);
    }
    Model::inverse_dynamics(q.data(), qd.data(), qdd.data(), tau.data(), {});
    REQUIRE(fd(q.data(), qd.data(), tau.data(), {}, back.data()));
    for (std::size_t i = 0; i < 6; ++i) CHECK(back[i] == Approx(qdd[i]).margin(1e-9));
  }
  // A NaN state is refused rather than propagated as a "solution".
  std::array<double, 6> q{}, qd{}, tau{}, out{};
  q[1] = std::nan("");
  CHECK_FALSE(fd(q.data(), qd.data(), tau.data(), {}, out.data()));
}

TEST_CASE("RK4 conserves energy in free motion", "[plant]") {
  // Models without friction, so free motion is conservative.
  auto check = [](auto model_tag, const char* yaml, double tol) {
    using Model = decltype(model_tag);
    constexpr int n = Model::kDof;
    gendyn_test::ref::RefArm arm(gendyn::model::load_model(yaml));
    runtime::plant::SimulatedPlant<Model> plant(Integrator::kRk4);
    std::array<double, n> q{}, qd{}, tau{};
    for (int i = 0; i < n; ++i) {
      q[static_cast<std::size_t>(i)] = 0.3 + 0.2 * i;
      qd[static_cast<std::size_t>(i)] = 0.5 - 0.1 * i;
    }
    plant.reset(q, qd);
    const double e0 = energy<Model>(arm, plant.q(), plant.qd());
    double worst = 0;
    for (int k = 0; k < 2000; ++k) {  // 2 s at 1 kHz
      REQUIRE(plant.step(tau, 1e-3));
      worst = std::max(worst, std::abs(energy<Model>(arm, plant.q(), plant.qd()) - e0));
    }
    INFO(yaml << ": energy drift " << worst << " J of " << e0);
    CHECK(worst < tol * std::max(1.0, std::abs(e0)));
  };
  check(puma3_simplified::Kernels{}, GENDYN_MODELS_DIR "/puma3_simplified.yaml", 1e-8);
  check(ur3::Kernels{}, GENDYN_MODELS_DIR "/ur3.yaml", 1e-8);
}

TEST_CASE("Euler drifts more than RK4 (the report's integrator, measured)", "[plant]") {
  using Model = puma3_simplified::Kernels;
  gendyn_test::ref::RefArm arm(gendyn::model::load_model(GENDYN_MODELS_DIR "/puma3_simplified.yaml"));
  double drift[2];
  int idx = 0;
  for (Integrator integ : {Integrator::kEuler, Integrator::kRk4}) {
    runtime::plant::SimulatedPlant<Model> plant(integ);
    plant.reset({0.3, 0.5, 0.7}, {0.5, 0.4, 0.3});
    const double e0 = energy<Model>(arm, plant.q(), plant.qd());
    for (int k = 0; k < 1000; ++k) REQUIRE(plant.step({0, 0, 0}, 1e-3));
    drift[idx++] = std::abs(energy<Model>(arm, plant.q(), plant.qd()) - e0);
  }
  CHECK(drift[1] < drift[0]);
}

TEST_CASE("computed torque on the exact model tracks far better than PD", "[servo]") {
  using Model = puma3_simplified::Kernels;
  constexpr int n = Model::kDof;
  auto gains = runtime::control::critically_damped<n>(20.0);
  auto run = [&](Law law) {
    runtime::control::Servo<Model> servo(law, gains);
    runtime::plant::SimulatedPlant<Model> plant(Integrator::kRk4);
    plant.reset({0, 0, 0}, {0, 0, 0});
    double worst = 0, last = 0;
    const double dt = 1e-3;
    for (int k = 0; k <= 3000; ++k) {
      double t = k * dt;
      Desired<n> d;
      for (int i = 0; i < n; ++i) {  // a smooth excursion on every joint
        auto u = static_cast<std::size_t>(i);
        double w = 1.0 + 0.5 * i;
        d.q[u] = 0.5 * std::sin(w * t);
        d.qd[u] = 0.5 * w * std::cos(w * t);
        d.qdd[u] = -0.5 * w * w * std::sin(w * t);
      }
      auto tau = servo.torque(plant.q(), plant.qd(), d);
      double err = 0;
      for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) err = std::max(err, std::abs(d.q[i] - plant.q()[i]));
      if (t >= 1.0) worst = std::max(worst, err);  // after the start-up transient (q̇_d(0) ≠ 0)
      last = err;
      REQUIRE(plant.step(tau, dt));
    }
    return std::pair{worst, last};
  };
  auto [ct_worst, ct_last] = run(Law::kComputedTorque);
  auto [pd_worst, pd_last] = run(Law::kPd);
  auto [pdg_worst, pdg_last] = run(Law::kPdGravity);
  INFO("computed torque " << ct_worst << ", PD " << pd_worst << ", PD+G " << pdg_worst);
  CHECK(ct_last < 1e-3);            // converges on an exact model (torque held over each step)
  CHECK(ct_worst < 0.01 * pd_worst);
  CHECK(pdg_worst < pd_worst);      // gravity compensation helps PD
}

TEST_CASE("critically damped gains and saturation", "[servo]") {
  auto g = runtime::control::critically_damped<2>(10.0);
  CHECK(g.kp[0] == Approx(100.0));
  CHECK(g.kv[1] == Approx(20.0));
  CHECK(runtime::control::critical_damping(4.0, 9.0) == Approx(12.0));  // b² = 4mk
  std::array<double, 2> tau{5.0, -7.0};
  runtime::control::saturate<2>(tau, {3.0, 0.0});  // 0: no limit
  CHECK(tau[0] == 3.0);
  CHECK(tau[1] == -7.0);
}
