// bench_batch: the batched kernels (gendyn --batch, NAME::batch::KERNEL(n, ...)) against the same
// model's single-state kernels called once per state, in the same run, on UR3 and the two 3-joint
// arms (report_rrr, puma3_simplified): ns per state at n = 1024 states for inverse dynamics, the
// mass matrix, gravity, forward dynamics and the derivatives of inverse dynamics. The summary adds
// each batched figure's distance from the operation-count bound: the kernel's additions,
// multiplications and divisions (the report's final stage, generated/NAME/NAME_report.json; the
// sines and cosines not counted) at two vector operations per cycle of kLanes states at the
// clock /proc/cpuinfo gives. Before timing, every batched result is compared with the single-state
// kernel's (exit status 1 if any differs by more than 1e-12 of the output's scale).
//
// The same three models generated with --precision float (X_float) are timed alike, single-state
// and batched (16-state groups, twice the lanes of the double batch); the summary gives the float
// batch's throughput over the double batch's. Their batches are checked against their own
// single-state float kernels (1e-5 of the output's scale: float roundings, fused or not).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "puma3_simplified_final.hpp"
#include "puma3_simplified_float.hpp"
#include "report_rrr_final.hpp"
#include "report_rrr_float.hpp"
#include "ur3_final.hpp"
#include "ur3_float.hpp"

namespace {

constexpr std::size_t kStates = 1024;
constexpr const char* kKernels[] = {"inverse_dynamics", "mass_matrix", "gravity", "forward_dynamics", "inverse_dynamics_derivatives"};
constexpr const char* kModels[] = {"ur3", "report_rrr", "puma3_simplified"};

// One kernel's arguments for kStates states, in both layouts: single[a] state after state, batch[a]
// entry after entry (rows of padded(kStates) states).
template <class Real>
struct Arrays {
  std::vector<std::vector<Real>> single, batch;
  std::vector<std::size_t> entries;
  std::vector<bool> output;
};

template <class Real, class Info>
Arrays<Real> make_arrays(const Info& info, std::size_t rows, gendyn_bench::Random& r) {
  Arrays<Real> a;
  for (int k = 0; k < info.num_args; ++k) {
    std::size_t e = 1;
    for (int d = 0; d < info.args[k].rank; ++d) e *= static_cast<std::size_t>(info.args[k].shape[d]);
    a.entries.push_back(e);
    a.output.push_back(info.args[k].output);
    a.single.emplace_back(e * kStates, Real{0});
    a.batch.emplace_back(e * rows, Real{0});
    if (info.args[k].output) continue;
    for (std::size_t i = 0; i < kStates; ++i)
      for (std::size_t j = 0; j < e; ++j) a.batch.back()[j * rows + i] = a.single.back()[i * e + j] = static_cast<Real>(r.uniform(-2.0, 2.0));
  }
  return a;
}

// The pointers of state i (single) or of the whole batch, inputs and outputs apart.
template <class Real>
struct Pointers {
  std::vector<const Real*> in;
  std::vector<Real*> out;
};
template <class Real>
Pointers<Real> pointers(Arrays<Real>& a, bool batch, std::size_t i) {
  Pointers<Real> p;
  for (std::size_t k = 0; k < a.output.size(); ++k) {
    Real* base = batch ? a.batch[k].data() : a.single[k].data() + i * a.entries[k];
    if (a.output[k]) p.out.push_back(base);
    else p.in.push_back(base);
  }
  return p;
}

int failures = 0;

// `variant` names the benchmarks: MODEL/single/KERNEL and MODEL/batch/KERNEL, or with "float_" before
// single and batch.
template <class NS>
void register_model(const char* model, const std::string& variant = "") {
  using Params = typename NS::Params;
  using Real = typename NS::Real;
  const double tolerance = sizeof(Real) == 4 ? 1e-5 : 1e-12;
  const std::size_t rows = NS::padded(kStates);
  gendyn_bench::Random r(2026);
  for (const char* kernel : kKernels) {
    int k = 0;
    while (k < NS::kNumKernels && std::string(NS::kTable[k].name) != kernel) ++k;
    if (k == NS::kNumKernels) continue;
    const auto& one = NS::kTable[k];
    const auto& many = NS::kBatchTable[k];
    auto arrays = std::make_shared<Arrays<Real>>(make_arrays<Real>(one, rows, r));
    // The check: every output of every state against the single-state kernel.
    {
      Pointers<Real> b = pointers(*arrays, true, 0);
      many.call(kStates, b.in.data(), b.out.data(), Params{});
      for (std::size_t i = 0; i < kStates; ++i) {
        Pointers<Real> s = pointers(*arrays, false, i);
        one.call(s.in.data(), s.out.data(), Params{});
      }
      double worst = 0;
      for (std::size_t a = 0; a < arrays->output.size(); ++a) {
        if (!arrays->output[a]) continue;
        const std::size_t e = arrays->entries[a];
        for (std::size_t i = 0; i < kStates; ++i) {
          double scale = 1;
          for (std::size_t j = 0; j < e; ++j) scale = std::max(scale, std::fabs(static_cast<double>(arrays->single[a][i * e + j])));
          for (std::size_t j = 0; j < e; ++j)
            worst = std::max(worst, std::fabs(static_cast<double>(arrays->batch[a][j * rows + i] - arrays->single[a][i * e + j])) / scale);
        }
      }
      if (!(worst <= tolerance)) {
        std::printf("%s%s batch::%s differs from the single-state kernel by %.3g of its scale\n", model, variant.c_str(), kernel, worst);
        ++failures;
      }
    }
    gendyn_bench::add(std::string(model) + "/" + variant + "single/" + kernel, [arrays, &one](benchmark::State& st) {
      std::vector<Pointers<Real>> each;
      for (std::size_t i = 0; i < kStates; ++i) each.push_back(pointers(*arrays, false, i));
      for (auto _ : st) {
        for (const Pointers<Real>& p : each) one.call(p.in.data(), p.out.data(), Params{});
        benchmark::ClobberMemory();
      }
      st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * kStates));
    });
    gendyn_bench::add(std::string(model) + "/" + variant + "batch/" + kernel, [arrays, &many](benchmark::State& st) {
      Pointers<Real> p = pointers(*arrays, true, 0);
      for (auto _ : st) {
        many.call(kStates, p.in.data(), p.out.data(), Params{});
        benchmark::ClobberMemory();
      }
      st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * kStates));
    });
  }
}

