// A free-flying quadruped in zero gravity moving its legs (issue 16): the Solo-12 on a floating
// base (examples/floating_zero_g/solo12_zero_g.yaml: the shipped URDF, gravity off) swings each
// leg through its own sinusoid under joint PD control at 1 kHz, simulated by
// runtime::plant::FloatingPlant (RK4 on the configuration's rate, the generated forward dynamics).
// With no external force the centre of mass must move in a straight line at constant speed and the
// momentum, linear and angular about the centre of mass, must not change, whatever the legs do;
// the base itself turns and drifts as the legs swing (the falling cat's trick).
//
//   floating_zero_g [OUTPUT_DIR]   writes motion.csv (plotted by scripts/plot_examples.py)
// Exit status 0 only if, over 3 s, the centre of mass stays within 1e-9 m of its straight line,
// the momentum within 1e-9 (relative) of its start, the legs move by more than 0.3 rad and track
// their sinusoids within 0.1 rad, and the base turns by more than 0.01 rad.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "runtime/plant/floating_plant.hpp"
#include "solo12_zero_g.hpp"

namespace {

using Model = solo12_zero_g::Kernels;
using Plant = runtime::plant::FloatingPlant<Model>;
constexpr int kNq = Model::kNq, kNv = Model::kDof, kJoints = kNv - 6;
constexpr double kDt = 1e-3, kDuration = 3.0;
constexpr double kKp = 4.0, kKd = 0.08, kEffort = 2.7;  // N m / rad, N m s / rad, the actuators' peak

struct Centroidal {
  std::array<double, 3> com, p, L;
};

Centroidal centroidal(const Plant::Config& q, const Plant::Vec& v) {
  std::array<double, 3> com{};
  std::array<double, 3 * kNv> J{};
  std::array<double, 6 * kNv> A{};
  std::array<double, 6> Adqd{};
  Model::center_of_mass(q.data(), com.data(), J.data(), {});
  Model::centroidal_momentum(q.data(), v.data(), A.data(), Adqd.data(), {});
  Centroidal c{com, {}, {}};
  for (int r = 0; r < 6; ++r) {
    double h = 0;
    for (int k = 0; k < kNv; ++k) h += A[static_cast<std::size_t>(r * kNv + k)] * v[static_cast<std::size_t>(k)];
    (r < 3 ? c.p : c.L)[static_cast<std::size_t>(r % 3)] = h;
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : ".";
  std::filesystem::create_directories(out);
  // A crouched stance, the base 0.3 m up, drifting and turning slowly at the start.
  Plant::Config q0{0, 0, 0.3, 0, 0, 0, 1};
  for (int leg = 0; leg < 4; ++leg) {
    const bool front = leg < 2;
    q0[static_cast<std::size_t>(7 + 3 * leg)] = 0.0;
    q0[static_cast<std::size_t>(8 + 3 * leg)] = front ? 0.8 : -0.8;
    q0[static_cast<std::size_t>(9 + 3 * leg)] = front ? -1.6 : 1.6;
  }
  Plant::Vec v0{};
  v0[0] = 0.05, v0[2] = 0.02, v0[4] = 0.1, v0[5] = 0.05;
  Plant plant;
  if (!plant.reset(q0, v0)) return 1;
  // Each joint's sinusoid: 0.5 rad at 1.5 Hz, phases spread over the legs and joints.
  auto desired = [&](int j, double t, double& pos, double& vel) {
    const double w = 2 * std::numbers::pi * 1.5, phase = 0.7 * j, a = 0.5 * std::min(1.0, t / 0.5);  // ramped in over 0.5 s
    pos = q0[static_cast<std::size_t>(7 + j)] + a * std::sin(w * t + phase) - 0.5 * std::min(1.0, t / 0.5) * std::sin(phase);
    vel = a * w * std::cos(w * t + phase) + (t < 0.5 ? (std::sin(w * t + phase) - std::sin(phase)) : 0.0);
  };
  const Centroidal c0 = centroidal(plant.q(), plant.qd());
  double mass = 0;  // from the momentum and the centre of mass's velocity
  {
    std::array<double, 3> com{};
    std::array<double, 3 * kNv> J{};
    Model::center_of_mass(plant.q().data(), com.data(), J.data(), {});
    double cd = 0;
    for (int k = 0; k < kNv; ++k) cd += J[static_cast<std::size_t>(k)] * plant.qd()[static_cast<std::size_t>(k)];
    mass = c0.p[0] / cd;
  }
  const std::array<double, 3> cdot0{c0.p[0] / mass, c0.p[1] / mass, c0.p[2] / mass};
  std::ofstream csv(out / "motion.csv");
  csv << "t,com_x,com_y,com_z,com_line_error,momentum_error,base_angle,q_FL_HFE,q_FL_KFE,q_HR_HFE,q_HR_KFE,tracking_error\n";
  const double scale = std::max(1.0, std::hypot(c0.p[0], c0.p[1], c0.p[2]) + std::hypot(c0.L[0], c0.L[1], c0.L[2]));
  double worst_line = 0, worst_momentum = 0, worst_tracking = 0, excursion = 0, base_angle = 0;
  const int steps = static_cast<int>(std::lround(kDuration / kDt));
  for (int k = 0; k <= steps; ++k) {
    const double t = k * kDt;
    const Plant::Config& q = plant.q();
    const Plant::Vec& v = plant.qd();
    const Centroidal c = centroidal(q, v);
    double line = 0, momentum = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      line = std::max(line, std::abs(c.com[i] - (c0.com[i] + cdot0[i] * t)));
      momentum = std::max({momentum, std::abs(c.p[i] - c0.p[i]) / scale, std::abs(c.L[i] - c0.L[i]) / scale});
    }
    base_angle = 2 * std::acos(std::min(1.0, std::abs(q[6])));  // from the start's orientation (the identity)
    Plant::Vec tau{};
    double tracking = 0;
    for (int j = 0; j < kJoints; ++j) {
      double pos = 0, vel = 0;
      desired(j, t, pos, vel);
      const auto uj = static_cast<std::size_t>(j);
      const double e = pos - q[7 + uj];
      tracking = std::max(tracking, std::abs(e));
      excursion = std::max(excursion, std::abs(q[7 + uj] - q0[7 + uj]));
      tau[6 + uj] = std::clamp(kKp * e + kKd * (vel - v[6 + uj]), -kEffort, kEffort);
    }
    worst_line = std::max(worst_line, line);
    worst_momentum = std::max(worst_momentum, momentum);
    if (t > 0.5) worst_tracking = std::max(worst_tracking, tracking);
    if (k % 5 == 0) {
      char row[512];
      std::snprintf(row, sizeof row, "%.3f,%.9f,%.9f,%.9f,%.3e,%.3e,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", t, c.com[0], c.com[1], c.com[2], line,
                    momentum, base_angle, q[8], q[9], q[17], q[18], tracking);
      csv << row;
    }
    if (k < steps && !plant.step(tau, kDt)) {
      std::fprintf(stderr, "floating_zero_g: the simulation failed at t = %.3f s\n", t);
      return 1;
    }
  }
  std::printf("floating_zero_g: %d steps of %.0f ms; mass %.4f kg\n", steps, kDt * 1e3, mass);
  std::printf("  centre of mass off its straight line: %.2e m (limit 1e-9)\n", worst_line);
  std::printf("  momentum change (relative): %.2e (limit 1e-9)\n", worst_momentum);
  std::printf("  legs: largest excursion %.3f rad (> 0.3), tracking error after the ramp %.3f rad (< 0.1)\n", excursion, worst_tracking);
  std::printf("  the base turned by %.3f rad at the end (> 0.01)\n", base_angle);
  const bool ok = worst_line < 1e-9 && worst_momentum < 1e-9 && excursion > 0.3 && worst_tracking < 0.1 && base_angle > 0.01;
  std::printf("%s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
