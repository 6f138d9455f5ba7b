// Uses the generated kernels and the runtime (gendyn::runtime) through the documented API only;
// exits non-zero if anything is off. Prints each model's M[0], which run.cmake compares across an
// edit of the URDF.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>

#define GENDYN_NO_EIGEN
#include "consumer_arm.hpp"          // the URDF, through gendyn_add_model
#include "consumer_arm_payload.hpp"  // a YAML model on that URDF
#include "report_rrr.hpp"            // a YAML model
#include "runtime/control/servo.hpp"
#include "runtime/core/clock.hpp"
#include "runtime/core/loop.hpp"
#include "runtime/core/servo_cycle.hpp"
#include "runtime/io/sim_daq.hpp"
#include "runtime/traj/quintic.hpp"

// K is a model's uniform binding (NS::Kernels): the same checks for every model.
template <class K>
int check(const char* name) {
  constexpr int n = K::kDof;
  double q[n], qd[n], qdd[n], M[n * n], G[n], tau[n], T[16 * K::kFrames];
  for (int i = 0; i < n; ++i) {
    q[i] = 0.1 - 0.5 * i;
    qd[i] = qdd[i] = 0;
  }
  typename K::Params p;
  K::mass_matrix(q, M, p);
  K::gravity(q, G, p);
  K::inverse_dynamics(q, qd, qdd, tau, p);
  K::transforms(q, T, p);
  for (int i = 0; i < n; ++i) {
    if (!(M[i * n + i] > 0)) return 1;
    if (std::abs(tau[i] - G[i]) > 1e-12 * (1 + std::abs(G[i]))) return 2;  // at rest, tau = G
    for (int j = 0; j < n; ++j)
      if (M[i * n + j] != M[j * n + i]) return 3;
  }
  if (T[15] != 1.0) return 4;
  std::printf("%s: M[0] = %.9f\n", name, M[0]);
  return 0;
}

// The runtime on the URDF arm: a 1 s quintic move and 0.5 s of hold under computed torque, at
// 1 kHz in simulated time (FixedRateLoop on a ManualClock), each cycle a ServoCycle through a
// simulated card with 16-bit converters.
namespace servo {
using Model = consumer_arm::Kernels;
constexpr int n = Model::kDof;
using Vec = std::array<double, n>;
using Card = runtime::io::SimulatedDaq<Model>;
using runtime::core::TimeNs;

struct Tracking {
  static constexpr int kDof = n;
  runtime::control::Servo<Model> servo{runtime::control::Law::kComputedTorque, runtime::control::critically_damped<n>(25.0)};
  runtime::traj::JointQuintic<n> move = runtime::traj::make_joint_quintic<n>(Vec{0.0, 0.3, -0.5}, Vec{0.8, -0.2, 0.6}, 1.0);
  Vec update(std::uint64_t cycle, TimeNs, const Vec& q, const Vec& qd) noexcept {
    const auto s = move.sample(1e-3 * static_cast<double>(cycle));
    return servo.torque(q, qd, {s.q, s.qd, s.qdd});
  }
};

// The arm behind the card moves after each cycle; `worst` is the largest tracking error.
struct Simulated {
  runtime::core::ServoCycle<Card, Tracking, runtime::core::ManualClock>& servo;
  Card& card;
  const Tracking& tracking;
  double worst = 0;
  void step(std::uint64_t i, TimeNs release) noexcept {
    servo.step(i, release);
    card.step(1e-3);
    const auto s = tracking.move.sample(1e-3 * static_cast<double>(i + 1));
    for (std::size_t j = 0; j < n; ++j) worst = std::max(worst, std::abs(s.q[j] - card.plant().q()[j]));
  }
  void on_overrun(std::uint64_t i, std::uint32_t k) noexcept { servo.on_overrun(i, k); }
  void on_fault(const runtime::core::LoopFault& f) noexcept { servo.on_fault(f); }
};

// The worst tracking error, or -1 if the loop or the safety monitor stopped the run.
double run() {
  Card::Config config;
  config.position.fill({{16, -3.2, 3.2, "rad"}});
  config.velocities = true;
  config.velocity.fill({{16, -10.0, 10.0, "rad/s"}});
  config.drive.fill({{16, -50.0, 50.0, "N m"}});
  runtime::core::SafetyLimits<n> limits;
  limits.q_min.fill(-3.0);
  limits.q_max.fill(3.0);
  limits.qd_max.fill(4.0);
  limits.tau_max.fill(45.0);
  static Card card(config);  // the card holds the plant: not on the stack
  card.reset({0.0, 0.3, -0.5}, {});
  Tracking tracking;
  runtime::core::ManualClock clock;
  runtime::core::ServoCycle<Card, Tracking, runtime::core::ManualClock> cycle(card, tracking, clock, limits);
  Simulated simulated{cycle, card, tracking};
  runtime::core::FixedRateLoop loop(clock, simulated);
  if (loop.run(1500) != runtime::core::RunResult::kCompleted || cycle.latched()) return -1;
  return simulated.worst;
}
}  // namespace servo

int main() {
  static_assert(my::arm::kDof == 3 && consumer_arm::kDof == 3 && consumer_arm_payload::kDof == 3);
  static_assert(!consumer_arm::kHasParams && consumer_arm_payload::kHasParams);
  // Named frames: every link of the URDF by name; frame::NAME indexes transforms()' output.
  static_assert(consumer_arm::frame::tool0 == consumer_arm::kToolFrame && consumer_arm::frame::forearm == 2 &&
                consumer_arm::frame::base_link == consumer_arm::kFrames - 1);
  if (int rc = check<my::arm::Kernels>("report_rrr")) return rc;
  if (int rc = check<consumer_arm::Kernels>("consumer_arm")) return 10 + rc;
  if (int rc = check<consumer_arm_payload::Kernels>("consumer_arm_payload")) return 20 + rc;
  // The payload is a runtime parameter of the YAML model: more of it, more gravity torque.
  consumer_arm_payload::Params p;
  double q[3] = {0.3, 0.4, -0.6}, G0[3], G1[3];
  consumer_arm_payload::gravity(q, G0, p);
  p.payload += 1.0;
  consumer_arm_payload::update_params(p);
  consumer_arm_payload::gravity(q, G1, p);
  if (!(std::abs(G1[1]) > std::abs(G0[1]))) return 30;
  // The runtime the kernels are for: the arm follows the move within 2 mrad.
  const double worst = servo::run();
  std::printf("servo loop: max tracking error %.3e rad\n", worst);
  if (!(worst >= 0 && worst < 2e-3)) return 40;
  std::printf("consumer ok\n");
  return 0;
}
