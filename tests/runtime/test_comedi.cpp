// ComediDaq (gendyn::runtime_comedi; compiled only when libcomedi is found). There is no card
// here: these tests cover opening a missing device and the conversion path, which goes through
// libcomedi's own comedi_to_phys / comedi_from_phys.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "runtime/io/comedi_daq.hpp"

namespace {
using namespace runtime::io;
static_assert(DaqBackend<ComediDaq>);
}  // namespace

TEST_CASE("comedi: opening a missing device fails at construction and names the device", "[daq][comedi]") {
  ComediOptions options;
  options.device = "/dev/comedi_gendyn_test_missing";
  try {
    ComediDaq daq(options);
    FAIL("opened a device that does not exist");
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("/dev/comedi_gendyn_test_missing") != std::string::npos);
    CHECK(what.find("cannot open") != std::string::npos);
  }
}

TEST_CASE("comedi: readings at the range ends arrive as NaN and map to kSaturated", "[daq][comedi]") {
  const ComediRange range{-10.0, 10.0, 0};  // UNIT_volt, as the report's card
  constexpr std::uint32_t kMaxdata = 4095;
  const ChannelDescriptor d = comedi_descriptor(range, kMaxdata);
  CHECK(d.bits == 12);
  CHECK(d.min == -10.0);
  CHECK(d.max == 10.0);
  CHECK(std::string(d.unit) == "V");
  CHECK(comedi_descriptor({0, 20, 1}, 65535).bits == 16);
  CHECK(std::string(comedi_descriptor({0, 20, 1}, 65535).unit) == "mA");

  CHECK(from_physical(std::nan("")).status == SampleStatus::kSaturated);
  for (std::uint32_t raw : {0u, kMaxdata}) {
    const Counts c = comedi_reading(raw, range, kMaxdata);
    CHECK(c.counts == static_cast<std::int32_t>(raw));
    CHECK(c.status == SampleStatus::kSaturated);
  }
  for (std::uint32_t raw : {1u, 2048u, kMaxdata - 1}) {
    const Counts c = comedi_reading(raw, range, kMaxdata);
    CHECK(c.status == SampleStatus::kOk);
    CHECK(from_counts(d, c).value == Approx(-10.0 + 20.0 * raw / kMaxdata));  // same scale as libcomedi's
  }
  // Outputs through comedi_from_phys: clamped, and flagged beyond the range.
  CHECK(comedi_command(12.0, range, kMaxdata).counts == static_cast<std::int32_t>(kMaxdata));
  CHECK(comedi_command(12.0, range, kMaxdata).status == SampleStatus::kSaturated);
  CHECK(comedi_command(-11.0, range, kMaxdata).counts == 0);
  CHECK(comedi_command(0.0, range, kMaxdata).status == SampleStatus::kOk);
  CHECK(std::abs(comedi_command(1.5, range, kMaxdata).counts - to_counts(d, 1.5).counts) <= 1);
  CHECK(comedi_command(std::nan(""), range, kMaxdata).status == SampleStatus::kError);
}
