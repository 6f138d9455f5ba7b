// The DAQ layer (runtime/io): the backend concept, the simulated card, record/replay, stale
// detection, and no allocation in read/write.

#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "one_link_motor.hpp"
#include "puma3_simplified.hpp"
#include "alloc_count.hpp"
#include "runtime/io/daq.hpp"
#include "runtime/io/file_daq.hpp"
#include "runtime/io/sim_daq.hpp"


namespace {

using namespace runtime::io;
using Puma = puma3_simplified::Kernels;
using Link = one_link_motor::Kernels;
using PumaDaq = SimulatedDaq<Puma>;

static_assert(DaqBackend<PumaDaq>);
static_assert(DaqBackend<SimulatedDaq<Link>>);
static_assert(DaqBackend<RecordingDaq<PumaDaq>>);
static_assert(DaqBackend<ReplayDaq>);
static_assert(DaqBackend<RecordingDaq<ReplayDaq>>);
static_assert(!DaqBackend<int>);

// The report's card, as constants.
static_assert(kReportCard.ad.size() == 16 && kReportCard.da.size() == 2);
static_assert(kReportCard.ad[15].bits == 12 && kReportCard.ad[15].min == -10.0 && kReportCard.ad[15].max == 10.0);
static_assert(kReportCard.da[1].bits == 12 && kReportCard.da[1].min == -10.0 && kReportCard.da[1].max == 10.0);

constexpr ChannelDescriptor kAngle{12, -3.2, 3.2, "rad"}, kSpeed{12, -10.0, 10.0, "rad/s"}, kTorque{12, -60.0, 60.0, "N m"};

PumaDaq::Config puma_config(double angle_noise = 0, std::uint64_t seed = 1) {
  PumaDaq::Config c;
  c.position.fill({kAngle, 1.0, angle_noise});
  c.velocities = true;
  c.velocity.fill({kSpeed, 1.0, 0.0});
  c.drive.fill({kTorque, 1.0});
  c.seed = seed;
  return c;
}

bool same(std::span<const Counts> a, std::span<const Counts> b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].counts != b[i].counts || a[i].status != b[i].status) return false;
  return true;
}

std::string temp_path(const char* name) {
  return "/tmp/gendyn_test_daq_" + std::to_string(::getpid()) + "_" + name;
}

}  // namespace

TEST_CASE("daq: frame helpers convert whole frames with per-channel status", "[daq]") {
  const std::array<ChannelDescriptor, 3> ch{kAngle, kSpeed, kTorque};
  const std::array<double, 3> v{0.5, 11.0, std::nan("")};
  std::array<Counts, 3> raw{};
  CHECK(encode_frame(ch, v, raw) == 2);
  CHECK(raw[0].status == SampleStatus::kOk);
  CHECK(raw[1].status == SampleStatus::kSaturated);
  CHECK(raw[1].counts == 4095);
  CHECK(raw[2].status == SampleStatus::kError);
  CHECK(worst_status(raw) == SampleStatus::kError);
  std::array<Value, 3> back{};
  CHECK(decode_frame(ch, raw, back) == 2);
  CHECK(std::abs(back[0].value - 0.5) <= kAngle.lsb() / 2);
  CHECK(back[1].status == SampleStatus::kSaturated);
  CHECK(back[2].status == SampleStatus::kError);
  std::array<Value, 4> longer{};  // a value without a channel is an error, not garbage
  CHECK(decode_frame(ch, raw, longer) == 3);
  CHECK(longer[3].status == SampleStatus::kError);
}

