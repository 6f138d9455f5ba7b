// The CRS arm lab (seed 003, "Inverse Dynamics Joint Control"): PD + feedforward against
// computed torque (inverse dynamics), both compensating friction through the model, on the lab's
// fast periodic cubic trajectory, with the normal end-effector and then with the heavier one
// (the lab's 1.54 kg disk weight).
//
// What the lab is about is a controller whose arm changes under it. So the CONTROLLER holds the
// nominal model (crs_arm) while the simulated PLANT is crs_arm (normal arm) and then
// crs_arm_heavy (heavy arm). A last pair of runs gives both controllers the heavy model, as the
// lab did once it had recomputed p1..p5 (its modes 2 and 3): the cost of the model mismatch.
//
// Set-up, as in the lab code:
//   * trajectory: every motor angle goes 0.25 -> 0.75 rad in 0.33 s (rest-to-rest cubic), dwells
//     to t = 4 s, returns in 0.33 s and dwells to t = 8 s (period 8 s). In the model's
//     coordinates q = S thm (q3 = th3m - th2m) that is q1 = q2 = the cubic and q3 = 0: link 3
//     keeps its absolute angle while the shoulder swings;
//   * 1 kHz servo, torque held between updates (the plant is integrated with RK4 at 4 kHz) and
//     the plant has the model's friction (asymmetric viscous + Coulomb, linear band);
//   * velocity from the lab's estimator (backward difference averaged with the two previous
//     estimates), for both controllers;
//   * the lab's gains, on the model's joint coordinates: PD Kp = (150, 500, 500),
//     Kd = (0.7, 2.0, 1.3); inverse-dynamics outer loop Kp = (10000, 15000), Kd = (80, 100) on
//     joints 2 and 3. The lab kept joint 1 on its PD; here joint 1's outer-loop gains are that PD
//     divided by the nominal joint-1 inertia at the start pose, i.e. the same loop;
//   * torques saturate at the model's effort limits (read from the YAML); every run counts the
//     cycles it spends saturated.
// The runtime's PD + feedforward puts the whole model on the desired path (tau_id(q_d, qd_d,
// qdd_d): inertia, Coriolis, gravity and friction), a stronger feedforward than the lab's J qdd_d.
//
//   crs_arm [OUTPUT_DIR]   writes tracking.csv, torques.csv and summary.csv (plotted by scripts/plot_examples.py)
// Exit status 0 only if the physical outcome holds:
//   * every run is finite and bounded (no dynamics failure, max joint error < 0.05 rad);
//   * heavy arm, nominal model: computed torque beats PD + feedforward on the shoulder (joint 2,
//     which carries the payload's gravity), on the peak error and on the error left at the end
//     of the dwells;
//   * with the correct model both laws track within 2 mrad (normal arm, and heavy arm with the
//     heavy model), and computed torque with the heavy model tracks the heavy arm at least 3x
//     better than with the nominal model;
//   * the normal arm never saturates (the heavy runs' saturation is reported).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "crs_arm.hpp"
#include "crs_arm_heavy.hpp"
#include "gendyn/model/load.hpp"
#include "runtime/control/servo.hpp"
#include "runtime/plant/sim_plant.hpp"
#include "runtime/traj/path.hpp"

namespace {

using Nominal = crs_arm::Kernels;
using Heavy = crs_arm_heavy::Kernels;
constexpr int kDof = Nominal::kDof;
static_assert(Heavy::kDof == kDof);
constexpr std::size_t kN = kDof;
using Vec = std::array<double, kN>;
using runtime::control::Gains;
using runtime::control::Law;

constexpr double kDt = 1e-3;     // the lab's 1 kHz servo
constexpr int kSubsteps = 4;     // plant steps per servo cycle
constexpr double kPeriod = 8.0;  // one period of the lab trajectory

// The lab's "new cubic trajectory" in model coordinates (q = S thm, all motor angles equal).
runtime::traj::Path<kDof, 3> lab_path() {
  const std::array<Vec, 3> points{Vec{0.25, 0.25, 0.0}, Vec{0.75, 0.75, 0.0}, Vec{0.25, 0.25, 0.0}};
  const std::array<double, 2> durations{0.33, 0.33};
  const std::array<double, 3> dwells{0.0, 4.0 - 0.33, 4.0 - 0.33};
  return {points, durations, dwells, runtime::traj::Repeat::kPeriodic};
}

// The lab's velocity estimate: w_k = (dq_k / dt + w_{k-1} + w_{k-2}) / 3.
class LabVelocity {
 public:
  explicit LabVelocity(const Vec& q0) : old_(q0) {}
  Vec update(const Vec& q) {
    Vec w;
    for (std::size_t i = 0; i < kN; ++i) {
      w[i] = ((q[i] - old_[i]) / kDt + w1_[i] + w2_[i]) / 3.0;
      old_[i] = q[i];
      w2_[i] = w1_[i];
      w1_[i] = w[i];
    }
    return w;
  }

