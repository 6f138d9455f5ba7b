// A whole control loop in simulated time, from the generated model to a plot: the simplified
// PUMA follows a quintic move under computed torque inside runtime::core::FixedRateLoop at 1 kHz.
// Each cycle is a runtime::core::ServoCycle: read the joints through 16-bit A/D converters (sample
// statuses to the safety monitor), compute the torque, check, write it through a 16-bit D/A (a
// failed write latches and re-sends zero); then the simulated arm advances. The card is
// runtime::io::SimulatedDaq, exchanging raw counts as a real one would. Every cycle is logged
// through the lock-free ring to CSV. At 4 s an E-stop is asserted: the monitor latches within
// that cycle and the command goes to zero torque.
//
//   simulated_loop [OUTPUT_DIR]   writes loop.csv (plotted by scripts/plot_examples.py)
// Exit status 0 only if tracking before the E-stop is within 2e-3 rad, the E-stop latched on its
// own cycle with zero torque from then on, no overrun occurred and no log record was dropped.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "puma3_simplified.hpp"
#include "runtime/control/servo.hpp"
#include "runtime/core/clock.hpp"
#include "runtime/core/loop.hpp"
#include "runtime/core/ring_log.hpp"
#include "runtime/core/safety.hpp"
#include "runtime/core/servo_cycle.hpp"
#include "runtime/io/daq.hpp"
#include "runtime/io/sim_daq.hpp"
#include "runtime/traj/quintic.hpp"

namespace {

using Model = puma3_simplified::Kernels;
constexpr int kDof = Model::kDof;
constexpr auto kN = static_cast<std::size_t>(kDof);
using Vec = std::array<double, kN>;
constexpr std::uint64_t kCycles = 5000, kEstopCycle = 4000;
constexpr double kDt = 1e-3;

struct Record {
  std::uint64_t cycle;
  double t, q[kN], q_des[kN], tau[kN];
  int fault;
  static const char* csv_header() { return "cycle,t,q1,q2,q3,q1_des,q2_des,q3_des,tau1,tau2,tau3,fault"; }
  void write_csv(std::FILE* f) const {
    std::fprintf(f, "%llu,%.3f", static_cast<unsigned long long>(cycle), t);
    for (double v : q) std::fprintf(f, ",%.9g", v);
    for (double v : q_des) std::fprintf(f, ",%.9g", v);
    for (double v : tau) std::fprintf(f, ",%.9g", v);
    std::fprintf(f, ",%d", fault);
  }
};
using Log = runtime::core::RingLog<Record, 8192>;

using Daq = runtime::io::SimulatedDaq<Model>;

// A/D: q then q̇, D/A: torque, all 16-bit and noiseless.
Daq::Config daq_config() {
  Daq::Config c;
  c.position.fill({{16, -3.2, 3.2, "rad"}});
  c.velocities = true;
  c.velocity.fill({{16, -10.0, 10.0, "rad/s"}});
  c.drive.fill({{16, -60.0, 60.0, "N m"}});
  return c;
}

// Computed torque towards the cycle's point of the move.
struct Tracking {
  static constexpr int kDof = Model::kDof;
  runtime::control::Servo<Model> servo{runtime::control::Law::kComputedTorque, runtime::control::critically_damped<kDof>(25.0)};
  runtime::control::Desired<kDof> point{};  // set by the cycle before each step: the log shows it too
  Vec update(std::uint64_t, runtime::core::TimeNs, const Vec& q, const Vec& qd) noexcept { return servo.torque(q, qd, point); }
};

struct Cycle {
  Daq daq{daq_config(), runtime::plant::Integrator::kRk4};
  Tracking tracking;
  runtime::core::ServoCycle<Daq, Tracking, runtime::core::ManualClock> servo;
  runtime::traj::JointQuintic<kDof> move = runtime::traj::make_joint_quintic<kDof>(Vec{0.0, 0.2, -0.4}, Vec{1.0, 0.8, 0.6}, 3.0);
  Log* log = nullptr;
  double worst_before_estop = 0;
  bool zero_after_estop = true, faulted_loop = false;
  std::uint64_t estop_latched_at = 0;

