// runtime::plant::GroundContact and runtime::control::WholeBodyController (issue 16) on the
// shipped Solo-12 (models/solo12.yaml, a floating base): the contact law on hand-computed cases,
// its generalised force against the net force and moment on the base, and the controller's
// solution against the equations of motion it must obey — the generated forward dynamics must
// give back its q̈ from its τ and forces, the stance feet must not accelerate, the forces must lie
// in the friction pyramid — and its failure on a QP it cannot solve; no allocation in a cycle.
#include <catch2/catch.hpp>

#include <cmath>

#include "runtime/alloc_count.hpp"
#include "runtime/control/whole_body.hpp"
#include "runtime/plant/floating_plant.hpp"
#include "runtime/plant/ground_contact.hpp"
#include "solo12.hpp"

namespace {

using Model = solo12::Kernels;
using Plant = runtime::plant::FloatingPlant<Model>;
using Wbc = runtime::control::WholeBodyController<Model, 4>;
using Ground = runtime::plant::GroundContact<Model, 4>;
constexpr int kDof = Model::kDof;
constexpr std::array<int, 4> kFeet{solo12::frame::FL_FOOT, solo12::frame::FR_FOOT, solo12::frame::HL_FOOT,
                                   solo12::frame::HR_FOOT};

std::size_t u(int i) { return static_cast<std::size_t>(i); }

// A standing pose, its feet on z = 0, slightly turned and tilted.
Plant::Config standing() {
  Plant::Config q{0.05, -0.02, 0.3, 0.02, -0.03, std::sin(0.1), 0};
  q[6] = std::sqrt(1 - q[3] * q[3] - q[4] * q[4] - q[5] * q[5]);
  for (int leg = 0; leg < 4; ++leg) {
    q[u(7 + 3 * leg)] = 0.05 * (leg % 2 ? 1 : -1);
    q[u(8 + 3 * leg)] = leg < 2 ? 0.8 : -0.8;
    q[u(9 + 3 * leg)] = leg < 2 ? -1.6 : 1.6;
  }
  std::array<double, 16 * Model::kFrames> T{};
  Model::transforms(q.data(), T.data(), {});
  double low = 1e9;
  for (int f : kFeet) low = std::min(low, T[u(16 * f + 11)]);
  q[2] -= low;
  return q;
}

// J̇_i q̇ of each foot by central differences of its Jacobian along the motion: a check that does
// not share the generated jacobian_dot.
std::array<std::array<double, 3>, 4> drift_fd(const Plant::Config& q, const Plant::Vec& v) {
  const double h = 1e-6;
  auto shifted = [&](double s) {
    Plant::Config r = Plant::rate(q, v), qs = q;
    for (std::size_t i = 0; i < qs.size(); ++i) qs[i] += s * r[i];
    const double n = std::sqrt(qs[3] * qs[3] + qs[4] * qs[4] + qs[5] * qs[5] + qs[6] * qs[6]);
    for (std::size_t i = 3; i < 7; ++i) qs[i] /= n;
    return qs;
  };
  std::array<double, 6 * kDof * Model::kFrames> Jp{}, Jm{};
  Model::frame_jacobians(shifted(h).data(), Jp.data(), {});
  Model::frame_jacobians(shifted(-h).data(), Jm.data(), {});
  std::array<std::array<double, 3>, 4> d{};
  for (int i = 0; i < 4; ++i)
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < kDof; ++k) {
        const std::size_t at = u(kFeet[u(i)] * 6 * kDof + r * kDof + k);
        d[u(i)][u(r)] += (Jp[at] - Jm[at]) / (2 * h) * v[u(k)];
      }
  return d;
}

Wbc::Input input(const Plant::Config& q, const Plant::Vec& v) {
  Wbc::Input in;
  in.q = q;
  in.qd = v;
  in.stance = {true, true, true, true};
  in.drift = drift_fd(q, v);
  return in;
}

