#pragma once
// Shared by the benchmark programs: a deterministic random source, a reporter that keeps every
// result so that a summary of ratios (all measured in the same run) can be printed at the end,
// and the variant wrapper that calls a generated kernel with or without its `const Params&`.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gendyn_bench {

// splitmix64: fixed sequence on every platform (std:: distributions are implementation-defined).
class Random {
 public:
  explicit Random(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t s_;
};

// Wraps a (possibly overloaded) kernel name in a generic lambda, so that a call with the wrong
// arity in a discarded `if constexpr` branch is never instantiated.
#define GENDYN_BENCH_FN(f) [](auto&&... a) noexcept { f(a...); }

// Calls a kernel, appending `p` when the model has symbolic parameters.
template <bool kHasParams, class Params, class Fn, class... A>
inline void call_kernel(const Fn& fn, const Params& p, A... a) noexcept {
  if constexpr (kHasParams)
    fn(a..., p);
  else
    fn(a...);
}

// Keeps the (median over repetitions of the) real time per iteration of every benchmark, in ns,
// while printing as the console reporter does.
class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  CollectingReporter() : benchmark::ConsoleReporter(isatty(STDOUT_FILENO) ? OO_ColorTabular : OO_Tabular) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      samples_[r.run_name.function_name].push_back(r.GetAdjustedRealTime() * to_ns(r.time_unit));
    }
    benchmark::ConsoleReporter::ReportRuns(runs);
  }

  // ns per iteration of benchmark `name`, if it ran.
  std::optional<double> ns(const std::string& name) const {
    auto it = samples_.find(name);
    if (it == samples_.end() || it->second.empty()) return std::nullopt;
    std::vector<double> v = it->second;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  }

 private:
  static double to_ns(benchmark::TimeUnit u) {
    switch (u) {
      case benchmark::kNanosecond: return 1.0;
      case benchmark::kMicrosecond: return 1e3;
      case benchmark::kMillisecond: return 1e6;
      case benchmark::kSecond: return 1e9;
    }
    return 1.0;
  }
  std::map<std::string, std::vector<double>> samples_;
};

// "12.3" or "-" when a figure is missing (filtered out).
inline std::string fmt(std::optional<double> v, const char* f = "%.1f") {
  if (!v) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, *v);
  return buf;
}

inline std::optional<double> ratio(std::optional<double> a, std::optional<double> b) {
  if (!a || !b || *b <= 0) return std::nullopt;
  return *a / *b;
}

}  // namespace gendyn_bench
