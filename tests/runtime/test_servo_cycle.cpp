// runtime::core::ServoCycle (core/servo_cycle.hpp) on its own: a two-joint card whose frames the
// test writes (ScriptedDaq) and a controller that counts its calls, so that each step of the
// cycle — read, sample statuses to the monitor, update, check, write and the failed-write path —
// is seen directly: which fault latches on which joint in which cycle, that the controller never
// sees a bad frame, that the D/A gets the zero code, that a latch is reported once, and that
// nothing allocates. tests/runtime/test_faults.cpp runs the same component on the UR3 under every
// injected fault class; the last test is the example of docs/runtime.md.

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <type_traits>

#include "alloc_count.hpp"
#include "report_rrr.hpp"
#include "runtime/control/gains.hpp"
#include "runtime/control/servo.hpp"
#include "runtime/core/clock.hpp"
#include "runtime/core/loop.hpp"
#include "runtime/core/safety.hpp"
#include "runtime/core/servo_cycle.hpp"
#include "runtime/io/daq.hpp"
#include "runtime/io/fault_daq.hpp"
#include "runtime/io/sim_daq.hpp"

namespace {

using namespace runtime::core;
using runtime::io::ChannelDescriptor;
using runtime::io::Counts;
using runtime::io::FaultKind;
using runtime::io::SampleStatus;

constexpr TimeNs kPeriod = kDefaultPeriodNs;
using Vec2 = std::array<double, 2>;

// 16-bit converters; the D/A is laid out two's-complement style so that 0 N m has an exact code.
constexpr ChannelDescriptor kAngle{16, -4.0, 4.0, "rad"};
constexpr ChannelDescriptor kSpeed{16, -8.0, 8.0, "rad/s"};
constexpr ChannelDescriptor kTorque{16, -10.0, 10.0 - 10.0 / 32768.0, "N m"};
constexpr std::int32_t kZeroCode = 32768;

// A/D q1 q2 qd1 qd2 from `value` (status forced where `status` is not kOk), D/A tau1 tau2; the
// next `fail_writes` writes are not delivered.
struct ScriptedDaq {
  std::array<ChannelDescriptor, 4> in{kAngle, kAngle, kSpeed, kSpeed};
  std::array<ChannelDescriptor, 2> out{kTorque, kTorque};
  std::size_t n_in = 4;
  std::array<double, 4> value{0.5, -0.25, 1.0, -2.0};
  std::array<SampleStatus, 4> status{};
  bool fail_read = false;
  int fail_writes = 0;
  std::array<Counts, 2> held{};  // what the D/A holds
  std::uint64_t reads = 0, writes = 0, delivered = 0;
  const char* error_ = "";

