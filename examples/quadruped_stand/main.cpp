// A quadruped standing on a compliant ground under gravity, held by a whole-body controller
// (issue 16): the Solo-12 (quadruped_stand/solo12_stand.yaml: the shipped URDF, a floating base)
// placed in a standing pose on runtime::plant::GroundContact (normal spring–damper that never
// pulls, stick–slip friction to an anchor, μ = 0.8), simulated by FloatingPlant at 10 kHz (RK4,
// the contact forces at every stage). runtime::control::WholeBodyController at 1 kHz solves one QP
// a cycle on the generated M, bias, feet Jacobians and J̇q̇ (frame_jacobians_dot: every frame's)
// and the centroidal momentum matrix:
// the centre of mass sways ±2 cm in height and ±2 cm sideways, the base held level, the contact
// forces inside the pyramid of μ = 0.5 and the joints within 2.7 N m; then a 0.6 N s lateral
// push on the base (12 N for 50 ms), which the controller does not know of, and it recovers.
//
//   quadruped_stand [OUTPUT_DIR]   writes motion.csv and forces.csv (plotted by scripts/plot_examples.py)
// Exit status 0 only if every QP is solved and the outcome holds within the limits printed (see
// examples/README.md for what they are and why).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "runtime/control/whole_body.hpp"
#include "runtime/plant/floating_plant.hpp"
#include "runtime/plant/ground_contact.hpp"
#include "solo12_stand.hpp"

