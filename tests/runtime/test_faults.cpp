// Runtime fault injection (tracker issue 7, "Hardening"): the whole control cycle on the UR3-class
// model — simulated card behind runtime::io::FaultInjectingDaq, runtime::core::ServoCycle (its
// SafetyMonitor, computed torque, D/A), lock-free logs — inside FixedRateLoop on a ManualClock.
// For every fault class: the safe state latches within one cycle of the injection, the torque
// command is zero (and the D/A holds the zero-torque code) from the latch on, the SafetyEvent has
// the right kind and cycle, and the cycle log holds every cycle or counts exactly how many it
// dropped. Then a soak: random faults and clears over many cycles, no allocation in the loop,
// bounded memory, an exact log.
//
// `runtime_tests "faults: table"` prints the fault table of docs/runtime.md.

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <string_view>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include "alloc_count.hpp"
#include "runtime/control/gains.hpp"
#include "runtime/control/servo.hpp"
#include "runtime/core/clock.hpp"
#include "runtime/core/loop.hpp"
#include "runtime/core/ring_log.hpp"
#include "runtime/core/safety.hpp"
#include "runtime/core/servo_cycle.hpp"
#include "runtime/io/daq.hpp"
#include "runtime/io/fault_daq.hpp"
#include "runtime/io/sim_daq.hpp"
#include "ur3.hpp"

namespace {

using namespace runtime::core;
using runtime::io::Counts;
using runtime::io::FaultKind;
using runtime::io::InjectedFault;
using runtime::io::SampleStatus;
using runtime::io::Value;

using Model = ur3::Kernels;
constexpr int kDof = Model::kDof;
constexpr auto kN = static_cast<std::size_t>(kDof);
using Vec = std::array<double, kN>;
using Sim = runtime::io::SimulatedDaq<Model>;
using Daq = runtime::io::FaultInjectingDaq<Sim>;

static_assert(runtime::io::DaqBackend<Daq>);
static_assert(runtime::io::DaqBackend<runtime::io::FaultInjectingDaq<Daq>>);  // stackable

constexpr TimeNs kPeriod = kDefaultPeriodNs;  // 1 kHz
constexpr double kDt = 1e-3;
// models/ur3.yaml: effort and velocity limits per joint; positions +-2 pi.
constexpr Vec kEffort{330, 56, 28, 12, 12, 12};
constexpr Vec kSpeedLimit{2.11, std::numbers::pi, std::numbers::pi, 2 * std::numbers::pi, 2 * std::numbers::pi,
                          2 * std::numbers::pi};

// Per joint, a bipolar 16-bit D/A in N m over +-1.25 x the effort limit, laid out as a
// two's-complement converter (min = -R, max = R - R/32768): code 32768 is exactly 0 N m, so the
// safe value has an exact code.
constexpr runtime::io::ChannelDescriptor drive_channel(std::size_t j) noexcept {
  const double r = 1.25 * kEffort[j];
  return {16, -r, r - r / 32768.0, "N m"};
}

Sim::Config card() {
  Sim::Config c;
  for (std::size_t j = 0; j < kN; ++j) {
    c.position[j] = {{16, -6.6, 6.6, "rad"}, 1.0, 1e-4};
    c.velocity[j] = {{16, -8.0, 8.0, "rad/s"}, 1.0, 1e-3};
    c.drive[j] = {drive_channel(j), 1.0};
  }
  c.velocities = true;
  c.seed = 7;
  return c;
}

SafetyLimits<kN> limits() {
  SafetyLimits<kN> l;
  for (std::size_t j = 0; j < kN; ++j) {
    l.q_min[j] = -2 * std::numbers::pi;
    l.q_max[j] = 2 * std::numbers::pi;
    l.qd_max[j] = kSpeedLimit[j];
    l.tau_max[j] = 1.05 * kEffort[j];  // the servo saturates at the effort limit
  }
  l.stale_cycles = 1;  // the card's sample counter must advance every cycle
  return l;
}

// The desired motion: a slow sine about a working pose on every joint.
constexpr Vec kPose{0.0, -1.2, 1.0, -1.0, -1.5, 0.0};
constexpr Vec kAmplitude{0.3, 0.2, 0.2, 0.3, 0.3, 0.3};
constexpr double kOmega = 2 * std::numbers::pi / 4.0;  // 4 s period

runtime::control::Desired<kDof> desired(double t) noexcept {
  runtime::control::Desired<kDof> d;
  for (std::size_t j = 0; j < kN; ++j) {
    const double ph = kOmega * t + 0.5 * static_cast<double>(j);
    d.q[j] = kPose[j] + kAmplitude[j] * std::sin(ph);
    d.qd[j] = kAmplitude[j] * kOmega * std::cos(ph);
    d.qdd[j] = -kAmplitude[j] * kOmega * kOmega * std::sin(ph);
  }
  return d;
}

// One cycle log record: what was commanded and what the D/A holds, and the safety state.
struct Record {
  std::uint64_t cycle = 0;
  std::uint64_t drops_before = 0;  // log drops counted before this record: every gap is accounted
  std::array<double, kN> tau{};    // the command after the safety monitor
  std::array<std::int32_t, kN> held{};  // the D/A codes the drive holds after this cycle's writes
  std::uint8_t latched = 0;        // SafetyFault latched (kNone = 0)
  bool latched_now = false;        // the latch happened in this cycle
};
static_assert(sizeof(Record) <= 128);
using EventLog = RingLog<SafetyEvent, 1024>;

// The desired motion under computed torque: the controller of the cycle.
struct Tracking {
  static constexpr int kDof = Model::kDof;
  runtime::control::Servo<Model> servo{runtime::control::Law::kComputedTorque,
                                       runtime::control::critically_damped<kDof>(20.0), Model::Params{}, kEffort};
  Vec update(std::uint64_t i, TimeNs, const Vec& q, const Vec& qd) noexcept {
    return servo.torque(q, qd, desired(static_cast<double>(i) * kDt));
  }
};
using Servo = ServoCycle<Daq, Tracking, ManualClock>;

// The production cycle (runtime::core::ServoCycle: read, sample statuses to the monitor, servo,
// late-command guard, check, write with the failed-write path) inside the test's rig. Per cycle:
//   1. the arm moves from the previous release to this one under the held D/A output (or, while
//      the safe state is latched, the brakes hold it);
//   2. the servo cycle;
//   3. log the cycle (and, separately, any new SafetyEvent: a full cycle log must not lose one).
template <class Log>
struct FaultCycle {
  Sim& sim;
  Daq& daq;
  Log& log;
  EventLog& events;
  Tracking controller;
  Servo servo;
  bool have_release = false, brakes = false;
  TimeNs last_release = 0;
  std::uint64_t latches = 0, loop_faults = 0;

