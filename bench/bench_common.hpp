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
#include <cmath>
#include <string>
#include <utility>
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

// Calls fn(p) for models with symbolic parameters, fn() otherwise. fn is a generic lambda, so the
// call with the wrong arity is never instantiated.
template <bool kHasParams, class Fn, class Params>
inline void with_params(const Fn& fn, const Params& p) noexcept {
  if constexpr (kHasParams)
    fn(p);
  else
    fn();
}

// A uniform face for the generated kernels of namespace NS: every wrapper takes `const Params&`
// and passes it on only when NS::kHasParams. The wrappers are inline; the kernels themselves are
// in the static library gendyn_add_model built, so every call is a real call into it.
#define GENDYN_BENCH_VARIANT(TYPE, NS)                                                              \
  struct TYPE {                                                                                    \
    static constexpr int kDof = ::NS::kDof;                                                        \
    static constexpr int kFrames = ::NS::kFrames;                                                  \
    static constexpr bool kHasParams = ::NS::kHasParams;                                           \
    static constexpr const bool* kPrismatic = ::NS::kPrismatic;                                    \
    using Params = ::NS::Params;                                                                   \
    static void inverse_dynamics(const double* q, const double* qd, const double* qdd, double* tau, \
                                 const Params& p) noexcept {                                       \
      ::gendyn_bench::with_params<kHasParams>(                                                     \
          [&](const auto&... x) { ::NS::inverse_dynamics(q, qd, qdd, tau, x...); }, p);           \
    }                                                                                              \
    static void mass_matrix(const double* q, double* M, const Params& p) noexcept {                \
      ::gendyn_bench::with_params<kHasParams>([&](const auto&... x) { ::NS::mass_matrix(q, M, x...); }, p); \
    }                                                                                              \
    static void gravity(const double* q, double* G, const Params& p) noexcept {                    \
      ::gendyn_bench::with_params<kHasParams>([&](const auto&... x) { ::NS::gravity(q, G, x...); }, p); \
    }                                                                                              \
    static void dynamics(const double* q, const double* qd, const double* base_acc, const double* f_ext, \
                         const double* m_ext, double* M, double* V, double* G, double* F,         \
                         const Params& p) noexcept {                                               \
      ::gendyn_bench::with_params<kHasParams>(                                                     \
          [&](const auto&... x) { ::NS::dynamics(q, qd, base_acc, f_ext, m_ext, M, V, G, F, x...); }, p); \
    }                                                                                              \
    static void transforms(const double* q, double* T, const Params& p) noexcept {                 \
      ::gendyn_bench::with_params<kHasParams>([&](const auto&... x) { ::NS::transforms(q, T, x...); }, p); \
    }                                                                                              \
  }

// The fastest of several repetitions is the figure least disturbed by other work on the machine.
inline double min_of(const std::vector<double>& v) { return v.empty() ? NAN : *std::min_element(v.begin(), v.end()); }

// RegisterBenchmark plus a "min" statistic over repetitions (shown with --benchmark_repetitions).
template <class Fn>
benchmark::internal::Benchmark* add(const std::string& name, Fn&& fn) {
  return benchmark::RegisterBenchmark(name.c_str(), std::forward<Fn>(fn))->ComputeStatistics("min", &min_of);
}

// A benchmark body calling fn(i), i cycling through `states` states (a power of two), one per iteration.
template <class Fn>
auto cycling(std::size_t states, Fn fn) {
  return [fn, mask = states - 1](benchmark::State& st) {
    std::size_t i = 0;
    for (auto _ : st) {
      fn(i);
      i = (i + 1) & mask;
    }
  };
}

// Prints as the console reporter does and keeps, for every benchmark, the real time per iteration
// in ns of its fastest repetition (of the "min" aggregate under --benchmark_report_aggregates_only).
class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  CollectingReporter() : benchmark::ConsoleReporter(isatty(STDOUT_FILENO) ? OO_ColorTabular : OO_Tabular) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      if (r.run_type == Run::RT_Iteration || r.aggregate_name == "min")
        samples_[r.run_name.function_name].push_back(r.GetAdjustedRealTime() * to_ns(r.time_unit));
    }
    benchmark::ConsoleReporter::ReportRuns(runs);
  }

  // ns per iteration of benchmark `name`; NaN if it did not run (filtered out). (NaN rather than
  // std::optional: GCC 12 gives false -Wmaybe-uninitialized warnings on optional<double>.)
  double ns(const std::string& name) const {
    auto it = samples_.find(name);
    return it == samples_.end() ? NAN : min_of(it->second);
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

// "12.3", or "-" when a figure is missing (NaN).
inline std::string fmt(double v, const char* f = "%.1f") {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// a / b, NaN when either is missing.
inline double ratio(double a, double b) { return b > 0 ? a / b : NAN; }

}  // namespace gendyn_bench
