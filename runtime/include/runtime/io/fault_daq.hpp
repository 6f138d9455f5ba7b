#pragma once
// FaultInjectingDaq<Backend>: a DaqBackend decorator that injects faults on a schedule, so that a
// whole control cycle (read, decode, safety check, servo, write, log) can be tested against every
// fault class it must survive, in simulated time and deterministically.
//
// Why a decorator: the cycle under test stays the production cycle, talking to "a DAQ"; the
// faults arrive where a real card's would, in the frames of counts, their statuses and the
// return values of read/write. The wrapped backend (SimulatedDaq, ReplayDaq, a card) keeps its
// own timeline: it is read and written every cycle as usual, and the decorator alters what the
// cycle sees.
//
// Schedule. A fixed-capacity array (kCapacity entries, no allocation): each InjectedFault names a
// kind, the first frame it affects and for how many consecutive frames. Frame n is read n
// (counted from 0 by this decorator) and the writes that follow it, before read n + 1; in a cycle
// that reads once per cycle, frame n is cycle n. schedule() may be called at any time, also from
// inside the loop (noexcept, no allocation); an entry whose frames have all been read is
// recycled.
//
// Kinds, and what the cycle sees in an affected frame:
//   kNanReading, kInfReading  the decoded value of the channel(s) is NaN / +Inf while its status
//                 stays kOk. The DaqBackend interface carries integer codes, so a non-finite
//                 number cannot cross it; it appears after decoding, which is where a scaling bug,
//                 a bad calibration or a backend reporting physical values would put it. The cycle
//                 decodes with decode() (decode_frame, then these faults) instead of decode_frame.
//   kStale        read() delivers the previous frame again, codes and statuses unchanged, and
//                 sequence() does not advance: a driver returning its old buffer. Nothing in the
//                 codes says so; only the sequence counter does (from frame 1 on).
//   kSaturated    the channel(s) at the top of the converter's range, status kSaturated.
//   kSampleError  the channel(s) in kError (the code as read): a converter reporting a failure.
//   kReadFailure  read() returns false (error() says why), every sample kError.
//   kDropWrite    the first write() of the frame is not delivered to the backend (the D/A keeps
//                 its previous output) and returns false; a second write in the same frame (a
//                 retry) goes through.
//   kSlowRead     read() takes `extra_ns` longer (before the cycle computes its command).
//   kSlowWrite    the first write() of the frame takes `extra_ns` longer (after the command).
//   kEstop        estop() (the card's E-stop input) is asserted.
// Per-sample kinds (NaN, Inf, saturated, sample error) take `channel` (-1: every channel).
//
// Time for the slow kinds: with set_clock(ManualClock*) the clock is advanced (simulated time);
// without one, the call spins on MonotonicClock for extra_ns (a real-time rig).
//
// read/write/decode never allocate or throw; the constructor throws std::invalid_argument if the
// backend has more than kMaxChannels A/D channels.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>

#include "runtime/core/clock.hpp"
#include "runtime/io/daq.hpp"

namespace runtime::io {

enum class FaultKind : std::uint8_t {
  kNanReading,
  kInfReading,
  kStale,
  kSaturated,
  kSampleError,
  kReadFailure,
  kDropWrite,
  kSlowRead,
  kSlowWrite,
  kEstop,
};
inline constexpr std::size_t kFaultKinds = 10;

[[nodiscard]] constexpr const char* to_string(FaultKind kind) noexcept {
  switch (kind) {
    case FaultKind::kNanReading: return "nan_reading";
    case FaultKind::kInfReading: return "inf_reading";
    case FaultKind::kStale: return "stale";
    case FaultKind::kSaturated: return "saturated";
    case FaultKind::kSampleError: return "sample_error";
    case FaultKind::kReadFailure: return "read_failure";
    case FaultKind::kDropWrite: return "drop_write";
    case FaultKind::kSlowRead: return "slow_read";
    case FaultKind::kSlowWrite: return "slow_write";
    case FaultKind::kEstop: return "estop";
  }
  return "unknown";
}

struct InjectedFault {
  FaultKind kind = FaultKind::kEstop;
  std::uint64_t frame = 0;      // first frame affected (read index, from 0)
  std::uint32_t frames = 1;     // consecutive frames affected (>= 1)
  int channel = -1;             // A/D channel for the per-sample kinds; -1: every channel
  core::TimeNs extra_ns = 0;    // kSlowRead / kSlowWrite: the extra time taken
};

template <DaqBackend Backend, std::size_t kCapacity = 32, std::size_t kMaxChannels = 32>
class FaultInjectingDaq {
  static_assert(kCapacity >= 1);
  static_assert(kMaxChannels >= 1 && kMaxChannels <= 64, "channel sets are 64-bit masks");

