// The passivity-based, robust and task-space laws, the DLS inverse kinematics and the Cartesian
// line on the simulated simplified PUMA (RK4, 1 kHz servo): tracking against plain PD with the
// same gains, contact force against a stiff wall, force regulation with position tracking, IK
// round trips, and no allocation in any of the per-cycle calls.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "alloc_count.hpp"
#include "crs_arm.hpp"
#include "puma3_simplified.hpp"
#include "runtime/control/ik.hpp"
#include "runtime/control/passivity.hpp"
#include "runtime/control/robust.hpp"
#include "runtime/control/servo.hpp"
#include "runtime/control/task_space.hpp"
#include "runtime/math/tool_kinematics.hpp"
#include "runtime/plant/contact.hpp"
#include "runtime/plant/sim_plant.hpp"
#include "runtime/traj/cartesian_line.hpp"
#include "runtime/traj/quintic.hpp"
#include "ur3.hpp"

namespace {

using Model = puma3_simplified::Kernels;
constexpr int kDof = Model::kDof;
constexpr std::size_t kN = static_cast<std::size_t>(kDof);
using Vec = std::array<double, kN>;
using runtime::math::Vec3;
constexpr double kDt = 1e-3;

struct Tracking {
  double peak = 0, final = 0;
};

// Runs a joint-space law on the report-style move (rest to rest in 2 s, then 1 s held), with an
// optional constant disturbance torque on the plant (unmodelled load).
template <class Law>
Tracking track(Law&& law, const Vec& disturbance = {}) {
  const Vec q0{0.0, 0.3, -0.6}, qf{1.2, 1.0, 0.4};
  auto move = runtime::traj::make_joint_quintic<kDof>(q0, qf, 2.0);
  runtime::plant::SimulatedPlant<Model> arm(runtime::plant::Integrator::kRk4);
  arm.reset(q0, Vec{});
  Tracking r;
  for (int k = 0; k <= 3000; ++k) {
    auto s = move.sample(k * kDt);
    runtime::control::Desired<kDof> d{s.q, s.qd, s.qdd};
    double e = 0;
    for (std::size_t i = 0; i < kN; ++i) e = std::max(e, std::abs(d.q[i] - arm.q()[i]));
    r.peak = std::max(r.peak, e);
    r.final = e;
    Vec tau = law(arm.q(), arm.qd(), d);
    for (std::size_t i = 0; i < kN; ++i) tau[i] += disturbance[i];
    if (!arm.step(tau, kDt)) return {INFINITY, INFINITY};
  }
  return r;
}

// The wall: a horizontal table below the tool's start, normal +z.
runtime::plant::PlaneWall table(double z) {
  runtime::plant::PlaneWall w;
  w.point = {0, 0, z};
  w.normal = {0, 0, 1};
  w.stiffness = 1e4;
  w.damping = 50;
  return w;
}

const Vec kContactStart{0.2, 0.5, -1.0};

}  // namespace

TEST_CASE("PD passivity-based control tracks a quintic far better than PD with the same gains", "[control][passivity]") {
  // Λ = 10, K = 40: near the path Kp = KΛ = 400, Kv ≈ 40, as PD's critically_damped(20).
  runtime::control::PassivityPd<Model> pb(runtime::control::passivity_gains<kDof>(10.0, 40.0));
  runtime::control::Servo<Model> pd(runtime::control::Law::kPd, runtime::control::critically_damped<kDof>(20.0));
  auto r_pb = track([&](const Vec& q, const Vec& qd, const auto& d) { return pb.torque(q, qd, d); });
  auto r_pd = track([&](const Vec& q, const Vec& qd, const auto& d) { return pd.torque(q, qd, d); });
  INFO("passivity peak " << r_pb.peak << " final " << r_pb.final << "; PD peak " << r_pd.peak << " final " << r_pd.final);
  CHECK(r_pb.peak < 1e-3);
  CHECK(r_pb.final < 1e-5);
  CHECK(r_pb.peak < 0.05 * r_pd.peak);
  CHECK(r_pb.final < r_pd.final);
}