  std::span<const ChannelDescriptor> channels_in() const noexcept { return {in.data(), n_in}; }
  std::span<const ChannelDescriptor> channels_out() const noexcept { return out; }
  const char* error() const noexcept { return error_; }
  bool read(std::span<Counts> frame) noexcept {
    ++reads;
    if (frame.size() != n_in) return false;
    for (std::size_t i = 0; i < n_in; ++i) {
      frame[i] = fail_read ? Counts{0, SampleStatus::kError} : runtime::io::to_counts(in[i], value[i]);
      if (status[i] != SampleStatus::kOk) frame[i].status = status[i];
    }
    error_ = fail_read ? "scripted read failure" : "";
    return !fail_read;
  }
  bool write(std::span<const Counts> frame) noexcept {
    ++writes;
    if (fail_writes > 0) {
      --fail_writes;
      error_ = "scripted dropped write";
      return false;
    }
    for (std::size_t j = 0; j < 2; ++j) held[j] = frame[j];
    ++delivered;
    return true;
  }
};
static_assert(runtime::io::DaqBackend<ScriptedDaq>);

// τ = (1 − 2 q1, 0.5 − q̇2): non-zero at the scripted state, so a zero command means the monitor.
struct CountingController {
  static constexpr int kDof = 2;
  std::uint64_t calls = 0, last_cycle = 0;
  Vec2 last_q{}, last_qd{};
  Vec2 update(std::uint64_t cycle, TimeNs, const Vec2& q, const Vec2& qd) noexcept {
    ++calls;
    last_cycle = cycle;
    last_q = q;
    last_qd = qd;
    return {1.0 - 2.0 * q[0], 0.5 - qd[1]};
  }
};
static_assert(CycleController<CountingController>);

SafetyLimits<2> limits(std::uint32_t stale_cycles = 3) {
  SafetyLimits<2> l;
  l.q_min = {-3.0, -3.0};
  l.q_max = {3.0, 3.0};
  l.qd_max = {6.0, 6.0};
  l.tau_max = {9.0, 9.0};
  l.stale_cycles = stale_cycles;
  return l;
}

// The scripted card itself, or a FaultInjectingDaq around it.
template <class Daq>
struct CardAnd {
  ScriptedDaq card;
  Daq injector{card};
  Daq& daq() noexcept { return injector; }
};
template <>
struct CardAnd<ScriptedDaq> {
  ScriptedDaq card;
  ScriptedDaq& daq() noexcept { return card; }
};

template <class Daq = ScriptedDaq>
struct Rig : CardAnd<Daq> {
  using Cycle = ServoCycle<Daq, CountingController, ManualClock>;
  CountingController controller;
  ManualClock clock{0};
  Cycle cycle;

  explicit Rig(std::uint32_t stale_cycles = 3) : cycle(this->daq(), controller, clock, limits(stale_cycles), kPeriod) {
    if constexpr (!std::is_same_v<Daq, ScriptedDaq>) this->injector.set_clock(&clock);
  }

  // One cycle released at i periods, the clock at the release.
  const CycleReport& step(std::uint64_t i) {
    clock.set_ns(static_cast<TimeNs>(i) * kPeriod);
    cycle.step(i, static_cast<TimeNs>(i) * kPeriod);
    return cycle.report();
  }
  bool zero_held() const { return this->card.held[0].counts == kZeroCode && this->card.held[1].counts == kZeroCode; }
};

static_assert(LoopCycle<ServoCycle<ScriptedDaq, CountingController, ManualClock>>);

}  // namespace

TEST_CASE("servo cycle: read, update and write in order, the controller's command on the D/A", "[servo_cycle]") {
  Rig<> rig;
  auto& cycle = rig.cycle;
  rig.clock.set_ns(0);
  cycle.read(0);
  CHECK(rig.card.reads == 1);
  CHECK(rig.controller.calls == 0);
  CHECK(cycle.input().q[0] == Approx(0.5).margin(kAngle.lsb()));
  CHECK(cycle.input().q[1] == Approx(-0.25).margin(kAngle.lsb()));
  CHECK(cycle.input().qd[0] == Approx(1.0).margin(kSpeed.lsb()));
  CHECK(cycle.input().qd[1] == Approx(-2.0).margin(kSpeed.lsb()));
  cycle.update(0, 0);
  CHECK(rig.controller.calls == 1);
  CHECK(rig.controller.last_q == cycle.input().q);
  CHECK(rig.controller.last_qd == cycle.input().qd);
  CHECK(rig.card.writes == 0);
  const Vec2 expected{1.0 - 2.0 * cycle.input().q[0], 0.5 - cycle.input().qd[1]};
  CHECK(cycle.command() == expected);
  cycle.write(0);
  CHECK(rig.card.writes == 1);
  for (std::size_t j = 0; j < 2; ++j) CHECK(rig.card.held[j].counts == runtime::io::to_counts(kTorque, expected[j]).counts);
  CHECK(cycle.written()[0].counts == rig.card.held[0].counts);
  const CycleReport& r = cycle.report();
  CHECK(r.cycle == 0);
  CHECK(r.read_ok);
  CHECK(r.controller_ran);
  CHECK(r.write_ok);
  CHECK_FALSE(r.write_retried);
  CHECK_FALSE(r.late);
  CHECK(r.found == SafetyFault::kNone);
  CHECK_FALSE(r.latched);
  CHECK_FALSE(r.latched_now);
  // step() is the three in a row.
  for (std::uint64_t i = 1; i < 50; ++i) CHECK_FALSE(rig.step(i).latched);
  CHECK(rig.controller.calls == 50);
  CHECK(rig.card.writes == 50);
}

