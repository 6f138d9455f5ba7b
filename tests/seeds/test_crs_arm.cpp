// Seed 003 — CRS robot arm of the inverse-dynamics lab report
// (/work/shared/seeds/003_63856eeee1d4cd91.txt): the generated kernels of models/crs_arm.yaml and
// models/crs_arm_heavy.yaml against the report's dynamics of joints 2 and 3 and its friction
// compensation.
//
// The report writes the dynamics in motor angles th_m = (th1m, th2m, th3m):
//   D(th) = [p1, -p3 sin(th3m - th2m); -p3 sin(th3m - th2m), p2]
//   C(th, thd) thd = [-p3 cos(th3m - th2m) thd3m^2; p3 cos(th3m - th2m) thd2m^2]
//   G(th) = [-p4 g sin th2m; -p5 g cos th3m]
// (signs of G as in the lab code's control law; the printed formula lost them). Its code maps motor
// angles to DH angles by  DH1 = th1m,  DH2 = th2m - pi/2,  DH3 = th3m - th2m + pi/2, and the
// model's DH angle is q + offset, so  q = S th_m + c  with the constant
//   S = [1 0 0; 0 1 0; 0 -1 1],   c = (0, -pi/2, pi/2) - offset.
// For constant S, Lagrange's equations transform as  M_m = S^T M S,  V_m = S^T V(q, S thd_m),
// G_m = S^T G. The report has no model of joint 1 (it is run with a PD + J1 feed-forward), so the
// comparison is on joints 2 and 3 with thd1m = 0.
//
// Friction: the lab's fric_comp (above +min_vel: vis_pos w + cmb_pos; below -min_vel:
// vis_neg w + cmb_neg; in between slope w), per joint, on that joint's velocity.
//
// p1..p5, g, the DH offsets and the friction coefficients are read from the YAML models; none is
// repeated here. The only constants below are the lab code's kinematic relations.

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <sstream>
#include <string>

#include "crs_arm.hpp"
#include "crs_arm_heavy.hpp"
#include "gendyn/model/load.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kN = 3;
constexpr double kTol = 1e-10;  // relative to max(1, |expected|); the kernels are closed forms
constexpr int kStates = 60;

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  // row-major

bool close(double a, double b, double tol = kTol) {
  return std::abs(a - b) <= tol * std::max(1.0, std::abs(b));
}

// The kernels of one generated model.
struct Kernels {
  const char* yaml;
  int dof;
  int frames;
  void (*transforms)(const double*, double*) noexcept;
  void (*dynamics)(const double*, const double*, const double*, const double*, const double*,
                   double*, double*, double*, double*) noexcept;
  void (*inverse_dynamics)(const double*, const double*, const double*, double*) noexcept;
  void (*mass_matrix)(const double*, double*) noexcept;
  void (*gravity)(const double*, double*) noexcept;
};

const Kernels kNormal{GENDYN_MODELS_DIR "/crs_arm.yaml", crs_arm::kDof, crs_arm::kFrames,
                      crs_arm::transforms, crs_arm::dynamics, crs_arm::inverse_dynamics,
                      crs_arm::mass_matrix, crs_arm::gravity};
const Kernels kHeavy{GENDYN_MODELS_DIR "/crs_arm_heavy.yaml", crs_arm_heavy::kDof,
                     crs_arm_heavy::kFrames, crs_arm_heavy::transforms, crs_arm_heavy::dynamics,
                     crs_arm_heavy::inverse_dynamics, crs_arm_heavy::mass_matrix,
                     crs_arm_heavy::gravity};

// One joint's coefficients of the lab's fric_comp.
struct LabFriction {
  double min_vel, vis_pos, cmb_pos, vis_neg, cmb_neg, slope;
};

// The report's parameters of one configuration, and the model's coordinate offsets.
struct Lab {
  double p1, p2, p3, p4, p5, g;
  Vec3 c;  // q = S th_m + c
  std::array<LabFriction, kN> friction;
};

double param(const gendyn::model::RobotModel& model, const char* name) {
  const auto* p = model.find_parameter(name);
  INFO("parameter " << name);
  REQUIRE(p != nullptr);
  return p->value;
}