TEST_CASE("sim daq: readings quantise to exactly the descriptor's LSB", "[daq][sim]") {
  PumaDaq daq(puma_config());
  REQUIRE(daq.channels_in().size() == 6);
  REQUIRE(daq.channels_out().size() == 3);
  std::array<Counts, 6> raw{};
  const double lsb = kAngle.lsb();
  std::int32_t previous = -1;
  double previous_value = 0;
  // Sweep joint 1 through 200 codes in quarter-LSB steps: every code appears, one LSB apart.
  for (int k = 0; k < 800; ++k) {
    const double q = -0.3 + k * lsb / 4;
    daq.reset({q, 0.1, -0.2}, {0, 0, 0});
    REQUIRE(daq.read(raw));
    const Value v = from_counts(kAngle, raw[0]);
    REQUIRE(raw[0].status == SampleStatus::kOk);
    CHECK(std::abs(v.value - q) <= lsb / 2 + 1e-12);
    CHECK(raw[0].counts == std::lround((q - kAngle.min) / lsb));
    if (previous >= 0 && raw[0].counts != previous) {
      CHECK(raw[0].counts == previous + 1);
      CHECK(v.value - previous_value == Approx(lsb).epsilon(1e-9));
    }
    previous = raw[0].counts;
    previous_value = v.value;
  }
  // Out of range: clamped to the end code and flagged.
  daq.reset({4.0, -4.0, 0}, {20.0, 0, 0});
  REQUIRE(daq.read(raw));
  CHECK(raw[0].counts == 4095);
  CHECK(raw[0].status == SampleStatus::kSaturated);
  CHECK(raw[1].counts == 0);
  CHECK(raw[1].status == SampleStatus::kSaturated);
  CHECK(raw[3].status == SampleStatus::kSaturated);  // the velocity channel of joint 1
  CHECK(raw[2].status == SampleStatus::kOk);
  // A span of the wrong size is refused with a reason.
  std::array<Counts, 5> short_frame{};
  CHECK_FALSE(daq.read(short_frame));
  CHECK(std::string(daq.error()).find("channels_in") != std::string::npos);
}

TEST_CASE("sim daq: sensor noise has the configured standard deviation and is deterministic per seed", "[daq][sim]") {
  // The report's card: ±10 V, 12 bits (LSB 4.88 mV); angle sensors at 10/π V/rad; 20 mV noise.
  using LinkDaq = SimulatedDaq<Link>;
  const double sd = 0.02, scale = 10.0 / std::numbers::pi, q0 = 0.3;
  LinkDaq::Config c;
  c.position[0] = {kReportCard.ad[0], scale, sd};
  c.velocities = true;
  c.velocity[0] = {kReportCard.ad[1], 1.0, 0.0};
  c.drive[0] = {kReportCard.da[0], 1.0};
  c.seed = 42;
  LinkDaq a(c), b(c);
  c.seed = 43;
  LinkDaq other(c);
  for (auto* d : {&a, &b, &other}) d->reset({q0}, {0});
  constexpr int kSamples = 40000;
  std::array<Counts, 2> ra{}, rb{}, ro{};
  double sum = 0, sum2 = 0;
  int within_1sd = 0, differ_from_other = 0;
  bool deterministic = true;
  const double truth = scale * q0;
  for (int n = 0; n < kSamples; ++n) {
    REQUIRE(a.read(ra));
    REQUIRE(b.read(rb));
    REQUIRE(other.read(ro));
    deterministic = deterministic && same(ra, rb);
    differ_from_other += ra[0].counts != ro[0].counts;
    const double v = from_counts(kReportCard.ad[0], ra[0]).value - truth;
    sum += v;
    sum2 += v * v;
    within_1sd += std::abs(v) <= sd;
  }
  const double mean = sum / kSamples, measured = std::sqrt(sum2 / kSamples - mean * mean);
  // Quantisation adds LSB²/12 of variance; the estimate's relative spread is 1/sqrt(2N) = 0.35 %.
  const double expected = std::sqrt(sd * sd + kReportCard.ad[0].lsb() * kReportCard.ad[0].lsb() / 12);
  std::printf("sim daq noise: configured %.5f V, expected with quantisation %.5f V, measured %.5f V, mean %+.2e V\n", sd,
              expected, measured, mean);
  CHECK(measured == Approx(expected).epsilon(0.02));
  CHECK(std::abs(mean) < 5 * sd / std::sqrt(kSamples) + kReportCard.ad[0].lsb() / 2);
  // Gaussian, not merely of the right spread: the share of readings within ±1 sd of the truth
  // (about 68 %), predicted exactly for the quantised grid from the normal CDF.
  const ChannelDescriptor& ad = kReportCard.ad[0];
  double p_within = 0;
  for (std::int32_t code = 0; code <= ad.max_count(); ++code) {
    const double centre = ad.min + code * ad.lsb();
    if (std::abs(centre - truth) > sd) continue;
    auto cdf = [&](double x) { return 0.5 * std::erfc(-(x - truth) / (sd * std::sqrt(2.0))); };
    p_within += cdf(centre + ad.lsb() / 2) - cdf(centre - ad.lsb() / 2);
  }
  CHECK(static_cast<double>(within_1sd) / kSamples == Approx(p_within).margin(0.012));  // 5 binomial sd
  CHECK(deterministic);
  CHECK(differ_from_other > kSamples / 2);
  CHECK(ra[1].counts == rb[1].counts);  // the noiseless channel is unaffected

  // Re-seeding by construction restarts the same stream.
  c.seed = 42;
  LinkDaq again(c);
  again.reset({q0}, {0});
  LinkDaq first(c);
  first.reset({q0}, {0});
  for (int n = 0; n < 100; ++n) {
    REQUIRE(again.read(ra));
    REQUIRE(first.read(rb));
    REQUIRE(same(ra, rb));
  }
}

