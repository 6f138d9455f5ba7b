#pragma once
// Clocks for the fixed-rate loop. A clock is a template parameter (no virtual calls in the
// cycle): anything with `now_ns()` and `sleep_until_ns(t)` on one monotonic nanosecond axis.
//
//   MonotonicClock  the real clock: CLOCK_MONOTONIC, absolute-time sleeps (no drift).
//   ManualClock     the test / simulated-time clock: time moves only when told. Sleeping jumps
//                   time forward, so a loop over it runs back-to-back as fast as possible; a
//                   compute-time hook makes each cycle "take" a scripted time.

#include <cerrno>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <span>

namespace runtime::core {

using TimeNs = std::int64_t;

inline constexpr TimeNs kNsPerSecond = 1'000'000'000;

template <class C>
concept LoopClock = requires(C& clock, const C& const_clock, TimeNs t) {
  { const_clock.now_ns() } -> std::convertible_to<TimeNs>;
  clock.sleep_until_ns(t);
};

class MonotonicClock {
 public:
  [[nodiscard]] TimeNs now_ns() const noexcept {
    timespec ts{};
    ::clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<TimeNs>(ts.tv_sec) * kNsPerSecond + static_cast<TimeNs>(ts.tv_nsec);
  }

  // Absolute sleep on CLOCK_MONOTONIC; a signal (EINTR) resumes the same absolute sleep.
  // A time already in the past returns at once.
  void sleep_until_ns(TimeNs t) noexcept {
    timespec ts{};
    ts.tv_sec = static_cast<std::time_t>(t / kNsPerSecond);
    ts.tv_nsec = static_cast<long>(t % kNsPerSecond);
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
  }
};

class ManualClock {
 public:
  // Called once per cycle by the loop after `step` (see FixedRateLoop): returns how long that
  // cycle "took"; the clock advances by it.
  using ComputeHook = TimeNs (*)(void* context, std::uint64_t cycle_index) noexcept;

  explicit ManualClock(TimeNs start_ns = 0) noexcept : now_(start_ns) {}

  [[nodiscard]] TimeNs now_ns() const noexcept { return now_; }

  // Jumps forward to `t` (never backwards): simulated time, no real waiting.
  void sleep_until_ns(TimeNs t) noexcept {
    if (t > now_) now_ = t;
    ++sleep_count_;
  }

  void advance_ns(TimeNs dt) noexcept {
    if (dt > 0) now_ += dt;
  }
  void set_ns(TimeNs t) noexcept { now_ = t; }

  // Per-cycle compute time from a function...
  void set_compute_hook(ComputeHook hook, void* context) noexcept {
    hook_ = hook;
    hook_context_ = context;
    script_ = {};
  }
  // ...or from a script: cycle i takes script[i]; cycles past its end take `tail_ns`.
  void set_compute_script(std::span<const TimeNs> script, TimeNs tail_ns = 0) noexcept {
    hook_ = nullptr;
    hook_context_ = nullptr;
    script_ = script;
    script_tail_ = tail_ns;
  }

  // The loop's compute-time point (called between `step` and reading the end time).
  void on_cycle_computed(std::uint64_t cycle_index) noexcept {
    if (hook_ != nullptr) {
      advance_ns(hook_(hook_context_, cycle_index));
    } else if (cycle_index < script_.size()) {
      advance_ns(script_[static_cast<std::size_t>(cycle_index)]);
    } else {
      advance_ns(script_tail_);
    }
  }

  [[nodiscard]] std::uint64_t sleep_count() const noexcept { return sleep_count_; }

 private:
  TimeNs now_ = 0;
  std::uint64_t sleep_count_ = 0;
  ComputeHook hook_ = nullptr;
  void* hook_context_ = nullptr;
  std::span<const TimeNs> script_{};
  TimeNs script_tail_ = 0;
};

static_assert(LoopClock<MonotonicClock>);
static_assert(LoopClock<ManualClock>);

}  // namespace runtime::core