Lab load_lab(const Kernels& k) {
  const auto model = gendyn::model::load_model(k.yaml);
  REQUIRE(model.dof() == kN);
  REQUIRE(k.dof == kN);
  REQUIRE(k.frames == kN + 1);
  Lab lab{};
  lab.p1 = param(model, "p1");
  lab.p2 = param(model, "p2");
  lab.p3 = param(model, "p3");
  lab.p4 = param(model, "p4");
  lab.p5 = param(model, "p5");
  // The report's g multiplies p4 and p5; the model's gravity must point straight down.
  REQUIRE(model.gravity[0].value == 0.0);
  REQUIRE(model.gravity[1].value == 0.0);
  REQUIRE(model.gravity[2].value < 0.0);
  lab.g = -model.gravity[2].value;
  // Lab DH angles: (th1m, th2m - pi/2, th3m - th2m + pi/2); model DH angle = q + offset.
  const Vec3 lab_const{0.0, -kPi / 2, kPi / 2};
  for (int i = 0; i < kN; ++i) {
    const auto& j = model.joints[static_cast<std::size_t>(i)];
    REQUIRE(j.type == gendyn::model::JointType::kRevolute);
    lab.c[static_cast<std::size_t>(i)] = lab_const[static_cast<std::size_t>(i)] - j.dh.offset.value;
    const auto& f = j.friction;
    INFO("joint " << i + 1);
    REQUIRE(f.present);
    REQUIRE(f.has_band);  // the lab model always has the band, with its own slope
    lab.friction[static_cast<std::size_t>(i)] =
        LabFriction{f.band_velocity.value, f.viscous_pos.value, f.coulomb_pos.value,
                    f.viscous_neg.value,   f.coulomb_neg.value, f.band_slope.value};
  }
  return lab;
}

// The lab code's fric_comp.
double fric_comp(double omega, const LabFriction& f) {
  if (omega > f.min_vel) return f.vis_pos * omega + f.cmb_pos;
  if (omega < -f.min_vel) return f.vis_neg * omega + f.cmb_neg;
  return f.slope * omega;
}

// q = S th + c (c = 0 for velocities and accelerations).
Vec3 to_joint(const Vec3& th, const Vec3& c) {
  return {th[0] + c[0], th[1] + c[1], th[2] - th[1] + c[2]};
}
// S^T v: generalized forces in joint coordinates -> motor coordinates.
Vec3 to_motor_force(const Vec3& v) { return {v[0], v[1] - v[2], v[2]}; }
// S^T M S.
Mat3 to_motor_mass(const Mat3& m) {
  const double s[9] = {1, 0, 0, 0, 1, 0, 0, -1, 1};
  Mat3 ms{}, out{};
  for (int r = 0; r < 3; ++r)
    for (int cc = 0; cc < 3; ++cc)
      for (int k = 0; k < 3; ++k) ms[3 * r + cc] += m[3 * r + k] * s[3 * k + cc];
  for (int r = 0; r < 3; ++r)
    for (int cc = 0; cc < 3; ++cc)
      for (int k = 0; k < 3; ++k) out[3 * r + cc] += s[3 * k + r] * ms[3 * k + cc];
  return out;
}

// The report's D, C thd, G for motor state (th, thd); index 0/1 = joint 2/3.
struct LabDyn {
  double D[2][2];
  double Cqd[2];
  double G[2];
};
LabDyn lab_dynamics(const Lab& p, const Vec3& th, const Vec3& thd) {
  const double t2 = th[1], t3 = th[2], w2 = thd[1], w3 = thd[2];
  LabDyn d{};
  d.D[0][0] = p.p1;
  d.D[0][1] = d.D[1][0] = -p.p3 * std::sin(t3 - t2);
  d.D[1][1] = p.p2;
  d.Cqd[0] = -p.p3 * std::cos(t3 - t2) * w3 * w3;
  d.Cqd[1] = p.p3 * std::cos(t3 - t2) * w2 * w2;
  d.G[0] = -p.p4 * p.g * std::sin(t2);
  d.G[1] = -p.p5 * p.g * std::cos(t3);
  return d;
}