namespace {

using Model = solo12_stand::Kernels;
using Plant = runtime::plant::FloatingPlant<Model>;
using Ground = runtime::plant::GroundContact<Model, 4>;
using Wbc = runtime::control::WholeBodyController<Model, 4>;
constexpr int kDof = Model::kDof, kJoints = kDof - 6;
constexpr std::array<int, 4> kFeet{solo12_stand::frame::FL_FOOT, solo12_stand::frame::FR_FOOT,
                                   solo12_stand::frame::HL_FOOT, solo12_stand::frame::HR_FOOT};
constexpr const char* kFootNames[4] = {"FL", "FR", "HL", "HR"};
constexpr double kDt = 1e-3;       // the controller's period
constexpr int kSubsteps = 10;      // the plant's steps per control period (10 kHz)
constexpr double kDuration = 6.0;  // s
constexpr double kSettle = 0.5, kRamp = 0.5, kSwayEnd = 3.5;  // s: hold, sway (ramped in and out), then still
constexpr double kPushStart = 4.0, kPushLength = 0.05, kPushForce = 12.0;  // s, s, N (lateral, +y)
constexpr double kAmplitude = 0.02, kHeightHz = 0.8, kLateralHz = 0.4;     // m, Hz

std::size_t u(int i) { return static_cast<std::size_t>(i); }

// A quintic smoothstep over [0, kRamp] of x (in s), with its two derivatives: the acceleration
// reference stays continuous (a cubic's jumps would jolt the contact forces).
void smoothstep(double x, double& e, double& ed, double& edd) {
  const double c = std::clamp(x / kRamp, 0.0, 1.0);
  e = c * c * c * (10 - 15 * c + 6 * c * c);
  ed = 30 * c * c * (1 - c) * (1 - c) / kRamp;
  edd = 60 * c * (1 - c) * (1 - 2 * c) / (kRamp * kRamp);
}

// A · e(τ) · sin(ωτ) over τ in [0, length], e ramping in over the first kRamp and out over the
// last, with its two derivatives: zero before and after.
void sway(double tau, double length, double amp, double hz, double& r, double& rd, double& rdd) {
  r = rd = rdd = 0;
  if (tau <= 0 || tau >= length) return;
  double a, ad, add, b, bd, bdd;
  smoothstep(tau, a, ad, add);
  smoothstep(length - tau, b, bd, bdd);
  const double e = a * b, ed = ad * b - a * bd, edd = add * b - 2 * ad * bd + a * bdd;
  const double w = 2 * std::numbers::pi * hz, s = std::sin(w * tau), c = std::cos(w * tau);
  r = amp * e * s;
  rd = amp * (ed * s + e * w * c);
  rdd = amp * (edd * s + 2 * ed * w * c - e * w * w * s);
}

// J̇_i q̇ of every foot (world axes, linear rows), from the frames' J̇q̇ kernel.
std::array<std::array<double, 3>, 4> drifts(const Plant::Config& q, const Plant::Vec& v) {
  std::array<double, 6 * Model::kFrames> a;
  solo12_stand::frame_jacobians_dot(q.data(), v.data(), a.data());
  std::array<std::array<double, 3>, 4> d;
  for (std::size_t i = 0; i < 4; ++i) {
    const auto f = static_cast<std::size_t>(6 * kFeet[i]);
    d[i] = {a[f], a[f + 1], a[f + 2]};
  }
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : ".";
  std::filesystem::create_directories(out);

  // The standing pose: knees bent, the base level; lowered until the lowest foot touches z = 0.
  Plant::Config q0{0, 0, 0.3, 0, 0, 0, 1};
  for (int leg = 0; leg < 4; ++leg) {
    q0[u(8 + 3 * leg)] = leg < 2 ? 0.8 : -0.8;
    q0[u(9 + 3 * leg)] = leg < 2 ? -1.6 : 1.6;
  }
  {
    std::array<double, 16 * Model::kFrames> T;
    Model::transforms(q0.data(), T.data(), {});
    double low = 1e9;
    for (int f : kFeet) low = std::min(low, T[u(16 * f + 11)]);
    q0[2] -= low + 0.3e-3;  // pressed in by about its weight's share: 2.5 kg g / (4 · 2e4 N/m)
  }
  Plant plant;
  if (!plant.reset(q0, {})) return 1;
  runtime::plant::GroundParams ground_params;  // 2e4 N/m, 200 N s/m both ways, μ = 0.8
  Ground ground(kFeet, ground_params);
  ground.reset(q0);
  std::array<std::array<double, 2>, 4> feet0;
  for (int i = 0; i < 4; ++i) feet0[u(i)] = {ground.last()[u(i)].position[0], ground.last()[u(i)].position[1]};

  runtime::control::WbcGains gains;  // CoM and orientation 400 / 40, mu 0.5, f_min 0.5 N
  gains.tau_max = 2.7;               // N m, the Solo-12's actuators' peak
  Wbc wbc(kFeet, gains);
  Wbc::Reference ref;
  {
    std::array<double, 3 * kDof> Jc;
    Model::center_of_mass(q0.data(), ref.com.data(), Jc.data(), {});
    for (int j = 0; j < kJoints; ++j) ref.posture[u(j)] = q0[u(7 + j)];
  }
  const std::array<double, 3> com0 = ref.com;

  std::ofstream motion(out / "motion.csv"), forces(out / "forces.csv");
  motion << "t,com_ref_y,com_ref_z,com_x,com_y,com_z,com_error,orientation_error,foot_slip,foot_slid,push,iterations\n";
  forces << "t";
  for (const char* n : kFootNames) forces << ",fn_" << n << ",ratio_" << n << ",wbc_fn_" << n << ",wbc_ratio_" << n;
  forces << "\n";

  const int steps = static_cast<int>(std::lround(kDuration / kDt));
  double worst_com = 0, worst_orientation = 0, worst_slip = 0, worst_drift = 0, worst_ratio = 0, worst_wbc_ratio = 0;
  double least_fn = 1e9, least_wbc_fn = 1e9, worst_tau = 0, push_peak = 0, recovered_error = 0;
  double sway_y_lo = 1e9, sway_y_hi = -1e9, sway_z_lo = 1e9, sway_z_hi = -1e9;
  int slides = 0, max_iterations = 0, settled_after = -1;
  long total_iterations = 0;
  Wbc::Input in;
  Wbc::Output cmd;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * kDt;
    const Plant::Config& q = plant.q();
    const Plant::Vec& v = plant.qd();
    // The references: the sway from kSettle to kSwayEnd, ramped in and out.
    double y = 0, yd = 0, ydd = 0, z = 0, zd = 0, zdd = 0;
    sway(t - kSettle, kSwayEnd - kSettle, kAmplitude, kLateralHz, y, yd, ydd);
    sway(t - kSettle, kSwayEnd - kSettle, kAmplitude, kHeightHz, z, zd, zdd);
    ref.com = {com0[0], com0[1] + y, com0[2] + z};
    ref.com_velocity = {0, yd, zd};
    ref.com_acceleration = {0, ydd, zdd};

    in.q = q;
    in.qd = v;
    in.stance = {true, true, true, true};
    in.drift = drifts(q, v);
    wbc.update(in, ref, cmd);
    if (cmd.status != runtime::control::WbcStatus::kOk) {
      std::fprintf(stderr, "quadruped_stand: the whole-body QP failed at t = %.3f s: %s\n", t,
                   runtime::control::to_string(cmd.status));
      return 1;
    }
    max_iterations = std::max(max_iterations, cmd.iterations);
    total_iterations += cmd.iterations;

    // The outcome at this instant.
    double com_error = 0;
    for (std::size_t r = 0; r < 3; ++r) com_error = std::max(com_error, std::abs(cmd.com[r] - ref.com[r]));
    const auto e = Wbc::rotation_error(q, {0, 0, 0, 1});
    const double orientation_error = std::hypot(e[0], e[1], e[2]);
    const auto& feet = ground.last();
    // The feet's horizontal displacement (the tangential springs' deflection, and any sliding) and
    // the anchors' (sliding alone).
    double slip = 0, drift = 0;
    for (int i = 0; i < 4; ++i) {
      slip = std::max(slip, std::hypot(feet[u(i)].position[0] - feet0[u(i)][0], feet[u(i)].position[1] - feet0[u(i)][1]));
      drift = std::max(drift, std::hypot(ground.anchors()[u(i)][0] - feet0[u(i)][0], ground.anchors()[u(i)][1] - feet0[u(i)][1]));
    }
    const bool pushed = t >= kPushStart && t < kPushStart + kPushLength;
    const bool in_push_window = t >= kPushStart && t < kPushStart + 1.0;  // the push and its recovery
    if (t >= kSettle && !in_push_window) {
      worst_com = std::max(worst_com, com_error);
      worst_orientation = std::max(worst_orientation, orientation_error);
    }
    if (in_push_window) push_peak = std::max(push_peak, com_error);
    if (t >= kPushStart + kPushLength && settled_after < 0 && com_error < 2e-3 && std::abs(v[1]) < 0.01 &&
        std::hypot(v[0], v[1], v[2]) < 0.02)
      settled_after = k;
    if (t >= kPushStart + 1.0 && t < kPushStart + 1.0 + kDt) recovered_error = com_error;
    if (t >= kSettle + kRamp && t <= kSwayEnd - kRamp) {
      sway_y_lo = std::min(sway_y_lo, cmd.com[1] - com0[1]), sway_y_hi = std::max(sway_y_hi, cmd.com[1] - com0[1]);
      sway_z_lo = std::min(sway_z_lo, cmd.com[2] - com0[2]), sway_z_hi = std::max(sway_z_hi, cmd.com[2] - com0[2]);
    }
    worst_slip = std::max(worst_slip, slip);
    worst_drift = std::max(worst_drift, drift);
    for (int i = 0; i < 4; ++i) {
      const auto& f = feet[u(i)].force;
      const auto& w = cmd.force[u(i)];
      if (k > 0) {  // the plant's forces are those of the last step's end state
        least_fn = std::min(least_fn, feet[u(i)].touching ? f[2] : 0.0);
        worst_ratio = std::max(worst_ratio, std::hypot(f[0], f[1]) / std::max(f[2], 1e-300));
      }
      least_wbc_fn = std::min(least_wbc_fn, w[2]);
      worst_wbc_ratio = std::max(worst_wbc_ratio, std::hypot(w[0], w[1]) / w[2]);
    }
    for (int j = 6; j < kDof; ++j) worst_tau = std::max(worst_tau, std::abs(cmd.tau[u(j)]));

    if (k % 5 == 0) {
      char row[512];
      std::snprintf(row, sizeof row, "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4e,%.4e,%.4e,%.4e,%.1f,%d\n", t, ref.com[1], ref.com[2],
                    cmd.com[0], cmd.com[1], cmd.com[2], com_error, orientation_error, slip, drift, pushed ? kPushForce : 0.0,
                    cmd.iterations);
      motion << row;
      std::snprintf(row, sizeof row, "%.3f", t);
      forces << row;
      for (int i = 0; i < 4; ++i) {
        const auto& f = feet[u(i)].force;
        const auto& w = cmd.force[u(i)];
        std::snprintf(row, sizeof row, ",%.5f,%.5f,%.5f,%.5f", f[2], f[2] > 0 ? std::hypot(f[0], f[1]) / f[2] : 0.0,
                      w[2], std::hypot(w[0], w[1]) / w[2]);
        forces << row;
      }
      forces << "\n";
    }
    if (k == steps) break;

    // The plant over one control period: the torques held, the ground and the push at every stage.
    for (int s = 0; s < kSubsteps; ++s) {
      const double ts = t + s * kDt / kSubsteps;
      const double push = ts >= kPushStart && ts < kPushStart + kPushLength ? kPushForce : 0.0;
      auto extra = [&](const Plant::Config& qs, const Plant::Vec& vs, Plant::Vec& tau) noexcept {
        ground.apply(qs, vs, tau);
        if (push == 0) return;
        // A world-axes force (0, push, 0) at the base's origin: Rᵀ F on the base's force rows.
        const double x = qs[3], yq = qs[4], zq = qs[5], w = qs[6];
        tau[0] += 2 * (x * yq + zq * w) * push;
        tau[1] += (1 - 2 * (x * x + zq * zq)) * push;
        tau[2] += 2 * (yq * zq - x * w) * push;
      };
      if (!plant.step(cmd.tau, kDt / kSubsteps, extra)) {
        std::fprintf(stderr, "quadruped_stand: the simulation failed at t = %.4f s\n", ts);
        return 1;
      }
      for (const auto& c : ground.commit(plant.q(), plant.qd())) slides += c.sliding ? 1 : 0;
    }
  }

