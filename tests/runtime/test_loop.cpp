// Fixed-rate loop, safety latch and SPSC log (runtime/core), all on an injected ManualClock:
// nothing here sleeps.

#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include <unistd.h>

#include "alloc_count.hpp"
#include "runtime/core/clock.hpp"
#include "runtime/core/loop.hpp"
#include "runtime/core/ring_log.hpp"
#include "runtime/core/safety.hpp"


namespace {

using namespace runtime::core;

constexpr TimeNs kP = kDefaultPeriodNs;  // 1 ms
constexpr TimeNs kStart = 5 * kNsPerSecond;

// A cycle that records when it ran.
struct RecordingCycle {
  explicit RecordingCycle(ManualClock* c) : clock(c) {}
  ManualClock* clock = nullptr;
  std::vector<TimeNs> release;  // t argument
  std::vector<TimeNs> now;      // clock at step
  std::vector<std::uint64_t> index;
  std::vector<std::uint32_t> overrun_consecutive;
  int faults = 0;
  LoopFault last_fault{};

  void step(std::uint64_t i, TimeNs t) {
    index.push_back(i);
    release.push_back(t);
    now.push_back(clock->now_ns());
  }
  void on_overrun(std::uint64_t, std::uint32_t consecutive) {
    overrun_consecutive.push_back(consecutive);
  }
  void on_fault(const LoopFault& f) {
    ++faults;
    last_fault = f;
  }
};

}  // namespace