struct Out {
  Mat3 M{};
  Vec3 V{}, G{}, F{};
};
Out run_dynamics(const Kernels& k, const Vec3& q, const Vec3& qd) {
  const double zero[6] = {0, 0, 0, 0, 0, 0};
  Out o;
  k.dynamics(q.data(), qd.data(), zero, zero, zero, o.M.data(), o.V.data(), o.G.data(),
             o.F.data());
  return o;
}

std::string state(const Vec3& th, const Vec3& thd) {
  std::ostringstream s;
  s.precision(17);
  s << "th_m = (" << th[0] << ", " << th[1] << ", " << th[2] << "), thd_m = (" << thd[0] << ", "
    << thd[1] << ", " << thd[2] << ")";
  return s.str();
}

void check_lab_dynamics(const Kernels& k) {
  const Lab lab = load_lab(k);
  std::mt19937_64 rng(20240603);
  std::uniform_real_distribution<double> ang(-kPi, kPi), vel(-3.0, 3.0);
  for (int n = 0; n < kStates; ++n) {
    const Vec3 th{ang(rng), ang(rng), ang(rng)};
    const Vec3 thd{0.0, vel(rng), vel(rng)};
    INFO(state(th, thd));
    const Vec3 q = to_joint(th, lab.c);
    const Vec3 qd = to_joint(thd, Vec3{0, 0, 0});
    const Out o = run_dynamics(k, q, qd);
    const Mat3 Mm = to_motor_mass(o.M);
    const Vec3 Vm = to_motor_force(o.V);
    const Vec3 Gm = to_motor_force(o.G);
    const LabDyn d = lab_dynamics(lab, th, thd);
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 2; ++c) {
        INFO("D(" << r + 2 << "," << c + 2 << ")");
        CHECK(close(Mm[3 * (r + 1) + (c + 1)], d.D[r][c]));
      }
      INFO("row " << r + 2);
      CHECK(close(Vm[static_cast<std::size_t>(r + 1)], d.Cqd[r]));
      CHECK(close(Gm[static_cast<std::size_t>(r + 1)], d.G[r]));
    }
    // Axis 1 is vertical: no gravity load on joint 1.
    CHECK(close(o.G[0], 0.0));
    // The stand-alone kernels agree with dynamics().
    Mat3 M2{};
    Vec3 G2{};
    k.mass_matrix(q.data(), M2.data());
    k.gravity(q.data(), G2.data());
    for (int i = 0; i < 9; ++i) CHECK(close(M2[static_cast<std::size_t>(i)],
                                            o.M[static_cast<std::size_t>(i)]));
    for (int i = 0; i < 3; ++i) CHECK(close(G2[static_cast<std::size_t>(i)],
                                            o.G[static_cast<std::size_t>(i)]));
  }
}

// The lab's inner-loop law tau_m = D a + C thd + G (+ friction): inverse_dynamics minus the
// friction part of dynamics(), mapped to motor torques, equals it for th_dd = a.
void check_computed_torque(const Kernels& k) {
  const Lab lab = load_lab(k);
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> ang(-kPi, kPi), vel(-3.0, 3.0), acc(-20.0, 20.0);
  for (int n = 0; n < kStates; ++n) {
    const Vec3 th{ang(rng), ang(rng), ang(rng)};
    const Vec3 thd{0.0, vel(rng), vel(rng)};
    const Vec3 thdd{0.0, acc(rng), acc(rng)};
    INFO(state(th, thd) << ", thdd_m = (0, " << thdd[1] << ", " << thdd[2] << ")");
    const Vec3 q = to_joint(th, lab.c);
    const Vec3 qd = to_joint(thd, Vec3{0, 0, 0});
    const Vec3 qdd = to_joint(thdd, Vec3{0, 0, 0});
    Vec3 tau{};
    k.inverse_dynamics(q.data(), qd.data(), qdd.data(), tau.data());
    const Out o = run_dynamics(k, q, qd);
    const Vec3 rigid{tau[0] - o.F[0], tau[1] - o.F[1], tau[2] - o.F[2]};
    const Vec3 tm = to_motor_force(rigid);
    const LabDyn d = lab_dynamics(lab, th, thd);
    for (int r = 0; r < 2; ++r) {
      const double expected =
          d.D[r][0] * thdd[1] + d.D[r][1] * thdd[2] + d.Cqd[r] + d.G[r];
      INFO("motor " << r + 2);
      CHECK(close(tm[static_cast<std::size_t>(r + 1)], expected));
    }
  }
}