  const double settle_time = settled_after < 0 ? 1e9 : settled_after * kDt - kPushStart;
  std::printf("quadruped_stand: %d control cycles at %.0f Hz, the plant at %.0f Hz; mass %.4f kg\n", steps, 1 / kDt,
              kSubsteps / kDt, cmd.mass);
  std::printf("  QP: every cycle solved, %d interior-point iterations at most, %.1f on average\n", max_iterations,
              static_cast<double>(total_iterations) / (steps + 1));
  std::printf("  sway achieved: y %+.4f .. %+.4f m, z %+.4f .. %+.4f m (reference ±%.3f m; > 0.0195 m each way)\n",
              sway_y_lo, sway_y_hi, sway_z_lo, sway_z_hi, kAmplitude);
  std::printf("  CoM off its reference (outside the push's second): %.3e m (limit 1.0e-4)\n", worst_com);
  std::printf("  base orientation error (outside the push's second): %.3e rad (limit 1.0e-4)\n", worst_orientation);
  std::printf("  feet: moved %.3e m at most (limit 2.5e-4, the tangential springs' deflection), slid %.3e m "
              "(%d plant steps on the ground's cone rim; limit 0)\n", worst_slip, worst_drift, slides);
  std::printf("  plant normal forces >= %.3f N (> 1); tangential / normal <= %.3f (< 0.5, the controller's mu; the ground's is 0.8)\n",
              least_fn, worst_ratio);
  std::printf("  controller: normal forces >= %.4f N (>= f_min 0.5 - 1e-9), |f_t| / f_n <= %.4f (<= mu 0.5 + 1e-9), |tau| <= %.4f N m (<= 2.7 + 1e-9)\n",
              least_wbc_fn, worst_wbc_ratio, worst_tau);
  std::printf("  push %.2f N s: CoM deviation peak %.3e m (> 3e-3: it was felt), settled (< 2 mm, < 2 cm/s) %.3f s after it (< 0.5 s), error 1 s after %.3e m (< 1e-4)\n",
              kPushForce * kPushLength, push_peak, settle_time, recovered_error);
  const bool ok = sway_y_lo < -0.0195 && sway_y_hi > 0.0195 && sway_z_lo < -0.0195 && sway_z_hi > 0.0195 &&
                  worst_com < 1.0e-4 && worst_orientation < 1.0e-4 && worst_slip < 2.5e-4 && slides == 0 &&
                  worst_drift == 0 && least_fn > 1.0 && worst_ratio < 0.5 && least_wbc_fn >= gains.f_min - 1e-9 &&
                  worst_wbc_ratio <= gains.mu + 1e-9 && worst_tau <= 2.7 + 1e-9 && push_peak > 3e-3 &&
                  settle_time < 0.5 && recovered_error < 1e-4;
  std::printf("%s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