TEST_CASE("servo cycle: a sample status latches its fault on its joint and the controller never sees the frame", "[servo_cycle]") {
  struct Case {
    const char* name;
    int channel;  // -1: the whole read fails
    SampleStatus status;
    SafetyFault expected;
    int joint;
  };
  const std::array<Case, 6> cases{{
      {"A/D error on q2", 1, SampleStatus::kError, SafetyFault::kSensorError, 1},
      {"A/D error on qd1", 2, SampleStatus::kError, SafetyFault::kSensorError, 0},
      {"stale flag on q1", 0, SampleStatus::kStale, SafetyFault::kStaleSensor, 0},
      {"saturated qd2", 3, SampleStatus::kSaturated, SafetyFault::kSensorSaturated, 1},
      {"saturated q1", 0, SampleStatus::kSaturated, SafetyFault::kSensorSaturated, 0},
      {"read failure", -1, SampleStatus::kError, SafetyFault::kSensorError, 0},
  }};
  for (const Case& c : cases) {
    INFO(c.name);
    Rig<> rig;
    for (std::uint64_t i = 0; i < 3; ++i) REQUIRE_FALSE(rig.step(i).latched);
    if (c.channel < 0) {
      rig.card.fail_read = true;
    } else {
      rig.card.status[static_cast<std::size_t>(c.channel)] = c.status;
    }
    const CycleReport r = rig.step(3);
    CHECK(r.read_ok == (c.channel >= 0));
    CHECK_FALSE(r.controller_ran);
    CHECK(rig.controller.calls == 3);  // the bad frame never reached it
    CHECK(r.found == c.expected);
    CHECK(r.latched);
    CHECK(r.latched_now);
    CHECK(rig.cycle.safety().fault().kind == c.expected);
    CHECK(rig.cycle.safety().fault().joint == c.joint);
    CHECK(rig.cycle.safety().fault().cycle == 3);
    CHECK(rig.cycle.command() == Vec2{0.0, 0.0});
    CHECK(rig.zero_held());
    // The frame is good again: still latched, reported once, zero torque, no controller.
    rig.card.fail_read = false;
    rig.card.status = {};
    const CycleReport next = rig.step(4);
    CHECK(next.latched);
    CHECK_FALSE(next.latched_now);
    CHECK(next.found == SafetyFault::kNone);
    CHECK_FALSE(next.controller_ran);
    CHECK(rig.zero_held());
    CHECK(rig.cycle.clear());
    CHECK(rig.step(5).controller_ran);
    CHECK_FALSE(rig.zero_held());
  }
}

TEST_CASE("servo cycle: a value the converter cannot encode is a sensor error, never a command", "[servo_cycle]") {
  Rig<> rig;
  rig.step(0);
  rig.card.value[1] = std::numeric_limits<double>::quiet_NaN();  // to_counts: kError
  const CycleReport r = rig.step(1);
  CHECK(r.found == SafetyFault::kSensorError);
  CHECK(rig.cycle.safety().fault().joint == 1);
  CHECK(rig.controller.calls == 1);
  CHECK(rig.zero_held());
}