// dynamics() with zero base acceleration and zero tool wrench: F is the lab's fric_comp of each
// joint's own velocity.
void check_friction(const Kernels& k) {
  const Lab lab = load_lab(k);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ang(-kPi, kPi), vel(-2.0, 2.0);

  SECTION("both sides of each threshold, inside the band, and far out") {
    // Multiples of each joint's own min_vel.
    const double factors[] = {-40.0, -3.0,     -1.000001, -0.999999, -0.5,     -1e-3, 0.0,
                              1e-3,  0.5,      0.999999,  1.000001,  3.0,      40.0};
    for (double f : factors) {
      const Vec3 q{ang(rng), ang(rng), ang(rng)};
      Vec3 qd{};
      for (int i = 0; i < kN; ++i)
        qd[static_cast<std::size_t>(i)] = f * lab.friction[static_cast<std::size_t>(i)].min_vel;
      const Out o = run_dynamics(k, q, qd);
      for (int i = 0; i < kN; ++i) {
        const auto ii = static_cast<std::size_t>(i);
        INFO("joint " << i + 1 << ", qd = " << qd[ii] << " (" << f << " min_vel)");
        CHECK(close(o.F[ii], fric_comp(qd[ii], lab.friction[ii])));
      }
    }
  }

  SECTION("just across each threshold the branch changes (the lab model is discontinuous)") {
    for (int i = 0; i < kN; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      const LabFriction& f = lab.friction[ii];
      for (double sign : {1.0, -1.0}) {
        const double eps = 1e-9;
        Vec3 qd_in{}, qd_out{};
        qd_in[ii] = sign * f.min_vel * (1.0 - eps);
        qd_out[ii] = sign * f.min_vel * (1.0 + eps);
        const Vec3 q{ang(rng), ang(rng), ang(rng)};
        const Out in = run_dynamics(k, q, qd_in);
        const Out out = run_dynamics(k, q, qd_out);
        INFO("joint " << i + 1 << ", sign " << sign);
        CHECK(close(in.F[ii], f.slope * qd_in[ii]));
        CHECK(close(out.F[ii], sign > 0 ? f.vis_pos * qd_out[ii] + f.cmb_pos
                                        : f.vis_neg * qd_out[ii] + f.cmb_neg));
      }
    }
  }

  SECTION("exactly at +-min_vel the band applies (strict comparisons in fric_comp)") {
    for (int i = 0; i < kN; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      for (double sign : {1.0, -1.0}) {
        Vec3 qd{};
        qd[ii] = sign * lab.friction[ii].min_vel;
        const Out o = run_dynamics(k, Vec3{0.1, 0.2, 0.3}, qd);
        INFO("joint " << i + 1 << ", qd = " << qd[ii]);
        CHECK(close(o.F[ii], lab.friction[ii].slope * qd[ii]));
      }
    }
  }

  SECTION("random states") {
    for (int n = 0; n < kStates; ++n) {
      const Vec3 q{ang(rng), ang(rng), ang(rng)};
      const Vec3 qd{vel(rng), vel(rng), vel(rng)};
      const Out o = run_dynamics(k, q, qd);
      for (int i = 0; i < kN; ++i) {
        const auto ii = static_cast<std::size_t>(i);
        INFO("joint " << i + 1 << ", qd = " << qd[ii]);
        CHECK(close(o.F[ii], fric_comp(qd[ii], lab.friction[ii])));
      }
    }
  }
}