TEST_CASE("PD passivity-based control compensates the model's friction (CRS arm)", "[control][passivity]") {
  using C = crs_arm::Kernels;
  using V = std::array<double, 3>;
  runtime::control::PassivityPd<C> pb(runtime::control::passivity_gains<3>(10.0, 5.0));
  runtime::control::Servo<C> pdg(runtime::control::Law::kPdGravity, {{50, 50, 50}, {5, 5, 5}});
  auto run = [&](auto& law) -> double {
    const V q0{0.0, 0.2, -0.3}, qf{0.8, 0.7, 0.3};
    auto move = runtime::traj::make_joint_quintic<3>(q0, qf, 2.0);
    runtime::plant::SimulatedPlant<C> arm(runtime::plant::Integrator::kRk4);
    arm.reset(q0, V{});
    double peak = 0;
    for (int k = 0; k <= 3000; ++k) {
      auto s = move.sample(k * kDt);
      runtime::control::Desired<3> d{s.q, s.qd, s.qdd};
      for (std::size_t i = 0; i < 3; ++i) peak = std::max(peak, std::abs(d.q[i] - arm.q()[i]));
      for (int sub = 0; sub < 4; ++sub)  // the Coulomb band is stiff: integrate it finer
        if (!arm.step(law.torque(arm.q(), arm.qd(), d), kDt / 4)) return INFINITY;
    }
    return peak;
  };
  const double e_pb = run(pb), e_pdg = run(pdg);
  INFO("passivity peak " << e_pb << ", PD + gravity (Kp = KΛ, Kv = K) peak " << e_pdg);
  CHECK(e_pb < 1e-3);
  CHECK(e_pb < 0.1 * e_pdg);
}

TEST_CASE("robust inverse dynamics rejects an unmodelled load that computed torque and PD do not", "[control][robust]") {
  const auto gains = runtime::control::critically_damped<kDof>(10.0);  // Kp = 100, Kd = 20 (report: 100)
  const Vec load{0.0, 4.0, 2.0};  // N·m, unknown to the controllers: η = M⁻¹ d ≈ 1–2 rad/s²
  // Q = diag(100 I, I): w ∝ q̃ + q̃̇/10, so the layer stiffens the position loop (see robust.hpp).
  const runtime::control::RobustParams rp{.rho = 10.0, .epsilon = 1e-2, .q_position = 100.0, .q_velocity = 1.0};
  runtime::control::RobustInverseDynamics<Model> robust(gains, rp);
  runtime::control::RobustInverseDynamics<Model> ct(gains, {.rho = 0.0});
  runtime::control::Servo<Model> pd(runtime::control::Law::kPd, gains);
  auto r_rob = track([&](const Vec& q, const Vec& qd, const auto& d) { return robust.torque(q, qd, d); }, load);
  auto r_ct = track([&](const Vec& q, const Vec& qd, const auto& d) { return ct.torque(q, qd, d); }, load);
  auto r_pd = track([&](const Vec& q, const Vec& qd, const auto& d) { return pd.torque(q, qd, d); }, load);
  auto r_rob0 = track([&](const Vec& q, const Vec& qd, const auto& d) { return robust.torque(q, qd, d); });
  INFO("robust peak " << r_rob.peak << " final " << r_rob.final << "; CT peak " << r_ct.peak << " final " << r_ct.final
                      << "; PD peak " << r_pd.peak << " final " << r_pd.final << "; robust, no load " << r_rob0.peak);
  CHECK(r_rob.peak < 0.25 * r_ct.peak);
  CHECK(r_rob.final < 0.25 * r_ct.final);
  CHECK(r_rob.peak < 3e-3);
  CHECK(r_rob.peak < 0.05 * r_pd.peak);
  CHECK(r_rob0.peak < 1e-3);  // on the exact model it is computed torque plus a small term
}