TEST_CASE("servo cycle: the DAQ's own decode, sample counter and E-stop are used when it has them", "[servo_cycle]") {
  using Injecting = runtime::io::FaultInjectingDaq<ScriptedDaq>;
  SECTION("a NaN after decoding (status kOk) latches non_finite; the controller does not run") {
    Rig<Injecting> rig;
    REQUIRE(rig.daq().schedule({FaultKind::kNanReading, 2, 1, 3}));  // qd2
    rig.step(0);
    rig.step(1);
    const CycleReport r = rig.step(2);
    CHECK(r.found == SafetyFault::kNonFinite);
    CHECK(rig.cycle.safety().fault().joint == 1);
    CHECK(std::isnan(rig.cycle.safety().fault().value));
    CHECK(rig.controller.calls == 2);
    CHECK(rig.zero_held());
  }
  SECTION("a frame repeated with its sequence stuck latches stale_sensor in that cycle") {
    Rig<Injecting> rig(1);
    REQUIRE(rig.daq().schedule({FaultKind::kStale, 2, 1}));
    rig.step(0);
    rig.step(1);
    CHECK(rig.step(2).found == SafetyFault::kStaleSensor);
    CHECK(rig.cycle.safety().fault().cycle == 2);
  }
  SECTION("the card's E-stop input latches estop") {
    Rig<Injecting> rig;
    REQUIRE(rig.daq().schedule({FaultKind::kEstop, 1, 1}));
    rig.step(0);
    CHECK(rig.step(1).found == SafetyFault::kEstop);
  }
  SECTION("without a DAQ counter, identical frames are not stale: the cycle counts its reads") {
    Rig<> rig(1);
    for (std::uint64_t i = 0; i < 20; ++i) CHECK_FALSE(rig.step(i).latched);
    CHECK(rig.cycle.input().sequence == 20);
  }
}

TEST_CASE("servo cycle: a failed write latches actuator_fault and writes zero again in the same cycle", "[servo_cycle]") {
  SECTION("a transient drop: the retry delivers zero torque") {
    Rig<> rig;
    for (std::uint64_t i = 0; i < 3; ++i) rig.step(i);
    REQUIRE_FALSE(rig.zero_held());
    rig.card.fail_writes = 1;
    const CycleReport r = rig.step(3);
    CHECK(rig.card.writes == 3 + 2);
    CHECK(r.write_retried);
    CHECK(r.write_ok);
    CHECK(r.found == SafetyFault::kActuatorFault);
    CHECK(r.latched_now);
    CHECK(rig.cycle.safety().fault().kind == SafetyFault::kActuatorFault);
    CHECK(rig.cycle.safety().fault().cycle == 3);
    CHECK(rig.cycle.command() == Vec2{0.0, 0.0});
    CHECK(rig.zero_held());
    CHECK_FALSE(rig.cycle.clear());  // tripped after the check: no check has passed since
    const CycleReport next = rig.step(4);
    CHECK(next.found == SafetyFault::kNone);
    CHECK(rig.card.writes == 5 + 1);
    CHECK(rig.cycle.clear());
    CHECK(rig.step(5).controller_ran);
  }
  SECTION("a dead D/A path: the next check still sees it, clear() waits for a delivered write") {
    Rig<> rig;
    for (std::uint64_t i = 0; i < 3; ++i) rig.step(i);
    const std::array<Counts, 2> before = rig.card.held;
    rig.card.fail_writes = 2;
    const CycleReport r = rig.step(3);
    CHECK(r.write_retried);
    CHECK_FALSE(r.write_ok);
    CHECK(r.latched_now);
    CHECK(rig.card.held[0].counts == before[0].counts);  // the drive keeps its last command
    const CycleReport next = rig.step(4);                 // this write goes through
    CHECK(next.found == SafetyFault::kActuatorFault);     // from the failed retry of cycle 3
    CHECK(next.write_ok);
    CHECK_FALSE(next.latched_now);
    CHECK(rig.zero_held());
    CHECK_FALSE(rig.cycle.clear());
    CHECK(rig.step(5).found == SafetyFault::kNone);
    CHECK(rig.cycle.clear());
  }
}

