#pragma once
// A/D and D/A converters as raw counts: each channel has a descriptor (bits, range, unit) and
// every sample carries a status. The simulated card of the source report has sixteen 12-bit A/D
// inputs and two 12-bit D/A outputs. Conversion saturates at the range ends and says so, and a
// non-finite value (what Comedi returns for a saturated reading) is an error, never a number.

#include <cmath>
#include <cstdint>

namespace runtime::io {

enum class SampleStatus : std::uint8_t { kOk, kStale, kSaturated, kError };

struct ChannelDescriptor {
  int bits = 12;
  double min = -10.0, max = 10.0;  // physical range in `unit`
  const char* unit = "V";
  std::int32_t max_count() const noexcept { return (std::int32_t{1} << bits) - 1; }
  double lsb() const noexcept { return (max - min) / max_count(); }
};

struct Counts {
  std::int32_t counts = 0;
  SampleStatus status = SampleStatus::kOk;
};

struct Value {
  double value = 0;
  SampleStatus status = SampleStatus::kOk;
};

// Physical value -> counts, rounding to the nearest code; clamps and flags the range ends.
inline Counts to_counts(const ChannelDescriptor& c, double v) noexcept {
  if (!std::isfinite(v)) return {0, SampleStatus::kError};
  const double x = (v - c.min) / c.lsb();
  if (x <= 0) return {0, v < c.min ? SampleStatus::kSaturated : SampleStatus::kOk};
  if (x >= c.max_count()) return {c.max_count(), v > c.max ? SampleStatus::kSaturated : SampleStatus::kOk};
  return {static_cast<std::int32_t>(std::lround(x)), SampleStatus::kOk};
}

// Counts -> physical value; a code at either end of the range is reported as saturated.
inline Value from_counts(const ChannelDescriptor& c, Counts raw) noexcept {
  if (raw.status == SampleStatus::kError) return {std::nan(""), SampleStatus::kError};
  const double v = c.min + raw.counts * c.lsb();
  if (raw.counts <= 0 || raw.counts >= c.max_count()) return {v, SampleStatus::kSaturated};
  return {v, raw.status};
}

// A reading that came in as a double (Comedi's comedi_to_phys gives NaN when saturated).
inline Value from_physical(double v) noexcept {
  if (std::isnan(v)) return {v, SampleStatus::kSaturated};
  if (!std::isfinite(v)) return {v, SampleStatus::kError};
  return {v, SampleStatus::kOk};
}

}  // namespace runtime::io