 public:
  // `backend` (and the clock, if set) are referenced, not owned.
  explicit FaultInjectingDaq(Backend& backend) : backend_(backend), n_in_(backend.channels_in().size()) {
    if (n_in_ > kMaxChannels) throw std::invalid_argument("FaultInjectingDaq: more A/D channels than kMaxChannels");
  }

  std::span<const ChannelDescriptor> channels_in() const noexcept { return backend_.channels_in(); }
  std::span<const ChannelDescriptor> channels_out() const noexcept { return backend_.channels_out(); }
  const char* error() const noexcept { return error_ != nullptr ? error_ : backend_.error(); }

  bool read(std::span<Counts> in) noexcept {
    const std::uint64_t frame = frames_++;
    begin_frame(frame);
    error_ = nullptr;
    if (active(FaultKind::kSlowRead)) take(slow_read_ns_);
    const bool ok = backend_.read(in);
    if (in.size() != n_in_) return ok;  // refused by the backend: nothing to alter
    if (active(FaultKind::kReadFailure)) {
      for (Counts& c : in) c.status = SampleStatus::kError;
      remember(in);
      error_ = "FaultInjectingDaq: injected read failure";
      return false;
    }
    const bool stale = active(FaultKind::kStale) && have_last_;
    if (stale) std::copy_n(last_.begin(), n_in_, in.begin());
    const auto channels = channels_in();
    for (std::size_t i = 0; i < n_in_; ++i) {
      const std::uint64_t bit = std::uint64_t{1} << i;
      if (saturated_mask_ & bit) in[i] = {channels[i].max_count(), SampleStatus::kSaturated};
      if (error_mask_ & bit) in[i].status = SampleStatus::kError;
    }
    if (ok && !stale) ++sequence_;
    remember(in);
    return ok;
  }

  bool write(std::span<const Counts> out) noexcept {
    const bool first = writes_in_frame_++ == 0;
    error_ = nullptr;
    if (first && active(FaultKind::kSlowWrite)) {
      take(slow_write_ns_);
      ++injected_[index(FaultKind::kSlowWrite)];
    }
    if (first && active(FaultKind::kDropWrite)) {
      ++injected_[index(FaultKind::kDropWrite)];
      error_ = "FaultInjectingDaq: injected dropped D/A write (not delivered)";
      return false;
    }
    return backend_.write(out);
  }

  // decode_frame of the last frame read, then that frame's NaN / +Inf readings. Returns the
  // number of samples not kOk, as decode_frame (a non-finite reading keeps its kOk status).
  std::size_t decode(std::span<const Counts> raw, std::span<Value> out) const noexcept {
    const std::size_t bad = decode_frame(channels_in(), raw, out);
    for (std::size_t i = 0; i < out.size() && i < kMaxChannels; ++i) {
      const std::uint64_t bit = std::uint64_t{1} << i;
      if (nan_mask_ & bit) out[i].value = std::numeric_limits<double>::quiet_NaN();
      if (inf_mask_ & bit) out[i].value = std::numeric_limits<double>::infinity();
    }
    return bad;
  }

  // Adds a fault. False if the schedule is full (no free or spent entry), or the fault is
  // malformed (frames == 0, a channel out of range, a negative extra time).
  bool schedule(const InjectedFault& fault) noexcept {
    if (fault.frames == 0 || fault.extra_ns < 0 || fault.channel < -1 || (fault.channel >= 0 && static_cast<std::size_t>(fault.channel) >= n_in_))
      return false;
    for (Slot& s : slots_) {
      if (s.used && s.fault.frame + s.fault.frames > frames_) continue;  // still to come
      s = {fault, true};
      return true;
    }
    return false;
  }
  void clear_schedule() noexcept {
    for (Slot& s : slots_) s.used = false;
  }
  // Entries whose frames are not all read yet.
  [[nodiscard]] std::size_t pending() const noexcept {
    return static_cast<std::size_t>(std::count_if(slots_.begin(), slots_.end(), [&](const Slot& s) {
      return s.used && s.fault.frame + s.fault.frames > frames_;
    }));
  }
  static constexpr std::size_t capacity() noexcept { return kCapacity; }