TEST_CASE("impedance control: at rest on a stiff wall the contact force is Kd times the set-point depth", "[control][impedance]") {
  runtime::math::ToolKinematics<Model> kin;
  const Vec3 x0 = kin.position(kContactStart.data(), {});
  const auto wall = table(x0[2] - 0.01);  // 1 cm below the tool
  runtime::control::ImpedanceGains g;
  g.md = {1, 1, 1};
  g.dd = {40, 40, 40};
  g.kd = {300, 300, 300};
  runtime::control::ImpedanceControl<Model> imp(g);
  runtime::control::TaskDesired d;
  d.x = {x0[0] + 0.05, x0[1] - 0.05, x0[2] - 0.06};  // 5 cm into the table, and sideways
  runtime::plant::SimulatedPlant<Model> arm(runtime::plant::Integrator::kRk4);
  arm.reset(kContactStart, Vec{});
  runtime::plant::ContactState c;
  for (int k = 0; k < 3000; ++k) {
    c = runtime::plant::contact_state(arm, wall, kin);
    REQUIRE(runtime::plant::step_in_contact(arm, imp.torque(arm.q(), arm.qd(), d, c.f), wall, kDt, 4, kin));
  }
  c = runtime::plant::contact_state(arm, wall, kin);
  const double expected = g.kd[2] * (c.x[2] - d.x[2]);  // Kd · (x − x_d) along the normal
  const double pen = wall.penetration(c.x);
  INFO("f_z " << c.f[2] << " N, Kd (z - z_d) " << expected << " N, penetration " << pen * 1e3 << " mm, tangential error "
              << std::hypot(c.x[0] - d.x[0], c.x[1] - d.x[1]));
  CHECK(pen > 0);
  CHECK(c.f[2] == Approx(expected).epsilon(0.01));
  CHECK(c.f[2] == Approx(g.kd[2] * wall.stiffness / (g.kd[2] + wall.stiffness) * (wall.point[2] - d.x[2])).epsilon(0.01));
  CHECK(std::hypot(c.x[0] - d.x[0], c.x[1] - d.x[1]) < 1e-4);  // frictionless wall: free along it
}

TEST_CASE("parallel force/position: the force error vanishes along the normal while position tracks along the wall", "[control][parallel]") {
  runtime::math::ToolKinematics<Model> kin;
  const Vec3 x0 = kin.position(kContactStart.data(), {});
  const auto wall = table(x0[2] - 0.001);
  runtime::control::ParallelGains g;
  g.md = {1, 1, 1};
  g.dd = {40, 40, 40};
  g.kp = {400, 400, 400};
  g.kf = {0, 0, 2e-5};
  g.ki = {0, 0, 5e-4};
  runtime::control::ParallelForcePosition<Model> par(g, kDt);
  const Vec3 f_d{0, 0, -10};  // press down on the table with 10 N
  // Slide 10 cm along x and 5 cm along y in 2 s; the position set point along z is 5 mm under
  // the surface (the position loop alone would press with 2 N), the force loop overrides it.
  auto sx = runtime::traj::make_quintic(x0[0], x0[0] + 0.10, 2.0), sy = runtime::traj::make_quintic(x0[1], x0[1] + 0.05, 2.0);
  runtime::plant::SimulatedPlant<Model> arm(runtime::plant::Integrator::kRk4);
  arm.reset(kContactStart, Vec{});
  double worst_tangential = 0;
  runtime::plant::ContactState c;
  runtime::control::TaskDesired d;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * kDt;
    const auto a = sx.sample(t), b = sy.sample(t);
    d.x = {a.q, b.q, wall.point[2] - 0.005};
    d.xd = {a.qd, b.qd, 0};
    d.xdd = {a.qdd, b.qdd, 0};
    c = runtime::plant::contact_state(arm, wall, kin);
    if (t > 0.5) worst_tangential = std::max(worst_tangential, std::hypot(c.x[0] - d.x[0], c.x[1] - d.x[1]));
    REQUIRE(runtime::plant::step_in_contact(arm, par.torque(arm.q(), arm.qd(), d, f_d, c.f), wall, kDt, 4, kin));
  }
  c = runtime::plant::contact_state(arm, wall, kin);
  const double f_err = -c.f[2] - f_d[2];  // applied force h = −f_ext
  INFO("final force error " << f_err << " N, x_F " << par.x_f()[2] << " m, worst tangential error after 0.5 s "
                            << worst_tangential << " m, final " << std::hypot(c.x[0] - d.x[0], c.x[1] - d.x[1]));
  CHECK(std::abs(f_err) < 0.05);
  CHECK(worst_tangential < 2e-3);
  CHECK(std::hypot(c.x[0] - d.x[0], c.x[1] - d.x[1]) < 1e-4);
}

