// bench_loop: the cost of runtime::core::FixedRateLoop and of a whole control cycle, in simulated
// time (ManualClock: sleeping jumps the clock, so cycles run back-to-back as fast as possible).
//
//   overhead/direct          a trivial cycle's step() called in a plain for loop
//   overhead/loop            the same cycle inside FixedRateLoop<ManualClock>; the difference of
//                            the two is the loop's own work per cycle (stop flag, clock reads,
//                            sleep, period and compute-time statistics, deadline check)
//   <model>/cycle/loop       one full control cycle inside FixedRateLoop<ManualClock>: read the
//                            joints through 16-bit A/D converters, sample the desired quintic
//                            path, computed-torque servo (one generated inverse_dynamics), safety
//                            check, 16-bit D/A of the torque, ring-log push, RK4 plant step (four
//                            generated dynamics calls, each with a Cholesky solve)
//   <model>/cycle/direct     the same cycle called directly, without the loop
//   <model>/kernels          the baseline: only the generated kernel calls one cycle makes
//                            (1 inverse_dynamics + 4 dynamics), on states recorded from a run
//   <model>/part/servo       Servo::torque alone (computed torque), recorded states
//   <model>/part/plant_rk4   SimulatedPlant::step (RK4) alone, recorded states and torques
// for report_rrr (3-link) and ur3 (6-DOF). The summary gives ns per cycle, the maximum
// sustainable rate on one core (1 / time per cycle inside the loop) and cycle / kernels.
//
// Inputs are deterministic: each model follows a closed path of rest-to-rest quintic segments
// through waypoints drawn from a fixed seed (splitmix64), so every run times the same motion.
// Before any timing, each model's cycle is run for several laps of its path inside the loop and
// checked (tracking, no safety fault, no sensor saturation, no log drop, no loop overrun); the
// program exits with status 1 otherwise.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "report_rrr_final.hpp"
#include "runtime/control/gains.hpp"
#include "runtime/control/servo.hpp"
#include "runtime/core/clock.hpp"
#include "runtime/core/loop.hpp"
#include "runtime/core/ring_log.hpp"
#include "runtime/core/safety.hpp"
#include "runtime/io/converter.hpp"
#include "runtime/plant/sim_plant.hpp"
#include "runtime/traj/quintic.hpp"
#include "ur3_final.hpp"