#define GENDYN_BENCH_BATCH_MODEL(TYPE, NS, REAL)                            \
  struct TYPE {                                                             \
    using Params = ::NS::Params;                                            \
    using Real = REAL;                                                      \
    static constexpr int kNumKernels = ::NS::kNumKernels;                   \
    static constexpr const auto* kTable = ::NS::kKernelTable;               \
    static constexpr const auto* kBatchTable = ::NS::batch::kKernelTable;   \
    static constexpr std::size_t kLanes = ::NS::batch::kLanes;              \
    static std::size_t padded(std::size_t n) { return ::NS::batch::padded(n); } \
  }
GENDYN_BENCH_BATCH_MODEL(Ur3, ur3_final, double);
GENDYN_BENCH_BATCH_MODEL(Rrr, report_rrr_final, double);
GENDYN_BENCH_BATCH_MODEL(Puma, puma3_simplified_final, double);
GENDYN_BENCH_BATCH_MODEL(Ur3Float, ur3_float, float);
GENDYN_BENCH_BATCH_MODEL(RrrFloat, report_rrr_float, float);
GENDYN_BENCH_BATCH_MODEL(PumaFloat, puma3_simplified_float, float);

// add + mul + div of `kernel`'s final stage in a generated report (0 if not found).
double final_ops(const std::string& report, const std::string& kernel) {
  std::ifstream f(report);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string s = ss.str();
  const auto at = s.find("\"" + kernel + "\": {");
  if (at == std::string::npos) return 0;
  const auto fin = s.find("\"final\": {", at);
  if (fin == std::string::npos) return 0;
  double sum = 0;
  for (const char* key : {"\"add\": ", "\"mul\": ", "\"div\": "}) {
    const auto k = s.find(key, fin);
    if (k != std::string::npos) sum += std::stod(s.substr(k + std::string(key).size()));
  }
  return sum;
}

double clock_ghz() {
  std::ifstream f("/proc/cpuinfo");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("cpu MHz", 0) == 0) return std::stod(line.substr(line.find(':') + 1)) / 1000.0;
  return NAN;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  register_model<Ur3>("ur3");
  register_model<Rrr>("report_rrr");
  register_model<Puma>("puma3_simplified");
  register_model<Ur3Float>("ur3", "float_");
  register_model<RrrFloat>("report_rrr", "float_");
  register_model<PumaFloat>("puma3_simplified", "float_");
  if (failures) return 1;
  gendyn_bench::CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  const double ghz = clock_ghz();
  std::printf("\nsummary: ns per state (real time), n = %zu; batch on %zu lanes; bound = ops / (2 x lanes x %.2f GHz)\n", kStates,
              Ur3::kLanes, ghz);
  std::printf("%-18s %-30s %8s %8s %8s %6s %8s %7s %8s %8s %8s\n", "model", "kernel", "single", "batch", "speedup", "ops", "bound", "of it",
              "f single", "f batch", "f/d");
  for (const char* m : kModels)
    for (const char* k : kKernels) {
      const double one = reporter.ns(std::string(m) + "/single/" + k) / kStates, many = reporter.ns(std::string(m) + "/batch/" + k) / kStates;
      if (std::isnan(one) && std::isnan(many)) continue;
      const double ops = final_ops(std::string(GENDYN_SOURCE_DIR) + "/generated/" + m + "/" + m + "_report.json", k);
      const double bound = ops / (2.0 * static_cast<double>(Ur3::kLanes) * ghz);
      const double fone = reporter.ns(std::string(m) + "/float_single/" + k) / kStates;
      const double fmany = reporter.ns(std::string(m) + "/float_batch/" + k) / kStates;
      std::printf("%-18s %-30s %8s %8s %7sx %6.0f %8s %6s%% %8s %8s %7sx\n", m, k, gendyn_bench::fmt(one).c_str(), gendyn_bench::fmt(many).c_str(),
                  gendyn_bench::fmt(gendyn_bench::ratio(one, many), "%.1f").c_str(), ops, gendyn_bench::fmt(bound, "%.2f").c_str(),
                  gendyn_bench::fmt(100.0 * gendyn_bench::ratio(bound, many), "%.0f").c_str(), gendyn_bench::fmt(fone).c_str(),
                  gendyn_bench::fmt(fmany).c_str(), gendyn_bench::fmt(gendyn_bench::ratio(many, fmany), "%.2f").c_str());
    }
  return 0;
}
