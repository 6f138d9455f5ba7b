#pragma once
// FixedRateLoop: runs `cycle.step(cycle_index, release_ns)` at a fixed period.
//
// Timing model. Period boundaries are t0 + k*period, t0 = the clock when run() starts; the first
// cycle is released at t0. A cycle's deadline is its release + period (the next boundary).
// `release_ns` passed to step is the scheduled boundary (exact, drift-free), not the wake time.
//
// Overrun policy (LoopConfig):
//   * Every cycle that ends after its deadline is counted as an overrun.
//   * Missed periods are skipped, never burst: the next cycle is released at the first period
//     boundary at or after the overrunning cycle's end; the boundaries passed over are counted
//     in `skipped_periods()`. The cycle index still advances by one per executed cycle.
//   * After `fault_after_overruns` consecutive overruns (0 = never) the loop faults: it calls
//     `cycle.on_fault(LoopFault)` exactly once (the fault stays latched until
//     reset_fault()), then, per `fault_action`:
//       kStop (default)  run() returns RunResult::kFaulted after that cycle;
//       kContinue        keeps running; the cycle is expected to be in its safe state (e.g. its
//                        SafetyMonitor latched in on_fault) and keeps writing safe commands.
//   * Optionally, a cycle with `on_overrun(cycle_index, consecutive)` hears of every overrun
//     (e.g. to feed SafetyMonitor's missed-deadline input).
//
// Simulated time: with ManualClock, sleeping jumps the clock, so cycles run back-to-back as fast
// as possible; the clock's compute-time hook is called after each step.
//
// Real-time guarantees of run(): no allocation, no exceptions, no locks; the only blocking call
// is the clock's sleep. Statistics are fixed-size. setup_realtime() (allocates a warning string)
// is for before the loop.

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include <sched.h>
#include <sys/mman.h>

#include "runtime/core/clock.hpp"

namespace runtime::core {

inline constexpr TimeNs kDefaultPeriodNs = 1'000'000;  // 1 kHz
inline constexpr TimeNs kMinPeriodNs = 100'000;        // 100 us

enum class FaultAction : std::uint8_t { kStop, kContinue };

struct LoopConfig {
  TimeNs period_ns = kDefaultPeriodNs;
  std::uint32_t fault_after_overruns = 10;  // consecutive overruns that fault; 0 = never
  FaultAction fault_action = FaultAction::kStop;
};

[[nodiscard]] constexpr bool is_valid(const LoopConfig& config) noexcept {
  return config.period_ns >= kMinPeriodNs;
}

struct LoopFault {
  std::uint64_t cycle_index = 0;           // the cycle whose overrun tripped the fault
  std::uint32_t consecutive_overruns = 0;  // == fault_after_overruns
  TimeNs late_ns = 0;                      // that cycle's end minus its deadline
};

enum class RunResult : std::uint8_t {
  kCompleted,      // ran all n cycles
  kStopped,        // request_stop()
  kFaulted,        // overrun fault with FaultAction::kStop
  kInvalidConfig,  // period < kMinPeriodNs; nothing ran
};

template <class C>
concept LoopCycle = requires(C& cycle, std::uint64_t index, TimeNs t, const LoopFault& fault) {
  cycle.step(index, t);
  cycle.on_fault(fault);
};

// Min / mean / max and an approximate p99 from a fixed histogram of kBins bins of width
// `bin_width_ns` (the last bin also takes everything above its range). No allocation.
template <std::size_t kBins = 256>
class DurationStats {
 public:
  static_assert(kBins >= 2);

  DurationStats() noexcept { reset(1); }
  explicit DurationStats(TimeNs bin_width_ns) noexcept { reset(bin_width_ns); }

  void reset(TimeNs bin_width_ns) noexcept {
    bin_width_ = std::max<TimeNs>(bin_width_ns, 1);
    bins_.fill(0);
    count_ = 0;
    sum_ = 0;
    min_ = std::numeric_limits<TimeNs>::max();
    max_ = std::numeric_limits<TimeNs>::min();
  }