namespace gendyn_bench {
namespace {

namespace core = runtime::core;
using core::TimeNs;

constexpr TimeNs kPeriodNs = 1'000'000;  // nominal period in simulated time (1 kHz)
constexpr double kDt = 1e-3;             // the plant step, = the period
constexpr std::uint64_t kBatch = 1024;   // cycles per loop.run() call (and per log drain)
constexpr std::size_t kLogCapacity = 2048;
static_assert(kLogCapacity >= kBatch);

constexpr core::LoopConfig loop_config() {
  core::LoopConfig c;
  c.period_ns = kPeriodNs;
  c.fault_after_overruns = 10;  // the default; never reached in simulated time (compute time 0)
  return c;
}

// ---- (a) the loop's own overhead -------------------------------------------------------------

// Opaque to the optimiser (noipa: no inlining, no interprocedural analysis), so that the direct
// loop and FixedRateLoop both make exactly this call and nothing of it can be merged into either.
std::uint64_t g_sink = 0;
[[gnu::noipa]] void trivial_work(std::uint64_t index, TimeNs release) noexcept {
  g_sink += index ^ static_cast<std::uint64_t>(release);
}

struct TrivialCycle {
  void step(std::uint64_t index, TimeNs release) noexcept { trivial_work(index, release); }
  void on_fault(const core::LoopFault&) noexcept {}
};

void bm_overhead_direct(benchmark::State& st) {
  TrivialCycle cycle;
  std::uint64_t index = 0;
  while (st.KeepRunningBatch(kBatch)) {
    for (std::uint64_t n = 0; n < kBatch; ++n, ++index) cycle.step(index, static_cast<TimeNs>(index) * kPeriodNs);
  }
  benchmark::DoNotOptimize(g_sink);
}

void bm_overhead_loop(benchmark::State& st) {
  TrivialCycle cycle;
  core::ManualClock clock;
  core::FixedRateLoop<core::ManualClock, TrivialCycle> loop(clock, cycle, loop_config());
  bool ok = true;
  while (st.KeepRunningBatch(kBatch)) ok = ok && loop.run(kBatch) == core::RunResult::kCompleted;
  benchmark::DoNotOptimize(g_sink);
  if (!ok || loop.stats().overruns != 0) st.SkipWithError("the loop did not complete its cycles");
}

// ---- (b) a full control cycle ----------------------------------------------------------------

template <std::size_t N>
struct Setup {
  std::array<double, N> home{};             // the path's waypoints are home +- spread (rad)
  double spread = 0.5;
  core::SafetyLimits<N> limits{};           // position, velocity and torque limits
  std::array<double, N> torque_limit{};     // servo saturation (0: none)
  double torque_range = 0;                  // D/A range +-torque_range N m
  std::uint64_t seed = 0;
};

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kTwoPi = 2 * 3.14159265358979323846;

// models/report_rrr.yaml: position and velocity limits, efforts 20 / 15 / 8 N m.
Setup<3> report_rrr_setup() {
  Setup<3> s;
  s.home = {0.0, 0.5, -0.8};
  s.limits.q_min = {-170 * kDeg, -120 * kDeg, -150 * kDeg};
  s.limits.q_max = {170 * kDeg, 120 * kDeg, 150 * kDeg};
  s.limits.qd_max = {3.0, 3.0, 3.0};
  s.limits.tau_max = {20.0, 15.0, 8.0};
  s.torque_limit = {20.0, 15.0, 8.0};
  s.torque_range = 25.0;
  s.seed = 0x5EED0003;
  return s;
}

// models/ur3.yaml's limits: +-2 pi on every joint; velocity 2.11 rad/s (shoulder_pan, the seed's
// simulator), pi (shoulder_lift, elbow) and 2 pi rad/s (wrists); effort 330, 56, 28, 12, 12, 12 N m.
Setup<6> ur3_setup() {
  Setup<6> s;
  s.home = {0.0, -1.2, 1.0, -1.2, -1.57, 0.0};
  for (std::size_t j = 0; j < 6; ++j) {
    s.limits.q_min[j] = -kTwoPi;
    s.limits.q_max[j] = kTwoPi;
  }
  s.limits.qd_max = {2.11, 3.14159265358979323846, 3.14159265358979323846, kTwoPi, kTwoPi, kTwoPi};
  s.limits.tau_max = {330.0, 56.0, 28.0, 12.0, 12.0, 12.0};
  s.torque_limit = s.limits.tau_max;
  s.torque_range = 150.0;
  s.seed = 0x5EED0006;
  return s;
}

constexpr std::uint64_t kCyclesPerSegment = 1000;  // 1 s per segment at 1 kHz
constexpr std::size_t kSegments = 8;               // closed path: w0 -> w1 -> ... -> w7 -> w0

template <class Model>
class ControlCycle {
 public:
  static constexpr int kDof = Model::kDof;
  static constexpr auto kN = static_cast<std::size_t>(kDof);
  using Vec = std::array<double, kN>;

  struct Record {  // what one cycle logs
    std::uint64_t cycle;
    TimeNs release_ns;
    double q[kN], q_des[kN], tau[kN];
    std::uint8_t fault;
  };
  using Log = core::RingLog<Record, kLogCapacity>;

  ControlCycle(const Setup<kN>& s, Log& log)
      : servo_(runtime::control::Law::kComputedTorque, runtime::control::critically_damped<kDof>(25.0), {},
               s.torque_limit),
        safety_(s.limits),
        torque_{16, -s.torque_range, s.torque_range, "N m"},
        log_(log) {
    Random rng(s.seed);
    std::array<Vec, kSegments> w{};
    for (auto& p : w)
      for (std::size_t j = 0; j < kN; ++j) p[j] = s.home[j] + rng.uniform(-s.spread, s.spread);
    for (std::size_t k = 0; k < kSegments; ++k)
      path_[k] = runtime::traj::make_joint_quintic<kDof>(w[k], w[(k + 1) % kSegments], kCyclesPerSegment * kDt);
    arm_.reset(w[0], Vec{});
  }