  FaultCycle(Sim& s, Daq& d, ManualClock& c, Log& l, EventLog& e)
      : sim(s), daq(d), log(l), events(e), servo(d, controller, c, limits(), kPeriod) {}

  void step(std::uint64_t i, TimeNs release) noexcept {
    // 1. the plant, up to this release
    if (have_release) {
      if (brakes) {
        sim.reset(sim.plant().q(), Vec{});
      } else {
        sim.step(static_cast<double>(release - last_release) * 1e-9);
      }
    }
    have_release = true;
    last_release = release;

    // 2. read, servo, check, write
    servo.step(i, release);
    brakes = servo.latched();

    // 3. logs
    Record r;
    r.cycle = i;
    r.drops_before = log.dropped();
    r.tau = servo.command();
    for (std::size_t j = 0; j < kN; ++j) r.held[j] = sim.last_write()[j].counts;
    r.latched = static_cast<std::uint8_t>(servo.safety().fault().kind);
    r.latched_now = servo.report().latched_now;
    log.try_push(r);
    if (r.latched_now) {
      ++latches;
      events.try_push(servo.safety().fault());
    }
  }
  void on_overrun(std::uint64_t i, std::uint32_t n) noexcept { servo.on_overrun(i, n); }
  void on_fault(const LoopFault& f) noexcept {
    ++loop_faults;
    servo.on_fault(f);
  }
};

// The D/A code of the safe value, 0 N m: the same on every joint (checked).
std::int32_t zero_code() noexcept { return runtime::io::to_counts(drive_channel(0), 0.0).counts; }

// A fresh rig: card, injector, clock, logs, cycle, loop. Large parts on the heap (made before
// any loop runs).
template <std::size_t kLogCapacity>
struct Rig {
  using Log = RingLog<Record, kLogCapacity>;
  using Cycle = FaultCycle<Log>;
  ManualClock clock{0};
  std::unique_ptr<Sim> sim;
  std::unique_ptr<Daq> daq;
  std::unique_ptr<Log> log = std::make_unique<Log>();
  std::unique_ptr<EventLog> events = std::make_unique<EventLog>();
  std::unique_ptr<Cycle> cycle;
  std::unique_ptr<FixedRateLoop<ManualClock, Cycle>> loop;