TEST_CASE("loop: cycles run at exact period boundaries", "[loop]") {
  ManualClock clock(kStart);
  RecordingCycle cycle{&clock};
  cycle.release.reserve(16);
  cycle.now.reserve(16);
  cycle.index.reserve(16);
  const std::array<TimeNs, 1> compute{300'000};
  clock.set_compute_script(compute, 300'000);  // every cycle takes 0.3 ms
  FixedRateLoop loop(clock, cycle);
  REQUIRE(loop.run(10) == RunResult::kCompleted);
  REQUIRE(cycle.release.size() == 10);
  for (std::size_t i = 0; i < 10; ++i) {
    CHECK(cycle.index[i] == i);
    CHECK(cycle.release[i] == kStart + static_cast<TimeNs>(i) * kP);
    CHECK(cycle.now[i] == cycle.release[i]);
  }
  CHECK(loop.stats().overruns == 0);
  CHECK(loop.stats().cycles == 10);
  CHECK(clock.now_ns() == kStart + 9 * kP + 300'000);

  SECTION("the 500 us period works too; below 100 us is rejected") {
    ManualClock c2(0);
    RecordingCycle cy2{&c2};
    FixedRateLoop fast(c2, cy2, LoopConfig{.period_ns = 500'000});
    REQUIRE(fast.run(4) == RunResult::kCompleted);
    CHECK(cy2.release == std::vector<TimeNs>{0, 500'000, 1'000'000, 1'500'000});
    FixedRateLoop bad(c2, cy2, LoopConfig{.period_ns = 99'999});
    CHECK(bad.run(4) == RunResult::kInvalidConfig);
    CHECK(cy2.release.size() == 4);
  }
}

TEST_CASE("loop: a slow cycle counts one overrun and skips the missed periods", "[loop]") {
  ManualClock clock(kStart);
  RecordingCycle cycle{&clock};
  // Cycle 3 takes 2.5 periods: ends at 5.5 P, so boundaries 4 P and 5 P are skipped and
  // cycle 4 runs at 6 P. Cycle 6 ends exactly on its deadline: not an overrun.
  const std::array<TimeNs, 8> compute{100'000, 100'000, 100'000, 2'500'000,
                                      100'000, 100'000, kP, 100'000};
  clock.set_compute_script(compute);
  FixedRateLoop loop(clock, cycle);
  REQUIRE(loop.run(8) == RunResult::kCompleted);
  const std::vector<TimeNs> periods{0, 1, 2, 3, 6, 7, 8, 9};
  REQUIRE(cycle.release.size() == 8);
  for (std::size_t i = 0; i < 8; ++i) CHECK(cycle.release[i] == kStart + periods[i] * kP);
  CHECK(loop.stats().overruns == 1);
  CHECK(loop.stats().skipped_periods == 2);
  CHECK(cycle.overrun_consecutive == std::vector<std::uint32_t>{1});
  CHECK(cycle.faults == 0);

  SECTION("an overrun of a fraction of a period skips exactly one boundary") {
    ManualClock c2(0);
    RecordingCycle cy2{&c2};
    const std::array<TimeNs, 3> script{1'000'001, 0, 0};
    c2.set_compute_script(script);
    FixedRateLoop l2(c2, cy2);
    REQUIRE(l2.run(3) == RunResult::kCompleted);
    CHECK(cy2.release == std::vector<TimeNs>{0, 2 * kP, 3 * kP});
    CHECK(l2.stats().skipped_periods == 1);
  }
}

TEST_CASE("loop: N consecutive overruns fault exactly once", "[loop]") {
  ManualClock clock(0);
  RecordingCycle cycle{&clock};
  // Cycles 0,1 fine; cycle 2 overruns alone; then 4.. overrun forever.
  const std::array<TimeNs, 4> script{0, 0, 1'500'000, 0};
  clock.set_compute_script(script, 1'500'000);

  SECTION("stop policy: run() returns kFaulted after the Nth") {
    FixedRateLoop loop(clock, cycle, LoopConfig{.fault_after_overruns = 3});
    CHECK(loop.run(100) == RunResult::kFaulted);
    CHECK(cycle.faults == 1);
    CHECK(cycle.index.size() == 7);  // overruns at 2, then 4, 5, 6 -> fault at 6
    CHECK(cycle.last_fault.cycle_index == 6);
    CHECK(cycle.last_fault.consecutive_overruns == 3);
    CHECK(cycle.last_fault.late_ns == 500'000);
    CHECK(loop.faulted());
    CHECK(loop.run(10) == RunResult::kFaulted);  // stays faulted until reset_fault()
    CHECK(cycle.index.size() == 7);
    CHECK(cycle.faults == 1);
  }
  SECTION("continue policy: keeps running, on_fault still once") {
    FixedRateLoop loop(clock, cycle,
                       LoopConfig{.fault_after_overruns = 3, .fault_action = FaultAction::kContinue});
    CHECK(loop.run(50) == RunResult::kCompleted);
    CHECK(cycle.index.size() == 50);
    CHECK(cycle.faults == 1);
    CHECK(cycle.last_fault.cycle_index == 6);
    CHECK(loop.stats().overruns == 47);
    CHECK(loop.stats().max_consecutive_overruns == 46);
  }
  SECTION("0 disables the fault") {
    FixedRateLoop loop(clock, cycle, LoopConfig{.fault_after_overruns = 0});
    CHECK(loop.run(20) == RunResult::kCompleted);
    CHECK(cycle.faults == 0);
  }
}

namespace {
struct StoppingCycle {
  void* context = nullptr;
  void (*stop)(void*) = nullptr;
  std::uint64_t ran = 0;
  void step(std::uint64_t i, TimeNs) {
    ++ran;
    if (i == 4) stop(context);
  }
  void on_fault(const LoopFault&) {}
};
}  // namespace

TEST_CASE("loop: request_stop ends the run before the next cycle", "[loop]") {
  ManualClock clock(0);
  StoppingCycle cycle;
  FixedRateLoop loop(clock, cycle);
  using Loop = decltype(loop);
  cycle.context = &loop;
  cycle.stop = [](void* l) { static_cast<Loop*>(l)->request_stop(); };
  CHECK(loop.run(100) == RunResult::kStopped);
  CHECK(cycle.ran == 5);
  CHECK(loop.run(2) == RunResult::kCompleted);  // the request is consumed
  CHECK(cycle.ran == 7);
}

TEST_CASE("loop: statistics for a scripted compute-time sequence", "[loop]") {
  ManualClock clock(kStart);
  RecordingCycle cycle{&clock};
  std::array<TimeNs, 100> script{};
  for (std::size_t i = 0; i < script.size(); ++i) script[i] = static_cast<TimeNs>(i + 1) * 5'000;
  clock.set_compute_script(script);  // 5 us .. 500 us
  FixedRateLoop loop(clock, cycle);
  REQUIRE(loop.run(100) == RunResult::kCompleted);
  const LoopStats& s = loop.stats();
  CHECK(s.cycles == 100);
  CHECK(s.overruns == 0);
  CHECK(s.compute.count() == 100);
  CHECK(s.compute.min_ns() == 5'000);
  CHECK(s.compute.max_ns() == 500'000);
  CHECK(s.compute.mean_ns() == Approx(252'500.0));
  const TimeNs exact_p99 = 495'000;  // nearest rank 99 of 100
  CHECK(s.compute.p99_ns() >= exact_p99);
  CHECK(s.compute.p99_ns() <= exact_p99 + s.compute.bin_width_ns());
  CHECK(s.compute.bin_width_ns() == kP / 64);
  // Start-to-start intervals: 99 of them, all exactly one period.
  CHECK(s.period.count() == 99);
  CHECK(s.period.min_ns() == kP);
  CHECK(s.period.max_ns() == kP);
  CHECK(s.period.mean_ns() == Approx(static_cast<double>(kP)));

  SECTION("overruns show in the period statistics; p99 saturates at max in the overflow bin") {
    ManualClock c2(0);
    RecordingCycle cy2{&c2};
    std::array<TimeNs, 10> slow{};
    slow[5] = 10 * kP;  // beyond the 4-period histogram range
    c2.set_compute_script(slow);
    FixedRateLoop l2(c2, cy2);
    REQUIRE(l2.run(10) == RunResult::kCompleted);
    CHECK(l2.stats().compute.max_ns() == 10 * kP);
    CHECK(l2.stats().compute.quantile_ns(1.0) == 10 * kP);
    CHECK(l2.stats().period.max_ns() == 10 * kP);
    CHECK(l2.stats().skipped_periods == 9);
  }
}

// ---- safety ----------------------------------------------------------------------------------

namespace {

constexpr std::size_t kJoints = 3;

SafetyLimits<kJoints> test_limits() {
  SafetyLimits<kJoints> l;
  l.q_min = {-1.0, -2.0, -3.0};
  l.q_max = {1.0, 2.0, 3.0};
  l.qd_max = {1.0, 1.0, 1.0};
  l.tau_max = {10.0, 10.0, 10.0};
  l.stale_cycles = 3;
  l.max_sample_age_ns = 2 * kP;
  return l;
}

SafetyInput<kJoints> good_input(std::uint64_t sequence) {
  SafetyInput<kJoints> in;
  in.q = {0.1, 0.2, 0.3};
  in.qd = {0.0, 0.1, -0.1};
  in.tau = {1.0, 2.0, 3.0};
  in.sequence = sequence;
  return in;
}

}  // namespace

TEST_CASE("safety: every latch triggers within one cycle and clears only explicitly", "[safety]") {
  struct Case {
    const char* name;
    SafetyFault kind;
    int joint;
    void (*spoil)(SafetyInput<kJoints>&);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  (void)nan;
  const std::array<Case, 13> cases{{
      {"estop", SafetyFault::kEstop, -1, [](SafetyInput<kJoints>& in) { in.estop = true; }},
      {"nan q", SafetyFault::kNonFinite, 1,
       [](SafetyInput<kJoints>& in) { in.q[1] = std::numeric_limits<double>::quiet_NaN(); }},
      {"inf qd", SafetyFault::kNonFinite, 2,
       [](SafetyInput<kJoints>& in) { in.qd[2] = std::numeric_limits<double>::infinity(); }},
      {"nan tau", SafetyFault::kNonFinite, 0,
       [](SafetyInput<kJoints>& in) { in.tau[0] = std::numeric_limits<double>::quiet_NaN(); }},
      {"old sample", SafetyFault::kStaleSensor, -1,
       [](SafetyInput<kJoints>& in) { in.sample_age_ns = 3 * kP; }},
      {"deadline", SafetyFault::kDeadlineMissed, -1,
       [](SafetyInput<kJoints>& in) { in.deadline_missed = true; }},
      {"position", SafetyFault::kPositionLimit, 2, [](SafetyInput<kJoints>& in) { in.q[2] = -3.5; }},
      {"velocity", SafetyFault::kVelocityLimit, 0, [](SafetyInput<kJoints>& in) { in.qd[0] = -1.2; }},
      {"torque", SafetyFault::kTorqueLimit, 1, [](SafetyInput<kJoints>& in) { in.tau[1] = 10.5; }},
      {"sensor error", SafetyFault::kSensorError, 2, [](SafetyInput<kJoints>& in) { in.sensor_error[2] = true; }},
      {"stale flag", SafetyFault::kStaleSensor, 1, [](SafetyInput<kJoints>& in) { in.sensor_stale[1] = true; }},
      {"saturated", SafetyFault::kSensorSaturated, 0, [](SafetyInput<kJoints>& in) { in.sensor_saturated[0] = true; }},
      {"actuator", SafetyFault::kActuatorFault, -1, [](SafetyInput<kJoints>& in) { in.actuator_failed = true; }},
  }};
  for (const Case& c : cases) {
    INFO(c.name);
    SafetyMonitor<kJoints> monitor(test_limits());
    std::uint64_t seq = 100;
    std::uint64_t cycle = 0;
    for (; cycle < 5; ++cycle) {
      REQUIRE(monitor.check(cycle, good_input(++seq)) == SafetyFault::kNone);
      std::array<double, kJoints> tau{1.0, 2.0, 3.0};
      monitor.apply(tau);
      REQUIRE(tau == std::array<double, kJoints>{1.0, 2.0, 3.0});
    }
    REQUIRE(monitor.clear());  // nothing latched: trivially fine

    SafetyInput<kJoints> bad = good_input(++seq);
    c.spoil(bad);
    CHECK(monitor.check(cycle, bad) == c.kind);  // the same cycle
    REQUIRE(monitor.latched());
    CHECK(monitor.fault().kind == c.kind);
    CHECK(monitor.fault().joint == c.joint);
    CHECK(monitor.fault().cycle == cycle);
    std::array<double, kJoints> tau{1.0, 2.0, 3.0};
    monitor.apply(tau);
    CHECK(tau == std::array<double, kJoints>{0.0, 0.0, 0.0});

    // Condition still present: clear() refuses.
    ++cycle;
    bad.sequence = ++seq;
    monitor.check(cycle, bad);
    CHECK_FALSE(monitor.clear());
    CHECK(monitor.latched());

    // Condition gone: still latched (no auto-reset), torque still zero, the record unchanged...
    for (int k = 0; k < 3; ++k) {
      ++cycle;
      CHECK(monitor.check(cycle, good_input(++seq)) == SafetyFault::kNone);
      CHECK(monitor.latched());
      tau = {1.0, 2.0, 3.0};
      monitor.apply(tau);
      CHECK(tau == std::array<double, kJoints>{0.0, 0.0, 0.0});
      CHECK(monitor.fault().cycle == 5);
    }
    // ...until an explicit clear().
    CHECK(monitor.clear());
    CHECK_FALSE(monitor.latched());
    tau = {1.0, 2.0, 3.0};
    monitor.apply(tau);
    CHECK(tau == std::array<double, kJoints>{1.0, 2.0, 3.0});
  }
}

TEST_CASE("safety: the watchdog trips when the sequence stops advancing", "[safety]") {
  SafetyMonitor<kJoints> monitor(test_limits());  // stale after 3 unchanged checks
  std::uint64_t cycle = 0;
  for (; cycle < 4; ++cycle) REQUIRE(monitor.check(cycle, good_input(cycle)) == SafetyFault::kNone);
  // Sequence frozen at 3: unchanged at cycles 4, 5 (fine), 6 (third: stale).
  CHECK(monitor.check(4, good_input(3)) == SafetyFault::kNone);
  CHECK(monitor.check(5, good_input(3)) == SafetyFault::kNone);
  CHECK(monitor.check(6, good_input(3)) == SafetyFault::kStaleSensor);
  CHECK(monitor.fault().kind == SafetyFault::kStaleSensor);
  CHECK(monitor.fault().cycle == 6);
  CHECK_FALSE(monitor.clear());
  CHECK(monitor.check(7, good_input(3)) == SafetyFault::kStaleSensor);
  CHECK_FALSE(monitor.clear());
  CHECK(monitor.check(8, good_input(4)) == SafetyFault::kNone);  // advancing again
  CHECK(monitor.latched());
  CHECK(monitor.clear());
}

TEST_CASE("safety: the first fault is the one recorded", "[safety]") {
  SafetyMonitor<kJoints> monitor(test_limits());
  SafetyInput<kJoints> in = good_input(1);
  in.tau[2] = 50.0;
  in.q[0] = 5.0;  // position is checked before torque
  CHECK(monitor.check(0, in) == SafetyFault::kPositionLimit);
  SafetyInput<kJoints> worse = good_input(2);
  worse.estop = true;
  CHECK(monitor.check(1, worse) == SafetyFault::kEstop);
  CHECK(monitor.fault().kind == SafetyFault::kPositionLimit);
  CHECK(monitor.fault().joint == 0);
  CHECK(monitor.fault().cycle == 0);
  CHECK(monitor.fault().value == 5.0);
  CHECK(std::string(to_string(monitor.fault().kind)) == "position_limit");
}

TEST_CASE("safety: causes are reported before their symptoms", "[safety]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  {  // a converter error and the NaN decoded from it: the error, on its joint
    SafetyMonitor<kJoints> monitor(test_limits());
    SafetyInput<kJoints> in = good_input(1);
    in.sensor_error[2] = true;
    in.q[2] = nan;
    in.tau = {nan, nan, nan};
    CHECK(monitor.check(0, in) == SafetyFault::kSensorError);
    CHECK(monitor.fault().joint == 2);
  }
  {  // a NaN q and the NaN torques computed from it: the sensor's joint, not joint 0's tau
    SafetyMonitor<kJoints> monitor(test_limits());
    SafetyInput<kJoints> in = good_input(1);
    in.q[2] = nan;
    in.tau = {nan, nan, nan};
    CHECK(monitor.check(0, in) == SafetyFault::kNonFinite);
    CHECK(monitor.fault().joint == 2);
  }
  {  // a clipped reading beyond the position limit: saturation, not a position limit
    SafetyMonitor<kJoints> monitor(test_limits());
    SafetyInput<kJoints> in = good_input(1);
    in.q[1] = 2.5;
    in.sensor_saturated[1] = true;
    CHECK(monitor.check(0, in) == SafetyFault::kSensorSaturated);
    CHECK(monitor.fault().joint == 1);
  }
  // The appended kinds keep the earlier numeric values and have names.
  CHECK(static_cast<int>(SafetyFault::kTorqueLimit) == 7);
  CHECK(std::string(to_string(SafetyFault::kSensorError)) == "sensor_error");
  CHECK(std::string(to_string(SafetyFault::kSensorSaturated)) == "sensor_saturated");
  CHECK(std::string(to_string(SafetyFault::kActuatorFault)) == "actuator_fault");
}

TEST_CASE("safety: trip() latches a fault found after check(), first fault wins", "[safety]") {
  SafetyMonitor<kJoints> monitor(test_limits());
  REQUIRE(monitor.check(0, good_input(1)) == SafetyFault::kNone);
  CHECK(monitor.trip(0, SafetyFault::kActuatorFault) == SafetyFault::kActuatorFault);
  REQUIRE(monitor.latched());
  CHECK(monitor.fault().cycle == 0);
  std::array<double, kJoints> tau{1.0, 2.0, 3.0};
  monitor.apply(tau);
  CHECK(tau == std::array<double, kJoints>{0.0, 0.0, 0.0});
  CHECK_FALSE(monitor.clear());  // no check() since the trip
  CHECK(monitor.trip(0, SafetyFault::kEstop) == SafetyFault::kActuatorFault);  // not overwritten
  CHECK(monitor.check(1, good_input(2)) == SafetyFault::kNone);
  CHECK(monitor.clear());
  CHECK(monitor.trip(2, SafetyFault::kNone) == SafetyFault::kNone);  // kNone trips nothing
  CHECK_FALSE(monitor.latched());
}

// ---- log ---------------------------------------------------------------------------------------

namespace {

struct LogRecord {
  std::uint64_t cycle = 0;
  TimeNs t_ns = 0;
  double tau0 = 0.0;
  std::uint8_t fault = 0;

  static const char* csv_header() { return "cycle,t_ns,tau0,fault"; }
  void write_csv(std::FILE* out) const {
    std::fprintf(out, "%llu,%lld,%.17g,%u", static_cast<unsigned long long>(cycle),
                 static_cast<long long>(t_ns), tau0, static_cast<unsigned>(fault));
  }
};

}  // namespace

TEST_CASE("log: drops are counted exactly while the consumer is stalled", "[log]") {
  RingLog<LogRecord, 8> ring;
  std::uint64_t accepted = 0;
  for (std::uint64_t i = 0; i < 20; ++i) accepted += ring.try_push(LogRecord{i, 0, 0.0, 0}) ? 1 : 0;
  CHECK(accepted == 8);
  CHECK(ring.dropped() == 12);
  CHECK(ring.size_approx() == 8);
  std::vector<std::uint64_t> got;
  CHECK(ring.drain([&](const LogRecord& r) { got.push_back(r.cycle); }) == 8);
  CHECK(got == std::vector<std::uint64_t>{0, 1, 2, 3, 4, 5, 6, 7});  // oldest kept, newest dropped
  for (std::uint64_t i = 0; i < 5; ++i) CHECK(ring.try_push(LogRecord{100 + i, 0, 0.0, 0}));
  CHECK(ring.dropped() == 12);
  LogRecord r;
  REQUIRE(ring.try_pop(r));
  CHECK(r.cycle == 100);
  CHECK(ring.drain([](const LogRecord&) {}, 2) == 2);
  CHECK(ring.size_approx() == 2);
}

TEST_CASE("log: the CSV drainer writes every record when the ring is large enough", "[log]") {
  using Ring = RingLog<LogRecord, 1024>;
  auto ring = std::make_unique<Ring>();
  const std::string path =
      "/tmp/gendyn_test_loop_" + std::to_string(static_cast<long>(::getpid())) + ".csv";
  constexpr std::uint64_t kRecords = 1000;
  {
    CsvDrainer<Ring> drainer(*ring, std::chrono::microseconds(100));
    REQUIRE(drainer.start(path));
    for (std::uint64_t i = 0; i < kRecords; ++i) {
      REQUIRE(ring->try_push(LogRecord{i, static_cast<TimeNs>(i) * kP, 0.5 * static_cast<double>(i), 0}));
    }
    REQUIRE(drainer.stop());
    CHECK(drainer.records_written() == kRecords);
    CHECK(drainer.records_dropped() == 0);
  }
  std::ifstream in(path);
  std::string line;
  REQUIRE(std::getline(in, line));
  CHECK(line == "cycle,t_ns,tau0,fault");
  std::uint64_t rows = 0;
  while (std::getline(in, line)) {
    const std::string expected = std::to_string(rows) + "," + std::to_string(rows * 1'000'000);
    CHECK(line.rfind(expected + ",", 0) == 0);
    ++rows;
  }
  CHECK(rows == kRecords);
  std::remove(path.c_str());

  SECTION("an unwritable path is reported, not thrown") {
    CsvDrainer<Ring> bad(*ring);
    CHECK_FALSE(bad.start("/nonexistent-dir/x.csv"));
    CHECK_FALSE(bad.error().empty());
  }
}

// ---- the whole cycle: no allocation ---------------------------------------------------------

namespace {

struct ControlCycle {
  ManualClock* clock = nullptr;
  SafetyMonitor<kJoints>* safety = nullptr;
  RingLog<LogRecord, 4096>* log = nullptr;
  std::array<double, kJoints> tau_out{};
  bool overran = false;
  int faults = 0;

  void step(std::uint64_t i, TimeNs t) noexcept {
    SafetyInput<kJoints> in;  // "read": a synthetic sensor
    const double s = std::sin(static_cast<double>(i) * 1e-3);
    in.q = {0.5 * s, 0.1, -0.1};
    in.qd = {0.5 * std::cos(static_cast<double>(i) * 1e-3), 0.0, 0.0};
    in.sequence = i;
    in.sample_age_ns = clock->now_ns() - t;
    in.deadline_missed = overran;
    overran = false;
    in.estop = (i == 700);  // one E-stop pulse
    // "update": a PD-ish law.
    for (std::size_t j = 0; j < kJoints; ++j) in.tau[j] = -5.0 * in.q[j] - 1.0 * in.qd[j];
    safety->check(i, in);
    tau_out = in.tau;
    safety->apply(tau_out);  // "write"
    log->try_push(LogRecord{i, t, tau_out[0], static_cast<std::uint8_t>(safety->fault().kind)});
    if (i == 900) safety->clear();
  }
  void on_overrun(std::uint64_t, std::uint32_t) noexcept { overran = true; }
  void on_fault(const LoopFault&) noexcept { ++faults; }
};

TimeNs scripted_compute(void*, std::uint64_t i) noexcept {
  if (i >= 300 && i < 303) return 1'200'000;  // three overruns in a row: faults (N = 3)
  if (i == 100) return 2'000'000;
  return 50'000 + static_cast<TimeNs>(i % 7) * 10'000;
}

}  // namespace

TEST_CASE("loop: no allocation inside run() with a safety monitor and logger", "[loop][safety][log]") {
  ManualClock clock(kStart);
  clock.set_compute_hook(&scripted_compute, nullptr);
  SafetyMonitor<kJoints> safety(test_limits());
  auto log = std::make_unique<RingLog<LogRecord, 4096>>();
  ControlCycle cycle{&clock, &safety, log.get()};
  FixedRateLoop loop(clock, cycle,
                     LoopConfig{.fault_after_overruns = 3, .fault_action = FaultAction::kContinue});
  RunResult result{};
  std::uint64_t allocations = 0;
  {
    const test_support::CountAllocations counting;
    result = loop.run(2000);
    allocations = counting.count();
  }
  CHECK(allocations == 0);
  CHECK(result == RunResult::kCompleted);
  CHECK(loop.stats().cycles == 2000);
  CHECK(loop.stats().overruns == 4);
  CHECK(cycle.faults == 1);
  CHECK(log->pushed() == 2000);
  CHECK(log->dropped() == 0);
  // The overrun at 100 is reported to the safety check of cycle 101: that latch is first and
  // clear() at 900 releases it (E-stop at 700 is already over by then).
  CHECK_FALSE(safety.latched());

  // And the counter does count: a vector growth while counting is seen.
  {
    const test_support::CountAllocations counting;
    std::vector<int> v;
    v.push_back(1);
    allocations = counting.count();
  }
  CHECK(allocations >= 1);
}