  void step(std::uint64_t i, TimeNs release) noexcept {
    // Read: quantised joint positions and velocities.
    Vec q{}, qd{};
    for (std::size_t j = 0; j < kN; ++j) {
      const auto a = runtime::io::from_counts(angle_, runtime::io::to_counts(angle_, arm_.q()[j]));
      const auto v = runtime::io::from_counts(speed_, runtime::io::to_counts(speed_, arm_.qd()[j]));
      q[j] = a.value;
      qd[j] = v.value;
      saturations_ += (a.status != runtime::io::SampleStatus::kOk) + (v.status != runtime::io::SampleStatus::kOk);
    }
    ++sequence_;
    // Desired point on the closed path.
    const auto s = path_[(i / kCyclesPerSegment) % kSegments].sample(static_cast<double>(i % kCyclesPerSegment) * kDt);
    runtime::control::Desired<kDof> d;
    d.q = s.q;
    d.qd = s.qd;
    d.qdd = s.qdd;
    // Computed torque, safety, D/A.
    Vec tau = servo_.torque(q, qd, d);
    core::SafetyInput<kN> in;
    in.q = q;
    in.qd = qd;
    in.tau = tau;
    in.sequence = sequence_;
    safety_.check(i, in);
    safety_.apply(tau);
    for (auto& v : tau) {
      const auto c = runtime::io::to_counts(torque_, v);
      saturations_ += c.status != runtime::io::SampleStatus::kOk;
      v = runtime::io::from_counts(torque_, c).value;
    }
    // Log.
    Record r;
    r.cycle = i;
    r.release_ns = release;
    for (std::size_t j = 0; j < kN; ++j) {
      r.q[j] = arm_.q()[j];
      r.q_des[j] = d.q[j];
      r.tau[j] = tau[j];
      worst_error_ = std::max(worst_error_, std::abs(d.q[j] - arm_.q()[j]));
      worst_tau_ = std::max(worst_tau_, std::abs(tau[j]));
    }
    r.fault = static_cast<std::uint8_t>(safety_.fault().kind);
    log_.try_push(r);
    // The simulated arm behind the converters.
    plant_failures_ += !arm_.step(tau, kDt);
    // Only during the untimed sanity run, and never beyond the reserved size: no allocation here.
    if (recording_ && i % 16 == 0 && recorded_.size() < recorded_.capacity())
      recorded_.push_back({q, qd, d, tau, arm_.q(), arm_.qd()});
  }
  void on_fault(const core::LoopFault&) noexcept { loop_faulted_ = true; }

  // Inputs recorded during the sanity run (every 16th cycle) for the kernel and part benchmarks.
  struct Recorded {
    Vec q, qd;
    runtime::control::Desired<kDof> d;
    Vec tau;
    Vec q_plant, qd_plant;
  };
  void record(bool on) {
    recording_ = on;
    if (on) recorded_.reserve(4096);
  }
  const std::vector<Recorded>& recorded() const { return recorded_; }

  double worst_error() const { return worst_error_; }
  double worst_tau() const { return worst_tau_; }
  std::uint64_t saturations() const { return saturations_; }
  std::uint64_t plant_failures() const { return plant_failures_; }
  bool loop_faulted() const { return loop_faulted_; }
  const core::SafetyMonitor<kN>& safety() const { return safety_; }
  void reset_error() { worst_error_ = 0; }