TEST_CASE("sim daq: D/A saturation is flagged and the drive clamped", "[daq][sim]") {
  PumaDaq daq(puma_config());
  daq.reset({0, 0.2, -0.4}, {0, 0, 0});
  const std::array<double, 3> tau{75.0, -10.0, -61.0};
  std::array<Counts, 3> out{};
  CHECK(encode_frame(daq.channels_out(), tau, out) == 2);
  CHECK(out[0].status == SampleStatus::kSaturated);
  CHECK(out[0].counts == 4095);
  CHECK(out[1].status == SampleStatus::kOk);
  CHECK(out[2].status == SampleStatus::kSaturated);
  CHECK(out[2].counts == 0);
  REQUIRE(daq.write(out));
  CHECK(daq.last_write()[0].status == SampleStatus::kSaturated);
  CHECK(daq.last_write()[1].status == SampleStatus::kOk);
  REQUIRE(daq.step(1e-3));
  CHECK(daq.applied_torque()[0] == Approx(60.0));
  CHECK(daq.applied_torque()[1] == Approx(-10.0).margin(kTorque.lsb() / 2));
  CHECK(daq.applied_torque()[2] == Approx(-60.0));
  // Codes beyond the converter are clamped and flagged too.
  REQUIRE(daq.write(std::array<Counts, 3>{Counts{5000}, Counts{-3}, Counts{2048}}));
  CHECK(daq.last_write()[0].counts == 4095);
  CHECK(daq.last_write()[0].status == SampleStatus::kSaturated);
  CHECK(daq.last_write()[1].counts == 0);
  CHECK(daq.last_write()[1].status == SampleStatus::kSaturated);
  // A sample in error drives zero and fails the write.
  CHECK_FALSE(daq.write(std::array<Counts, 3>{Counts{4000}, Counts{0, SampleStatus::kError}, Counts{2048}}));
  REQUIRE(daq.step(1e-3));
  CHECK(daq.applied_torque()[1] == 0.0);
}

TEST_CASE("sim daq: voltage drive through the motor model and a selectable integrator", "[daq][sim]") {
  using LinkDaq = SimulatedDaq<Link>;
  LinkDaq::Config c;  // the report's card channels by default
  c.drive_kind = Drive::kVoltage;
  const runtime::plant::MotorData motor{4.96, 13.4e-3, 0.14688, 0.147, 1.0};
  c.motor[0] = motor;
  LinkDaq daq(c);
  daq.reset({0}, {0});
  std::array<Counts, 1> out{};
  REQUIRE(encode_frame(daq.channels_out(), std::array<double, 1>{2.0}, out) == 0);
  REQUIRE(daq.write(out));
  const double volts = from_counts(kReportCard.da[0], out[0]).value, dt = 1e-3;
  REQUIRE(daq.step(dt));
  // From rest the back-EMF is zero over the first step: i = V/R (1 − e^(−R dt/L)).
  const double i = volts / motor.resistance * (1 - std::exp(-motor.resistance / motor.inductance * dt));
  CHECK(daq.applied_torque()[0] == Approx(motor.torque_constant * i).epsilon(1e-12));
  CHECK(daq.plant().qd()[0] > 0);

  LinkDaq::Config bad = c;
  bad.motor[0].resistance = 0;
  CHECK_THROWS_AS(LinkDaq(bad), std::invalid_argument);

  // The integrators differ measurably over a second of motion under the same drive.
  auto run = [&](runtime::plant::Integrator integrator) {
    LinkDaq d(c, integrator);
    d.reset({0}, {0});
    REQUIRE(d.write(out));
    for (int n = 0; n < 1000; ++n) REQUIRE(d.step(dt));
    return d.plant().q()[0];
  };
  const double euler = run(runtime::plant::Integrator::kEuler), rk4 = run(runtime::plant::Integrator::kRk4),
               semi = run(runtime::plant::Integrator::kSemiImplicitEuler);
  CHECK(euler != rk4);
  CHECK(semi != rk4);
  CHECK(euler == Approx(rk4).epsilon(1e-2));
}