 private:
  Vec old_, w1_{}, w2_{};
};

// The tool point (the lab's end-effector point) in the base frame, m. Both models share the
// kinematics.
Vec tool_point(const Vec& q) {
  std::array<double, 16 * Nominal::kFrames> T{};
  Nominal::transforms(q.data(), T.data(), {});
  const double* tool = T.data() + 16 * (Nominal::kFrames - 1);
  return {tool[3], tool[7], tool[11]};
}

struct Run {
  std::string key, label;
  std::array<std::vector<double>, kN> err, tau;
  std::vector<double> tool_err;  // tool-point position error, m
  Vec max_err{}, dwell_err{}, rms_err{}, peak_tau{}, peak_motor_tau{};
  std::array<long, kN> saturated{};
  double max_tool_err = 0;
  bool failed = false;
  double worst() const { return *std::max_element(max_err.begin(), max_err.end()); }
  long saturated_cycles() const { return saturated[0] + saturated[1] + saturated[2]; }
};

// One period of the lab trajectory: controller model Ctrl, simulated arm Plant.
template <class Ctrl, class Plant>
Run simulate(std::string key, std::string label, Law law, const Gains<kDof>& gains, const Vec& limit) {
  const auto path = lab_path();
  runtime::control::Servo<Ctrl> servo(law, gains, {}, limit);
  runtime::plant::SimulatedPlant<Plant> arm(runtime::plant::Integrator::kRk4);
  const auto start = path.sample(0.0);
  arm.reset(start.q, Vec{});
  LabVelocity velocity(start.q);
  Run r;
  r.key = std::move(key);
  r.label = std::move(label);
  const long cycles = std::lround(kPeriod / kDt), end_of_first_dwell = std::lround(4.0 / kDt) - 1;
  for (long k = 0; k < cycles; ++k) {
    const double t = static_cast<double>(k) * kDt;
    const auto s = path.sample(t);
    runtime::control::Desired<kDof> d;
    d.q = s.q;
    d.qd = s.qd;
    d.qdd = s.qdd;
    const Vec tau = servo.torque(arm.q(), velocity.update(arm.q()), d);
    for (std::size_t i = 0; i < kN; ++i) {
      const double e = d.q[i] - arm.q()[i];
      r.err[i].push_back(e);
      r.tau[i].push_back(tau[i]);
      r.max_err[i] = std::max(r.max_err[i], std::abs(e));
      r.rms_err[i] += e * e;
      r.peak_tau[i] = std::max(r.peak_tau[i], std::abs(tau[i]));
      if (limit[i] > 0 && std::abs(tau[i]) >= limit[i]) ++r.saturated[i];
      // The error left at the end of each dwell, just before the next move.
      if (k == end_of_first_dwell || k == cycles - 1) r.dwell_err[i] = std::max(r.dwell_err[i], std::abs(e));
    }
    const Vec p_des = tool_point(d.q), p = tool_point(arm.q());
    r.tool_err.push_back(std::hypot(p_des[0] - p[0], p_des[1] - p[1], p_des[2] - p[2]));
    r.max_tool_err = std::max(r.max_tool_err, r.tool_err.back());
    // Motor-axis torques tau_m = S^T tau (the lab's +-5 command limit is on these).
    const Vec tau_m{tau[0], tau[1] - tau[2], tau[2]};
    for (std::size_t i = 0; i < kN; ++i) r.peak_motor_tau[i] = std::max(r.peak_motor_tau[i], std::abs(tau_m[i]));
    for (int j = 0; j < kSubsteps; ++j) {
      if (!arm.step(tau, kDt / kSubsteps)) {
        std::fprintf(stderr, "%s: dynamics failed at t = %g\n", r.label.c_str(), t);
        r.failed = true;
        return r;
      }
    }
  }
  for (auto& v : r.rms_err) v = std::sqrt(v / static_cast<double>(cycles));
  return r;
}

bool finite_and_bounded(const Run& r) {
  if (r.failed) return false;
  for (const auto& e : r.err)
    if (!std::all_of(e.begin(), e.end(), [](double v) { return std::isfinite(v); })) return false;
  return r.worst() < 0.05;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : ".";
  std::filesystem::create_directories(dir);

  // Torque limits: the model's effort limits.
  Vec limit{};
  const auto yaml = gendyn::model::load_model(GENDYN_MODELS_DIR "/crs_arm.yaml");
  for (std::size_t i = 0; i < kN; ++i)
    if (yaml.joints[i].limits.has_effort) limit[i] = yaml.joints[i].limits.effort.value;

  // The lab's gains. Joint 1 of the inverse-dynamics loop: its PD over the joint-1 inertia.
  const Gains<kDof> pd{{150, 500, 500}, {0.7, 2.0, 1.3}};
  std::array<double, kN * kN> M{};
  Nominal::mass_matrix(lab_path().sample(0.0).q.data(), M.data(), {});
  const Gains<kDof> id{{150 / M[0], 10000, 15000}, {0.7 / M[0], 80, 100}};

  const std::vector<Run> runs{
      simulate<Nominal, Nominal>("normal_pdff", "normal arm: PD + FF", Law::kPdFeedforward, pd, limit),
      simulate<Nominal, Nominal>("normal_ct", "normal arm: computed torque", Law::kComputedTorque, id, limit),
      simulate<Nominal, Heavy>("heavy_pdff_nominal", "heavy arm: PD + FF, nominal model", Law::kPdFeedforward, pd, limit),
      simulate<Nominal, Heavy>("heavy_ct_nominal", "heavy arm: computed torque, nominal model", Law::kComputedTorque, id, limit),
      simulate<Heavy, Heavy>("heavy_pdff_heavy", "heavy arm: PD + FF, heavy model", Law::kPdFeedforward, pd, limit),
      simulate<Heavy, Heavy>("heavy_ct_heavy", "heavy arm: computed torque, heavy model", Law::kComputedTorque, id, limit),
  };
  const Run &pd_n = runs[0], &ct_n = runs[1], &pd_h = runs[2], &ct_h = runs[3], &pd_hh = runs[4], &ct_hh = runs[5];
  for (const Run& r : runs)
    if (r.failed) return 1;

  // CSV: the desired path and every run's errors; every run's torques; one summary row per run.
  const auto path = lab_path();
  std::vector<double> t;
  std::array<std::vector<double>, kN> q_des;
  for (std::size_t k = 0; k < pd_n.err[0].size(); ++k) {
    t.push_back(static_cast<double>(k) * kDt);
    const auto s = path.sample(t.back());
    for (std::size_t i = 0; i < kN; ++i) q_des[i].push_back(s.q[i]);
  }
  std::FILE* f = std::fopen((dir / "tracking.csv").c_str(), "w");
  std::FILE* g = std::fopen((dir / "torques.csv").c_str(), "w");
  std::FILE* s = std::fopen((dir / "summary.csv").c_str(), "w");
  if (!f || !g || !s) return 2;
  std::fprintf(f, "t,q1_des,q2_des,q3_des");
  std::fprintf(g, "t");
  for (const Run& r : runs) {
    for (std::size_t i = 0; i < kN; ++i) std::fprintf(f, ",%s_e%zu", r.key.c_str(), i + 1), std::fprintf(g, ",%s_tau%zu", r.key.c_str(), i + 1);
    std::fprintf(f, ",%s_tool_mm", r.key.c_str());
  }
  std::fprintf(f, "\n");
  std::fprintf(g, "\n");
  for (std::size_t k = 0; k < t.size(); ++k) {
    std::fprintf(f, "%.3f,%.9g,%.9g,%.9g", t[k], q_des[0][k], q_des[1][k], q_des[2][k]);
    std::fprintf(g, "%.3f", t[k]);
    for (const Run& r : runs) {
      for (std::size_t i = 0; i < kN; ++i) std::fprintf(f, ",%.9g", r.err[i][k]), std::fprintf(g, ",%.9g", r.tau[i][k]);
      std::fprintf(f, ",%.9g", 1e3 * r.tool_err[k]);
    }
    std::fprintf(f, "\n");
    std::fprintf(g, "\n");
  }
  std::fclose(f);
  std::fclose(g);
  std::fprintf(s, "run");
  for (const char* col : {"max_error_rad", "end_of_dwell_error_rad", "rms_error_rad", "peak_torque", "saturated_cycles", "peak_motor_torque"})
    for (std::size_t i = 0; i < kN; ++i) std::fprintf(s, ",%s_q%zu", col, i + 1);
  std::fprintf(s, ",max_tool_error_mm,torque_limit\n");
  for (const Run& r : runs) {
    std::fprintf(s, "%s", r.key.c_str());
    for (const Vec* v : {&r.max_err, &r.dwell_err, &r.rms_err, &r.peak_tau})
      for (double x : *v) std::fprintf(s, ",%.9g", x);
    for (long n : r.saturated) std::fprintf(s, ",%ld", n);
    for (double x : r.peak_motor_tau) std::fprintf(s, ",%.9g", x);
    std::fprintf(s, ",%.9g,%g\n", 1e3 * r.max_tool_err, limit[1]);
  }
  std::fclose(s);


  std::printf("CRS arm, one 8 s period of the lab trajectory. Errors in rad, tool error in mm, torques in lab command units "
              "(limit %g)\n", limit[1]);
  std::printf("computed-torque joint 1: Kp = %.0f, Kd = %.1f (the lab's PD 150 / 0.7 over the nominal joint-1 inertia %.4f)\n", id.kp[0], id.kv[0], M[0]);
  std::printf("%-42s %-26s %-26s %-8s %-17s %s\n", "run", "max |e|  q1 q2 q3", "end-of-dwell |e| q1 q2 q3", "tool", "peak |tau| q1-q3",
              "saturated");
  for (const Run& r : runs)
    std::printf("%-42s %8.2e %8.2e %8.2e %8.2e %8.2e %8.2e %8.3f %5.2f %5.2f %5.2f %ld\n", r.label.c_str(), r.max_err[0], r.max_err[1],
                r.max_err[2], r.dwell_err[0], r.dwell_err[1], r.dwell_err[2], 1e3 * r.max_tool_err, r.peak_tau[0], r.peak_tau[1],
                r.peak_tau[2], r.saturated_cycles());
  std::printf("peak motor-2 torque |tau2 - tau3| (motor axes: S^T tau), per run:");
  for (const Run& r : runs) std::printf(" %.2f", r.peak_motor_tau[1]);
  std::printf("\n");

  bool ok = true;
  auto expect = [&ok](bool cond, const char* what) {
    std::printf("%s %s\n", cond ? "ok:  " : "FAIL:", what);
    ok = ok && cond;
  };
  expect(std::all_of(runs.begin(), runs.end(), finite_and_bounded), "every run finite and bounded (max joint error < 0.05 rad)");
  expect(ct_h.max_err[1] < pd_h.max_err[1] && ct_h.dwell_err[1] < pd_h.dwell_err[1],
         "heavy arm, nominal model: computed torque beats PD + FF on joint 2 (peak and end-of-dwell error)");
  expect(std::max({pd_n.worst(), ct_n.worst(), pd_hh.worst(), ct_hh.worst()}) < 2e-3, "correct model: both laws within 2 mrad");
  expect(3 * ct_hh.worst() < ct_h.worst(), "heavy arm: computed torque with the heavy model >= 3x better than with the nominal one");
  expect(pd_n.saturated_cycles() == 0 && ct_n.saturated_cycles() == 0, "normal arm: torques within the model's limits");
  return ok ? 0 : 1;
}