 private:
  runtime::plant::SimulatedPlant<Model> arm_{runtime::plant::Integrator::kRk4};
  runtime::control::Servo<Model> servo_;
  core::SafetyMonitor<kN> safety_;
  std::array<runtime::traj::JointQuintic<kDof>, kSegments> path_{};
  runtime::io::ChannelDescriptor angle_{16, -3.2, 3.2, "rad"};
  runtime::io::ChannelDescriptor speed_{16, -10.0, 10.0, "rad/s"};
  runtime::io::ChannelDescriptor torque_;
  Log& log_;
  std::uint64_t sequence_ = 0;
  std::uint64_t saturations_ = 0;
  std::uint64_t plant_failures_ = 0;
  double worst_error_ = 0;
  double worst_tau_ = 0;
  bool loop_faulted_ = false;
  bool recording_ = false;
  std::vector<Recorded> recorded_;
};

// The consumer side of the log: the same thread empties the ring between batches (timing paused),
// so the ring never fills and every push takes the normal path. A drain thread on another core
// would add cache-line transfers that this does not measure.
template <class Log>
std::size_t drain(Log& log) {
  typename Log::RecordType r{};
  std::size_t n = 0;
  while (log.try_pop(r)) ++n;
  benchmark::DoNotOptimize(r);
  return n;
}

template <class Model, class SetupFn>
void bm_cycle_loop(benchmark::State& st, SetupFn setup) {
  using Cycle = ControlCycle<Model>;
  auto log = std::make_unique<typename Cycle::Log>();
  Cycle cycle(setup(), *log);
  core::ManualClock clock;
  core::FixedRateLoop<core::ManualClock, Cycle> loop(clock, cycle, loop_config());
  bool ok = true;
  while (st.KeepRunningBatch(kBatch)) {
    ok = ok && loop.run(kBatch) == core::RunResult::kCompleted;
    st.PauseTiming();
    drain(*log);
    st.ResumeTiming();
  }
  if (!ok || cycle.safety().latched() || log->dropped() != 0 || cycle.plant_failures() != 0)
    st.SkipWithError("the control cycle faulted, dropped a log record or lost the plant");
}

template <class Model, class SetupFn>
void bm_cycle_direct(benchmark::State& st, SetupFn setup) {
  using Cycle = ControlCycle<Model>;
  auto log = std::make_unique<typename Cycle::Log>();
  Cycle cycle(setup(), *log);
  std::uint64_t index = 0;
  while (st.KeepRunningBatch(kBatch)) {
    for (std::uint64_t n = 0; n < kBatch; ++n, ++index) cycle.step(index, static_cast<TimeNs>(index) * kPeriodNs);
    st.PauseTiming();
    drain(*log);
    st.ResumeTiming();
  }
  if (cycle.safety().latched() || log->dropped() != 0 || cycle.plant_failures() != 0)
    st.SkipWithError("the control cycle faulted, dropped a log record or lost the plant");
}

// Recorded inputs of each model (filled by the sanity run in main).
template <class Model>
std::vector<typename ControlCycle<Model>::Recorded>& recorded() {
  static std::vector<typename ControlCycle<Model>::Recorded> r;
  return r;
}

// The generated kernel calls of one cycle: inverse_dynamics (the servo) and four dynamics (the RK4
// stages), on recorded states. The stages' states differ a little in a real step; here they are
// four consecutive recorded states.
template <class Model>
void bm_kernels(benchmark::State& st) {
  const auto& rec = recorded<Model>();
  const typename Model::Params p{};
  constexpr auto n = static_cast<std::size_t>(Model::kDof);
  static constexpr double kZero3[3] = {0, 0, 0};
  std::array<double, n> a{}, tau{}, V{}, G{}, F{};
  std::array<double, n * n> M{};
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& r = rec[i];
    for (std::size_t j = 0; j < n; ++j) a[j] = r.d.qdd[j];
    Model::inverse_dynamics(r.q.data(), r.qd.data(), a.data(), tau.data(), p);
    benchmark::DoNotOptimize(tau.data());
    for (std::size_t k = 0; k < 4; ++k) {
      const auto& rk = rec[(i + k) % rec.size()];
      Model::dynamics(rk.q_plant.data(), rk.qd_plant.data(), kZero3, kZero3, kZero3, M.data(), V.data(), G.data(),
                      F.data(), p);
      benchmark::DoNotOptimize(M.data());
    }
    benchmark::ClobberMemory();
    if (++i == rec.size()) i = 0;
  }
}

template <class Model, class SetupFn>
void bm_part_servo(benchmark::State& st, SetupFn setup) {
  const auto& rec = recorded<Model>();
  const auto s = setup();
  runtime::control::Servo<Model> servo(runtime::control::Law::kComputedTorque,
                                       runtime::control::critically_damped<Model::kDof>(25.0), {}, s.torque_limit);
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& r = rec[i];
    auto tau = servo.torque(r.q, r.qd, r.d);
    benchmark::DoNotOptimize(tau);
    if (++i == rec.size()) i = 0;
  }
}

