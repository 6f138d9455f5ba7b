// UR3 pick-and-place, seed 004 (a UR3e in Webots picks cans off a conveyor and drops them into
// cartons through a channel). Cans come every 1.14 m / (0.2 m/s) = 5.7 s, so one whole cycle
// must fit in 5.7 s. The cycle follows the seed's "Path generation" slide:
//   move 1  drop pose (the seed's "initial position", Θ = 0) -> grab pose over the belt
//   grab    gripper closes on the can (arm at rest)
//   move 2  grab pose -> drop pose
//   release gripper opens over the channel, then the arm waits for the next can
// Each move is one rest-to-rest minimum-snap segment from runtime/traj/min_snap.hpp (degree 7:
// velocity, acceleration and jerk zero at both ends). The seed's MATLAB solves a degree-9
// polynomial that also zeroes the snap at the ends; we use the runtime's true minimum-snap one.
//
// Via configurations: the seed gives them in joint space (Θ_i and Θ_f on the same slide), so no
// inverse kinematics is needed. Their Cartesian positions in the seed are in the simulator's world
// frame, not at the flange; FK is checked against them like this: the world frame is the DH base
// frame turned by π about z (the Universal Robots "base" vs "base_link" convention), plus an offset
// b, and the seed's point lies a distance L beyond the flange along the tool z axis (the gripper).
// b and L (4 unknowns) are fitted by least squares to the 2 poses × 3 coordinates; the residual
// left over (2 redundant equations) must be under 2 mm. The seed's angles have two decimals,
// i.e. up to 0.005 rad, about 2 mm at the UR3's reach.
//
// Segment durations (actuator sizing): the inverse dynamics of a rest-to-rest segment of
// duration T along a fixed path is τ(s) = A(s) / T² + G(q(s)) (M q̈ and the Coriolis/centrifugal
// terms scale as 1/T², gravity not; the model has no friction), and q̇(s) = V(s) / T. For each
// joint with a limit in models/ur3.yaml this gives the shortest T exactly on a 2001-point grid of
// s: T ≥ max|V|/q̇_max, and 1/T² ≤ min over s of (±τ_max − G)/A. Each move keeps the seed's 2 s
// unless that shortest T is longer. The gripper times are not in the seed: 0.5 s each assumed.
// models/ur3.yaml gives velocity/effort limits for shoulder_pan only (the only joint the seed
// shows); for the other joints the sizing table reports the peaks as the ratings they need.
//
// Closed loop: computed torque (runtime::control::Servo, ωn = 20 rad/s, saturated at the yaml
// effort limits) on the simulated arm (RK4, 1 kHz), over one whole 5.7 s can period.
//
//   ur3_pick_place [OUTPUT_DIR]   writes cycle.csv and sizing.csv (plotted by scripts/plot_examples.py)
// Exit status 0 only if: FK of both via configurations matches the seed's positions (≤ 2 mm), the
// cycle fits the 5.7 s budget, the simulated arm tracks the plan within 1e-3 rad on every joint
// and 1 mm at the tool point, and peak |q̇|, |τ| and q stay within every limit models/ur3.yaml gives.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <tuple>

#include "gendyn/model/load.hpp"
#include "runtime/control/servo.hpp"
#include "runtime/plant/sim_plant.hpp"
#include "runtime/traj/min_snap.hpp"
#include "ur3.hpp"

