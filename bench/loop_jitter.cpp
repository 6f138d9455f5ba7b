// loop_jitter: timing of the real loop, runtime::core::FixedRateLoop<MonotonicClock, ...>
// (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) to each period boundary), with an empty cycle,
// after setup_realtime() (mlockall + SCHED_FIFO; failures are reported and the run goes on).
// Not a Google Benchmark program: these are statistics of one long run of a real-time loop, not
// the cost of a call.
//
// Per cycle, the first thing step() does is read CLOCK_MONOTONIC (`now`). Two figures come from it:
//   wakeup latency  now - release, where release is the absolute time the loop slept until (the
//                   scheduled period boundary it passes to step). This is what cyclictest reports
//                   (its wakeup time minus the absolute time it slept until), so scripts/jitter.sh
//                   compares these two. Ours includes the loop's few bookkeeping instructions
//                   between the wakeup and step() (its own clock read and a histogram update).
//   period error    (now - previous cycle's now) - nominal period: the jitter of the period
//                   itself, negative when a cycle starts early relative to the one before it.
// Statistics are exact (every sample is kept in memory allocated and touched before the run).
// The loop's own LoopStats (histogram p99 at period/64 resolution) and its overrun count are
// printed too. Overruns never stop the loop here (fault_after_overruns = 0).
//
//   loop_jitter [--seconds S] [--period-us P] [--priority P] [--no-realtime] [--cpu-dma-latency]
//
// --cpu-dma-latency holds /dev/cpu_dma_latency at 0 us for the run (the PM QoS request cyclictest
// makes by default). Lines starting with "RESULT" are for scripts. Exit status: 0 when the loop
// ran all its cycles (whatever the timing), 1 when it did not, 2 on bad arguments.

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "runtime/core/clock.hpp"
#include "runtime/core/loop.hpp"

namespace {

namespace core = runtime::core;
using core::TimeNs;

struct Options {
  double seconds = 10.0;
  TimeNs period_ns = 1'000'000;
  int priority = 80;
  bool realtime = true;
  bool dma_latency = false;
};

void usage(std::FILE* f) {
  std::fprintf(f,
               "usage: loop_jitter [--seconds S] [--period-us P] [--priority P] [--no-realtime] [--cpu-dma-latency]\n"
               "  --seconds S         run time (default 10)\n"
               "  --period-us P       loop period in microseconds (default 1000, at least 100)\n"
               "  --priority P        SCHED_FIFO priority for setup_realtime() (default 80)\n"
               "  --no-realtime       do not call setup_realtime() (no mlockall, normal scheduling)\n"
               "  --cpu-dma-latency   hold /dev/cpu_dma_latency at 0 us during the run, as cyclictest does\n");
}

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](double& out) {
      if (i + 1 >= argc) return false;
      char* end = nullptr;
      out = std::strtod(argv[++i], &end);
      return end != argv[i] && *end == '\0' && std::isfinite(out);
    };
    double v = 0;
    if (a == "--seconds") {
      if (!value(v) || !(v > 0)) return false;
      o.seconds = v;
    } else if (a == "--period-us") {
      if (!value(v) || v < 100 || v > 1e7) return false;
      o.period_ns = static_cast<TimeNs>(std::llround(v * 1e3));
    } else if (a == "--priority") {
      if (!value(v) || v < 1 || v > 99) return false;
      o.priority = static_cast<int>(v);
    } else if (a == "--no-realtime") {
      o.realtime = false;
    } else if (a == "--cpu-dma-latency") {
      o.dma_latency = true;
    } else if (a == "--help" || a == "-h") {
      usage(stdout);
      std::exit(0);
    } else {
      return false;
    }
  }
  return true;
}

// The cycle: one clock read, stored. Nothing else (an "empty" cycle).
struct JitterCycle {
  core::MonotonicClock* clock = nullptr;
  TimeNs* start = nullptr;
  TimeNs* release = nullptr;
  std::uint64_t capacity = 0;
  std::uint64_t faults = 0;

  void step(std::uint64_t i, TimeNs release_ns) noexcept {
    const TimeNs now = clock->now_ns();
    if (i < capacity) {
      start[i] = now;
      release[i] = release_ns;
    }
  }
  void on_fault(const core::LoopFault&) noexcept { ++faults; }
};

struct Summary {
  double min = 0, mean = 0, p99 = 0, p999 = 0, max = 0;  // ns
};

// Nearest-rank quantiles of exact samples.
Summary summarise(std::vector<TimeNs> v) {
  Summary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto rank = [&](double q) {
    auto r = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::clamp<std::size_t>(r, 1, v.size()) - 1];
  };
  long double sum = 0;
  for (TimeNs x : v) sum += static_cast<long double>(x);
  s.min = static_cast<double>(v.front());
  s.max = static_cast<double>(v.back());
  s.mean = static_cast<double>(sum / static_cast<long double>(v.size()));
  s.p99 = static_cast<double>(rank(0.99));
  s.p999 = static_cast<double>(rank(0.999));
  return s;
}