Wbc::Reference hold(const Plant::Config& q) {
  Wbc::Reference ref;
  std::array<double, 3 * kDof> Jc{};
  Model::center_of_mass(q.data(), ref.com.data(), Jc.data(), {});
  ref.orientation = {q[3], q[4], q[5], q[6]};
  for (int j = 0; j < kDof - 6; ++j) ref.posture[u(j)] = q[u(7 + j)];
  return ref;
}

// M q̈ + h − Sᵀτ − Σ J_iᵀ f_i, each row, and the forward dynamics' q̈ at τ + Σ J_iᵀ f_i.
void check_dynamics(const Wbc::Input& in, const Wbc::Output& out) {
  std::array<double, kDof * kDof> M{};
  Plant::Vec h{}, zero{}, applied = out.tau;
  std::array<double, 6 * kDof * Model::kFrames> J{};
  Model::mass_matrix(in.q.data(), M.data(), {});
  Model::inverse_dynamics(in.q.data(), in.qd.data(), zero.data(), h.data(), {});
  Model::frame_jacobians(in.q.data(), J.data(), {});
  for (int k = 0; k < 6; ++k) CHECK(out.tau[u(k)] == 0.0);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < kDof; ++k)
      for (int a = 0; a < 3; ++a) applied[u(k)] += J[u(kFeet[u(i)] * 6 * kDof + a * kDof + k)] * out.force[u(i)][u(a)];
  double eom = 0;
  for (int r = 0; r < kDof; ++r) {
    double s = h[u(r)] - applied[u(r)];
    for (int k = 0; k < kDof; ++k) s += M[u(r * kDof + k)] * out.qdd[u(k)];
    eom = std::max(eom, std::abs(s));
  }
  CHECK(eom < 1e-9);
  Plant::Vec qdd{};
  Model::forward_dynamics(in.q.data(), in.qd.data(), applied.data(), qdd.data(), {});
  for (int k = 0; k < kDof; ++k) CHECK(std::abs(qdd[u(k)] - out.qdd[u(k)]) < 1e-8);
  for (int i = 0; i < 4; ++i) {
    if (!in.stance[u(i)]) continue;
    for (int a = 0; a < 3; ++a) {
      double acc = in.drift[u(i)][u(a)];
      for (int k = 0; k < kDof; ++k) acc += J[u(kFeet[u(i)] * 6 * kDof + a * kDof + k)] * out.qdd[u(k)];
      CHECK(std::abs(acc) < 1e-9);
    }
  }
}

void check_cone(const Wbc::Input& in, const Wbc::Output& out, const runtime::control::WbcGains& g) {
  for (int i = 0; i < 4; ++i) {
    const auto& f = out.force[u(i)];
    if (!in.stance[u(i)]) {
      CHECK(std::hypot(f[0], f[1], f[2]) < 1e-12);
      continue;
    }
    CHECK(f[2] >= g.f_min - 1e-9);
    CHECK(std::abs(f[0]) <= g.mu / std::sqrt(2.0) * f[2] + 1e-9);
    CHECK(std::abs(f[1]) <= g.mu / std::sqrt(2.0) * f[2] + 1e-9);
  }
}

}  // namespace