  explicit Rig(Sim::Config config = card()) {
    sim = std::make_unique<Sim>(config, runtime::plant::Integrator::kRk4);
    const auto d0 = desired(0.0);
    sim->reset(d0.q, d0.qd);
    daq = std::make_unique<Daq>(*sim);
    daq->set_clock(&clock);
    cycle = std::make_unique<Cycle>(*sim, *daq, clock, *log, *events);
    loop = std::make_unique<FixedRateLoop<ManualClock, Cycle>>(clock, *cycle, LoopConfig{.period_ns = kPeriod, .fault_after_overruns = 0});
  }
};

// ---- one fault class ---------------------------------------------------------------------------

struct FaultCase {
  const char* name;        // the fault class, as the table names it
  InjectedFault fault;
  SafetyFault expected;
  int joint;               // expected event joint (-1: not joint-specific)
  std::uint64_t max_latency;
};

struct CaseResult {
  bool latched = false;
  std::uint64_t latch_cycle = 0;
  SafetyEvent event{};          // from the event log
  std::uint64_t events = 0;     // events logged
  bool latched_before = false;  // a latch before the injection (must not happen)
  bool zero_from_latch = true;  // command == 0 and D/A == zero code on every cycle from the latch on
  bool nonzero_before = false;  // the cycle before the injection drove the arm (so zero means something)
  std::uint64_t records = 0, dropped = 0, gaps = 0, cycles = 0, overruns = 0;
  bool log_consistent = true;   // each gap between records equals the drops counted across it
  std::uint64_t injected = 0;
};

constexpr std::uint64_t kAt = 100, kCycles = 200;

template <std::size_t kLogCapacity = 1024>
CaseResult run_case(const FaultCase& c) {
  Rig<kLogCapacity> rig;
  REQUIRE(rig.daq->schedule(c.fault));
  const RunResult run = rig.loop->run(kCycles);
  REQUIRE(run == RunResult::kCompleted);
  CaseResult r;
  r.cycles = rig.loop->stats().cycles;
  r.overruns = rig.loop->stats().overruns;
  r.dropped = rig.log->dropped();
  r.injected = rig.daq->injected(c.fault.kind);
  const std::int32_t zero = zero_code();
  std::uint64_t expected_next = 0, drops_seen = 0;
  rig.log->drain([&](const Record& rec) {
    ++r.records;
    if (rec.cycle != expected_next || rec.drops_before != drops_seen) {
      ++r.gaps;
      if (rec.cycle - expected_next != rec.drops_before - drops_seen) r.log_consistent = false;
    }
    expected_next = rec.cycle + 1;
    drops_seen = rec.drops_before;
    if (rec.latched != 0 && !r.latched) {
      r.latched = true;
      r.latch_cycle = rec.cycle;
      if (rec.cycle < c.fault.frame) r.latched_before = true;
    }
    if (r.latched) {
      const bool zero_cmd = std::all_of(rec.tau.begin(), rec.tau.end(), [](double v) { return v == 0.0; });
      const bool zero_held = std::all_of(rec.held.begin(), rec.held.end(), [&](std::int32_t k) { return k == zero; });
      r.zero_from_latch = r.zero_from_latch && zero_cmd && zero_held;
    }
    if (rec.cycle + 1 == c.fault.frame)
      r.nonzero_before = std::any_of(rec.held.begin(), rec.held.end(), [&](std::int32_t k) { return k != zero; });
  });
  // Drops after the last record: the total must still add up.
  if (expected_next != r.cycles && r.cycles - expected_next != r.dropped - drops_seen) r.log_consistent = false;
  SafetyEvent e;
  while (rig.events->try_pop(e)) {
    if (r.events++ == 0) r.event = e;
  }
  if (!r.latched && rig.cycle->servo.latched()) {  // latched, but the record was dropped: take the event's cycle
    r.latched = true;
    r.latch_cycle = r.event.cycle;
  }
  return r;
}

void check_case(const FaultCase& c, const CaseResult& r) {
  INFO(c.name << ": latched " << r.latched << " at " << r.latch_cycle << ", event " << to_string(r.event.kind) << " joint "
               << r.event.joint << " cycle " << r.event.cycle);
  REQUIRE(r.latched);
  CHECK_FALSE(r.latched_before);
  CHECK(r.latch_cycle >= c.fault.frame);
  CHECK(r.latch_cycle - c.fault.frame <= c.max_latency);
  CHECK(r.latch_cycle - c.fault.frame <= 1);  // the goal, whatever the class
  CHECK(r.zero_from_latch);
  CHECK(r.nonzero_before);
  CHECK(r.events == 1);
  CHECK(r.event.kind == c.expected);
  CHECK(r.event.joint == c.joint);
  CHECK(r.event.cycle == r.latch_cycle);
  CHECK(r.cycles == kCycles);
  CHECK(r.records + r.dropped == r.cycles);
  CHECK(r.log_consistent);
  CHECK(r.injected >= 1);
}

// The classes. Channel 2 is joint 2's position, channel kN + 1 = 7 joint 1's velocity.
const std::array<FaultCase, 11> kCases{{
    {"NaN reading (joint 2 position)", {FaultKind::kNanReading, kAt, 1, 2}, SafetyFault::kNonFinite, 2, 0},
    {"+Inf reading (joint 1 velocity)", {FaultKind::kInfReading, kAt, 1, 7}, SafetyFault::kNonFinite, 1, 0},
    {"stale frame (sequence stuck)", {FaultKind::kStale, kAt, 1}, SafetyFault::kStaleSensor, -1, 0},
    {"saturated A/D (joint 3 position)", {FaultKind::kSaturated, kAt, 1, 3}, SafetyFault::kSensorSaturated, 3, 0},
    {"A/D sample error (joint 4 velocity)", {FaultKind::kSampleError, kAt, 1, 10}, SafetyFault::kSensorError, 4, 0},
    {"read failure (whole frame)", {FaultKind::kReadFailure, kAt, 1}, SafetyFault::kSensorError, 0, 0},
    {"dropped D/A write", {FaultKind::kDropWrite, kAt, 1}, SafetyFault::kActuatorFault, -1, 0},
    {"slow cycle, late before the write", {FaultKind::kSlowRead, kAt, 1, -1, 3 * kPeriod / 2}, SafetyFault::kDeadlineMissed, -1, 0},
    {"slow cycle, late after the write", {FaultKind::kSlowWrite, kAt, 1, -1, 3 * kPeriod / 2}, SafetyFault::kDeadlineMissed, -1, 1},
    {"E-stop asserted", {FaultKind::kEstop, kAt, 20}, SafetyFault::kEstop, -1, 0},
    {"NaN reading, every channel", {FaultKind::kNanReading, kAt, 5, -1}, SafetyFault::kNonFinite, 0, 0},
}};

const FaultCase& find_case(FaultKind kind) {
  return *std::find_if(kCases.begin(), kCases.end(), [&](const FaultCase& c) { return c.fault.kind == kind; });
}

}  // namespace