  void add(TimeNs d) noexcept {
    if (d < 0) d = 0;
    ++count_;
    sum_ += d;
    min_ = std::min(min_, d);
    max_ = std::max(max_, d);
    const TimeNs bin = d / bin_width_;
    ++bins_[bin >= static_cast<TimeNs>(kBins) ? kBins - 1 : static_cast<std::size_t>(bin)];
  }

  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  [[nodiscard]] TimeNs min_ns() const noexcept { return count_ ? min_ : 0; }
  [[nodiscard]] TimeNs max_ns() const noexcept { return count_ ? max_ : 0; }
  [[nodiscard]] double mean_ns() const noexcept {
    return count_ ? static_cast<double>(sum_) / static_cast<double>(count_) : 0.0;
  }
  [[nodiscard]] TimeNs bin_width_ns() const noexcept { return bin_width_; }

  // Nearest-rank quantile, resolved to the upper edge of its bin and clamped to [min, max]:
  // at most one bin width above the exact value (exact when it falls in the overflow bin).
  [[nodiscard]] TimeNs quantile_ns(double q) const noexcept {
    if (count_ == 0) return 0;
    q = std::clamp(q, 0.0, 1.0);
    auto rank = static_cast<std::uint64_t>(q * static_cast<double>(count_));
    if (static_cast<double>(rank) < q * static_cast<double>(count_)) ++rank;  // ceil
    rank = std::clamp<std::uint64_t>(rank, 1, count_);
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kBins; ++i) {
      seen += bins_[i];
      if (seen >= rank) {
        if (i == kBins - 1) return max_;
        return std::clamp(static_cast<TimeNs>(i + 1) * bin_width_, min_, max_);
      }
    }
    return max_;
  }
  [[nodiscard]] TimeNs p99_ns() const noexcept { return quantile_ns(0.99); }

 private:
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  TimeNs sum_ = 0;
  TimeNs bin_width_ = 1;
  TimeNs min_ = 0;
  TimeNs max_ = 0;
};

// Histograms span 0 .. 4 periods in 256 bins (bin = period / 64; 15.6 us at 1 kHz).
inline constexpr std::size_t kStatsBins = 256;
inline constexpr TimeNs kStatsBinsPerPeriod = 64;

struct LoopStats {
  DurationStats<kStatsBins> period;   // start-to-start interval (from the 2nd cycle on)
  DurationStats<kStatsBins> compute;  // step start to step end
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped_periods = 0;
  std::uint32_t max_consecutive_overruns = 0;
};

template <LoopClock Clock, LoopCycle Cycle>
class FixedRateLoop {
 public:
  // Clock and cycle are referenced, not owned; both must outlive the loop.
  FixedRateLoop(Clock& clock, Cycle& cycle, LoopConfig config = {}) noexcept
      : clock_(clock), cycle_(cycle), config_(config) {
    reset_stats();
  }

  // Runs up to n_cycles cycles (on this thread). Statistics accumulate over calls until
  // reset_stats(); the cycle index continues across calls too.
  RunResult run(std::uint64_t n_cycles) noexcept {
    if (!is_valid(config_)) return RunResult::kInvalidConfig;
    if (faulted_ && config_.fault_action == FaultAction::kStop) return RunResult::kFaulted;
    const TimeNs period = config_.period_ns;
    const TimeNs t0 = clock_.now_ns();
    TimeNs release = t0;
    TimeNs previous_start = 0;
    bool have_previous = false;

    for (std::uint64_t n = 0; n < n_cycles; ++n) {
      if (stop_requested_.load(std::memory_order_acquire)) {
        stop_requested_.store(false, std::memory_order_relaxed);
        return RunResult::kStopped;
      }
      clock_.sleep_until_ns(release);
      const TimeNs start = clock_.now_ns();
      if (have_previous) stats_.period.add(start - previous_start);
      previous_start = start;
      have_previous = true;

      const std::uint64_t index = next_index_++;
      cycle_.step(index, release);
      if constexpr (requires { clock_.on_cycle_computed(index); }) clock_.on_cycle_computed(index);
      const TimeNs end = clock_.now_ns();
      stats_.compute.add(end - start);
      ++stats_.cycles;

      const TimeNs deadline = release + period;
      if (end > deadline) {
        ++stats_.overruns;
        ++consecutive_;
        stats_.max_consecutive_overruns = std::max(stats_.max_consecutive_overruns, consecutive_);
        // First boundary at or after `end` (> deadline, so at least release + 2 periods).
        const TimeNs k = (end - t0 + period - 1) / period;
        const TimeNs next = t0 + k * period;
        stats_.skipped_periods += static_cast<std::uint64_t>((next - release) / period - 1);
        release = next;
        if constexpr (requires { cycle_.on_overrun(index, consecutive_); }) {
          cycle_.on_overrun(index, consecutive_);
        }
        if (!faulted_ && config_.fault_after_overruns != 0 &&
            consecutive_ >= config_.fault_after_overruns) {
          faulted_ = true;
          fault_ = LoopFault{index, consecutive_, end - deadline};
          cycle_.on_fault(fault_);
          if (config_.fault_action == FaultAction::kStop) return RunResult::kFaulted;
        }
      } else {
        consecutive_ = 0;
        release = deadline;
      }
    }
    return RunResult::kCompleted;
  }