TEST_CASE("DLS inverse kinematics: FK(IK(x)) = x at reachable points, a status and no NaN otherwise", "[control][ik]") {
  runtime::control::InverseKinematics<Model> ik;
  runtime::math::ToolKinematics<Model> kin;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), nudge(-0.4, 0.4);
  int converged = 0;
  constexpr int kTrials = 200;
  for (int trial = 0; trial < kTrials; ++trial) {
    Vec q_true{angle(rng), angle(rng), angle(rng)}, q{};
    for (std::size_t i = 0; i < kN; ++i) q[i] = q_true[i] + nudge(rng);
    runtime::control::IkTarget target;
    target.p = kin.position(q_true.data(), {});
    auto r = ik.solve(target, q);
    const Vec3 p = kin.position(q.data(), {});
    const double err = std::hypot(p[0] - target.p[0], p[1] - target.p[1], p[2] - target.p[2]);
    if (r.status == runtime::control::IkStatus::kConverged) {
      ++converged;
      CHECK(err < 1e-9);
    }
    CHECK(std::isfinite(err));
  }
  INFO("converged " << converged << " / " << kTrials);
  CHECK(converged >= kTrials * 97 / 100);  // the rest sit on a singular seed path, flagged, finite

  // Out of reach (the arm spans 2 m from the shoulder at height 1).
  for (const Vec3 far : {Vec3{0, 5, 1}, Vec3{3, 3, 3}, Vec3{0, 0, -2}}) {
    Vec q{0.1, 0.2, 0.3};
    runtime::control::IkTarget target;
    target.p = far;
    auto r = ik.solve(target, q);
    INFO("status " << runtime::control::to_string(r.status) << " residual " << r.residual);
    CHECK(r.status != runtime::control::IkStatus::kConverged);
    CHECK(r.status == runtime::control::IkStatus::kUnreachable);
    for (double v : q) CHECK(std::isfinite(v));
    CHECK(std::isfinite(r.residual));
  }
  Vec q{0.1, 0.2, 0.3};
  runtime::control::IkTarget bad;
  bad.p = {NAN, 0, 1};
  CHECK(ik.solve(bad, q).status == runtime::control::IkStatus::kInvalid);
  CHECK(q == Vec{0.1, 0.2, 0.3});
}