TEST_CASE("ground contact: the force law on hand-computed cases", "[whole_body][contact]") {
  runtime::plant::GroundParams g;  // k = 2e4 N/m, b = 200 N s/m, tangential the same, mu 0.8
  std::array<double, 2> a{};
  SECTION("in the air: no force, the anchor follows the foot") {
    const auto c = runtime::plant::foot_force(g, {0.1, 0.2, 1e-4}, {0, 0, -1}, {0, 0}, a);
    CHECK_FALSE(c.touching);
    CHECK(c.force == std::array<double, 3>{0, 0, 0});
    CHECK(a == std::array<double, 2>{0.1, 0.2});
  }
  SECTION("pressed 1 mm, still: the spring alone, no tangential force") {
    const auto c = runtime::plant::foot_force(g, {0.1, 0.2, -1e-3}, {0, 0, 0}, {0.1, 0.2}, a);
    CHECK(c.touching);
    CHECK(c.force[2] == Approx(20.0).epsilon(1e-12));
    CHECK(c.force[0] == 0.0);
    CHECK(c.force[1] == 0.0);
  }
  SECTION("pressed 1 mm, moving down at 0.05 m/s: spring plus damper") {
    const auto c = runtime::plant::foot_force(g, {0, 0, -1e-3}, {0, 0, -0.05}, {0, 0}, a);
    CHECK(c.force[2] == Approx(20.0 + 10.0).epsilon(1e-12));
  }
  SECTION("pressed 1 mm, leaving at 1 m/s: the damper would pull, the ground does not") {
    const auto c = runtime::plant::foot_force(g, {0, 0, -1e-3}, {0, 0, 1.0}, {0, 0}, a);
    CHECK(c.force[2] == 0.0);
  }
  SECTION("stuck: 0.1 mm from its anchor, 2 N < mu f_n = 16 N, the anchor stays") {
    const auto c = runtime::plant::foot_force(g, {0.1001, 0.2, -1e-3}, {0, 0, 0}, {0.1, 0.2}, a);
    CHECK(c.force[0] == Approx(-2.0).epsilon(1e-9));
    CHECK_FALSE(c.sliding);
    CHECK(a == std::array<double, 2>{0.1, 0.2});
  }
  SECTION("sliding: 1 mm from its anchor would be 20 N; capped at 16 N, the anchor dragged to 0.8 mm") {
    const auto c = runtime::plant::foot_force(g, {0.101, 0.2, -1e-3}, {0, 0, 0}, {0.1, 0.2}, a);
    CHECK(c.sliding);
    CHECK(c.force[0] == Approx(-16.0).epsilon(1e-12));
    CHECK(std::abs(c.force[1]) < 1e-12);
    CHECK(a[0] == Approx(0.101 - 0.8e-3).epsilon(1e-12));
    // Diagonal, with the damper: the cap is on the magnitude, the direction kept.
    const auto d = runtime::plant::foot_force(g, {0.101, 0.201, -1e-3}, {0.01, 0.01, 0}, {0.1, 0.2}, a);
    CHECK(std::hypot(d.force[0], d.force[1]) == Approx(16.0).epsilon(1e-12));
    CHECK(d.force[0] == Approx(d.force[1]).epsilon(1e-12));
    CHECK(d.force[0] < 0);
  }
}