// The lab code's forward kinematics (mm, DH angles):
//   x = 508 cos DH1 cos(DH2 + DH3/2) cos(DH3/2),  y = 508 sin DH1 (...),
//   z = -254 (-1 + sin DH2 + sin(DH2 + DH3)).
void check_lab_fk(const Kernels& k) {
  const Lab lab = load_lab(k);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  for (int n = 0; n < kStates; ++n) {
    const Vec3 th{ang(rng), ang(rng), ang(rng)};
    INFO(state(th, Vec3{0, 0, 0}));
    const Vec3 q = to_joint(th, lab.c);
    std::array<double, 16 * (kN + 1)> T{};
    k.transforms(q.data(), T.data());
    const double d1 = th[0], d2 = th[1] - kPi / 2, d3 = th[2] - th[1] + kPi / 2;
    const double r = 508.0 * std::cos(d2 + d3 / 2) * std::cos(d3 / 2);
    const double expected[3] = {r * std::cos(d1), r * std::sin(d1),
                                -254.0 * (-1.0 + std::sin(d2) + std::sin(d2 + d3))};
    const double* tool = T.data() + 16 * kN;
    for (int i = 0; i < 3; ++i) {
      INFO("coordinate " << i);
      CHECK(std::abs(1000.0 * tool[4 * i + 3] - expected[i]) < 1e-9);
    }
    // The tool's rotation is orthonormal with det +1 (sanity of the transform list).
    double det = tool[0] * (tool[5] * tool[10] - tool[6] * tool[9]) -
                 tool[1] * (tool[4] * tool[10] - tool[6] * tool[8]) +
                 tool[2] * (tool[4] * tool[9] - tool[5] * tool[8]);
    CHECK(close(det, 1.0));
  }
}

}  // namespace

TEST_CASE("crs_arm: forward kinematics is the lab's", "[seed][crs_arm]") {
  check_lab_fk(kNormal);
}

TEST_CASE("crs_arm_heavy: forward kinematics is the lab's", "[seed][crs_arm]") {
  check_lab_fk(kHeavy);
}

TEST_CASE("crs_arm: M, V, G in motor angles are the report's D, C, G (p1..p5)",
          "[seed][crs_arm]") {
  check_lab_dynamics(kNormal);
}

TEST_CASE("crs_arm_heavy: M, V, G in motor angles are the report's D, C, G (heavy p1..p5)",
          "[seed][crs_arm]") {
  check_lab_dynamics(kHeavy);
}

TEST_CASE("crs_arm: inverse dynamics is the lab's computed-torque law", "[seed][crs_arm]") {
  check_computed_torque(kNormal);
}

TEST_CASE("crs_arm_heavy: inverse dynamics is the lab's computed-torque law", "[seed][crs_arm]") {
  check_computed_torque(kHeavy);
}

TEST_CASE("crs_arm: friction is the lab's fric_comp", "[seed][crs_arm][friction]") {
  check_friction(kNormal);
}

TEST_CASE("crs_arm_heavy: friction is the lab's fric_comp", "[seed][crs_arm][friction]") {
  check_friction(kHeavy);
}

TEST_CASE("crs_arm: the heavy end-effector only changes link 3 and p", "[seed][crs_arm]") {
  const auto normal = gendyn::model::load_model(kNormal.yaml);
  const auto heavy = gendyn::model::load_model(kHeavy.yaml);
  // Heavier at the tip: more inertia and more gravity load on both joints.
  for (const char* p : {"p1", "p2", "p3", "p4", "p5"}) {
    INFO(p);
    CHECK(param(heavy, p) > param(normal, p));
  }
  REQUIRE(normal.dof() == heavy.dof());
  for (std::size_t i = 0; i < normal.joints.size(); ++i) {
    INFO("joint " << i + 1);
    CHECK(normal.joints[i].dh.a.value == heavy.joints[i].dh.a.value);
    CHECK(normal.joints[i].dh.alpha.value == heavy.joints[i].dh.alpha.value);
    CHECK(normal.joints[i].dh.d.value == heavy.joints[i].dh.d.value);
    CHECK(normal.joints[i].dh.offset.value == heavy.joints[i].dh.offset.value);
  }
  CHECK(heavy.links[2].mass.value > normal.links[2].mass.value);
}