TEST_CASE("DLS inverse kinematics, full pose on a 6-DOF arm (ur3)", "[control][ik]") {
  using U = ur3::Kernels;
  using V6 = std::array<double, 6>;
  runtime::control::InverseKinematics<U> ik;
  runtime::math::ToolKinematics<U> kin;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), nudge(-0.3, 0.3);
  int converged = 0;
  constexpr int kTrials = 100;
  for (int trial = 0; trial < kTrials; ++trial) {
    V6 q_true, q;
    for (std::size_t i = 0; i < 6; ++i) q_true[i] = angle(rng), q[i] = q_true[i] + nudge(rng);
    runtime::control::IkTarget target;
    kin.pose(q_true.data(), {}, target.p, &target.R);
    auto r = ik.solve(target, q);
    if (r.status == runtime::control::IkStatus::kConverged) {
      ++converged;
      runtime::math::Vec3 p;
      runtime::math::Mat3 R;
      kin.pose(q.data(), {}, p, &R);
      double dr = 0;
      for (std::size_t i = 0; i < 9; ++i) dr = std::max(dr, std::abs(R[i] - target.R[i]));
      CHECK(std::hypot(p[0] - target.p[0], p[1] - target.p[1], p[2] - target.p[2]) < 1e-9);
      CHECK(dr < 1e-9);
    }
    for (double v : q) CHECK(std::isfinite(v));
  }
  INFO("converged " << converged << " / " << kTrials);
  CHECK(converged >= kTrials * 95 / 100);
}

TEST_CASE("cartesian line: the IK'd joint path keeps the tool on the segment, and the arm follows it", "[traj][cartesian]") {
  const Vec q0{0.3, 0.6, -1.2};
  runtime::math::ToolKinematics<Model> kin;
  const Vec3 p0 = kin.position(q0.data(), {});
  const Vec3 p1{p0[0] + 0.3, p0[1] - 0.4, p0[2] + 0.25};
  runtime::traj::CartesianLine<Model> line(q0, p1, 2.0);
  runtime::control::Servo<Model> ct(runtime::control::Law::kComputedTorque, runtime::control::critically_damped<kDof>(20.0));
  runtime::plant::SimulatedPlant<Model> arm(runtime::plant::Integrator::kRk4);
  arm.reset(q0, Vec{});
  const Vec3 u{p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  const double len = std::hypot(u[0], u[1], u[2]);
  auto off_line = [&](const Vec3& p) {  // distance from the segment's line
    const Vec3 w{p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]};
    return std::hypot(w[1] * u[2] - w[2] * u[1], w[2] * u[0] - w[0] * u[2], w[0] * u[1] - w[1] * u[0]) / len;  // |w × u|/|u|
  };
  double ref_off = 0, ref_err = 0, vel_err = 0, arm_off = 0;
  for (int k = 0; k <= 2500; ++k) {
    const auto pt = line.sample(k * kDt);
    REQUIRE(pt.ik.status == runtime::control::IkStatus::kConverged);
    REQUIRE(pt.closed_form.status == runtime::control::ClosedFormStatus::kOk);  // the generated closed form
    const Vec3 p = kin.position(pt.joint.q.data(), {});
    ref_off = std::max(ref_off, off_line(p));
    ref_err = std::max(ref_err, std::hypot(p[0] - pt.x[0], p[1] - pt.x[1], p[2] - pt.x[2]));
    const auto& J = kin.jacobian(pt.joint.q.data(), {});
    for (std::size_t i = 0; i < 3; ++i) {
      double v = 0;
      for (std::size_t j = 0; j < kN; ++j) v += J[i * kN + j] * pt.joint.qd[j];
      vel_err = std::max(vel_err, std::abs(v - pt.xd[i]));
    }
    arm_off = std::max(arm_off, off_line(kin.position(arm.q().data(), {})));
    REQUIRE(arm.step(ct.torque(arm.q(), arm.qd(), {pt.joint.q, pt.joint.qd, pt.joint.qdd}), kDt));
  }
  const Vec3 pe = kin.position(arm.q().data(), {});
  INFO("reference off the line " << ref_off << " m, reference vs x(t) " << ref_err << ", J qd - xd " << vel_err
                                 << " m/s, arm off the line " << arm_off << " m, arm end error "
                                 << std::hypot(pe[0] - p1[0], pe[1] - p1[1], pe[2] - p1[2]));
  CHECK(ref_off < 1e-9);
  CHECK(ref_err < 1e-9);
  CHECK(vel_err < 1e-6);
  CHECK(arm_off < 1e-4);
  CHECK(std::hypot(pe[0] - p1[0], pe[1] - p1[1], pe[2] - p1[2]) < 1e-5);
}

