// The runtime on a floating base (issue 16): the configuration difference and integration of
// runtime/math/configuration.hpp (each the inverse of the other, and to first order the rate
// FloatingPlant integrates), the servo over q of kNq entries (its laws against the generated
// kernels called directly, a quaternion that is not of unit norm refused before any kernel), and
// the safety monitor's latch on an invalid configuration.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "runtime/control/servo.hpp"
#include "runtime/core/safety.hpp"
#include "runtime/math/configuration.hpp"
#include "runtime/plant/floating_plant.hpp"
#include "solo12.hpp"
#include "ur3.hpp"

namespace {

using Solo = solo12::Kernels;
using Config = runtime::math::Configuration<Solo>;
using Velocity = runtime::math::Velocity<Solo>;

Config random_configuration(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> normal;
  Config q{};
  for (double& x : q) x = u(rng);
  double n = 0;
  for (std::size_t i = 3; i < 7; ++i) n += (q[i] = normal(rng)) * q[i];
  for (std::size_t i = 3; i < 7; ++i) q[i] /= std::sqrt(n);
  return q;
}

// The same configuration, a quaternion and its negation being the same rotation.
double config_distance(const Config& a, const Config& b) {
  double d = 0, plus = 0, minus = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (i < 3 || i >= 7) d = std::max(d, std::abs(a[i] - b[i]));
  for (std::size_t i = 3; i < 7; ++i) {
    plus = std::max(plus, std::abs(a[i] - b[i]));
    minus = std::max(minus, std::abs(a[i] + b[i]));
  }
  return std::max(d, std::min(plus, minus));
}

}  // namespace

TEST_CASE("configuration: difference and integrate are inverse, and integrate follows the rate", "[runtime][floating][configuration]") {
  std::mt19937_64 rng(0xc0f1);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst_round = 0, worst_back = 0, worst_rate = 0;
  for (int s = 0; s < 500; ++s) {
    const Config q0 = random_configuration(rng), q1 = random_configuration(rng);
    // q0 ⊕ (q1 ⊖ q0) = q1 for any two configurations.
    worst_round = std::max(worst_round, config_distance(runtime::math::integrate<Solo>(q0, runtime::math::difference<Solo>(q0, q1)), q1));
    // (q0 ⊕ v) ⊖ q0 = v for a turn below π.
    Velocity v{};
    for (double& x : v) x = u(rng);
    const Velocity back = runtime::math::difference<Solo>(q0, runtime::math::integrate<Solo>(q0, v));
    for (std::size_t i = 0; i < v.size(); ++i) worst_back = std::max(worst_back, std::abs(back[i] - v[i]));
    // A small step h v agrees with h times the configuration's rate to O(h²).
    const double h = 1e-6;
    Velocity hv = v;
    for (double& x : hv) x *= h;
    const Config step = runtime::math::integrate<Solo>(q0, hv);
    const Config rate = runtime::plant::FloatingPlant<Solo>::rate(q0, v);
    for (std::size_t i = 0; i < q0.size(); ++i) worst_rate = std::max(worst_rate, std::abs((step[i] - q0[i]) / h - rate[i]));
  }
  INFO("round trip " << worst_round << ", back " << worst_back << ", rate " << worst_rate);
  CHECK(worst_round < 1e-14);
  CHECK(worst_back < 1e-13);
  CHECK(worst_rate < 1e-5);  // O(h) with h = 1e-6, and the cancellation of the difference quotient
  // Zero difference to itself; the shorter arc: a half turn less a little is that, not its complement.
  const Config q = random_configuration(rng);
  for (double x : runtime::math::difference<Solo>(q, q)) CHECK(x == 0.0);
  Velocity turn{};
  turn[5] = 3.1;
  CHECK(runtime::math::difference<Solo>(q, runtime::math::integrate<Solo>(q, turn))[5] == Approx(3.1).margin(1e-12));
  turn[5] = 3.3;  // past π: the same rotation is −(2π − 3.3) about z
  CHECK(runtime::math::difference<Solo>(q, runtime::math::integrate<Solo>(q, turn))[5] == Approx(3.3 - 2 * M_PI).margin(1e-12));
}

TEST_CASE("configuration: on a fixed base it is the vector space", "[runtime][configuration]") {
  using Ur3 = ur3::Kernels;
  static_assert(!runtime::math::floating_base<Ur3>());
  runtime::math::Configuration<Ur3> a{0.1, -0.2, 0.3, 2.0, -3.0, 0.5}, b{1.1, 0.2, -0.3, -2.0, 3.0, 0.25};
  const auto v = runtime::math::difference<Ur3>(a, b);
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(v[i] == b[i] - a[i]);
  CHECK(runtime::math::integrate<Ur3>(a, v) == b);
  CHECK(runtime::math::quaternion_norm<Ur3>(a) == 1.0);
}

