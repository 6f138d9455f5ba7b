// The simplified-PUMA report's second controller family on the simulated arm (RK4, 1 kHz):
//   1. PD passivity-based (Slotine–Li) vs PD with matching gains, on the quintic move;
//   2. robust inverse dynamics vs computed torque with an unmodelled load;
//   3. impedance control pressing into a stiff table (contact force vs Kd · depth);
//   4. parallel force/position control sliding along the table while pressing with 10 N;
//   5. a straight-line Cartesian move through the IK (the generated closed form, nearest solution
//      each cycle), tracked by computed torque.
// Writes errors.csv (one column per run; scripts/plot_examples.py plots it).
//
//   task_space_controllers [OUTPUT_DIR]
// Exit status 0 only if every run meets its outcome check (printed).

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "puma3_simplified.hpp"
#include "runtime/control/passivity.hpp"
#include "runtime/control/robust.hpp"
#include "runtime/control/servo.hpp"
#include "runtime/control/task_space.hpp"
#include "runtime/math/tool_kinematics.hpp"
#include "runtime/plant/contact.hpp"
#include "runtime/plant/sim_plant.hpp"
#include "runtime/traj/cartesian_line.hpp"
#include "runtime/traj/quintic.hpp"

namespace {

using Model = puma3_simplified::Kernels;
constexpr int kDof = Model::kDof;
constexpr std::size_t kN = static_cast<std::size_t>(kDof);
using Vec = std::array<double, kN>;
using runtime::math::ToolKinematics;
using runtime::math::Vec3;
constexpr double kDt = 1e-3, kDuration = 4.0;
constexpr int kSteps = 4000;

using Trace = std::vector<double>;

double max_of(const Trace& v, std::size_t from = 0) {
  double m = 0;
  for (std::size_t i = from; i < v.size(); ++i) m = std::isfinite(v[i]) ? std::max(m, std::abs(v[i])) : INFINITY;
  return m;
}

// Max joint error on the quintic move (2 s, then held), optional constant load on the plant.
template <class Law>
Trace joint_run(Law&& law, const Vec& load = {}) {
  const Vec q0{0.0, 0.3, -0.6}, qf{1.2, 1.0, 0.4};
  auto move = runtime::traj::make_joint_quintic<kDof>(q0, qf, 2.0);
  runtime::plant::SimulatedPlant<Model> arm(runtime::plant::Integrator::kRk4);
  arm.reset(q0, Vec{});
  Trace err(kSteps, NAN);
  for (int k = 0; k < kSteps; ++k) {
    auto s = move.sample(k * kDt);
    runtime::control::Desired<kDof> d{s.q, s.qd, s.qdd};
    double e = 0;
    for (std::size_t i = 0; i < kN; ++i) e = std::max(e, std::abs(d.q[i] - arm.q()[i]));
    err[static_cast<std::size_t>(k)] = e;
    Vec tau = law(arm.q(), arm.qd(), d);
    for (std::size_t i = 0; i < kN; ++i) tau[i] += load[i];
    if (!arm.step(tau, kDt)) break;
  }
  return err;
}

const Vec kContactStart{0.2, 0.5, -1.0};

runtime::plant::PlaneWall table(double z) {
  runtime::plant::PlaneWall w;
  w.point = {0, 0, z};
  w.stiffness = 1e4;
  w.damping = 50;
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : "task_space_controllers";
  std::filesystem::create_directories(dir);
  using namespace runtime::control;
  bool ok = true;
  auto check = [&](bool pass, const char* what) {
    std::printf("  %s: %s\n", pass ? "ok  " : "FAIL", what);
    ok = ok && pass;
  };

  // 1. Passivity-based vs PD (Kp = KΛ = 400, Kv = 40).
  PassivityPd<Model> pb(passivity_gains<kDof>(10.0, 40.0));
  Servo<Model> pd(Law::kPd, critically_damped<kDof>(20.0));
  Trace e_pb = joint_run([&](const Vec& q, const Vec& qd, const auto& d) { return pb.torque(q, qd, d); });
  Trace e_pd = joint_run([&](const Vec& q, const Vec& qd, const auto& d) { return pd.torque(q, qd, d); });
  std::printf("passivity-based: peak %.3e rad (PD %.3e), final %.3e rad\n", max_of(e_pb), max_of(e_pd), e_pb.back());
  check(max_of(e_pb) < 0.05 * max_of(e_pd), "passivity-based peak error < 5% of PD's");

  // 2. Robust inverse dynamics vs computed torque, 4 and 2 N·m of load on joints 2 and 3.
  const auto g10 = critically_damped<kDof>(10.0);
  const Vec load{0.0, 4.0, 2.0};
  const RobustParams rp{.rho = 10.0, .epsilon = 1e-2, .q_position = 100.0, .q_velocity = 1.0};
  RobustInverseDynamics<Model> rob(g10, rp), ct(g10, {.rho = 0.0});
  Trace e_rob = joint_run([&](const Vec& q, const Vec& qd, const auto& d) { return rob.torque(q, qd, d); }, load);
  Trace e_ct = joint_run([&](const Vec& q, const Vec& qd, const auto& d) { return ct.torque(q, qd, d); }, load);
  std::printf("robust ID under load: peak %.3e rad (computed torque %.3e), final %.3e (%.3e)\n", max_of(e_rob), max_of(e_ct),
              e_rob.back(), e_ct.back());
  check(max_of(e_rob) < 0.5 * max_of(e_ct), "robust peak error < half of computed torque's");

  // 3. Impedance: set point 5 cm into a table 1 cm under the tool (Kd = 300 N/m, k_wall = 1e4).
  ToolKinematics<Model> kin;
  const Vec3 x0 = kin.position(kContactStart.data(), {});
  Trace f_imp(kSteps, NAN), f_imp_model(kSteps, NAN);
  double imp_force = 0, imp_expected = 0;
  {
    const auto wall = table(x0[2] - 0.01);
    ImpedanceGains g;
    g.kd = {300, 300, 300};
    ImpedanceControl<Model> imp(g);
    TaskDesired d;
    d.x = {x0[0] + 0.05, x0[1] - 0.05, x0[2] - 0.06};
    runtime::plant::SimulatedPlant<Model> arm(runtime::plant::Integrator::kRk4);
    arm.reset(kContactStart, Vec{});
    for (int k = 0; k < kSteps; ++k) {
      auto c = runtime::plant::contact_state(arm, wall, kin);
      f_imp[static_cast<std::size_t>(k)] = c.f[2];
      f_imp_model[static_cast<std::size_t>(k)] = g.kd[2] * (c.x[2] - d.x[2]);
      if (!runtime::plant::step_in_contact(arm, imp.torque(arm.q(), arm.qd(), d, c.f), wall, kDt, 4, kin)) break;
    }
    imp_force = f_imp.back();
    imp_expected = f_imp_model.back();
  }
  std::printf("impedance: contact force %.4f N, Kd (z - z_d) %.4f N\n", imp_force, imp_expected);
  check(std::abs(imp_force - imp_expected) < 0.01 * std::abs(imp_expected) && imp_force > 0, "impedance force = Kd * depth within 1%");

  // 4. Parallel force/position: press with 10 N while sliding 10 cm / 5 cm along the table.
  Trace f_err(kSteps, NAN), tan_err(kSteps, NAN);
  {
    const auto wall = table(x0[2] - 0.001);
    ParallelGains g;
    g.kf = {0, 0, 2e-5};
    g.ki = {0, 0, 5e-4};
    ParallelForcePosition<Model> par(g, kDt);
    const Vec3 f_d{0, 0, -10};
    auto sx = runtime::traj::make_quintic(x0[0], x0[0] + 0.10, 2.0), sy = runtime::traj::make_quintic(x0[1], x0[1] + 0.05, 2.0);
    runtime::plant::SimulatedPlant<Model> arm(runtime::plant::Integrator::kRk4);
    arm.reset(kContactStart, Vec{});
    for (int k = 0; k < kSteps; ++k) {
      const auto a = sx.sample(k * kDt), b = sy.sample(k * kDt);
      TaskDesired d;
      d.x = {a.q, b.q, wall.point[2] - 0.005};
      d.xd = {a.qd, b.qd, 0};
      d.xdd = {a.qdd, b.qdd, 0};
      auto c = runtime::plant::contact_state(arm, wall, kin);
      f_err[static_cast<std::size_t>(k)] = -c.f[2] - f_d[2];
      tan_err[static_cast<std::size_t>(k)] = std::hypot(c.x[0] - d.x[0], c.x[1] - d.x[1]);
      if (!runtime::plant::step_in_contact(arm, par.torque(arm.q(), arm.qd(), d, f_d, c.f), wall, kDt, 4, kin)) break;
    }
  }
  std::printf("parallel: final force error %.3e N, tangential error peak (after 0.5 s) %.3e m, final %.3e m\n", f_err.back(),
              max_of(tan_err, 500), tan_err.back());
  check(std::abs(f_err.back()) < 0.05 && max_of(tan_err, 500) < 2e-3, "parallel force error -> 0, tangential error < 2 mm");

  // 5. Cartesian line through the IK, computed torque on the joint references.
  Trace line_off(kSteps, NAN);
  bool ik_ok = true;
  {
    const Vec q0{0.3, 0.6, -1.2};
    const Vec3 p0 = kin.position(q0.data(), {}), p1{p0[0] + 0.3, p0[1] - 0.4, p0[2] + 0.25};
    runtime::traj::CartesianLine<Model> line(q0, p1, 2.0);
    Servo<Model> ctl(Law::kComputedTorque, critically_damped<kDof>(20.0));
    runtime::plant::SimulatedPlant<Model> arm(runtime::plant::Integrator::kRk4);
    arm.reset(q0, Vec{});
    const Vec3 u{p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    const double len = std::hypot(u[0], u[1], u[2]);
    for (int k = 0; k < kSteps; ++k) {
      const auto pt = line.sample(k * kDt);
      ik_ok = ik_ok && pt.ik.status == IkStatus::kConverged;
      const Vec3 p = kin.position(arm.q().data(), {});
      const Vec3 w{p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]};
      line_off[static_cast<std::size_t>(k)] = std::hypot(w[1] * u[2] - w[2] * u[1], w[2] * u[0] - w[0] * u[2], w[0] * u[1] - w[1] * u[0]) / len;
      if (!arm.step(ctl.torque(arm.q(), arm.qd(), {pt.joint.q, pt.joint.qd, pt.joint.qdd}), kDt)) break;
    }
  }
  std::printf("cartesian line: tool off the line at most %.3e m, IK %s every cycle\n", max_of(line_off), ik_ok ? "converged" : "FAILED");
  check(ik_ok && max_of(line_off) < 1e-4, "tool within 0.1 mm of the line");

  std::vector<double> t(kSteps);
  for (int k = 0; k < kSteps; ++k) t[static_cast<std::size_t>(k)] = k * kDt;
  std::FILE* f = std::fopen((dir / "errors.csv").c_str(), "w");
  if (!f) return 2;
  std::fprintf(f, "t,pd,passivity_pd,computed_torque_loaded,robust_loaded,impedance_force,impedance_kd_depth,parallel_force_error,parallel_tangential_error,line_offset\n");
  for (std::size_t k = 0; k < t.size(); ++k)
    std::fprintf(f, "%.3f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", t[k], e_pd[k], e_pb[k], e_ct[k], e_rob[k], f_imp[k], f_imp_model[k],
                 f_err[k], tan_err[k], line_off[k]);
  std::fclose(f);
  std::printf("%s\n", ok ? "all outcome checks hold" : "some outcome check FAILED");
  return ok ? 0 : 1;
}