namespace {

using Model = ur3::Kernels;
constexpr int kDof = Model::kDof;
constexpr auto kN = static_cast<std::size_t>(kDof);
using Vec = std::array<double, kN>;
using Vec3 = std::array<double, 3>;

constexpr double kBudget = 1.14 / 0.2;   // s: can spacing over belt speed
constexpr double kSeedMove = 2.0;        // s: the seed's time for each move
constexpr double kGrab = 0.5, kRelease = 0.5;  // s: gripper times (assumed, not in the seed)
constexpr double kDt = 1e-3;             // s: servo period
constexpr double kWn = 20.0;             // rad/s: servo bandwidth
constexpr int kGrid = 2000;              // time-scaling grid intervals per segment
constexpr double kFkTol = 2e-3, kJointTol = 1e-3, kToolTol = 1e-3;  // m, rad, m

struct ViaPose {
  const char* name;
  Vec q;       // rad, from the seed
  Vec3 seed;   // m, the seed's position of the gripper in the world frame
};
// Seed, "Path generation": x_i, Θ_i and x_f, Θ_f.
const ViaPose kDrop{"drop", {0, 0, 0, 0, 0, 0}, {0.4570, 0.2610, 0.0670}};
const ViaPose kPick{"grab", {0, -1.88, -2.14, -2.38, -1.51, 0}, {-0.3290, 0.1391, 0.1210}};

struct Limits {
  std::array<bool, kN> has_qd{}, has_tau{}, has_q{};
  Vec qd{}, tau{}, q_lo{}, q_hi{};
};

Limits load_limits() {
  const auto model = gendyn::model::load_model(GENDYN_MODELS_DIR "/ur3.yaml");
  Limits l;
  for (std::size_t j = 0; j < kN; ++j) {
    const auto& lj = model.joints[j].limits;
    l.has_qd[j] = lj.has_velocity;
    l.has_tau[j] = lj.has_effort;
    l.has_q[j] = lj.has_position;
    l.qd[j] = lj.velocity.value;
    l.tau[j] = lj.effort.value;
    l.q_lo[j] = lj.lower.value;
    l.q_hi[j] = lj.upper.value;
  }
  return l;
}

// Flange (tool frame) origin and z axis in the DH base frame, from the generated transforms.
struct Flange {
  Vec3 p, z;
};
Flange flange(const Vec& q) {
  std::array<double, 16 * Model::kFrames> T{};
  Model::transforms(q.data(), T.data(), Model::Params{});
  const double* F = T.data() + 16 * (Model::kFrames - 1);  // row-major 4x4 per frame, tool last
  return {{F[3], F[7], F[11]}, {F[2], F[6], F[10]}};
}
Vec3 rz_pi(const Vec3& v) { return {-v[0], -v[1], v[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

// seed = Rz(π) (p + L z) + b, i.e. r = seed − Rz(π) p = b + L w with w = Rz(π) z.
struct SeedFrame {
  Vec3 b{};
  double L = 0;
  Vec3 point(const Vec& q) const {
    const Flange f = flange(q);
    const Vec3 p = rz_pi(f.p), w = rz_pi(f.z);
    return {p[0] + L * w[0] + b[0], p[1] + L * w[1] + b[1], p[2] + L * w[2] + b[2]};
  }
};
SeedFrame fit_seed_frame(const ViaPose& a, const ViaPose& c) {
  const Flange fa = flange(a.q), fc = flange(c.q);
  const Vec3 ra = sub(a.seed, rz_pi(fa.p)), rc = sub(c.seed, rz_pi(fc.p));
  const Vec3 wa = rz_pi(fa.z), wc = rz_pi(fc.z);
  const Vec3 dw = sub(wc, wa);
  SeedFrame s;
  s.L = dot(sub(rc, ra), dw) / dot(dw, dw);  // least squares of r = b + L w over both poses
  for (std::size_t i = 0; i < 3; ++i) s.b[i] = 0.5 * (ra[i] + rc[i]) - s.L * 0.5 * (wa[i] + wc[i]);
  return s;
}

// Shortest duration of the rest-to-rest minimum-snap move q0 -> qf meeting the given limits.
struct Scaling {
  double t_qd = 0, t_tau = 0;   // shortest T for the velocity and the torque limits
  int joint_qd = -1, joint_tau = -1;  // the joint that sets each
  bool feasible = true;          // false if gravity alone breaks a torque limit somewhere
  double shortest() const { return std::max(t_qd, t_tau); }
};
Scaling shortest_duration(const Vec& q0, const Vec& qf, const Limits& lim) {
  const auto unit = runtime::traj::make_joint_min_snap<kDof>(q0, qf, 1.0);
  Scaling sc;
  double u_max = INFINITY;  // largest admissible 1/T²
  for (int k = 0; k <= kGrid; ++k) {
    const auto x = unit.sample(static_cast<double>(k) / kGrid);
    Vec tau{}, g{};
    Model::inverse_dynamics(x.q.data(), x.qd.data(), x.qdd.data(), tau.data(), Model::Params{});
    Model::gravity(x.q.data(), g.data(), Model::Params{});
    for (std::size_t j = 0; j < kN; ++j) {
      if (lim.has_qd[j] && std::abs(x.qd[j]) / lim.qd[j] > sc.t_qd) {
        sc.t_qd = std::abs(x.qd[j]) / lim.qd[j];
        sc.joint_qd = static_cast<int>(j);
      }
      if (!lim.has_tau[j]) continue;
      if (std::abs(g[j]) > lim.tau[j]) sc.feasible = false;
      const double a = tau[j] - g[j];  // the part that scales with 1/T²
      const double u = a > 0 ? (lim.tau[j] - g[j]) / a : a < 0 ? (-lim.tau[j] - g[j]) / a : INFINITY;
      if (u < u_max) {
        u_max = u;
        sc.joint_tau = static_cast<int>(j);
      }
    }
  }
  sc.t_tau = std::isfinite(u_max) ? 1.0 / std::sqrt(u_max) : 0.0;
  return sc;
}

// The cycle's timeline: move 1, grab, move 2, release, wait for the next can.
struct Plan {
  runtime::traj::JointMinSnap<kDof> to_pick, to_drop;
  double t1 = 0, t2 = 0;
  double back_start() const { return t1 + kGrab; }
  double cycle() const { return t1 + kGrab + t2 + kRelease; }
  runtime::control::Desired<kDof> at(double t) const {
    // Rest-to-rest segments hold their end outside [0, T], so each half samples its own segment.
    const auto s = t < back_start() ? to_pick.sample(t) : to_drop.sample(t - back_start());
    return {s.q, s.qd, s.qdd};
  }
  const char* phase(double t) const {
    if (t < t1) return "move_to_grab";
    if (t < back_start()) return "grab";
    if (t < back_start() + t2) return "move_to_drop";
    if (t < cycle()) return "release";
    return "wait";
  }
};

double margin(double peak, double limit) { return 100.0 * (limit - peak) / limit; }

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : ".";
  std::filesystem::create_directories(dir);
  Limits lim;
  try {
    lim = load_limits();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  bool ok = true;

  // 1. FK of the seed's via configurations against its Cartesian positions.
  const SeedFrame frame = fit_seed_frame(kDrop, kPick);
  std::printf("seed world frame: DH base turned pi about z, offset b = (%.4f, %.4f, %.4f) m; gripper point %.4f m beyond the flange\n",
              frame.b[0], frame.b[1], frame.b[2], frame.L);
  for (const ViaPose* v : {&kDrop, &kPick}) {
    const Vec3 p = frame.point(v->q), e = sub(p, v->seed);
    const double err = std::sqrt(dot(e, e));
    std::printf("FK %-4s: (%.4f, %.4f, %.4f) m, seed (%.4f, %.4f, %.4f) m, |error| %.2f mm\n", v->name, p[0], p[1], p[2],
                v->seed[0], v->seed[1], v->seed[2], 1e3 * err);
    ok = ok && err <= kFkTol;
  }

  // 2. Segment durations: the seed's 2 s, stretched only if the limits need more.
  Plan plan;
  const Scaling sc1 = shortest_duration(kDrop.q, kPick.q, lim), sc2 = shortest_duration(kPick.q, kDrop.q, lim);
  auto name = [](int j) { return j < 0 ? "none" : ur3::kJointNames[j]; };
  for (const auto& [label, sc, t] : {std::tuple{"move 1 (drop -> grab)", sc1, &plan.t1}, std::tuple{"move 2 (grab -> drop)", sc2, &plan.t2}}) {
    *t = std::max(kSeedMove, sc.shortest());
    std::printf("%s: shortest T for the yaml limits %.3f s (velocity %.3f s, set by %s; torque %.3f s, set by %s)%s -> T = %.3f s\n",
                label, sc.shortest(), sc.t_qd, name(sc.joint_qd), sc.t_tau, name(sc.joint_tau),
                sc.feasible ? "" : " INFEASIBLE (gravity alone exceeds a torque limit)", *t);
    ok = ok && sc.feasible;
  }
  std::string unlimited;
  for (std::size_t j = 0; j < kN; ++j)
    if (kPick.q[j] != kDrop.q[j] && !(lim.has_qd[j] && lim.has_tau[j])) unlimited += std::string(unlimited.empty() ? "" : ", ") + ur3::kJointNames[j];
  if (!unlimited.empty())
    std::printf("note: moving joints without a velocity/effort limit in models/ur3.yaml: %s; the shortest T above bounds only the\n"
                "      limited joints, so it is no real bound here: each move keeps the seed's %.1f s\n",
                unlimited.c_str(), kSeedMove);
  plan.to_pick = runtime::traj::make_joint_min_snap<kDof>(kDrop.q, kPick.q, plan.t1);
  plan.to_drop = runtime::traj::make_joint_min_snap<kDof>(kPick.q, kDrop.q, plan.t2);
  const bool fits = plan.cycle() <= kBudget;
  std::printf("cycle: %.3f + grab %.3f + %.3f + release %.3f = %.3f s, budget %.3f s (slack %.3f s): %s\n", plan.t1, kGrab, plan.t2,
              kRelease, plan.cycle(), kBudget, kBudget - plan.cycle(), fits ? "fits" : "DOES NOT FIT");
  ok = ok && fits;

  // 3. Computed torque on the simulated arm over one can period.
  Vec tau_limit{};
  for (std::size_t j = 0; j < kN; ++j) tau_limit[j] = lim.has_tau[j] ? lim.tau[j] : 0.0;  // 0: no saturation
  runtime::control::Servo<Model> servo(runtime::control::Law::kComputedTorque, runtime::control::critically_damped<kDof>(kWn),
                                       Model::Params{}, tau_limit);
  runtime::plant::SimulatedPlant<Model> arm(runtime::plant::Integrator::kRk4);
  arm.reset(kDrop.q, Vec{});
  const long steps = std::lround(kBudget / kDt);
  Vec peak_qd{}, peak_tau{}, peak_tau_plan{}, q_min, q_max;
  q_min.fill(INFINITY);
  q_max.fill(-INFINITY);
  double worst_joint = 0, worst_tool = 0;
  std::FILE* csv = std::fopen((dir / "cycle.csv").c_str(), "w");
  if (!csv) return 2;
  std::fprintf(csv, "t,phase");
  for (const char* p : {"q_des", "q", "qd", "tau"})
    for (std::size_t j = 1; j <= kN; ++j) std::fprintf(csv, ",%s%zu", p, j);
  std::fprintf(csv, ",joint_err,tool_err\n");
  for (long k = 0; k <= steps; ++k) {
    const double tk = static_cast<double>(k) * kDt;
    const auto d = plan.at(tk);
    const Vec tau = servo.torque(arm.q(), arm.qd(), d);
    Vec tau_plan{};
    Model::inverse_dynamics(d.q.data(), d.qd.data(), d.qdd.data(), tau_plan.data(), Model::Params{});
    double ej = 0;
    for (std::size_t j = 0; j < kN; ++j) {
      ej = std::max(ej, std::abs(d.q[j] - arm.q()[j]));
      peak_qd[j] = std::max(peak_qd[j], std::abs(arm.qd()[j]));
      peak_tau[j] = std::max(peak_tau[j], std::abs(tau[j]));
      peak_tau_plan[j] = std::max(peak_tau_plan[j], std::abs(tau_plan[j]));
      q_min[j] = std::min(q_min[j], arm.q()[j]);
      q_max[j] = std::max(q_max[j], arm.q()[j]);
    }
    const Vec3 et = sub(frame.point(arm.q()), frame.point(d.q));
    const double e_tool = std::sqrt(dot(et, et));
    worst_joint = std::max(worst_joint, ej);
    worst_tool = std::max(worst_tool, e_tool);
    std::fprintf(csv, "%.3f,%s", tk, plan.phase(tk));
    for (const Vec* v : {&d.q, &arm.q(), &arm.qd(), &tau})
      for (double x : *v) std::fprintf(csv, ",%.7g", x);
    std::fprintf(csv, ",%.4g,%.4g\n", ej, e_tool);
    if (k < steps && !arm.step(tau, kDt)) {
      std::fprintf(stderr, "forward dynamics failed at t = %.3f s\n", tk);
      std::fclose(csv);
      return 1;
    }
  }
  std::fclose(csv);
  const bool tracks = worst_joint <= kJointTol && worst_tool <= kToolTol;
  std::printf("computed torque (wn %.0f rad/s, RK4 %.0f Hz): max joint error %.2e rad (tol %.0e), max tool-point error %.2e m (tol %.0e): %s\n",
              kWn, 1.0 / kDt, worst_joint, kJointTol, worst_tool, kToolTol, tracks ? "ok" : "FAIL");
  ok = ok && tracks;

  // 4. Sizing table: simulated peaks against the yaml limits.
  std::FILE* sz = std::fopen((dir / "sizing.csv").c_str(), "w");
  if (!sz) return 2;
  std::fprintf(sz, "joint,peak_qd,limit_qd,margin_qd_pct,peak_tau,peak_tau_plan,limit_tau,margin_tau_pct,q_min,q_max\n");
  std::printf("\n%-14s %10s %9s %9s   %10s %9s %9s\n", "joint", "peak|qd|", "limit", "margin", "peak|tau|", "limit", "margin");
  std::printf("%-14s %10s %9s %9s   %10s %9s %9s\n", "", "rad/s", "rad/s", "%", "N m", "N m", "%");
  for (std::size_t j = 0; j < kN; ++j) {
    char lv[32] = "-", mv[32] = "-", lt[32] = "-", mt[32] = "-";
    if (lim.has_qd[j]) {
      std::snprintf(lv, sizeof lv, "%.3f", lim.qd[j]);
      std::snprintf(mv, sizeof mv, "%.1f", margin(peak_qd[j], lim.qd[j]));
      ok = ok && peak_qd[j] <= lim.qd[j];
    }
    if (lim.has_tau[j]) {
      std::snprintf(lt, sizeof lt, "%.1f", lim.tau[j]);
      std::snprintf(mt, sizeof mt, "%.1f", margin(peak_tau[j], lim.tau[j]));
      ok = ok && peak_tau[j] <= lim.tau[j];
    }
    if (lim.has_q[j]) ok = ok && q_min[j] >= lim.q_lo[j] && q_max[j] <= lim.q_hi[j];
    std::printf("%-14s %10.3f %9s %9s   %10.3f %9s %9s\n", ur3::kJointNames[j], peak_qd[j], lv, mv, peak_tau[j], lt, mt);
    std::fprintf(sz, "%s,%.6g,%s,%s,%.6g,%.6g,%s,%s,%.6g,%.6g\n", ur3::kJointNames[j], peak_qd[j], lim.has_qd[j] ? lv : "",
                 lim.has_qd[j] ? mv : "", peak_tau[j], peak_tau_plan[j], lim.has_tau[j] ? lt : "", lim.has_tau[j] ? mt : "",
                 q_min[j], q_max[j]);
  }
  std::fclose(sz);
  std::printf("('-': models/ur3.yaml gives no limit; the peak is the rating that joint's actuator needs.)\n");
  std::printf("joint positions within the yaml position limits: %s\n", [&] {
    for (std::size_t j = 0; j < kN; ++j)
      if (lim.has_q[j] && (q_min[j] < lim.q_lo[j] || q_max[j] > lim.q_hi[j])) return "NO";
    return "yes";
  }());

  std::printf("%s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