TEST_CASE("ground contact: the generalised force is the feet's net force and moment on the base", "[whole_body][contact]") {
  Plant::Config q = standing();
  q[2] -= 0.04;  // every foot in (the pose is tilted: from 6 to 40 mm)
  Plant::Vec v{};
  v[0] = 0.02, v[4] = 0.1, v[9] = 0.3;
  Ground ground(kFeet, {});
  ground.reset(q);
  Plant::Vec tau{};
  Ground::Feet feet;
  {
    test_support::CountAllocations count;
    ground.apply(q, v, tau, feet);
    Plant plant;
    REQUIRE(plant.reset(q, v));
    REQUIRE(plant.step({}, 1e-4, [&](const Plant::Config& qs, const Plant::Vec& vs, Plant::Vec& t) noexcept {
      ground.apply(qs, vs, t);
    }));
    ground.commit(plant.q(), plant.qd());
    CHECK(count.count() == 0);
  }
  ground.reset(q);
  // Independently: Σ f_i and Σ (p_i − p_base) × f_i, into base axes (the base's rows of τ).
  const double x = q[3], y = q[4], z = q[5], w = q[6];
  const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                          {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                          {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
  double F[3] = {0, 0, 0}, N[3] = {0, 0, 0};
  for (const auto& c : feet) {
    REQUIRE(c.touching);
    const double r[3] = {c.position[0] - q[0], c.position[1] - q[1], c.position[2] - q[2]};
    for (int a = 0; a < 3; ++a) F[a] += c.force[u(a)];
    N[0] += r[1] * c.force[2] - r[2] * c.force[1];
    N[1] += r[2] * c.force[0] - r[0] * c.force[2];
    N[2] += r[0] * c.force[1] - r[1] * c.force[0];
  }
  CHECK(F[2] > 0);
  for (int a = 0; a < 3; ++a) {
    CHECK(tau[u(a)] == Approx(R[0][a] * F[0] + R[1][a] * F[1] + R[2][a] * F[2]).margin(1e-10));
    CHECK(tau[u(3 + a)] == Approx(R[0][a] * N[0] + R[1][a] * N[1] + R[2][a] * N[2]).margin(1e-10));
  }
}

TEST_CASE("whole-body controller: holding still, the forces carry the weight", "[whole_body]") {
  const Plant::Config q = standing();
  const Plant::Vec v{};
  runtime::control::WbcGains g;
  Wbc wbc(kFeet, g);
  const Wbc::Input in = input(q, v);
  Wbc::Output out;
  wbc.update(in, hold(q), out);
  REQUIRE(out.status == runtime::control::WbcStatus::kOk);
  check_dynamics(in, out);
  check_cone(in, out, g);
  // Every task is met by q̈ = 0, so the feet carry the weight m g; m g from the gravity kernel (the
  // base's rows of G are Rᵀ (0, 0, m g)).
  Plant::Vec G{};
  Model::gravity(q.data(), G.data(), {});
  const double mg = std::hypot(G[0], G[1], G[2]);
  CHECK(mg == Approx(out.mass * 9.81).epsilon(1e-9));
  double fz = 0, fx = 0, fy = 0;
  for (const auto& f : out.force) fx += f[0], fy += f[1], fz += f[2];
  // The forces' regularisation acts on the internal forces (a penalty on all of them gave 1.6e-4
  // mg too little: the robot sagging to make the forces smaller).
  CHECK(fz == Approx(mg).epsilon(1e-6));
  CHECK(std::abs(fx) < 1e-6 * mg);
  CHECK(std::abs(fy) < 1e-6 * mg);
  for (double a : out.qdd) CHECK(std::abs(a) < 1e-4);
}

TEST_CASE("whole-body controller: moving, against the equations of motion and the cone, without allocating", "[whole_body]") {
  const Plant::Config q = standing();
  Plant::Vec v{};
  for (int k = 0; k < kDof; ++k) v[u(k)] = 0.2 * std::sin(1.3 * k + 0.4);
  runtime::control::WbcGains g;
  g.tau_max = 2.7;
  Wbc wbc(kFeet, g);
  Wbc::Reference ref = hold(q);
  ref.com[0] += 0.02, ref.com[2] -= 0.015;
  ref.angular_velocity = {0.1, -0.2, 0.05};
  Wbc::Input in = input(q, v);
  // The front left foot is the tool: its drift from the generated jacobian_dot agrees with the
  // differences.
  std::array<double, 6 * kDof> Jd{};
  std::array<double, 6> jdqd{};
  Model::jacobian_dot(q.data(), v.data(), Jd.data(), jdqd.data(), {});
  for (int a = 0; a < 3; ++a) CHECK(jdqd[u(a)] == Approx(in.drift[0][u(a)]).margin(1e-7));
  Wbc::Output out;
  std::uint64_t allocations = 0;
  {
    test_support::CountAllocations count;
    wbc.update(in, ref, out);
    allocations = count.count();
  }
  CHECK(allocations == 0);
  REQUIRE(out.status == runtime::control::WbcStatus::kOk);
  CHECK(out.iterations < Wbc::Qp::kMaxIterations);
  check_dynamics(in, out);
  check_cone(in, out, g);
  for (int k = 6; k < kDof; ++k) CHECK(std::abs(out.tau[u(k)]) <= 2.7 + 1e-9);

  SECTION("a lateral acceleration the friction cannot give: the forces stay on the pyramid") {
    ref.com_acceleration = {0, 30, 0};  // 3 g sideways with mu 0.5
    wbc.update(in, ref, out);
    REQUIRE(out.status == runtime::control::WbcStatus::kOk);
    check_dynamics(in, out);
    check_cone(in, out, g);
    double fy = 0, fz = 0;
    for (const auto& f : out.force) fy += f[1], fz += f[2];
    CHECK(fy == Approx(g.mu / std::sqrt(2.0) * fz).epsilon(1e-6));  // on its rim
  }
  SECTION("one foot in swing: its force is zero, the others hold") {
    in.stance[3] = false;
    wbc.update(in, ref, out);
    REQUIRE(out.status == runtime::control::WbcStatus::kOk);
    check_dynamics(in, out);
    check_cone(in, out, g);
  }
  SECTION("joints that cannot hold the weight: reported, not thrown, and no torque") {
    wbc.gains().tau_max = 1e-3;
    wbc.update(in, ref, out);
    CHECK(out.status != runtime::control::WbcStatus::kOk);
    for (double t : out.tau) CHECK(t == 0.0);
  }
  SECTION("a non-finite state is refused") {
    in.qd[7] = std::nan("");
    wbc.update(in, ref, out);
    CHECK(out.status == runtime::control::WbcStatus::kNotFinite);
  }
}

TEST_CASE("whole-body controller: the rotation error", "[whole_body]") {
  Plant::Config q{};
  q[6] = 1;
  const double a = 0.3;
  const auto e = Wbc::rotation_error(q, {0, std::sin(a / 2), 0, std::cos(a / 2)});
  CHECK(e[0] == Approx(0).margin(1e-15));
  CHECK(e[1] == Approx(a).epsilon(1e-14));
  CHECK(e[2] == Approx(0).margin(1e-15));
  // From a base turned 90° about z, the reference R_z(90°) R_y(a) is still a about the base's y.
  q[5] = std::sin(std::acos(-1.0) / 4), q[6] = std::cos(std::acos(-1.0) / 4);
  // R_ref = R_z(90°) R_y(a) in world: q_ref = q_z ⊗ q_y.
  const double cz = q[6], sz = q[5], cy = std::cos(a / 2), sy = std::sin(a / 2);
  const auto f = Wbc::rotation_error(q, {-sz * sy, cz * sy, sz * cy, cz * cy});
  CHECK(f[0] == Approx(0).margin(1e-14));
  CHECK(f[1] == Approx(a).epsilon(1e-13));
  CHECK(f[2] == Approx(0).margin(1e-14));
}

TEST_CASE("floating plant: the step with a force callable adds its forces at every stage", "[whole_body][floating]") {
  const Plant::Config q0 = standing();
  Plant::Vec v0{}, tau{}, extra{};
  for (int k = 0; k < kDof; ++k) {
    v0[u(k)] = 0.1 * std::cos(0.7 * k);
    tau[u(k)] = k >= 6 ? 0.2 * std::sin(k) : 0.0;
    extra[u(k)] = 0.3 * std::cos(1.1 * k);  // a constant extra force: the same as adding it to tau
  }
  Plant a, b;
  REQUIRE(a.reset(q0, v0));
  REQUIRE(b.reset(q0, v0));
  Plant::Vec sum = tau;
  for (int k = 0; k < kDof; ++k) sum[u(k)] += extra[u(k)];
  int calls = 0;
  for (int n = 0; n < 10; ++n) {
    REQUIRE(a.step(tau, 1e-3, [&](const Plant::Config&, const Plant::Vec&, Plant::Vec& t) noexcept {
      ++calls;
      for (int k = 0; k < kDof; ++k) t[u(k)] += extra[u(k)];
    }));
    REQUIRE(b.step(sum, 1e-3));
  }
  CHECK(calls == 40);  // four RK4 stages a step
  for (std::size_t i = 0; i < a.q().size(); ++i) CHECK(a.q()[i] == Approx(b.q()[i]).margin(1e-15));
  for (std::size_t i = 0; i < a.qd().size(); ++i) CHECK(a.qd()[i] == Approx(b.qd()[i]).margin(1e-13));
}