TEST_CASE("file daq: record -> replay reproduces every frame's counts and status bit for bit", "[daq][file]") {
  // A noisy arm under PD, with the angle of joint 3 driven out of range (saturated A/D codes) and
  // D/A statuses cycling through all four values, so every status appears in the file.
  auto config = puma_config(2e-3, 7);
  config.position[2].channel = {10, -0.3, 0.3, "rad"};
  PumaDaq sim(config);
  sim.reset({0, 0.2, -0.45}, {0, 0, 0.5});
  RecordingDaq recorder(sim, 400);
  constexpr int kCycles = 300;
  std::array<Counts, 6> raw{};
  std::array<Value, 6> in{};
  std::array<Counts, 3> out{};
  for (int n = 0; n < kCycles; ++n) {
    recorder.read(raw);
    decode_frame(recorder.channels_in(), raw, in);
    std::array<double, 3> tau{};
    for (std::size_t j = 0; j < 3; ++j) tau[j] = -50.0 * (in[j].value - 0.1) - 5.0 * in[3 + j].value;
    encode_frame(recorder.channels_out(), tau, out);
    out[1].status = static_cast<SampleStatus>(n % 4);
    recorder.write(out);
    sim.step(1e-3);
  }
  REQUIRE(recorder.frames() == kCycles);
  REQUIRE(recorder.dropped() == 0);
  std::array<int, 4> in_status{}, out_status{};
  for (std::size_t n = 0; n < kCycles; ++n) {
    for (const Counts& c : recorder.frame_in(n)) ++in_status[static_cast<std::size_t>(c.status)];
    for (const Counts& c : recorder.frame_out(n)) ++out_status[static_cast<std::size_t>(c.status)];
  }
  CHECK(in_status[static_cast<std::size_t>(SampleStatus::kSaturated)] > 0);
  for (int count : out_status) CHECK(count > 0);

  const std::string path = temp_path("roundtrip.csv");
  recorder.save(path);
  ReplayDaq replay(path);
  std::remove(path.c_str());
  REQUIRE(replay.frames() == kCycles);
  REQUIRE(replay.channels_in().size() == 6);
  REQUIRE(replay.channels_out().size() == 3);
  for (std::size_t i = 0; i < 6; ++i) {
    const ChannelDescriptor &a = sim.channels_in()[i], &b = replay.channels_in()[i];
    CHECK(a.bits == b.bits);
    CHECK(a.min == b.min);  // exact: written with 17 digits
    CHECK(a.max == b.max);
    CHECK(std::strcmp(a.unit, b.unit) == 0);
  }
  CHECK(std::strcmp(replay.channels_out()[0].unit, "N m") == 0);
  std::array<Counts, 6> played{};
  for (std::size_t n = 0; n < kCycles; ++n) {
    REQUIRE(replay.read(played));
    REQUIRE(same(played, recorder.frame_in(n)));
    REQUIRE(replay.write(recorder.frame_out(n)));  // the same D/A frame compares equal
  }
  CHECK(replay.mismatches() == 0);

  // A different D/A frame is caught; in kIgnore mode it is only captured.
  replay.rewind();
  REQUIRE(replay.read(played));
  std::array<Counts, 3> wrong{};
  std::copy(recorder.frame_out(0).begin(), recorder.frame_out(0).end(), wrong.begin());
  wrong[2].counts += 1;
  CHECK_FALSE(replay.write(wrong));
  CHECK(replay.mismatches() == 1);
  CHECK(replay.first_mismatch_frame() == 0);
  std::istringstream text([&] {
    std::ostringstream os;
    write_recording_csv(os, recorder.channels_in(), recorder.channels_out(), std::span<const Counts>());
    return os.str();
  }());
  ReplayDaq ignoring(text, "header only", ReplayWrites::kIgnore);
  CHECK(ignoring.frames() == 0);
  CHECK(ignoring.write(wrong));
  CHECK(ignoring.last_write()[2].counts == wrong[2].counts);
}