TEST_CASE("fault daq: each kind alters exactly what it says, on its frame only, without allocating", "[faults][daq]") {
  Sim sim(card());
  sim.reset(kPose, Vec{});
  ManualClock clock(0);
  Daq daq(sim);
  daq.set_clock(&clock);
  const std::array<InjectedFault, 10> plan{{
      {FaultKind::kStale, 1},
      {FaultKind::kSaturated, 2, 1, 3},
      {FaultKind::kSampleError, 3, 1, 5},
      {FaultKind::kReadFailure, 4},
      {FaultKind::kDropWrite, 5},
      {FaultKind::kSlowRead, 6, 1, -1, 5000},
      {FaultKind::kSlowWrite, 7, 1, -1, 7000},
      {FaultKind::kEstop, 8, 2},
      {FaultKind::kNanReading, 10, 1, 0},
      {FaultKind::kInfReading, 11, 1, 11},
  }};
  for (const InjectedFault& f : plan) REQUIRE(daq.schedule(f));
  std::array<Counts, 2 * kN> prev{}, now{};
  std::array<Value, 2 * kN> val{};
  std::array<Counts, kN> out{};
  for (std::size_t j = 0; j < kN; ++j) out[j] = runtime::io::to_counts(drive_channel(j), 1.0);
  const auto all_ok = [](std::span<const Counts> f) {
    return std::all_of(f.begin(), f.end(), [](const Counts& c) { return c.status == SampleStatus::kOk; });
  };
  for (std::uint64_t frame = 0; frame < 13; ++frame) {
    INFO("frame " << frame);
    const std::uint64_t seq = daq.sequence();
    const TimeNs t = clock.now_ns();
    const bool read_ok = daq.read(now);
    CHECK(daq.frame() == frame);
    CHECK(clock.now_ns() - t == (frame == 6 ? 5000 : 0));
    CHECK(read_ok == (frame != 4));
    CHECK(daq.sequence() == seq + (frame == 1 || frame == 4 ? 0 : 1));
    CHECK(daq.estop() == (frame == 8 || frame == 9));
    daq.decode(now, val);
    for (std::size_t i = 0; i < now.size(); ++i) {
      const bool nan = frame == 10 && i == 0, inf = frame == 11 && i == 11;
      CHECK(std::isnan(val[i].value) == (nan || now[i].status == SampleStatus::kError));
      CHECK(std::isinf(val[i].value) == inf);
    }
    switch (frame) {
      case 1:
        for (std::size_t i = 0; i < now.size(); ++i) CHECK((now[i].counts == prev[i].counts && now[i].status == prev[i].status));
        break;
      case 2:
        CHECK(now[3].counts == 65535);
        CHECK(now[3].status == SampleStatus::kSaturated);
        now[3].status = SampleStatus::kOk;
        CHECK(all_ok(now));
        break;
      case 3:
        CHECK(now[5].status == SampleStatus::kError);
        now[5].status = SampleStatus::kOk;
        CHECK(all_ok(now));
        break;
      case 4:
        CHECK(std::all_of(now.begin(), now.end(), [](const Counts& c) { return c.status == SampleStatus::kError; }));
        CHECK(std::string_view(daq.error()).find("injected read failure") != std::string_view::npos);
        break;
      default: CHECK(all_ok(now));
    }
    // Writes: the frame's first write is the one dropped or slowed; a retry goes through.
    out[0].counts = static_cast<std::int32_t>(40000 + frame);
    const TimeNs tw = clock.now_ns();
    const bool wrote = daq.write(out);
    CHECK(clock.now_ns() - tw == (frame == 7 ? 7000 : 0));
    CHECK(wrote == (frame != 5));
    CHECK(sim.last_write()[0].counts == (frame == 5 ? 40004 : static_cast<std::int32_t>(40000 + frame)));
    if (frame == 5) {
      CHECK(std::string_view(daq.error()).find("dropped D/A write") != std::string_view::npos);
      CHECK(daq.write(out));
      CHECK(sim.last_write()[0].counts == 40005);
    }
    prev = now;
  }
  for (const InjectedFault& f : plan) CHECK(daq.injected(f.kind) == f.frames);
  CHECK(daq.pending() == 0);

  // The same plan again on a fresh injector, with nothing but the DAQ calls while counting.
  Daq again(sim);
  again.set_clock(&clock);
  std::uint64_t allocations = 0;
  {
    const test_support::CountAllocations counting;
    for (const InjectedFault& f : plan) again.schedule(f);
    for (int frame = 0; frame < 13; ++frame) {
      again.read(now);
      again.decode(now, val);
      if (!again.write(out)) again.write(out);
    }
    allocations = counting.count();
  }
  CHECK(allocations == 0);
}