  Cycle(runtime::core::ManualClock& clock, const runtime::core::SafetyLimits<kN>& limits)
      : servo(daq, tracking, clock, limits) {}

  void step(std::uint64_t i, runtime::core::TimeNs release) noexcept {
    const double t = static_cast<double>(i) * kDt;
    const auto s = move.sample(t);
    tracking.point = {s.q, s.qd, s.qdd};
    servo.set_estop(i >= kEstopCycle);
    servo.step(i, release);  // read, servo, safety, write
    if (servo.report().latched_now && estop_latched_at == 0) estop_latched_at = i;
    Vec tau{};  // what the D/A holds
    for (std::size_t j = 0; j < kN; ++j) tau[j] = runtime::io::from_counts(daq.channels_out()[j], servo.written()[j]).value;
    const auto& arm = daq.plant();
    if (i < kEstopCycle)
      for (std::size_t j = 0; j < kN; ++j) worst_before_estop = std::max(worst_before_estop, std::abs(s.q[j] - arm.q()[j]));
    else
      for (double v : tau) zero_after_estop = zero_after_estop && std::abs(v) <= daq.channels_out()[0].lsb();
    Record r{i, t, {}, {}, {}, static_cast<int>(servo.safety().fault().kind)};
    for (std::size_t j = 0; j < kN; ++j) {
      r.q[j] = arm.q()[j];
      r.q_des[j] = s.q[j];
      r.tau[j] = tau[j];
    }
    log->try_push(r);
    daq.step(kDt);  // the simulated arm behind the converters
  }
  void on_overrun(std::uint64_t i, std::uint32_t n) noexcept { servo.on_overrun(i, n); }
  void on_fault(const runtime::core::LoopFault& f) noexcept {
    faulted_loop = true;
    servo.on_fault(f);
  }
};

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : "simulated_loop";
  std::filesystem::create_directories(dir);
  runtime::core::SafetyLimits<kN> limits;
  for (std::size_t j = 0; j < kN; ++j) {
    limits.q_min[j] = -3.0;
    limits.q_max[j] = 3.0;
    limits.qd_max[j] = 8.0;
    limits.tau_max[j] = 55.0;
  }
  static Log log;  // large and shared with the drain thread: not on the stack
  runtime::core::CsvDrainer<Log> drainer(log);
  if (!drainer.start((dir / "loop.csv").string())) return 2;
  runtime::core::ManualClock clock;
  Cycle cycle(clock, limits);
  cycle.log = &log;
  cycle.daq.reset({0.0, 0.2, -0.4}, {0, 0, 0});
  runtime::core::FixedRateLoop<runtime::core::ManualClock, Cycle> loop(clock, cycle, {});
  auto result = loop.run(kCycles);
  drainer.stop();
  const auto& st = loop.stats();
  std::printf("cycles %llu, overruns %llu, log written %zu dropped %zu\n", static_cast<unsigned long long>(st.cycles),
              static_cast<unsigned long long>(st.overruns), static_cast<std::size_t>(drainer.records_written()),
              static_cast<std::size_t>(drainer.records_dropped()));
  std::printf("max tracking error before the E-stop %.3e rad; E-stop latched at cycle %llu (asserted at %llu): %s\n",
              cycle.worst_before_estop, static_cast<unsigned long long>(cycle.estop_latched_at),
              static_cast<unsigned long long>(kEstopCycle), runtime::core::to_string(cycle.servo.safety().fault().kind));
  // The log file, as a user would read it (scripts/plot_examples.py plots it): one row per cycle.
  std::ifstream in(dir / "loop.csv");
  std::string line;
  std::getline(in, line);
  std::uint64_t rows = 0;
  while (std::getline(in, line)) rows += std::count(line.begin(), line.end(), ',') == 11;
  const bool ok = result == runtime::core::RunResult::kCompleted && !cycle.faulted_loop && st.overruns == 0 &&
                  cycle.worst_before_estop < 2e-3 && cycle.estop_latched_at == kEstopCycle &&
                  cycle.servo.safety().fault().kind == runtime::core::SafetyFault::kEstop && cycle.zero_after_estop &&
                  drainer.records_dropped() == 0 && drainer.records_written() == kCycles && rows == kCycles;
  return ok ? 0 : 1;
}