TEST_CASE("file daq: replay past the end reports stale frames and an error and never garbage", "[daq][file]") {
  std::istringstream text(
      "# two frames\n"
      "frame,ai0[V;12;-10;10],ai0.status,ai1[V;12;-10;10],ai1.status,ao0[V;12;-10;10],ao0.status\n"
      "0,100,ok,4095,saturated,2048,ok\n"
      "1,101,ok,4000,ok,2047,ok\n");
  ReplayDaq replay(text, "two frames");
  std::array<Counts, 2> in{};
  REQUIRE(replay.read(in));
  REQUIRE(replay.read(in));
  CHECK(in[1].counts == 4000);
  for (int n = 0; n < 3; ++n) {
    CHECK_FALSE(replay.read(in));
    CHECK(in[0].status == SampleStatus::kStale);
    CHECK(in[1].status == SampleStatus::kStale);
    CHECK(in[0].counts == 101);  // the last codes held
    CHECK(std::string(replay.error()).find("end of the recording") != std::string::npos);
  }
  CHECK_FALSE(replay.write(std::array<Counts, 1>{Counts{2047}}));
  CHECK(replay.position() == 2);
  replay.rewind();
  REQUIRE(replay.read(in));
  CHECK(in[0].counts == 100);
  CHECK(in[1].status == SampleStatus::kSaturated);
}