template <class Model>
void bm_part_plant(benchmark::State& st) {
  const auto& rec = recorded<Model>();
  runtime::plant::SimulatedPlant<Model> arm(runtime::plant::Integrator::kRk4);
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& r = rec[i];
    arm.reset(r.q_plant, r.qd_plant);
    bool ok = arm.step(r.tau, kDt);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(arm.q().data());
    benchmark::ClobberMemory();
    if (++i == rec.size()) i = 0;
  }
}

// ---- sanity run --------------------------------------------------------------------------------

constexpr std::uint64_t kSanityLaps = 3;
// rad. ur3 (no friction) tracks within about 4e-4 rad, the A/D resolution's order. report_rrr's
// Coulomb friction steps where a joint's velocity changes sign, at every waypoint of this
// rest-to-rest path, and the servo sees a quantised velocity there: about 6e-3 rad.
constexpr double kMaxTrackingError = 2e-2;

template <class Model, class SetupFn>
bool sanity(const char* name, SetupFn setup) {
  using Cycle = ControlCycle<Model>;
  auto log = std::make_unique<typename Cycle::Log>();
  Cycle cycle(setup(), *log);
  core::ManualClock clock;
  core::FixedRateLoop<core::ManualClock, Cycle> loop(clock, cycle, loop_config());
  const std::uint64_t lap = kCyclesPerSegment * kSegments;
  bool completed = true;
  cycle.record(true);
  std::array<double, kSanityLaps> lap_error{};
  for (std::uint64_t l = 0; l < kSanityLaps; ++l) {
    if (l == 1) cycle.record(false);  // record the first lap
    cycle.reset_error();
    for (std::uint64_t done = 0; done < lap; done += kBatch) {
      completed = completed && loop.run(std::min(kBatch, lap - done)) == core::RunResult::kCompleted;
      drain(*log);
    }
    lap_error[l] = cycle.worst_error();
  }
  recorded<Model>() = cycle.recorded();
  const auto& stats = loop.stats();
  // Tracking: judged on the later laps (the first starts from rest at w0), which must also not
  // grow from lap to lap.
  const double tracking = *std::max_element(lap_error.begin() + 1, lap_error.end());
  const bool ok = completed && !cycle.loop_faulted() && stats.overruns == 0 && !cycle.safety().latched() &&
                  cycle.saturations() == 0 && cycle.plant_failures() == 0 && log->dropped() == 0 &&
                  tracking < kMaxTrackingError && lap_error.back() <= 1.5 * lap_error[1] &&
                  recorded<Model>().size() >= 64;
  std::string laps;
  for (double e : lap_error) laps += (laps.empty() ? "" : ", ") + fmt(e, "%.2e");
  std::printf("%-10s %d DOF: %llu cycles (%llu s simulated) in FixedRateLoop<ManualClock>: max tracking error per "
              "%llu s lap %s rad, max |tau| %.1f N m, safety %s, sensor/D-A saturations %llu, log drops %llu, "
              "overruns %llu: %s\n",
              name, Model::kDof, static_cast<unsigned long long>(stats.cycles),
              static_cast<unsigned long long>(stats.cycles / 1000), static_cast<unsigned long long>(lap / 1000),
              laps.c_str(), cycle.worst_tau(), core::to_string(cycle.safety().fault().kind),
              static_cast<unsigned long long>(cycle.saturations()), static_cast<unsigned long long>(log->dropped()),
              static_cast<unsigned long long>(stats.overruns), ok ? "ok" : "FAILED");
  return ok;
}

}  // namespace
}  // namespace gendyn_bench