TEST_CASE("faults: a fault-free run never latches, tracks, and logs every cycle", "[faults]") {
  for (std::size_t j = 0; j < kN; ++j) {  // the safe value's code is exact on every joint
    CHECK(runtime::io::to_counts(drive_channel(j), 0.0).counts == 32768);
    CHECK(runtime::io::from_counts(drive_channel(j), {32768, SampleStatus::kOk}).value == 0.0);
  }
  Rig<4096> rig;
  REQUIRE(rig.loop->run(3000) == RunResult::kCompleted);
  CHECK_FALSE(rig.cycle->servo.latched());
  CHECK(rig.cycle->latches == 0);
  CHECK(rig.loop->stats().overruns == 0);
  CHECK(rig.log->dropped() == 0);
  CHECK(rig.log->pushed() == 3000);
  CHECK(rig.events->size_approx() == 0);
  // It does servo: the arm follows the motion closely and the drive is not idle.
  double worst = 0;  // the plant has moved up to the last release, cycle 2999
  for (std::size_t j = 0; j < kN; ++j) worst = std::max(worst, std::abs(rig.sim->plant().q()[j] - desired(2999 * kDt).q[j]));
  CHECK(worst < 5e-3);
  CHECK(std::any_of(rig.cycle->servo.command().begin(), rig.cycle->servo.command().end(), [](double v) { return std::abs(v) > 1.0; }));
  for (std::size_t c = 0; c < runtime::io::kFaultKinds; ++c) CHECK(rig.daq->injected(static_cast<FaultKind>(c)) == 0);
}

TEST_CASE("faults: NaN reading latches non_finite in its own cycle", "[faults]") {
  for (const FaultCase& c : kCases)
    if (c.fault.kind == FaultKind::kNanReading) {
      const CaseResult r = run_case(c);
      check_case(c, r);
      CHECK(std::isnan(r.event.value));
    }
}

TEST_CASE("faults: +Inf reading latches non_finite in its own cycle", "[faults]") {
  const FaultCase& c = find_case(FaultKind::kInfReading);
  const CaseResult r = run_case(c);
  check_case(c, r);
  CHECK(r.event.value == std::numeric_limits<double>::infinity());
}

TEST_CASE("faults: a stale frame (sequence not advancing) latches stale_sensor in its own cycle", "[faults]") {
  check_case(find_case(FaultKind::kStale), run_case(find_case(FaultKind::kStale)));
}

TEST_CASE("faults: a saturated A/D latches sensor_saturated in its own cycle", "[faults]") {
  check_case(find_case(FaultKind::kSaturated), run_case(find_case(FaultKind::kSaturated)));
}

TEST_CASE("faults: a converter error latches sensor_error in its own cycle", "[faults]") {
  check_case(find_case(FaultKind::kSampleError), run_case(find_case(FaultKind::kSampleError)));
  check_case(find_case(FaultKind::kReadFailure), run_case(find_case(FaultKind::kReadFailure)));
}

TEST_CASE("faults: a dropped D/A write latches actuator_fault and the retry delivers zero torque", "[faults]") {
  const FaultCase& c = find_case(FaultKind::kDropWrite);
  check_case(c, run_case(c));
}

TEST_CASE("faults: a slow cycle latches deadline_missed in its own cycle, or the next if late after the write", "[faults]") {
  const FaultCase& before = find_case(FaultKind::kSlowRead);
  const CaseResult a = run_case(before);
  check_case(before, a);
  CHECK(a.latch_cycle == before.fault.frame);
  CHECK(a.overruns == 1);  // the loop saw it too
  const FaultCase& after = find_case(FaultKind::kSlowWrite);
  const CaseResult b = run_case(after);
  check_case(after, b);
  CHECK(b.latch_cycle == after.fault.frame + 1);  // the late command had already gone out
  CHECK(b.overruns == 1);
}

TEST_CASE("faults: E-stop latches estop in its own cycle and stays latched after release", "[faults]") {
  const FaultCase& c = find_case(FaultKind::kEstop);
  const CaseResult r = run_case(c);
  check_case(c, r);
}

TEST_CASE("faults: a full cycle log counts every drop exactly and the event log keeps the fault", "[faults][log]") {
  // 64 records for 200 cycles and no consumer: the newest 136 are dropped and counted; the fault
  // at cycle 100 is among them, and its SafetyEvent still arrives through the event log.
  const FaultCase& c = find_case(FaultKind::kSaturated);
  const CaseResult r = run_case<64>(c);
  CHECK(r.records == 64);
  CHECK(r.dropped == kCycles - 64);
  CHECK(r.records + r.dropped == r.cycles);
  CHECK(r.log_consistent);
  REQUIRE(r.events == 1);
  CHECK(r.event.kind == SafetyFault::kSensorSaturated);
  CHECK(r.event.cycle == kAt);
}

TEST_CASE("faults: clear() is refused while the condition lasts and accepted after", "[faults]") {
  Rig<1024> rig;
  REQUIRE(rig.daq->schedule({FaultKind::kEstop, 50, 10}));
  REQUIRE(rig.loop->run(55) == RunResult::kCompleted);
  CHECK(rig.cycle->servo.latched());
  CHECK_FALSE(rig.cycle->servo.clear());  // E-stop still asserted (frames 50..59)
  REQUIRE(rig.loop->run(10) == RunResult::kCompleted);
  CHECK(rig.cycle->servo.clear());
  REQUIRE(rig.loop->run(10) == RunResult::kCompleted);
  CHECK_FALSE(rig.cycle->servo.latched());
  CHECK(rig.cycle->latches == 1);
  // The schedule is fixed-size and recycles spent entries.
  for (std::size_t k = 0; k < Daq::capacity(); ++k) CHECK(rig.daq->schedule({FaultKind::kStale, 1000 + k, 1}));
  CHECK_FALSE(rig.daq->schedule({FaultKind::kStale, 5000, 1}));
  CHECK(rig.daq->pending() == Daq::capacity());
  CHECK_FALSE(rig.daq->schedule({FaultKind::kSaturated, 0, 1, 99}));  // no such channel
  CHECK_FALSE(rig.daq->schedule({FaultKind::kSaturated, 0, 0}));      // no frames
}

