#pragma once
// The DAQ interface: A/D inputs (joint positions, velocities) and D/A outputs (torques or
// voltages) exchanged as raw counts, one Counts{counts, status} per channel, with a
// ChannelDescriptor{bits, min, max, unit} per channel. A backend is any type satisfying the
// DaqBackend concept, so the cycle calls it directly (templates, no virtual call):
//
//   SimulatedDaq<Model>  (sim_daq.hpp)    the generated dynamics behind quantising converters
//   RecordingDaq<B>, ReplayDaq (file_daq.hpp)  record any backend / play a recording back
//   ComediDaq (comedi_daq.hpp)            a real card through libcomedi
//
// Contract, for every backend:
//   * channels_in()/channels_out() are fixed after construction.
//   * read(in) fills in[0 .. channels_in().size()) and write(out) sends as many; a span of the
//     wrong size is refused (false). read/write never allocate, throw or block beyond the I/O.
//   * Each sample carries its own status (saturated, stale, error); read/write return false
//     only when the frame failed as a whole, and error() then says why (a static string, valid
//     until the next call).
//
// Usage in a cycle (buffers sized before the loop):
//
//   template <runtime::io::DaqBackend Daq> struct Cycle {
//     Daq& daq;
//     std::array<Counts, 6> raw_in; std::array<Value, 6> in;
//     std::array<double, 3> tau; std::array<Counts, 3> raw_out;
//     runtime::io::StaleDetector<6> stale{50};  // 50 identical reads = a frozen channel
//     void step(std::uint64_t, TimeNs) {
//       if (!daq.read(raw_in)) { /* safe state; daq.error() says why */ }
//       stale.apply(raw_in);
//       if (decode_frame(daq.channels_in(), raw_in, in) != 0) { /* some sample not ok */ }
//       ... tau = servo(in) ...
//       encode_frame(daq.channels_out(), tau, raw_out);  // flags kSaturated at the range ends
//       daq.write(raw_out);
//     }
//   };

#include <algorithm>
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

#include "runtime/io/converter.hpp"

namespace runtime::io {

template <class B>
concept DaqBackend = requires(B& b, const B& cb, std::span<Counts> in, std::span<const Counts> out) {
  { cb.channels_in() } noexcept -> std::convertible_to<std::span<const ChannelDescriptor>>;
  { cb.channels_out() } noexcept -> std::convertible_to<std::span<const ChannelDescriptor>>;
  { b.read(in) } noexcept -> std::same_as<bool>;
  { b.write(out) } noexcept -> std::same_as<bool>;
  { cb.error() } noexcept -> std::convertible_to<const char*>;
};

// The enumerators are ordered by severity, so the worst of several is their maximum.
constexpr SampleStatus worst(SampleStatus a, SampleStatus b) noexcept { return a < b ? b : a; }

inline const char* to_string(SampleStatus s) noexcept {
  switch (s) {
    case SampleStatus::kOk: return "ok";
    case SampleStatus::kStale: return "stale";
    case SampleStatus::kSaturated: return "saturated";
    case SampleStatus::kError: return "error";
  }
  return "error";
}

// Counts -> physical values for a whole frame. Returns how many samples are not kOk; a value
// without a channel (or a channel without a value) counts as an error.
inline std::size_t decode_frame(std::span<const ChannelDescriptor> channels, std::span<const Counts> raw,
                                std::span<Value> out) noexcept {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = i < channels.size() && i < raw.size() ? from_counts(channels[i], raw[i]) : Value{0.0, SampleStatus::kError};
    bad += out[i].status != SampleStatus::kOk;
  }
  return bad + (raw.size() > out.size() ? raw.size() - out.size() : 0);
}

// Physical values -> counts for a whole frame (clamped, kSaturated at the range ends, kError for
// a non-finite value). Returns how many samples are not kOk, as decode_frame.
inline std::size_t encode_frame(std::span<const ChannelDescriptor> channels, std::span<const double> values,
                                std::span<Counts> out) noexcept {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = i < channels.size() && i < values.size() ? to_counts(channels[i], values[i]) : Counts{0, SampleStatus::kError};
    bad += out[i].status != SampleStatus::kOk;
  }
  return bad + (values.size() > out.size() ? values.size() - out.size() : 0);
}

inline SampleStatus worst_status(std::span<const Counts> frame) noexcept {
  SampleStatus w = SampleStatus::kOk;
  for (const Counts& c : frame) w = worst(w, c.status);
  return w;
}

// Staleness: a sample whose counts did not change over `limit` consecutive reads (the same code
// limit + 1 times in a row) is marked kStale: a frozen converter or a dead driver repeats its
// last code exactly, whereas a live A/D always shows some noise. So is every sample of a frame
// whose backend sequence number did not advance for `limit` reads. Statuses already worse than
// kOk are kept (a backend's own kStale included). limit 0 disables the check; channels beyond
// kMaxChannels are left as they are.
template <std::size_t kMaxChannels = 16>
class StaleDetector {
 public:
  explicit StaleDetector(std::uint32_t limit) noexcept : limit_(limit) {}

  void apply(std::span<Counts> frame) noexcept {
    const std::size_t n = std::min(frame.size(), kMaxChannels);
    for (std::size_t i = 0; i < n; ++i) {
      const bool same = seen_ && frame[i].counts == last_[i];
      repeats_[i] = same ? repeats_[i] + 1 : 0;
      last_[i] = frame[i].counts;
      if (limit_ != 0 && repeats_[i] >= limit_ && frame[i].status == SampleStatus::kOk) frame[i].status = SampleStatus::kStale;
    }
    seen_ = true;
  }

  // As apply(frame), and also stale as a whole if `sequence` is stuck.
  void apply(std::span<Counts> frame, std::uint64_t sequence) noexcept {
    sequence_repeats_ = seen_sequence_ && sequence == last_sequence_ ? sequence_repeats_ + 1 : 0;
    last_sequence_ = sequence;
    seen_sequence_ = true;
    apply(frame);
    if (limit_ != 0 && sequence_repeats_ >= limit_)
      for (Counts& c : frame) c.status = worst(c.status, SampleStatus::kStale);
  }

  void reset() noexcept {
    seen_ = seen_sequence_ = false;
    repeats_.fill(0);
    sequence_repeats_ = 0;
  }

 private:
  std::uint32_t limit_;
  bool seen_ = false, seen_sequence_ = false;
  std::array<std::int32_t, kMaxChannels> last_{};
  std::array<std::uint32_t, kMaxChannels> repeats_{};
  std::uint64_t last_sequence_ = 0;
  std::uint32_t sequence_repeats_ = 0;
};

}  // namespace runtime::io