  // From any thread (or a signal handler): the loop returns kStopped before its next cycle.
  void request_stop() noexcept { stop_requested_.store(true, std::memory_order_release); }

  void reset_stats() noexcept {
    const TimeNs width = std::max<TimeNs>(config_.period_ns / kStatsBinsPerPeriod, 1);
    stats_ = LoopStats{};
    stats_.period.reset(width);
    stats_.compute.reset(width);
  }
  void reset_fault() noexcept {
    faulted_ = false;
    consecutive_ = 0;
    fault_ = {};
  }

  // Read these when run() is not executing (they are not synchronised).
  [[nodiscard]] const LoopStats& stats() const noexcept { return stats_; }
  [[nodiscard]] bool faulted() const noexcept { return faulted_; }
  [[nodiscard]] const LoopFault& fault() const noexcept { return fault_; }
  [[nodiscard]] const LoopConfig& config() const noexcept { return config_; }
  [[nodiscard]] std::uint64_t next_cycle_index() const noexcept { return next_index_; }

 private:
  Clock& clock_;
  Cycle& cycle_;
  LoopConfig config_;
  LoopStats stats_{};
  std::atomic<bool> stop_requested_{false};
  std::uint64_t next_index_ = 0;
  std::uint32_t consecutive_ = 0;
  bool faulted_ = false;
  LoopFault fault_{};
};

// ---- real-time setup (call before the loop; never throws) ------------------------------------

struct RealtimeStatus {
  bool memory_locked = false;  // mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  bool sched_fifo = false;     // SCHED_FIFO at the requested priority on this thread
  std::string warning;         // empty when both succeeded; otherwise what failed and why
  [[nodiscard]] bool ok() const noexcept { return memory_locked && sched_fifo; }
};

// Locks memory and switches the calling thread to SCHED_FIFO `priority` (clamped to the valid
// range). Failures (typically EPERM without CAP_SYS_NICE / CAP_IPC_LOCK or rtprio limits) are
// reported in `warning`; the process continues with normal scheduling.
inline RealtimeStatus setup_realtime(int priority = 80) {
  RealtimeStatus status;
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    status.memory_locked = true;
  } else {
    const int err = errno;
    status.warning += "warning: mlockall(MCL_CURRENT|MCL_FUTURE) failed: ";
    status.warning += std::strerror(err);
    status.warning += " (page faults may add latency; needs CAP_IPC_LOCK or a memlock limit)";
  }
  const int lo = ::sched_get_priority_min(SCHED_FIFO);
  const int hi = ::sched_get_priority_max(SCHED_FIFO);
  sched_param param{};
  param.sched_priority = std::clamp(priority, lo, hi);
  if (::sched_setscheduler(0, SCHED_FIFO, &param) == 0) {
    status.sched_fifo = true;
  } else {
    const int err = errno;
    if (!status.warning.empty()) status.warning += "; ";
    status.warning += "warning: SCHED_FIFO priority " + std::to_string(param.sched_priority) +
                      " not permitted: ";
    status.warning += std::strerror(err);
    status.warning += " (running with normal scheduling; needs CAP_SYS_NICE or an rtprio limit)";
  }
  return status;
}

// Touches `kBytes` of stack so the loop's stack pages are resident (after mlockall).
template <std::size_t kBytes = 64 * 1024>
inline void prefault_stack() noexcept {
  volatile unsigned char buffer[kBytes];
  for (std::size_t i = 0; i < kBytes; i += 4096) buffer[i] = 0;
  (void)buffer[0];  // read back, so the writes are not "set but unused"
}

}  // namespace runtime::core