TEST_CASE("faults: table", "[faults][table]") {
  std::printf("\n| fault class (injected at cycle %llu) | detected by | latency (cycles) | safe torque | event kind |\n",
              static_cast<unsigned long long>(kAt));
  std::printf("|---|---|---|---|---|\n");
  for (const FaultCase& c : kCases) {
    const CaseResult r = run_case(c);
    check_case(c, r);
    const char* by = "";
    switch (c.fault.kind) {
      case FaultKind::kNanReading:
      case FaultKind::kInfReading: by = "isfinite(q, qd)"; break;
      case FaultKind::kStale: by = "sequence counter (stale_cycles = 1)"; break;
      case FaultKind::kSaturated: by = "sample status kSaturated"; break;
      case FaultKind::kSampleError: by = "sample status kError"; break;
      case FaultKind::kReadFailure: by = "read() == false"; break;
      case FaultKind::kDropWrite: by = "write() == false -> trip(), retry"; break;
      case FaultKind::kSlowRead: by = "late-command guard before the write"; break;
      case FaultKind::kSlowWrite: by = "loop on_overrun -> next check"; break;
      case FaultKind::kEstop: by = "E-stop input"; break;
    }
    std::printf("| %s | %s | %llu | 0 N m (D/A code %d) | `%s` (joint %d, cycle %llu) |\n", c.name, by,
                static_cast<unsigned long long>(r.latch_cycle - c.fault.frame), zero_code(), to_string(r.event.kind),
                r.event.joint, static_cast<unsigned long long>(r.event.cycle));
  }
}

// ---- soak --------------------------------------------------------------------------------------

namespace {

std::uint64_t rss_bytes() noexcept {
  const int fd = ::open("/proc/self/statm", O_RDONLY);
  if (fd < 0) return 0;
  char buf[128];
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  if (n <= 0) return 0;
  buf[static_cast<std::size_t>(n)] = '\0';
  unsigned long long size = 0, resident = 0;
  if (std::sscanf(buf, "%llu %llu", &size, &resident) != 2) return 0;
  return resident * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
}

SafetyFault expected_for(FaultKind k) noexcept {
  switch (k) {
    case FaultKind::kNanReading:
    case FaultKind::kInfReading: return SafetyFault::kNonFinite;
    case FaultKind::kStale: return SafetyFault::kStaleSensor;
    case FaultKind::kSaturated: return SafetyFault::kSensorSaturated;
    case FaultKind::kSampleError:
    case FaultKind::kReadFailure: return SafetyFault::kSensorError;
    case FaultKind::kDropWrite: return SafetyFault::kActuatorFault;
    case FaultKind::kSlowRead:
    case FaultKind::kSlowWrite: return SafetyFault::kDeadlineMissed;
    case FaultKind::kEstop: return SafetyFault::kEstop;
  }
  return SafetyFault::kNone;
}

constexpr std::size_t kSoakLog = 1 << 15;

// Random faults and clears around FaultCycle: when the arm is running and the gap has passed, one
// random fault is scheduled for the next frame; its latch (kind, latency) is checked; zero torque
// is checked on every latched cycle; 20 cycles after the fault ends, clear() is tried each cycle.
struct SoakCycle {
  using Inner = FaultCycle<RingLog<Record, kSoakLog>>;
  Inner& inner;
  runtime::io::GaussianNoise rng{2026};
  std::uint64_t next_fault = 500;
  bool armed = false;  // a fault is scheduled and not yet latched
  std::uint64_t fault_frame = 0, fault_end = 0;
  FaultKind fault_kind = FaultKind::kEstop;
  // Results
  std::uint64_t injected = 0, latched_ok = 0, wrong_kind = 0, too_late = 0, schedule_full = 0;
  std::uint64_t nonzero_latched = 0, clears = 0, unexpected_latches = 0, unexpected_latency = 0;
  std::array<std::uint64_t, 3> latency{};  // 0, 1, >1 cycles
  std::array<std::uint64_t, runtime::io::kFaultKinds> per_kind{};
  std::int32_t zero = zero_code();

  explicit SoakCycle(Inner& c) noexcept : inner(c) {}

  std::uint64_t uniform(std::uint64_t n) noexcept { return rng.next_u64() % n; }

  void step(std::uint64_t i, TimeNs release) noexcept {
    if (!armed && !inner.servo.latched() && i + 1 >= next_fault) schedule(i);
    inner.step(i, release);
    const auto& safety = inner.servo.safety();
    if (safety.latched()) {
      for (std::size_t j = 0; j < kN; ++j)
        if (inner.servo.command()[j] != 0.0 || inner.sim.last_write()[j].counts != zero) {
          ++nonzero_latched;
          break;
        }
    }
    if (armed) {
      if (safety.latched()) {
        armed = false;
        const std::uint64_t late = safety.fault().cycle - fault_frame;
        ++latency[late > 1 ? 2 : late];
        // Latency 1 is expected of exactly one class: lateness after the write.
        if (late != (fault_kind == FaultKind::kSlowWrite ? 1u : 0u)) ++unexpected_latency;
        if (safety.fault().cycle < fault_frame) ++unexpected_latches;
        if (safety.fault().kind != expected_for(fault_kind)) ++wrong_kind;
        else ++latched_ok;
      } else if (i > fault_frame) {
        ++too_late;
        armed = false;
      }
    } else if (safety.latched()) {
      if (i >= fault_end + 20 && inner.servo.clear()) {
        ++clears;
        next_fault = i + 50 + uniform(1500);
      }
    }
  }
  void on_overrun(std::uint64_t i, std::uint32_t n) noexcept { inner.on_overrun(i, n); }
  void on_fault(const LoopFault& f) noexcept { inner.on_fault(f); }