TEST_CASE("cartesian line on UR3: closed-form IK, orientation held, no branch jump", "[traj][cartesian]") {
  using Ur = ur3::Kernels;
  using UrVec = std::array<double, 6>;
  const UrVec q0{0.3, -1.2, 1.4, -0.6, 1.1, 0.4};
  runtime::math::ToolKinematics<Ur> kin;
  Vec3 p0;
  runtime::math::Mat3 R0;
  kin.pose(q0.data(), {}, p0, &R0);
  const Vec3 p1{p0[0] - 0.1, p0[1] + 0.08, p0[2] - 0.05};
  runtime::traj::CartesianLine<Ur> line(q0, p1, 1.0);
  UrVec prev = q0;
  double step = 0, pos_err = 0, rot_err = 0;
  for (int k = 0; k <= 1000; ++k) {
    const auto pt = line.sample(k * kDt);
    REQUIRE(pt.closed_form.status == runtime::control::ClosedFormStatus::kOk);
    Vec3 p;
    runtime::math::Mat3 R;
    kin.pose(pt.joint.q.data(), {}, p, &R);
    pos_err = std::max(pos_err, std::hypot(p[0] - pt.x[0], p[1] - pt.x[1], p[2] - pt.x[2]));
    for (std::size_t i = 0; i < 9; ++i) rot_err = std::max(rot_err, std::abs(R[i] - R0[i]));
    for (std::size_t j = 0; j < 6; ++j) step = std::max(step, std::abs(pt.joint.q[j] - prev[j]));
    prev = pt.joint.q;
  }
  INFO("position " << pos_err << " m, orientation " << rot_err << ", largest joint step " << step << " rad");
  CHECK(pos_err < 1e-9);
  CHECK(rot_err < 1e-9);
  CHECK(step < 0.01);  // 1 ms steps along a 0.14 m line: a branch change would be a jump of ~1 rad
}

TEST_CASE("the new laws, the IK and the Cartesian line do not allocate per cycle", "[control][alloc]") {
  runtime::control::PassivityPd<Model> pb(runtime::control::passivity_gains<kDof>(10.0, 40.0));
  runtime::control::RobustInverseDynamics<Model> rob(runtime::control::critically_damped<kDof>(10.0), {.rho = 10.0, .epsilon = 1e-2});
  runtime::control::ImpedanceControl<Model> imp(runtime::control::ImpedanceGains{});
  runtime::control::ParallelForcePosition<Model> par(runtime::control::ParallelGains{}, kDt);
  runtime::control::InverseKinematics<Model> ik;
  runtime::math::ToolKinematics<Model> kin;
  const Vec q0{0.3, 0.6, -1.2};
  runtime::traj::CartesianLine<Model> line(q0, {0.5, 1.2, 1.3}, 1.0);
  const Vec q{0.2, 0.5, -1.0}, qd{0.1, -0.2, 0.3};
  runtime::control::Desired<kDof> d{{0.25, 0.55, -0.9}, {0, 0, 0}, {0, 0, 0}};
  runtime::control::TaskDesired td;
  td.x = kin.position(q0.data(), {});
  double sink = 0;
  std::uint64_t allocations = 0;
  {
    const test_support::CountAllocations counting;
    for (int k = 0; k < 100; ++k) {
      sink += pb.torque(q, qd, d)[0] + rob.torque(q, qd, d)[1];
      sink += imp.torque(q, qd, td, {0, 0, 1})[2] + par.torque(q, qd, td, {0, 0, -1}, {0, 0, 1})[0];
      Vec qs = q;
      runtime::control::IkTarget target;
      target.p = td.x;
      sink += ik.solve(target, qs).residual;
      sink += line.sample(k * 1e-2).joint.q[0];
    }
    allocations = counting.count();
  }
  CHECK(std::isfinite(sink));
  CHECK(allocations == 0);
}
