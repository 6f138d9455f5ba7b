// Update rate vs error (the source report's section 5.3 and Figure 6): the report's model 3
// (report_rrr, generated without friction) tracks the same cubic trajectory with a computed-torque servo (inverse dynamics
// inner loop, critically damped PD outer loop) whose torque is recomputed at 150 Hz and at
// 1000 Hz and held in between — so what remains of the error is what the update rate costs — while the arm itself is simulated
// finely (RK4 at 10 kHz). Then a sweep over update rates gives the maximum error per rate, so a
// user can pick the slowest rate with an acceptable error.
//
//   update_rate [OUTPUT_DIR]   writes errors.csv and sweep.csv (scripts/plot_examples.py plots them)
// Exit status 0 only if the physical outcome holds: 1000 Hz tracks better than 150 Hz and the
// error grows as the rate falls.

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "report_rrr_nofriction.hpp"
#include "runtime/control/servo.hpp"
#include "runtime/plant/sim_plant.hpp"

namespace {

using Model = report_rrr_nofriction::Kernels;
constexpr int kDof = Model::kDof;
using Vec = std::array<double, kDof>;

constexpr double kPlantDt = 1e-4;  // 10 kHz plant
constexpr double kDuration = 4.0;  // move for 2 s, hold for 2 s
constexpr Vec kStart{0.0, -0.3, 0.6}, kGoal{1.2, 0.5, -0.4};

// The report's rest-to-rest cubic: a2 = 3/tf² Δ, a3 = −2/tf³ Δ.
runtime::control::Desired<kDof> cubic(double t, double tf) {
  runtime::control::Desired<kDof> d;
  const double s = std::clamp(t, 0.0, tf);
  for (std::size_t i = 0; i < kDof; ++i) {
    const double delta = kGoal[i] - kStart[i], a2 = 3 / (tf * tf) * delta, a3 = -2 / (tf * tf * tf) * delta;
    d.q[i] = kStart[i] + a2 * s * s + a3 * s * s * s;
    d.qd[i] = t < tf ? 2 * a2 * s + 3 * a3 * s * s : 0.0;
    d.qdd[i] = t < tf ? 2 * a2 + 6 * a3 * s : 0.0;
  }
  return d;
}

struct Run {
  std::vector<double> t, err;  // max joint position error, sampled at 1 kHz
  double max_err = 0, rms_err = 0;
};

Run simulate(double rate_hz) {
  // The inner loop makes every joint a unit inertia: critically damped at wn = 25 rad/s.
  auto g = runtime::control::critically_damped<kDof>(25.0);
  runtime::control::Servo<Model> servo(runtime::control::Law::kComputedTorque, g);
  runtime::plant::SimulatedPlant<Model> plant(runtime::plant::Integrator::kRk4);
  plant.reset(kStart, Vec{});
  const long steps = std::lround(kDuration / kPlantDt);
  const double period = 1.0 / rate_hz;
  double next_update = 0;
  Vec tau{};
  Run r;
  for (long k = 0; k <= steps; ++k) {
    const double t = k * kPlantDt;
    if (t + 1e-12 >= next_update) {  // the servo runs, the torque is held until the next update
      tau = servo.torque(plant.q(), plant.qd(), cubic(t, 2.0));
      next_update += period;
    }
    if (k % 10 == 0) {
      auto d = cubic(t, 2.0);
      double e = 0;
      for (std::size_t i = 0; i < kDof; ++i) e = std::max(e, std::abs(d.q[i] - plant.q()[i]));
      r.t.push_back(t);
      r.err.push_back(e);
      r.max_err = std::max(r.max_err, e);
      r.rms_err += e * e;
    }
    if (!plant.step(tau, kPlantDt)) {
      std::fprintf(stderr, "dynamics failed at t = %g\n", t);
      r.max_err = INFINITY;
      return r;
    }
  }
  r.rms_err = std::sqrt(r.rms_err / static_cast<double>(r.err.size()));
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : "update_rate";
  std::filesystem::create_directories(dir);
  Run slow = simulate(150), fast = simulate(1000);
  {
    std::FILE* f = std::fopen((dir / "errors.csv").c_str(), "w");
    if (!f) return 2;
    std::fprintf(f, "t,error_150hz,error_1000hz\n");
    for (std::size_t i = 0; i < fast.t.size(); ++i) std::fprintf(f, "%.4f,%.9g,%.9g\n", fast.t[i], slow.err[i], fast.err[i]);
    std::fclose(f);
  }
  std::vector<double> rates{50, 75, 100, 150, 200, 300, 500, 750, 1000, 2000};
  std::vector<double> max_err, rms_err;
  std::FILE* s = std::fopen((dir / "sweep.csv").c_str(), "w");
  if (!s) return 2;
  std::fprintf(s, "rate_hz,max_error_rad,rms_error_rad\n");
  for (double r : rates) {
    Run run = simulate(r);
    max_err.push_back(run.max_err);
    rms_err.push_back(run.rms_err);
    std::fprintf(s, "%g,%.9g,%.9g\n", r, run.max_err, run.rms_err);
    std::printf("%6.0f Hz: max position error %.3e rad, rms %.3e rad\n", r, run.max_err, run.rms_err);
  }
  std::fclose(s);
  std::printf("max error: 150 Hz %.3e rad, 1000 Hz %.3e rad\n", slow.max_err, fast.max_err);
  // The physical outcome the report describes: a faster update tracks better.
  // Over the sweep the rms error falls as the rate rises (the max is less regular: where the
  // held torque lands relative to the trajectory's corners varies with the rate).
  bool ok = fast.max_err < slow.max_err && fast.rms_err < slow.rms_err;
  for (std::size_t i = 0; i + 1 < rates.size(); ++i) ok = ok && rms_err[i + 1] <= rms_err[i] * 1.05;
  return ok ? 0 : 1;
}
