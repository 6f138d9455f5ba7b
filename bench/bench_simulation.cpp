// bench_simulation: the source report's simulation benchmark (its sections 4 and 7.2-7.3) on its
// model 3, report_rrr: 1000 Hz for 10 s = 10,000 updates. Each update
//   spline   cubic rest-to-rest trajectory point: a0 = th0, a1 = 0, a2 = 3/tf^2 (thf - th0),
//            a3 = -2/tf^3 (thf - th0); desired position, velocity, acceleration
//   dynamics M, V, G, F at the current state (one generated `dynamics` call, which also does the
//            trig: sin/cos of the joint angles)
//   servo    PD servo, critically damped: u = qdd_d + Kv (qd_d - qd) + Kp (q_d - q), Kv = 2 sqrt(Kp)
//   torque   computed torque tau = M u + V + G + F
//   solve    forward dynamics qdd = M^-1 (tau - V - G - F), fixed-size unrolled Cholesky
//   update   Euler as in the report: q += qd dt + 1/2 qdd dt^2, qd += qdd dt (with the old qd in q)
// The whole 10 s run is timed for the three variants of the kernels, the three bars of the
// report's Figure 17 (raw; alg, its Mathematica form with multiple-angle trig calls; final); each
// routine is also timed alone, on inputs recorded from a run, for a breakdown like the report's
// gprof tables. The report's own figures are printed beside ours.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "report_rrr_alg_dynamics.hpp"
#include "report_rrr_alg_inverse_dynamics.hpp"
#include "report_rrr_alg_transforms.hpp"
#include "report_rrr_final_model.hpp"
#include "report_rrr_final_dynamics.hpp"
#include "report_rrr_final_inverse_dynamics.hpp"
#include "report_rrr_final_transforms.hpp"
#include "report_rrr_raw_dynamics.hpp"
#include "report_rrr_raw_inverse_dynamics.hpp"
#include "report_rrr_raw_transforms.hpp"