int main(int argc, char** argv) {
  using namespace gendyn_bench;
  using Rrr = report_rrr_final::Kernels;
  using Ur3 = ur3_final::Kernels;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  const bool ok_rrr = sanity<Rrr>("report_rrr", report_rrr_setup);
  const bool ok_ur3 = sanity<Ur3>("ur3", ur3_setup);
  std::printf("\n");
  if (!ok_rrr || !ok_ur3) {
    std::fprintf(stderr, "bench_loop: a control cycle does not run cleanly; not timing it\n");
    return 1;
  }

  add("overhead/direct", bm_overhead_direct);
  add("overhead/loop", bm_overhead_loop);
  add("report_rrr/cycle/loop", [](benchmark::State& st) { bm_cycle_loop<Rrr>(st, report_rrr_setup); });
  add("report_rrr/cycle/direct", [](benchmark::State& st) { bm_cycle_direct<Rrr>(st, report_rrr_setup); });
  add("report_rrr/kernels", bm_kernels<Rrr>);
  add("report_rrr/part/servo", [](benchmark::State& st) { bm_part_servo<Rrr>(st, report_rrr_setup); });
  add("report_rrr/part/plant_rk4", bm_part_plant<Rrr>);
  add("ur3/cycle/loop", [](benchmark::State& st) { bm_cycle_loop<Ur3>(st, ur3_setup); });
  add("ur3/cycle/direct", [](benchmark::State& st) { bm_cycle_direct<Ur3>(st, ur3_setup); });
  add("ur3/kernels", bm_kernels<Ur3>);
  add("ur3/part/servo", [](benchmark::State& st) { bm_part_servo<Ur3>(st, ur3_setup); });
  add("ur3/part/plant_rk4", bm_part_plant<Ur3>);

  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  std::printf("\nsummary: simulated time (ManualClock, nominal period 1 ms), real time per cycle\n");
  const double direct = reporter.ns("overhead/direct");
  const double looped = reporter.ns("overhead/loop");
  std::printf("loop overhead, trivial cycle: direct %s ns, in FixedRateLoop %s ns, overhead %s ns per cycle "
              "(loop / direct %s)\n",
              fmt(direct, "%.2f").c_str(), fmt(looped, "%.2f").c_str(), fmt(looped - direct, "%.2f").c_str(),
              fmt(ratio(looped, direct), "%.2f").c_str());
  std::printf("\n%-10s %4s %12s %12s %10s %10s %12s %10s %10s %10s %14s\n", "model", "dof", "cycle(loop)",
              "cycle(direct)", "loop diff", "kernels", "cycle/kern", "servo", "plant rk4", "rest", "max rate");
  std::printf("%-10s %4s %12s %12s %10s %10s %12s %10s %10s %10s %14s\n", "", "", "ns", "ns", "ns", "ns", "", "ns",
              "ns", "ns", "cycles/s");
  struct Row {
    const char* name;
    int dof;
  };
  for (const Row& m : {Row{"report_rrr", 3}, Row{"ur3", 6}}) {
    const std::string p = m.name;
    const double loop = reporter.ns(p + "/cycle/loop");
    const double dir = reporter.ns(p + "/cycle/direct");
    const double kern = reporter.ns(p + "/kernels");
    const double servo = reporter.ns(p + "/part/servo");
    const double plant = reporter.ns(p + "/part/plant_rk4");
    std::printf("%-10s %4d %12s %12s %10s %10s %12s %10s %10s %10s %14s\n", m.name, m.dof, fmt(loop).c_str(),
                fmt(dir).c_str(), fmt(loop - dir).c_str(), fmt(kern).c_str(), fmt(ratio(loop, kern), "%.2f").c_str(),
                fmt(servo).c_str(), fmt(plant).c_str(), fmt(loop - servo - plant).c_str(),
                fmt(1e9 / loop, "%.4g").c_str());
  }
  std::printf("max rate = 1 / cycle(loop) on one core, in simulated time: no sleeping, no wakeup latency (see\n"
              "loop_jitter for those). kernels = 1 inverse_dynamics + 4 dynamics, the generated code one cycle "
              "calls;\nrest = cycle(loop) - servo - plant rk4 (converters, path, safety, log, loop).\n");
  return 0;
}