 private:
  void schedule(std::uint64_t i) noexcept {
    InjectedFault f;
    f.kind = static_cast<FaultKind>(uniform(runtime::io::kFaultKinds));
    f.frame = i + 1 > next_fault ? i + 1 : next_fault;
    f.frames = static_cast<std::uint32_t>(1 + uniform(f.kind == FaultKind::kEstop ? 50 : 3));
    const bool per_sample = f.kind == FaultKind::kNanReading || f.kind == FaultKind::kInfReading ||
                            f.kind == FaultKind::kSaturated || f.kind == FaultKind::kSampleError;
    f.channel = per_sample ? static_cast<int>(uniform(2 * kN + 1)) - 1 : -1;
    if (f.kind == FaultKind::kSlowRead || f.kind == FaultKind::kSlowWrite)
      f.extra_ns = kPeriod + 1 + static_cast<TimeNs>(uniform(static_cast<std::uint64_t>(2 * kPeriod)));
    if (!inner.daq.schedule(f)) {
      ++schedule_full;
      return;
    }
    armed = true;
    fault_frame = f.frame;
    fault_end = f.frame + f.frames;
    fault_kind = f.kind;
    ++injected;
    ++per_kind[static_cast<std::size_t>(f.kind)];
  }
};

void soak(std::uint64_t n_cycles) {
  using Log = RingLog<Record, kSoakLog>;
  Rig<kSoakLog> rig;
  SoakCycle soak_cycle(*rig.cycle);
  FixedRateLoop<ManualClock, SoakCycle> loop(rig.clock, soak_cycle, LoopConfig{.period_ns = kPeriod, .fault_after_overruns = 0});

  // The consumer thread: drains both logs, checks the cycle log's accounting as it goes, samples RSS.
  // Its storage is sized and touched here, so that what it keeps does not show as growth.
  struct Consumer {
    std::uint64_t records = 0, gaps = 0, latched_now = 0, events = 0, max_rss = 0, warm_rss = 0;
    bool consistent = true;
    std::uint64_t expected_next = 0, drops_seen = 0;
    std::vector<std::uint64_t> event_cycles = std::vector<std::uint64_t>(1 << 16);
    std::vector<std::uint64_t> latched_now_cycles = std::vector<std::uint64_t>(1 << 16);
  } consumer;
  std::atomic<bool> stop{false};
  Log& log = *rig.log;
  EventLog& events = *rig.events;
  const std::uint64_t rss_before = rss_bytes();
  consumer.max_rss = rss_before;
  std::thread drain([&] {
    auto take = [&](const Record& rec) {
      ++consumer.records;
      if (rec.cycle != consumer.expected_next || rec.drops_before != consumer.drops_seen) {
        ++consumer.gaps;
        if (rec.cycle - consumer.expected_next != rec.drops_before - consumer.drops_seen) consumer.consistent = false;
      }
      consumer.expected_next = rec.cycle + 1;
      consumer.drops_seen = rec.drops_before;
      if (rec.latched_now) {
        if (consumer.latched_now < consumer.latched_now_cycles.size()) consumer.latched_now_cycles[consumer.latched_now] = rec.cycle;
        ++consumer.latched_now;
      }
    };
    auto take_event = [&](const SafetyEvent& e) {
      if (consumer.events < consumer.event_cycles.size()) consumer.event_cycles[consumer.events] = e.cycle;
      ++consumer.events;
    };
    auto last_sample = std::chrono::steady_clock::now();
    for (;;) {
      const bool stopping = stop.load(std::memory_order_acquire);
      const std::size_t n = log.drain(take) + events.drain(take_event);
      if (std::chrono::steady_clock::now() - last_sample > std::chrono::milliseconds(50)) {
        const std::uint64_t rss = rss_bytes();
        consumer.max_rss = std::max(consumer.max_rss, rss);
        if (consumer.warm_rss == 0 && consumer.records >= n_cycles / 10) consumer.warm_rss = rss;  // after 10 % of the run
        last_sample = std::chrono::steady_clock::now();
      }
      if (stopping) {
        log.drain(take);
        events.drain(take_event);
        break;
      }
      if (n == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });

  std::uint64_t allocations = 0;
  RunResult result{};
  const auto t0 = std::chrono::steady_clock::now();
  {
    const test_support::CountAllocations counting;  // this thread only: the loop
    result = loop.run(n_cycles);
    allocations = counting.count();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stop.store(true, std::memory_order_release);
  drain.join();
  const std::uint64_t rss_after = rss_bytes();
  consumer.max_rss = std::max(consumer.max_rss, rss_after);
  if (consumer.warm_rss == 0) consumer.warm_rss = rss_after;  // a run too short to sample
  const std::uint64_t dropped = log.dropped();
  if (consumer.expected_next != n_cycles && n_cycles - consumer.expected_next != dropped - consumer.drops_seen)
    consumer.consistent = false;

  const auto& st = loop.stats();
  std::printf("\nsoak: %llu cycles in %.2f s wall (%.2f us/cycle, %.0fx real time); allocations in the loop %llu; "
              "RSS before %.2f MiB, at 10 %% %.2f MiB, max %.2f MiB, after %.2f MiB\n",
              static_cast<unsigned long long>(st.cycles), wall, 1e6 * wall / static_cast<double>(st.cycles),
              static_cast<double>(st.cycles) * 1e-3 / wall, static_cast<unsigned long long>(allocations),
              static_cast<double>(rss_before) / 1048576.0, static_cast<double>(consumer.warm_rss) / 1048576.0,
              static_cast<double>(consumer.max_rss) / 1048576.0,
              static_cast<double>(rss_after) / 1048576.0);
  std::printf("soak: faults injected %llu (latched right %llu, wrong kind %llu, too late %llu; latency 0: %llu, 1: %llu, >1: %llu), "
              "clears %llu, schedule full %llu, unexplained latches %llu, non-zero torque while latched %llu\n",
              static_cast<unsigned long long>(soak_cycle.injected), static_cast<unsigned long long>(soak_cycle.latched_ok),
              static_cast<unsigned long long>(soak_cycle.wrong_kind), static_cast<unsigned long long>(soak_cycle.too_late),
              static_cast<unsigned long long>(soak_cycle.latency[0]), static_cast<unsigned long long>(soak_cycle.latency[1]),
              static_cast<unsigned long long>(soak_cycle.latency[2]), static_cast<unsigned long long>(soak_cycle.clears),
              static_cast<unsigned long long>(soak_cycle.schedule_full), static_cast<unsigned long long>(soak_cycle.unexpected_latches),
              static_cast<unsigned long long>(soak_cycle.nonzero_latched));
  std::printf("soak: log records %llu + dropped %llu = %llu (cycles %llu), gaps %llu; events %llu, latches %llu; overruns %llu\n",
              static_cast<unsigned long long>(consumer.records), static_cast<unsigned long long>(dropped),
              static_cast<unsigned long long>(consumer.records + dropped), static_cast<unsigned long long>(st.cycles),
              static_cast<unsigned long long>(consumer.gaps), static_cast<unsigned long long>(consumer.events),
              static_cast<unsigned long long>(rig.cycle->latches), static_cast<unsigned long long>(st.overruns));

  std::printf("soak: per kind:");
  for (std::size_t k = 0; k < runtime::io::kFaultKinds; ++k)
    std::printf(" %s %llu", runtime::io::to_string(static_cast<FaultKind>(k)), static_cast<unsigned long long>(soak_cycle.per_kind[k]));
  std::printf("\n");

  CHECK(result == RunResult::kCompleted);
  CHECK(st.cycles == n_cycles);
  CHECK(allocations == 0);
  // Bounded memory: resident memory may grow by the consumer thread's start (stack, arena), once,
  // and not with the cycles run: from 10 % of the run to its end it stays put (page granularity).
  CHECK(consumer.max_rss <= rss_before + 2 * 1048576);
  CHECK(consumer.max_rss <= consumer.warm_rss + 256 * 1024);
  CHECK(consumer.records + dropped == n_cycles);
  CHECK(consumer.consistent);
  CHECK(events.dropped() == 0);
  CHECK(consumer.events == rig.cycle->latches);
  REQUIRE(consumer.events <= consumer.event_cycles.size());
  if (dropped == 0) {
    CHECK(consumer.latched_now == consumer.events);
    CHECK(std::equal(consumer.event_cycles.begin(), consumer.event_cycles.begin() + static_cast<std::ptrdiff_t>(consumer.events),
                     consumer.latched_now_cycles.begin()));
  }
  // Every fault latched with the right kind within a cycle, zero torque throughout, and nothing latched without a fault.
  CHECK(soak_cycle.injected >= n_cycles / 2000);
  CHECK(soak_cycle.latched_ok == soak_cycle.injected - (soak_cycle.armed ? 1 : 0));
  CHECK(soak_cycle.wrong_kind == 0);
  CHECK(soak_cycle.too_late == 0);
  CHECK(soak_cycle.latency[2] == 0);
  CHECK(soak_cycle.unexpected_latency == 0);
  CHECK(soak_cycle.latency[1] == soak_cycle.per_kind[static_cast<std::size_t>(FaultKind::kSlowWrite)] -
                                     (soak_cycle.armed && soak_cycle.fault_kind == FaultKind::kSlowWrite ? 1 : 0));
  CHECK(soak_cycle.nonzero_latched == 0);
  CHECK(soak_cycle.unexpected_latches == 0);
  CHECK(rig.cycle->latches == soak_cycle.latched_ok + soak_cycle.wrong_kind);
  CHECK(soak_cycle.schedule_full == 0);
  for (std::size_t k = 0; k < runtime::io::kFaultKinds; ++k) CHECK(soak_cycle.per_kind[k] > 0);
}

}  // namespace

TEST_CASE("soak: 1e5 simulated cycles on ur3 with random faults and clears", "[faults][soak]") { soak(100'000); }

// The full soak of the issue: hidden from the default run; ctest runs it as "runtime:soak 1e7" (label long).
TEST_CASE("soak: 1e7 simulated cycles on ur3 with random faults and clears", "[.soak_long]") { soak(10'000'000); }