TEST_CASE("servo cycle: the first fault stays latched and is reported once per latch", "[servo_cycle]") {
  Rig<> rig;
  std::uint64_t reported = 0;
  SafetyEvent first{};
  for (std::uint64_t i = 0; i < 12; ++i) {
    rig.cycle.set_estop(i >= 2 && i <= 4);
    rig.card.status[1] = i == 3 ? SampleStatus::kError : SampleStatus::kOk;  // a second fault while latched
    rig.card.status[0] = i == 9 ? SampleStatus::kSaturated : SampleStatus::kOk;  // a new one after the clear
    const CycleReport& r = rig.step(i);
    if (r.latched_now) {
      if (reported++ == 0) first = rig.cycle.safety().fault();
    }
    if (i >= 2 && i <= 4) {
      CHECK(r.latched);
      CHECK(rig.cycle.safety().fault().kind == SafetyFault::kEstop);  // the first wins
      CHECK(rig.cycle.safety().fault().cycle == 2);
      CHECK_FALSE(rig.cycle.clear());  // the E-stop is still asserted
    }
    if (i == 5) CHECK(rig.cycle.clear());
    if (i >= 9) {
      CHECK(r.latched);
      CHECK(rig.cycle.safety().fault().kind == SafetyFault::kSensorSaturated);
      CHECK(rig.cycle.safety().fault().cycle == 9);
    }
  }
  CHECK(reported == 2);
  CHECK(first.kind == SafetyFault::kEstop);
  CHECK(first.cycle == 2);
}

TEST_CASE("servo cycle: late commands and loop overruns latch deadline_missed", "[servo_cycle]") {
  SECTION("late before the write: the guard latches in the same cycle") {
    Rig<> rig;
    rig.step(0);
    rig.clock.set_ns(kPeriod);
    rig.cycle.read(1);
    rig.clock.advance_ns(kPeriod + 1);  // the controller took more than a period
    rig.cycle.update(1, kPeriod);
    rig.cycle.write(1);
    CHECK(rig.cycle.report().late);
    CHECK(rig.cycle.report().found == SafetyFault::kDeadlineMissed);
    CHECK(rig.cycle.safety().fault().cycle == 1);
    CHECK(rig.zero_held());
  }
  SECTION("late after the write, in FixedRateLoop: on_overrun latches at the next check") {
    Rig<> rig;
    static constexpr std::array<TimeNs, 6> kScript{0, 0, 0, 0, 0, 3 * kPeriod / 2};  // cycle 5 overruns
    rig.clock.set_compute_script(kScript, 0);
    FixedRateLoop loop(rig.clock, rig.cycle, LoopConfig{.period_ns = kPeriod, .fault_after_overruns = 0});
    REQUIRE(loop.run(10) == RunResult::kCompleted);
    CHECK(loop.stats().overruns == 1);
    CHECK(rig.cycle.safety().fault().kind == SafetyFault::kDeadlineMissed);
    CHECK(rig.cycle.safety().fault().cycle == 6);
  }
  SECTION("the loop's overrun fault latches between cycles and the next report carries it") {
    Rig<> rig;
    rig.step(7);
    rig.cycle.on_fault(LoopFault{7, 10, 1000});
    CHECK(rig.cycle.latched());
    const CycleReport& r = rig.step(8);
    CHECK(r.latched_now);
    CHECK(rig.cycle.safety().fault().kind == SafetyFault::kDeadlineMissed);
    CHECK(rig.cycle.safety().fault().cycle == 7);
    CHECK_FALSE(rig.step(9).latched_now);
  }
}

TEST_CASE("servo cycle: a DAQ without q, qd inputs and tau outputs for every joint is refused at construction", "[servo_cycle]") {
  ScriptedDaq card;
  CountingController controller;
  ManualClock clock;
  card.n_in = 2;  // positions only
  CHECK_THROWS_AS((ServoCycle<ScriptedDaq, CountingController, ManualClock>(card, controller, clock, limits())),
                  std::invalid_argument);
}