TEST_CASE("servo on a floating base: the laws are the kernels' and a bad quaternion never reaches one", "[runtime][floating][servo]") {
  using runtime::control::Law;
  std::mt19937_64 rng(0x5e7);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto gains = runtime::control::critically_damped<Solo::kDof>(10.0);
  for (int s = 0; s < 20; ++s) {
    const Config q = random_configuration(rng);
    Velocity qd{}, qdd{};
    for (double& x : qd) x = u(rng);
    for (double& x : qdd) x = u(rng);
    runtime::control::Desired<Solo::kDof, Solo::kNq> d{random_configuration(rng), {}, qdd};
    for (double& x : d.qd) x = u(rng);
    // Computed torque: τ_id(q, q̇, q̈_d + Kv ė + Kp (q_d ⊖ q)).
    runtime::control::Servo<Solo> ct(Law::kComputedTorque, gains);
    const Velocity e = runtime::math::difference<Solo>(q, d.q);
    Velocity a{}, expect{};
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = qdd[i] + gains.kv[i] * (d.qd[i] - qd[i]) + gains.kp[i] * e[i];
    Solo::inverse_dynamics(q.data(), qd.data(), a.data(), expect.data(), {});
    const Velocity tau = ct.torque(q, qd, d);
    CHECK_FALSE(ct.invalid_input());
    for (std::size_t i = 0; i < tau.size(); ++i) CHECK(tau[i] == Approx(expect[i]).margin(1e-9));
    // PD + gravity with no gains on the base: the base rows are gravity's only.
    auto joint_gains = gains;
    for (std::size_t i = 0; i < 6; ++i) joint_gains.kp[i] = joint_gains.kv[i] = 0;
    runtime::control::Servo<Solo> pdg(Law::kPdGravity, joint_gains);
    Velocity G{};
    Solo::gravity(q.data(), G.data(), {});
    const Velocity t2 = pdg.torque(q, qd, d);
    for (std::size_t i = 0; i < 6; ++i) CHECK(t2[i] == G[i]);
    for (std::size_t i = 6; i < t2.size(); ++i) CHECK(t2[i] == Approx(G[i] + gains.kp[i] * (d.q[i + 1] - q[i + 1]) + gains.kv[i] * (d.qd[i] - qd[i])).margin(1e-12));
  }
  // A quaternion off the unit sphere (or not finite), measured or desired: NaN command, flagged.
  runtime::control::Servo<Solo> servo(Law::kComputedTorque, gains);
  Config q = random_configuration(rng);
  runtime::control::Desired<Solo::kDof, Solo::kNq> d{q, {}, {}};
  CHECK(std::isfinite(servo.torque(q, {}, d)[0]));
  CHECK_FALSE(servo.invalid_input());
  Config scaled = q;
  for (std::size_t i = 3; i < 7; ++i) scaled[i] *= 1 + 1e-6;
  for (double x : servo.torque(scaled, {}, d)) CHECK(std::isnan(x));
  CHECK(servo.invalid_input());
  d.q[4] = std::numeric_limits<double>::infinity();
  CHECK(std::isnan(servo.torque(q, {}, d)[7]));
  CHECK(servo.invalid_input());
}

TEST_CASE("safety: a floating base's quaternion off the unit sphere latches invalid_configuration", "[runtime][floating][safety]") {
  using runtime::core::SafetyFault;
  constexpr std::size_t N = Solo::kDof;
  runtime::core::SafetyLimits<N> limits;
  limits.q_min.fill(-10);
  limits.q_max.fill(10);
  limits.qd_max.fill(10);
  limits.tau_max.fill(100);
  runtime::core::SafetyInput<N> in;
  runtime::core::SafetyMonitor<N> monitor(limits);
  in.sequence = 1;
  in.quaternion_norm = 1 + 1e-12;  // within the kernels' tolerance
  CHECK(monitor.check(1, in) == SafetyFault::kNone);
  in.sequence = 2;
  in.quaternion_norm = 1.001;
  CHECK(monitor.check(2, in) == SafetyFault::kInvalidConfiguration);
  CHECK(monitor.latched());
  CHECK(monitor.fault().value == 1.001);
  std::array<double, N> tau{};
  tau.fill(3);
  monitor.apply(tau);
  for (double t : tau) CHECK(t == 0);
  in.sequence = 3;
  in.quaternion_norm = std::numeric_limits<double>::quiet_NaN();
  CHECK(monitor.check(3, in) == SafetyFault::kInvalidConfiguration);
  CHECK_FALSE(monitor.clear());
  in.sequence = 4;
  std::mt19937_64 rng(7);
  in.quaternion_norm = runtime::math::quaternion_norm<Solo>(random_configuration(rng));
  CHECK(monitor.check(4, in) == SafetyFault::kNone);
  CHECK(monitor.clear());
  CHECK(std::string(runtime::core::to_string(SafetyFault::kInvalidConfiguration)) == "invalid_configuration");
}
