#include <catch2/catch.hpp>

#include <cmath>

#include "runtime/io/converter.hpp"
#include "runtime/plant/motor.hpp"

using namespace runtime;

TEST_CASE("motor: v = R/KT tau + L/KT dtau/dt + KE w, and the electrical model inverts it", "[motor]") {
  // The source report's motor (section 6.1): L = 13.4 mH, R = 4.96 ohm, KE = 0.147 V s/rad, KT = KE.
  plant::MotorData m{4.96, 13.4e-3, 0.147, 0.147, 1.0};
  plant::TorqueToVoltage conv(m);
  const double dt = 1e-3;
  CHECK(conv.voltage(0.1, 2.0, dt) == Approx(4.96 / 0.147 * 0.1 + 0.147 * 2.0));  // first sample: no tau-dot
  CHECK(conv.voltage(0.2, 2.0, dt) == Approx(4.96 / 0.147 * 0.2 + 13.4e-3 / 0.147 * (0.1 / dt) + 0.147 * 2.0));
  // Holding a constant voltage, the current settles where the motor torque equals the command.
  plant::MotorElectrics e(m);
  const double v = conv.voltage(0.2, 0.0, dt);  // tau-dot = 0 now
  for (int k = 0; k < 1000; ++k) e.step(v, 0.0, dt);
  CHECK(e.joint_torque() == Approx(0.2).epsilon(1e-9));
  // The electrical time constant L/R = 2.7 ms: after one constant, 63 % of the way.
  plant::MotorElectrics e2(m);
  e2.step(1.0, 0.0, 13.4e-3 / 4.96);
  CHECK(e2.current() == Approx((1.0 / 4.96) * (1 - std::exp(-1.0))).epsilon(1e-12));
}

TEST_CASE("converters quantise to the card's resolution and flag saturation", "[io]") {
  io::ChannelDescriptor c{12, -10.0, 10.0, "V"};  // the report's 12-bit card
  CHECK(c.max_count() == 4095);
  for (double v : {-9.3, -0.004, 0.0, 1.2345, 9.99}) {
    auto raw = io::to_counts(c, v);
    CHECK(raw.status == io::SampleStatus::kOk);
    auto back = io::from_counts(c, raw);
    CHECK(std::abs(back.value - v) <= c.lsb() / 2 + 1e-12);  // within half a code
  }
  CHECK(io::to_counts(c, 12.0).status == io::SampleStatus::kSaturated);
  CHECK(io::to_counts(c, 12.0).counts == 4095);
  CHECK(io::to_counts(c, -11.0).counts == 0);
  CHECK(io::from_counts(c, {4095, io::SampleStatus::kOk}).status == io::SampleStatus::kSaturated);
  CHECK(io::to_counts(c, std::nan("")).status == io::SampleStatus::kError);
  CHECK(io::from_physical(std::nan("")).status == io::SampleStatus::kSaturated);  // Comedi's saturated reading
  CHECK(io::from_physical(INFINITY).status == io::SampleStatus::kError);
  CHECK(io::from_physical(1.5).status == io::SampleStatus::kOk);
}