  // Simulated time for the slow kinds (nullptr: spin on the monotonic clock).
  void set_clock(core::ManualClock* clock) noexcept { clock_ = clock; }

  // The card's E-stop input, as of the last read.
  [[nodiscard]] bool estop() const noexcept { return active(FaultKind::kEstop); }
  // Fresh frames delivered: advances on every successful read that is not a stale repeat.
  [[nodiscard]] std::uint64_t sequence() const noexcept { return sequence_; }
  // Index of the last frame read (the current one inside a cycle); frames_read() reads so far.
  [[nodiscard]] std::uint64_t frame() const noexcept { return frames_ == 0 ? 0 : frames_ - 1; }
  [[nodiscard]] std::uint64_t frames_read() const noexcept { return frames_; }
  // Whether `kind` affects the current frame (the write-side kinds: whether it is scheduled for it).
  [[nodiscard]] bool active(FaultKind kind) const noexcept { return (active_ & (1u << index(kind))) != 0; }
  // Frames affected so far, per kind (the write-side kinds: writes dropped / slowed).
  [[nodiscard]] std::uint64_t injected(FaultKind kind) const noexcept { return injected_[index(kind)]; }
  Backend& backend() noexcept { return backend_; }

 private:
  struct Slot {
    InjectedFault fault{};
    bool used = false;
  };

  static constexpr std::size_t index(FaultKind kind) noexcept { return static_cast<std::size_t>(kind); }

  void begin_frame(std::uint64_t frame) noexcept {
    active_ = 0;
    writes_in_frame_ = 0;
    nan_mask_ = inf_mask_ = saturated_mask_ = error_mask_ = 0;
    slow_read_ns_ = slow_write_ns_ = 0;
    const std::uint64_t all = n_in_ >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n_in_) - 1;
    for (const Slot& s : slots_) {
      const InjectedFault& f = s.fault;
      if (!s.used || frame < f.frame || frame - f.frame >= f.frames) continue;
      active_ |= 1u << index(f.kind);
      const std::uint64_t mask = f.channel < 0 ? all : std::uint64_t{1} << f.channel;
      switch (f.kind) {
        case FaultKind::kNanReading: nan_mask_ |= mask; break;
        case FaultKind::kInfReading: inf_mask_ |= mask; break;
        case FaultKind::kSaturated: saturated_mask_ |= mask; break;
        case FaultKind::kSampleError: error_mask_ |= mask; break;
        case FaultKind::kSlowRead: slow_read_ns_ += f.extra_ns; break;
        case FaultKind::kSlowWrite: slow_write_ns_ += f.extra_ns; break;
        default: break;
      }
    }
    for (std::size_t k = 0; k < kFaultKinds; ++k) {
      const auto kind = static_cast<FaultKind>(k);
      if (kind != FaultKind::kDropWrite && kind != FaultKind::kSlowWrite && active(kind)) ++injected_[k];
    }
  }

  void take(core::TimeNs ns) noexcept {
    if (ns <= 0) return;
    if (clock_ != nullptr) {
      clock_->advance_ns(ns);
      return;
    }
    const core::MonotonicClock mono;
    const core::TimeNs until = mono.now_ns() + ns;
    while (mono.now_ns() < until) {
    }
  }

  void remember(std::span<const Counts> in) noexcept {
    std::copy_n(in.begin(), n_in_, last_.begin());
    have_last_ = true;
  }

  Backend& backend_;
  std::size_t n_in_;
  std::array<Slot, kCapacity> slots_{};
  std::array<Counts, kMaxChannels> last_{};
  std::array<std::uint64_t, kFaultKinds> injected_{};
  core::ManualClock* clock_ = nullptr;
  const char* error_ = nullptr;  // an injected failure's message, else the backend's error()
  std::uint64_t frames_ = 0, sequence_ = 0;
  std::uint64_t nan_mask_ = 0, inf_mask_ = 0, saturated_mask_ = 0, error_mask_ = 0;
  core::TimeNs slow_read_ns_ = 0, slow_write_ns_ = 0;
  std::uint32_t active_ = 0, writes_in_frame_ = 0;
  bool have_last_ = false;
};

}  // namespace runtime::io