namespace gendyn_bench {
namespace {

GENDYN_BENCH_VARIANT(RrrRaw, report_rrr_raw);
GENDYN_BENCH_VARIANT(RrrAlg, report_rrr_alg);
GENDYN_BENCH_VARIANT(RrrFinal, report_rrr_final);

constexpr int kN = 3;
constexpr double kRate = 1000.0;       // Hz
constexpr double kDuration = 10.0;     // s
constexpr int kSteps = 10000;          // kRate * kDuration
constexpr double kDt = 1.0 / kRate;
static_assert(kSteps == static_cast<int>(kRate * kDuration));
constexpr double kKp = 100.0;          // 1/s^2 (natural frequency 10 rad/s)
constexpr double kKv = 20.0;           // 2 sqrt(Kp): critically damped
constexpr double kInitialError = 0.05; // rad on every joint at t = 0

// Rest-to-rest cubic segments through waypoints (within the joint limits), tf = 2 s each.
constexpr int kSegments = 5;
constexpr double kTf = kDuration / kSegments;
constexpr double kWaypoints[kSegments + 1][kN] = {
    {0.0, 0.3, -0.5}, {1.2, 0.9, -1.4}, {-0.6, 1.5, 0.8}, {0.9, -0.4, 1.9}, {-1.5, 0.2, -0.7}, {0.0, 0.3, -0.5}};
constexpr double kA2 = 3.0 / (kTf * kTf);
constexpr double kA3 = -2.0 / (kTf * kTf * kTf);

// ---- the routines of one update --------------------------------------------------------------

inline void spline(double t, double* qd_pos, double* qd_vel, double* qd_acc) noexcept {
  int seg = static_cast<int>(t * (1.0 / kTf));
  if (seg >= kSegments) seg = kSegments - 1;
  const double s = t - seg * kTf;
  const double* th0 = kWaypoints[seg];
  const double* thf = kWaypoints[seg + 1];
  for (int j = 0; j < kN; ++j) {
    const double delta = thf[j] - th0[j];
    const double a2 = kA2 * delta, a3 = kA3 * delta;  // a0 = th0, a1 = 0
    qd_pos[j] = th0[j] + (a2 + a3 * s) * s * s;
    qd_vel[j] = (2.0 * a2 + 3.0 * a3 * s) * s;
    qd_acc[j] = 2.0 * a2 + 6.0 * a3 * s;
  }
}

inline void servo(const double* qd_pos, const double* qd_vel, const double* qd_acc, const double* q, const double* qd,
                  double* u) noexcept {
  for (int j = 0; j < kN; ++j) u[j] = qd_acc[j] + kKv * (qd_vel[j] - qd[j]) + kKp * (qd_pos[j] - q[j]);
}

inline void torque(const double* M, const double* V, const double* G, const double* F, const double* u,
                   double* tau) noexcept {
  for (int i = 0; i < kN; ++i) {
    double t = V[i] + G[i] + F[i];
    for (int j = 0; j < kN; ++j) t += M[i * kN + j] * u[j];
    tau[i] = t;
  }
}

// qdd = M^-1 (tau - V - G - F) by Cholesky M = L L^T, sizes fixed at compile time, loops fully
// unrolled, no allocation.
template <int N>
inline void forward_dynamics(const double* M, const double* tau, const double* V, const double* G, const double* F,
                             double* qdd) noexcept {
  double L[N][N] = {};
  double inv_diag[N];
#pragma GCC unroll 8
  for (int j = 0; j < N; ++j) {
    double d = M[j * N + j];
#pragma GCC unroll 8
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
    const double ljj = std::sqrt(d);
    inv_diag[j] = 1.0 / ljj;
    L[j][j] = ljj;
#pragma GCC unroll 8
    for (int i = j + 1; i < N; ++i) {
      double s = M[i * N + j];
#pragma GCC unroll 8
      for (int k = 0; k < j; ++k) s -= L[i][k] * L[j][k];
      L[i][j] = s * inv_diag[j];
    }
  }
  double y[N];
#pragma GCC unroll 8
  for (int i = 0; i < N; ++i) {
    double s = tau[i] - V[i] - G[i] - F[i];
#pragma GCC unroll 8
    for (int k = 0; k < i; ++k) s -= L[i][k] * y[k];
    y[i] = s * inv_diag[i];
  }
#pragma GCC unroll 8
  for (int i = N - 1; i >= 0; --i) {
    double s = y[i];
#pragma GCC unroll 8
    for (int k = i + 1; k < N; ++k) s -= L[k][i] * qdd[k];
    qdd[i] = s * inv_diag[i];
  }
}

inline void update(double* q, double* qd, const double* qdd) noexcept {
  for (int j = 0; j < kN; ++j) {
    q[j] += qd[j] * kDt + 0.5 * qdd[j] * kDt * kDt;  // theta(t + dt) = theta + thetadot dt + 1/2 thetaddot dt^2
    qd[j] += qdd[j] * kDt;                           // thetadot(t + dt) = thetadot + thetaddot dt
  }
}

// The trig the report's `trig` routine did; here it is inside the generated `dynamics` (timed
// separately only to show its share).
inline void trig(const double* q, double* s, double* c) noexcept {
  for (int j = 0; j < kN; ++j) {
    const auto [sj, cj] = report_rrr_final::sin_cos(q[j]);  // what the final kernels call
    s[j] = sj;
    c[j] = cj;
  }
}

// ---- the whole run ---------------------------------------------------------------------------

struct Sample {  // inputs of every routine at one update, recorded from a run
  double t;
  double q[kN], qd[kN], pos[kN], vel[kN], acc[kN], u[kN], M[kN * kN], V[kN], G[kN], F[kN], tau[kN], qdd[kN];
};

struct RunResult {
  double q[kN];
  double final_error;  // max |q - q_desired| at the end
};

// kRecord: also store every 10th update's inputs of every routine in *record (for the per-routine
// benchmarks); off in the timed runs.
template <class K, bool kRecord = false>
RunResult simulate(std::vector<Sample>* record = nullptr) noexcept {
  const typename K::Params p{};
  const double zero3[3] = {0, 0, 0};
  double q[kN], qd[kN] = {0, 0, 0};
  for (int j = 0; j < kN; ++j) q[j] = kWaypoints[0][j] + kInitialError;
  double pos[kN], vel[kN], acc[kN], u[kN], M[kN * kN], V[kN], G[kN], F[kN], tau[kN], qdd[kN];
  for (int k = 0; k < kSteps; ++k) {
    const double t = k * kDt;
    spline(t, pos, vel, acc);
    K::dynamics(q, qd, zero3, zero3, zero3, M, V, G, F, p);
    servo(pos, vel, acc, q, qd, u);
    torque(M, V, G, F, u, tau);
    forward_dynamics<kN>(M, tau, V, G, F, qdd);
    if constexpr (kRecord) {
      if (k % 10 == 0) {
        Sample s;
        s.t = t;
        for (int j = 0; j < kN; ++j) {
          s.q[j] = q[j], s.qd[j] = qd[j], s.pos[j] = pos[j], s.vel[j] = vel[j], s.acc[j] = acc[j], s.u[j] = u[j];
          s.V[j] = V[j], s.G[j] = G[j], s.F[j] = F[j], s.tau[j] = tau[j], s.qdd[j] = qdd[j];
        }
        for (int j = 0; j < kN * kN; ++j) s.M[j] = M[j];
        record->push_back(s);
      }
    }
    update(q, qd, qdd);
  }
  RunResult r{};
  double pos_end[kN], vel_end[kN], acc_end[kN];
  spline(kSteps * kDt, pos_end, vel_end, acc_end);
  for (int j = 0; j < kN; ++j) {
    r.q[j] = q[j];
    r.final_error = std::max(r.final_error, std::abs(q[j] - pos_end[j]));
  }
  return r;
}

template <class K>
void bm_run(benchmark::State& st) {
  for (auto _ : st) {
    RunResult r = simulate<K>();
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
  st.counters["updates/s"] = benchmark::Counter(kSteps, benchmark::Counter::kIsIterationInvariantRate);
}

// ---- the routines alone, on recorded inputs --------------------------------------------------

const std::vector<Sample>* g_samples = nullptr;

template <class Body>
void cycle(benchmark::State& st, Body body) {
  const std::vector<Sample>& s = *g_samples;
  std::size_t i = 0;
  for (auto _ : st) {
    body(s[i]);
    benchmark::ClobberMemory();
    if (++i == s.size()) i = 0;
  }
}

void bm_spline(benchmark::State& st) {
  double out[3 * kN];
  double* o = out;
  cycle(st, [&](const Sample& s) {
    spline(s.t, o, o + kN, o + 2 * kN);
    benchmark::DoNotOptimize(o);
  });
}
void bm_servo(benchmark::State& st) {
  double u[kN];
  double* o = u;
  cycle(st, [&](const Sample& s) {
    servo(s.pos, s.vel, s.acc, s.q, s.qd, o);
    benchmark::DoNotOptimize(o);
  });
}
void bm_trig(benchmark::State& st) {
  double out[2 * kN];
  double* o = out;
  cycle(st, [&](const Sample& s) {
    trig(s.q, o, o + kN);
    benchmark::DoNotOptimize(o);
  });
}
template <class K>
void bm_dynamics(benchmark::State& st) {
  const typename K::Params p{};
  const double zero3[3] = {0, 0, 0};
  double out[kN * kN + 3 * kN];
  double* o = out;
  cycle(st, [&](const Sample& s) {
    K::dynamics(s.q, s.qd, zero3, zero3, zero3, o, o + 9, o + 12, o + 15, p);
    benchmark::DoNotOptimize(o);
  });
}
void bm_torque(benchmark::State& st) {
  double tau[kN];
  double* o = tau;
  cycle(st, [&](const Sample& s) {
    torque(s.M, s.V, s.G, s.F, s.u, o);
    benchmark::DoNotOptimize(o);
  });
}
void bm_solve(benchmark::State& st) {
  double qdd[kN];
  double* o = qdd;
  cycle(st, [&](const Sample& s) {
    forward_dynamics<kN>(s.M, s.tau, s.V, s.G, s.F, o);
    benchmark::DoNotOptimize(o);
  });
}
void bm_update(benchmark::State& st) {
  double x[2 * kN];
  double* o = x;
  cycle(st, [&](const Sample& s) {
    for (int j = 0; j < kN; ++j) o[j] = s.q[j], o[kN + j] = s.qd[j];
    update(o, o + kN, s.qdd);
    benchmark::DoNotOptimize(o);
  });
}

// The report's gprof tables (section 7.3), 10,000 updates of model 3: cumulative seconds (the
// last line of each table) and the % time of each routine.
struct ReportMachine {
  const char* name;
  double seconds;
  const char* dyn;
  const char* solve;
  const char* trig;
  const char* torque;
  const char* update;
  const char* spline;
  const char* servo;
};
constexpr ReportMachine kReport[] = {
    {"SPARC-10 model 30", 1.02, "39.2", "18.6", "10.8+7.8", "7.4", "4.4", "3.9", "2.0"},
    {"SPARC-10 model 41", 0.92, "46.7", "16.3", "9.8+8.7", "8.7", "3.3", "3.3", "2.2"},
    {"HP-730", 0.56, "23.2", "8.9", "8.9+17.8", "12.5", "10.7", "3.6", "1.8"},
};

}  // namespace
}  // namespace gendyn_bench

int main(int argc, char** argv) {
  using namespace gendyn_bench;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  // Sanity: the three variants simulate the same motion, and the servo tracks the trajectory.
  std::vector<Sample> samples;
  const RunResult fin = simulate<RrrFinal, true>(&samples);
  const RunResult raw = simulate<RrrRaw>();
  const RunResult alg = simulate<RrrAlg>();
  double spread = 0;
  for (int j = 0; j < kN; ++j)
    spread = std::max({spread, std::abs(raw.q[j] - fin.q[j]), std::abs(alg.q[j] - fin.q[j])});
  std::printf("10 s run: final tracking error %.2e rad; |q_raw - q_final|, |q_alg - q_final| <= %.2e rad\n\n",
              fin.final_error, spread);
  if (!(fin.final_error < 1e-3) || !(spread < 1e-9)) {
    std::fprintf(stderr, "bench_simulation: the simulation does not track, or the variants disagree\n");
    return 1;
  }
  g_samples = &samples;

  add("sim/run10s/raw", bm_run<RrrRaw>)->Unit(benchmark::kMicrosecond);
  add("sim/run10s/alg", bm_run<RrrAlg>)->Unit(benchmark::kMicrosecond);
  add("sim/run10s/final", bm_run<RrrFinal>)->Unit(benchmark::kMicrosecond);
  add("routine/dynamics/raw", bm_dynamics<RrrRaw>);
  add("routine/dynamics/alg", bm_dynamics<RrrAlg>);
  add("routine/dynamics/final", bm_dynamics<RrrFinal>);
  add("routine/solve", bm_solve);
  add("routine/trig", bm_trig);
  add("routine/torque", bm_torque);
  add("routine/update", bm_update);
  add("routine/spline", bm_spline);
  add("routine/servo", bm_servo);

  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  std::printf("\nsummary: report_rrr, %d Hz x %.0f s = %d updates per run (real time)\n", static_cast<int>(kRate),
              kDuration, kSteps);
  std::printf("%-8s %12s %12s %14s %14s\n", "variant", "ms per run", "ns/update", "updates/s", "time/final");
  const double run_final = reporter.ns("sim/run10s/final");
  for (const char* v : {"raw", "alg", "final"}) {
    const double run = reporter.ns(std::string("sim/run10s/") + v);
    if (std::isnan(run)) continue;
    std::printf("%-8s %12.3f %12.1f %14.4g %14s\n", v, run * 1e-6, run / kSteps, kSteps / (run * 1e-9),
                fmt(ratio(run, run_final), "%.2f").c_str());
  }
  const double rate_final = kSteps / (run_final * 1e-9);  // NaN if not run
  std::printf("the report (gprof, cumulative seconds for 10,000 updates; profiling overhead included):\n");
  for (const ReportMachine& m : kReport) {
    const double rate = kSteps / m.seconds;
    std::printf("  %-18s %6.2f s  -> %8.0f updates/s   final here: %s x that\n", m.name, m.seconds, rate,
                fmt(rate_final / rate, "%.0f").c_str());
  }
  if (!std::isnan(rate_final))
    std::printf("goal >= 1e6 updates/s on one core (final): %s\n", rate_final >= 1e6 ? "met" : "NOT met");

  // Per-routine breakdown; % of the sum of the routines (trig is inside dynamics and not added)
  // and of the measured update (whole run / 10,000), both with the final dynamics.
  struct Row {
    const char* label;
    const char* name;
    bool in_sum;
  };
  const Row rows[] = {{"dynamics (final, incl. trig)", "routine/dynamics/final", true},
                      {"forward-dynamics solve", "routine/solve", true},
                      {"trig (inside dynamics)", "routine/trig", false},
                      {"torque", "routine/torque", true},
                      {"update (Euler)", "routine/update", true},
                      {"spline", "routine/spline", true},
                      {"servo", "routine/servo", true}};
  const char* report_cols[][3] = {{kReport[0].dyn, kReport[1].dyn, kReport[2].dyn},
                                  {kReport[0].solve, kReport[1].solve, kReport[2].solve},
                                  {kReport[0].trig, kReport[1].trig, kReport[2].trig},
                                  {kReport[0].torque, kReport[1].torque, kReport[2].torque},
                                  {kReport[0].update, kReport[1].update, kReport[2].update},
                                  {kReport[0].spline, kReport[1].spline, kReport[2].spline},
                                  {kReport[0].servo, kReport[1].servo, kReport[2].servo}};
  double sum = 0;
  for (const Row& r : rows)
    if (r.in_sum) sum += reporter.ns(r.name);  // NaN if any is missing
  const double per_update = run_final / kSteps;
  std::printf("\nper routine (ns per call; report: %% time, SPARC-10/30, SPARC-10/41, HP-730)\n");
  std::printf("%-30s %9s %9s %11s   %-9s %-9s %-9s\n", "routine", "ns/call", "% of sum", "% of update", "S10/30",
              "S10/41", "HP-730");
  for (std::size_t k = 0; k < std::size(rows); ++k) {
    const double ns = reporter.ns(rows[k].name);
    std::printf("%-30s %9s %9s %11s   %-9s %-9s %-9s\n", rows[k].label, fmt(ns).c_str(),
                fmt(100.0 * ratio(ns, sum)).c_str(), fmt(100.0 * ratio(ns, per_update)).c_str(), report_cols[k][0],
                report_cols[k][1], report_cols[k][2]);
  }
  std::printf("%-30s %9s %9s %11s\n", "sum of the routines", fmt(sum).c_str(), "100.0",
              fmt(100.0 * ratio(sum, per_update)).c_str());
  std::printf("%-30s %9s\n", "measured update (run / 10,000)", fmt(per_update).c_str());
  for (const char* v : {"raw", "alg"}) {
    const double ns = reporter.ns(std::string("routine/dynamics/") + v);
    if (!std::isnan(ns))
      std::printf("dynamics (%s): %.1f ns per call, %s x final\n", v, ns,
                  fmt(ratio(ns, reporter.ns("routine/dynamics/final")), "%.2f").c_str());
  }
  return 0;
}