TEST_CASE("servo cycle: nothing allocates in the cycle, faults and the failed-write path included", "[servo_cycle][alloc]") {
  Rig<runtime::io::FaultInjectingDaq<ScriptedDaq>> rig;
  std::uint64_t allocations = 0, latches = 0;
  {
    const test_support::CountAllocations counting;
    for (std::uint64_t i = 0; i < 2000; ++i) {
      if (i % 100 == 10) rig.daq().schedule({static_cast<FaultKind>((i / 100) % runtime::io::kFaultKinds), i + 1, 2, -1, 2 * kPeriod});
      rig.card.fail_writes = i % 100 == 50 ? 2 : 0;
      rig.card.status[2] = i % 100 == 70 ? SampleStatus::kSaturated : SampleStatus::kOk;
      rig.cycle.set_estop(i % 100 == 80);
      latches += rig.step(i).latched_now;
      if (i % 100 == 95) rig.cycle.clear();
    }
    allocations = counting.count();
  }
  CHECK(allocations == 0);
  CHECK(latches >= 10);
}

// ---- docs/runtime.md, "The servo cycle": the example, as it stands there -----------------------

namespace docs_example {

using Model = report_rrr::Kernels;
using Vec = std::array<double, Model::kDof>;
using Card = runtime::io::SimulatedDaq<Model>;

// The controller: computed torque to a fixed pose.
struct Hold {
  static constexpr int kDof = Model::kDof;
  runtime::control::Servo<Model> servo{runtime::control::Law::kComputedTorque,
                                       runtime::control::critically_damped<kDof>(25.0)};
  runtime::control::Desired<kDof> pose{{0.3, 0.5, -0.8}, {}, {}};
  Vec update(std::uint64_t, TimeNs, const Vec& q, const Vec& qd) noexcept { return servo.torque(q, qd, pose); }
};

// In simulation the arm behind the card moves after each cycle; on hardware ServoCycle is the loop's cycle.
struct Simulated {
  ServoCycle<Card, Hold, ManualClock>& servo;
  Card& card;
  void step(std::uint64_t i, TimeNs release) noexcept {
    servo.step(i, release);
    card.step(1e-3);
  }
  void on_overrun(std::uint64_t i, std::uint32_t n) noexcept { servo.on_overrun(i, n); }
  void on_fault(const LoopFault& f) noexcept { servo.on_fault(f); }
};

}  // namespace docs_example

TEST_CASE("docs: a ServoCycle in FixedRateLoop holds the arm, and an E-stop latches zero torque", "[servo_cycle][docs]") {
  using namespace docs_example;
  Card::Config config;  // 16-bit A/D for q then qd, D/A for tau
  config.position.fill({{16, -3.2, 3.2, "rad"}});
  config.velocities = true;
  config.velocity.fill({{16, -10.0, 10.0, "rad/s"}});
  config.drive.fill({{16, -25.0, 25.0, "N m"}});
  SafetyLimits<3> limits;
  limits.q_min.fill(-3.0);
  limits.q_max.fill(3.0);
  limits.qd_max.fill(3.0);
  limits.tau_max.fill(20.0);

  auto card = std::make_unique<Card>(config);
  card->reset({0.3, 0.5, -0.8}, {});
  Hold hold;
  ManualClock clock;  // MonotonicClock on hardware
  ServoCycle<Card, Hold, ManualClock> servo(*card, hold, clock, limits);
  Simulated cycle{servo, *card};
  FixedRateLoop loop(clock, cycle);

  REQUIRE(loop.run(1000) == RunResult::kCompleted);
  CHECK_FALSE(servo.latched());
  servo.set_estop(true);
  loop.run(1);
  CHECK(servo.report().latched_now);
  CHECK(servo.safety().fault().kind == SafetyFault::kEstop);
  CHECK(servo.command() == Vec{});
  // The arm held its pose for the first second.
  CHECK(std::abs(card->plant().q()[1] - 0.5) < 1e-3);
}