TEST_CASE("file daq: a malformed file fails at construction with the line named", "[daq][file]") {
  const std::string header = "frame,ai0[rad;12;-3.2;3.2],ai0.status,ao0[N m;12;-60;60],ao0.status\n";
  auto error_of = [](const std::string& text) -> std::string {
    std::istringstream is(text);
    try {
      ReplayDaq r(is, "bad.csv");
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  };
  using Catch::Matchers::Contains;
  CHECK_THAT(error_of(header + "0,10,ok,20,ok\n1,11,ok,x2,ok\n"), Contains("'bad.csv', line 3") && Contains("count 'x2'"));
  CHECK_THAT(error_of("# comment\n" + header + "0,10,ok,20,fine\n"), Contains("line 3") && Contains("status 'fine'"));
  CHECK_THAT(error_of(header + "0,10,ok,20\n"), Contains("line 2") && Contains("expected 5 columns, found 4"));
  CHECK_THAT(error_of(header + "0,10,ok,4096,ok\n"), Contains("line 2") && Contains("0..4095"));
  CHECK_THAT(error_of(header + "0,10,ok,20,ok\n2,10,ok,20,ok\n"), Contains("line 3") && Contains("expected 1"));
  CHECK_THAT(error_of("frame,ai0[rad;12;-3.2],ai0.status\n"), Contains("line 1") && Contains("[unit;bits;min;max]"));
  CHECK_THAT(error_of("frame,ai1[rad;12;-1;1],ai1.status\n"), Contains("line 1") && Contains("ai0"));
  CHECK_THAT(error_of("frame,ai0[rad;12;-1;1],ai0.state\n"), Contains("line 1") && Contains("ai0.status"));
  CHECK_THAT(error_of("time,q\n"), Contains("line 1") && Contains("'frame'"));
  CHECK_THAT(error_of(""), Contains("no header"));
  try {
    ReplayDaq missing("/nonexistent/dir/recording.csv");
    FAIL("no error for a missing file");
  } catch (const std::runtime_error& e) {
    CHECK_THAT(e.what(), Contains("/nonexistent/dir/recording.csv"));
  }
}

TEST_CASE("daq: stale detection from repeated codes or a stuck sequence or the backend", "[daq]") {
  StaleDetector<4> stale(3);
  std::array<Counts, 2> f{};
  auto feed = [&](std::int32_t a, std::int32_t b, SampleStatus sb = SampleStatus::kOk) {
    f = {Counts{a}, Counts{b, sb}};
    stale.apply(f);
  };
  feed(10, 20);
  feed(10, 21);
  feed(10, 22);
  CHECK(f[0].status == SampleStatus::kOk);  // the same code 3 times: not yet
  feed(10, 23);
  CHECK(f[0].status == SampleStatus::kStale);  // 3 reads without a change
  CHECK(f[1].status == SampleStatus::kOk);
  feed(11, 24);
  CHECK(f[0].status == SampleStatus::kOk);  // moved again
  feed(11, 25, SampleStatus::kStale);
  CHECK(f[1].status == SampleStatus::kStale);  // the backend's own mark is kept
  feed(11, 25, SampleStatus::kSaturated);
  CHECK(f[1].status == SampleStatus::kSaturated);  // worse statuses are not downgraded

  StaleDetector<4> by_sequence(2);
  for (std::uint64_t seq : {1u, 2u, 3u, 3u}) {
    f = {Counts{static_cast<std::int32_t>(seq)}, Counts{static_cast<std::int32_t>(seq) * 2}};
    by_sequence.apply(f, seq);
  }
  CHECK(f[0].status == SampleStatus::kOk);
  f = {Counts{7}, Counts{8}};
  by_sequence.apply(f, 3);  // the third read of sequence 3
  CHECK(f[0].status == SampleStatus::kStale);
  CHECK(f[1].status == SampleStatus::kStale);

  StaleDetector<4> off(0);
  for (int n = 0; n < 10; ++n) {
    f = {Counts{5}, Counts{5}};
    off.apply(f);
  }
  CHECK(f[0].status == SampleStatus::kOk);
}

TEST_CASE("daq: no allocation in read or write or step of any backend", "[daq]") {
  PumaDaq sim(puma_config(1e-3));
  sim.reset({0, 0.2, -0.4}, {0, 0, 0});
  RecordingDaq recorder(sim, 64);
  std::ostringstream os;
  {
    PumaDaq src(puma_config(1e-3));
    RecordingDaq rec(src, 8);
    std::array<Counts, 6> r{};
    std::array<Counts, 3> o{};
    for (int n = 0; n < 4; ++n) {
      rec.read(r);
      rec.write(o);
    }
    write_recording_csv(os, rec.channels_in(), rec.channels_out(), [&] {
      std::vector<Counts> rows;
      for (std::size_t n = 0; n < rec.frames(); ++n) {
        rows.insert(rows.end(), rec.frame_in(n).begin(), rec.frame_in(n).end());
        rows.insert(rows.end(), rec.frame_out(n).begin(), rec.frame_out(n).end());
      }
      return rows;
    }());
  }
  std::istringstream is(os.str());
  ReplayDaq replay(is, "in memory");
  StaleDetector<6> stale(10);
  std::array<Counts, 6> raw{};
  std::array<Value, 6> in{};
  std::array<double, 3> tau{};
  std::array<Counts, 3> out{};
  bool ok = true;
  std::uint64_t mallocs = 0;
  {
    test_support::CountAllocations counting;
    for (int n = 0; n < 100; ++n) {  // past the recorder's capacity and the replay's end
      ok = recorder.read(raw) && ok;
      stale.apply(raw, static_cast<std::uint64_t>(n));
      decode_frame(recorder.channels_in(), raw, in);
      for (std::size_t j = 0; j < 3; ++j) tau[j] = -20.0 * in[j].value;
      encode_frame(recorder.channels_out(), tau, out);
      ok = recorder.write(out) && ok;
      ok = sim.step(1e-3) && ok;
      replay.read(raw);
      replay.write(out);  // mismatches and the end of the recording, without allocating
    }
    mallocs = counting.count();
  }
  CHECK(ok);
  CHECK(recorder.frames() == 64);
  CHECK(recorder.dropped() == 36);
  CHECK(replay.mismatches() > 0);
  CHECK(mallocs == 0);
  {  // the counter does count: a std::string of this size goes to the heap
    test_support::CountAllocations counting;
    static std::string kept;  // static, so the allocation cannot be optimised away
    kept.assign(100, 'x');
    mallocs = counting.count();
  }
  CHECK(mallocs >= 1);
}

TEST_CASE("file daq: current_out() plays a recording's D/A frames open loop into a fresh backend", "[daq][file]") {
  // A voltage-driven link under PD through the card, recorded; the recorded D/A frames sent to an
  // identical fresh card without feedback reproduce the motion bit for bit.
  using LinkDaq = SimulatedDaq<Link>;
  LinkDaq::Config c;
  c.position[0].channel = {12, -3.2, 3.2, "rad"};
  c.velocities = true;
  c.velocity[0].channel = {12, -10.0, 10.0, "rad/s"};
  c.drive_kind = Drive::kVoltage;
  c.motor[0] = {4.96, 13.4e-3, 0.14688, 0.147, 1.0};
  LinkDaq sim(c);
  sim.reset({0}, {0});
  RecordingDaq recorder(sim, 500);
  constexpr int kCycles = 400;
  std::array<Counts, 2> raw{};
  std::array<Value, 2> in{};
  std::array<Counts, 1> out{};
  std::vector<double> q;
  for (int n = 0; n < kCycles; ++n) {
    REQUIRE(recorder.read(raw));
    decode_frame(recorder.channels_in(), raw, in);
    const std::array<double, 1> volts{40.0 * (0.5 - in[0].value) - 1.0 * in[1].value};  // saturates at first
    encode_frame(recorder.channels_out(), volts, out);
    REQUIRE(recorder.write(out));
    q.push_back(sim.plant().q()[0]);
    REQUIRE(sim.step(1e-3));
  }
  CHECK(recorder.frame_out(0)[0].status == SampleStatus::kSaturated);
  CHECK(std::abs(sim.plant().q()[0] - 0.5) < 0.05);
  std::ostringstream os;
  write_recording_csv(os, recorder.channels_in(), recorder.channels_out(), [&] {
    std::vector<Counts> rows;
    for (std::size_t n = 0; n < recorder.frames(); ++n) {
      rows.insert(rows.end(), recorder.frame_in(n).begin(), recorder.frame_in(n).end());
      rows.insert(rows.end(), recorder.frame_out(n).begin(), recorder.frame_out(n).end());
    }
    return rows;
  }());
  std::istringstream is(os.str());
  ReplayDaq replay(is, "link recording", ReplayWrites::kIgnore);
  REQUIRE(replay.frames() == kCycles);
  REQUIRE(replay.current_out().size() == 1);
  CHECK(replay.current_out()[0].counts == 0);  // before the first read: a D/A not yet written
  CHECK(replay.current_out()[0].status == SampleStatus::kStale);

  LinkDaq fresh(c);
  fresh.reset({0}, {0});
  bool same_motion = true;
  std::uint64_t mallocs = 0;
  {
    test_support::CountAllocations counting;
    for (std::size_t n = 0; n < kCycles; ++n) {
      same_motion = replay.read(raw) && same_motion;
      same_motion = same(replay.current_out(), recorder.frame_out(n)) && same_motion;
      fresh.write(replay.current_out());  // false only for a kError sample: none here
      same_motion = fresh.plant().q()[0] == q[n] && same_motion;
      same_motion = fresh.step(1e-3) && same_motion;
    }
    mallocs = counting.count();
  }
  CHECK(same_motion);
  CHECK(fresh.plant().q()[0] == sim.plant().q()[0]);
  CHECK(mallocs == 0);

  // Past the end: the last recorded frame, every sample stale.
  CHECK_FALSE(replay.read(raw));
  CHECK(replay.current_out()[0].counts == recorder.frame_out(kCycles - 1)[0].counts);
  CHECK(replay.current_out()[0].status == SampleStatus::kStale);
  replay.rewind();
  CHECK(replay.current_out()[0].status == SampleStatus::kStale);
  REQUIRE(replay.read(raw));
  CHECK(same(replay.current_out(), recorder.frame_out(0)));
}