void print_row(const char* label, const Summary& s) {
  std::printf("  %-22s %10.2f %10.2f %10.2f %10.2f %10.2f\n", label, s.min * 1e-3, s.mean * 1e-3, s.p99 * 1e-3,
              s.p999 * 1e-3, s.max * 1e-3);
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse(argc, argv, opt)) {
    usage(stderr);
    return 2;
  }
  const auto n = static_cast<std::uint64_t>(
      std::max(2.0, std::round(opt.seconds * 1e9 / static_cast<double>(opt.period_ns))));

  // All memory the run touches is allocated and written before it (and locked by mlockall).
  std::vector<TimeNs> start(n, 0), release(n, 0);

  int dma_fd = -1;
  std::string dma_status = "not requested";
  if (opt.dma_latency) {
    dma_fd = ::open("/dev/cpu_dma_latency", O_RDWR);
    const std::int32_t zero = 0;
    if (dma_fd >= 0 && ::write(dma_fd, &zero, sizeof zero) == static_cast<ssize_t>(sizeof zero)) {
      dma_status = "held at 0 us";
    } else {
      dma_status = std::string("failed: ") + std::strerror(errno);
      if (dma_fd >= 0) ::close(dma_fd);
      dma_fd = -1;
    }
  }

  core::RealtimeStatus rt;
  if (opt.realtime) {
    rt = core::setup_realtime(opt.priority);
    if (!rt.warning.empty()) std::fprintf(stderr, "loop_jitter: %s\n", rt.warning.c_str());
    core::prefault_stack();
  }

  core::MonotonicClock clock;
  JitterCycle cycle{&clock, start.data(), release.data(), n, 0};
  core::LoopConfig config;
  config.period_ns = opt.period_ns;
  config.fault_after_overruns = 0;  // measure; never stop
  core::FixedRateLoop<core::MonotonicClock, JitterCycle> loop(clock, cycle, config);
  const core::RunResult result = loop.run(n);
  if (dma_fd >= 0) ::close(dma_fd);

  const core::LoopStats& st = loop.stats();
  const std::uint64_t done = std::min<std::uint64_t>(st.cycles, n);
  std::vector<TimeNs> latency, period_error;
  latency.reserve(done);
  period_error.reserve(done);
  for (std::uint64_t i = 0; i < done; ++i) {
    latency.push_back(start[i] - release[i]);
    if (i > 0) period_error.push_back(start[i] - start[i - 1] - opt.period_ns);
  }
  const Summary lat = summarise(latency);
  const Summary per = summarise(period_error);

  std::printf("loop_jitter: FixedRateLoop<MonotonicClock> (clock_nanosleep TIMER_ABSTIME), empty cycle, period %.0f us, "
              "%llu cycles (%.1f s)\n",
              static_cast<double>(opt.period_ns) * 1e-3, static_cast<unsigned long long>(n),
              static_cast<double>(n) * static_cast<double>(opt.period_ns) * 1e-9);
  if (opt.realtime) {
    std::printf("setup_realtime(%d): mlockall %s, SCHED_FIFO %s\n", opt.priority, rt.memory_locked ? "ok" : "FAILED",
                rt.sched_fifo ? "ok" : "FAILED");
  } else {
    std::printf("setup_realtime: not called (--no-realtime): normal scheduling, memory not locked\n");
  }
  std::printf("/dev/cpu_dma_latency: %s\n", dma_status.c_str());
  std::printf("  %-22s %10s %10s %10s %10s %10s   (us)\n", "", "min", "mean", "p99", "p99.9", "max");
  print_row("wakeup latency", lat);
  print_row("period error", per);
  std::printf("  wakeup latency = CLOCK_MONOTONIC at the top of step() - the absolute time slept until (as cyclictest)\n");
  std::printf("  period error   = start-to-start interval - nominal period\n");
  std::printf("loop's own LoopStats: period min %.2f mean %.2f p99 %.2f (histogram, %.1f us bins) max %.2f us; "
              "compute max %.2f us\n",
              static_cast<double>(st.period.min_ns()) * 1e-3, st.period.mean_ns() * 1e-3,
              static_cast<double>(st.period.p99_ns()) * 1e-3, static_cast<double>(st.period.bin_width_ns()) * 1e-3,
              static_cast<double>(st.period.max_ns()) * 1e-3, static_cast<double>(st.compute.max_ns()) * 1e-3);
  std::printf("overruns %llu, skipped periods %llu, max consecutive overruns %u\n",
              static_cast<unsigned long long>(st.overruns), static_cast<unsigned long long>(st.skipped_periods),
              st.max_consecutive_overruns);

  std::printf("RESULT cycles %llu\n", static_cast<unsigned long long>(done));
  std::printf("RESULT realtime mlock=%d fifo=%d priority=%d dma_latency=%d\n", rt.memory_locked ? 1 : 0,
              rt.sched_fifo ? 1 : 0, opt.realtime ? opt.priority : 0, dma_status == "held at 0 us" ? 1 : 0);
  std::printf("RESULT latency_us %.3f %.3f %.3f %.3f\n", lat.min * 1e-3, lat.mean * 1e-3, lat.p99 * 1e-3,
              lat.max * 1e-3);
  std::printf("RESULT period_error_us %.3f %.3f %.3f %.3f\n", per.min * 1e-3, per.mean * 1e-3, per.p99 * 1e-3,
              per.max * 1e-3);
  std::printf("RESULT overruns %llu %llu\n", static_cast<unsigned long long>(st.overruns),
              static_cast<unsigned long long>(st.skipped_periods));
  return result == core::RunResult::kCompleted && done == n ? 0 : 1;
}
