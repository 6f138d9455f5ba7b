// Tests of the numeric reference on its own, against textbook closed forms and against
// identities that do not use the Newton–Euler recursion (energies, virtual work, Lagrange's
// equations by finite differences). Models are built in code so these tests need neither the
// loader nor the shipped YAML files.

#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <random>

#include "gendyn/model/robot_model.hpp"
#include "reference/numeric_rnea.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using gendyn::model::Convention;
using gendyn::model::JointType;
using gendyn::model::Quantity;
using gendyn::model::RobotModel;
namespace ref = gendyn_test::ref;

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81;
constexpr double kExactTol = 1e-12;  // closed forms: only rounding separates the two sides
constexpr double kFdTol = 1e-7;      // central differences with kFdStep
constexpr double kFdStep = 1e-5;

Quantity num(double v) {
  Quantity q;
  q.value = v;  // expr stays null: the reference must read only .value
  return q;
}

std::array<Quantity, 3> num3(double x, double y, double z) { return {num(x), num(y), num(z)}; }

struct JointSpec {
  JointType type = JointType::kRevolute;
  double a = 0, alpha = 0, d = 0, theta = 0, offset = 0;
};

gendyn::model::Joint make_joint(const JointSpec& s) {
  gendyn::model::Joint j;
  j.type = s.type;
  j.dh.a = num(s.a);
  j.dh.alpha = num(s.alpha);
  j.dh.d = num(s.d);
  j.dh.theta = num(s.theta);
  j.dh.offset = num(s.offset);
  return j;
}

// Inertia entries in tensor form [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]].
gendyn::model::Link make_link(double mass, const Vector3d& com, const Matrix3d& inertia,
                              bool about_com = true) {
  gendyn::model::Link l;
  l.mass = num(mass);
  l.com = num3(com.x(), com.y(), com.z());
  l.inertia.xx = num(inertia(0, 0));
  l.inertia.yy = num(inertia(1, 1));
  l.inertia.zz = num(inertia(2, 2));
  l.inertia.xy = num(inertia(0, 1));
  l.inertia.xz = num(inertia(0, 2));
  l.inertia.yz = num(inertia(1, 2));
  l.inertia_about_com = about_com;
  return l;
}

RobotModel empty_model(Convention c, const Vector3d& g) {
  RobotModel m;
  m.name = "hand_built";
  m.convention = c;
  m.gravity = num3(g.x(), g.y(), g.z());
  m.tool.xyz = num3(0, 0, 0);
  m.tool.rpy = num3(0, 0, 0);
  return m;
}

Matrix3d diag3(double x, double y, double z) { return Vector3d(x, y, z).asDiagonal(); }

// Textbook closed-form DH matrices, written out entry by entry (not as products).
Matrix4d dh_closed_form(double a, double alpha, double d, double theta) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha),
               sa = std::sin(alpha);
  Matrix4d t;
  t << ct, -st * ca, st * sa, a * ct,  //
      st, ct * ca, -ct * sa, a * st,   //
      0, sa, ca, d,                    //
      0, 0, 0, 1;
  return t;
}

// Craig (3.6).
Matrix4d mdh_closed_form(double a_prev, double alpha_prev, double d, double theta) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha_prev),
               sa = std::sin(alpha_prev);
  Matrix4d t;
  t << ct, -st, 0, a_prev,             //
      st * ca, ct * ca, -sa, -sa * d,  //
      st * sa, ct * sa, ca, ca * d,    //
      0, 0, 0, 1;
  return t;
}

// URDF rpy, expanded: Rz(y) Ry(p) Rx(r).
Matrix3d rpy_closed_form(double r, double p, double y) {
  const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p),
               cy = std::cos(y), sy = std::sin(y);
  Matrix3d m;
  m << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return m;
}

Vector3d vee(const Matrix3d& s) { return {s(2, 1), s(0, 2), s(1, 0)}; }

// ---- Hand-built arms -------------------------------------------------------------------------

struct Planar2R {
  double m1 = 1.7, m2 = 1.1, l1 = 0.45, l2 = 0.35, lc1 = 0.2, lc2 = 0.15, i1 = 0.031, i2 = 0.017;
};

// Planar 2R in the x-y plane, gravity along -y. `about_com = false` writes the inertia about
// the frame origin instead, which must give the same arm.
RobotModel planar_2r(const Planar2R& p, Convention c, bool about_com = true) {
  RobotModel m = empty_model(c, {0, -kG, 0});
  const auto link = [&](double mass, const Vector3d& com, double izz) {
    Matrix3d ic = diag3(0.3 * izz, 0.8 * izz, izz);
    if (about_com) return make_link(mass, com, ic, true);
    const Matrix3d io =
        ic + mass * (com.squaredNorm() * Matrix3d::Identity() - com * com.transpose());
    return make_link(mass, com, io, false);
  };
  if (c == Convention::kDh) {
    // Frame i at the far end of link i.
    m.joints.push_back(make_joint({JointType::kRevolute, p.l1, 0, 0, 0, 0}));
    m.joints.push_back(make_joint({JointType::kRevolute, p.l2, 0, 0, 0, 0}));
    m.links.push_back(link(p.m1, {p.lc1 - p.l1, 0, 0}, p.i1));
    m.links.push_back(link(p.m2, {p.lc2 - p.l2, 0, 0}, p.i2));
  } else {
    // Frame i on joint axis i; the row of joint 2 holds a_1 = l1; the tool reaches the tip.
    m.joints.push_back(make_joint({JointType::kRevolute, 0, 0, 0, 0, 0}));
    m.joints.push_back(make_joint({JointType::kRevolute, p.l1, 0, 0, 0, 0}));
    m.links.push_back(link(p.m1, {p.lc1, 0, 0}, p.i1));
    m.links.push_back(link(p.m2, {p.lc2, 0, 0}, p.i2));
    m.tool.xyz = num3(p.l2, 0, 0);
  }
  return m;
}

// A general spatial arm: mixed joint types, non-zero twists and offsets, full inertia tensors,
// off-axis COMs, a rotated tool, motors and friction. Built from `seed` so several variants run.
RobotModel general_arm(Convention c, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RobotModel m = empty_model(c, {0.3, -0.5, -kG});
  const JointType types[] = {JointType::kRevolute, JointType::kRevolute, JointType::kPrismatic,
                             JointType::kRevolute, JointType::kRevolute, JointType::kPrismatic};
  for (JointType t : types) {
    JointSpec s;
    s.type = t;
    s.a = 0.3 * u(rng);
    s.alpha = kPi * u(rng);
    s.offset = 0.5 * u(rng);
    if (t == JointType::kRevolute)
      s.d = 0.2 * u(rng);
    else
      s.theta = kPi * u(rng);
    auto j = make_joint(s);
    j.motor.present = true;
    j.motor.gear_ratio = num(20.0 + 30.0 * std::abs(u(rng)));
    j.motor.rotor_inertia = num(1e-5 * (1.0 + u(rng)));
    j.friction.present = true;
    j.friction.has_band = true;
    j.friction.viscous_pos = num(0.2);
    j.friction.viscous_neg = num(0.25);
    j.friction.coulomb_pos = num(0.4);
    j.friction.coulomb_neg = num(-0.35);
    j.friction.band_velocity = num(0.05);
    m.joints.push_back(j);

    // A realisable tensor: principal moments obeying the triangle inequality, rotated.
    const Matrix3d r = (Eigen::AngleAxisd(kPi * u(rng), Vector3d(u(rng), u(rng), 1).normalized()))
                           .toRotationMatrix();
    const Matrix3d ic =
        r * diag3(0.02 + 0.01 * u(rng), 0.03 + 0.01 * u(rng), 0.04 + 0.01 * u(rng)) * r.transpose();
    m.links.push_back(
        make_link(1.5 + u(rng), Vector3d(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)), ic));
  }
  m.tool.xyz = num3(0.05, -0.02, 0.12);
  m.tool.rpy = num3(0.3, -0.7, 1.1);
  return m;
}

VectorXd random_vec(std::mt19937_64& rng, int n, double half) {
  std::uniform_real_distribution<double> u(-half, half);
  VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

}  // namespace

// ---- Closed forms ----------------------------------------------------------------------------

TEST_CASE("reference: pendulum gravity torque, inertia and rotor term", "[reference]") {
  const double m = 2.3, l = 0.6, lc = 0.4, izz = 0.05, gear = 12.0, jm = 2e-4;
  for (Convention c : {Convention::kDh, Convention::kMdh}) {
    RobotModel model = empty_model(c, {0, -kG, 0});
    if (c == Convention::kDh) {
      model.joints.push_back(make_joint({JointType::kRevolute, l, 0, 0, 0, 0}));
      model.links.push_back(make_link(m, {lc - l, 0, 0}, diag3(0.01, 0.02, izz)));
    } else {
      model.joints.push_back(make_joint({JointType::kRevolute, 0, 0, 0, 0, 0}));
      model.links.push_back(make_link(m, {lc, 0, 0}, diag3(0.01, 0.02, izz)));
    }
    model.joints[0].motor.present = true;
    model.joints[0].motor.gear_ratio = num(gear);
    model.joints[0].motor.rotor_inertia = num(jm);
    const ref::RefArm arm(model);
    for (double q : {-2.5, -0.7, 0.0, 0.3, 1.2, 3.0}) {
      const VectorXd qv = VectorXd::Constant(1, q);
      const VectorXd qd = VectorXd::Constant(1, 1.7);
      const double inertia = izz + m * lc * lc + gear * gear * jm;
      CHECK(ref::gravity(arm, qv)(0) == Approx(m * kG * lc * std::cos(q)).epsilon(kExactTol));
      CHECK(ref::mass_matrix(arm, qv)(0, 0) == Approx(inertia).epsilon(kExactTol));
      CHECK(std::abs(ref::coriolis(arm, qv, qd)(0)) < kExactTol);
      const VectorXd qdd = VectorXd::Constant(1, -3.1);
      CHECK(ref::inverse_dynamics(arm, qv, qd, qdd)(0) ==
            Approx(inertia * -3.1 + m * kG * lc * std::cos(q)).epsilon(kExactTol));
      CHECK(ref::kinetic_energy(arm, qv, qd) ==
            Approx(0.5 * inertia * 1.7 * 1.7).epsilon(kExactTol));
    }
  }
}

TEST_CASE("reference: pendulum on a horizontal axis (twisted MDH row)", "[reference]") {
  // alpha_0 = 90deg turns joint axis 1 into -y0, so the link swings in the x-z plane and its
  // COM height is lc sin(q); gravity along -z.
  const double m = 1.4, lc = 0.3;
  RobotModel model = empty_model(Convention::kMdh, {0, 0, -kG});
  model.joints.push_back(make_joint({JointType::kRevolute, 0, kPi / 2, 0.2, 0, 0}));
  model.links.push_back(make_link(m, {lc, 0, 0}, diag3(0.01, 0.01, 0.01)));
  const ref::RefArm arm(model);
  for (double q : {-1.0, 0.0, 0.5, 2.0}) {
    const VectorXd qv = VectorXd::Constant(1, q);
    CHECK(ref::gravity(arm, qv)(0) == Approx(m * kG * lc * std::cos(q)).epsilon(kExactTol));
    CHECK(ref::potential_energy(arm, qv) ==
          Approx(m * kG * lc * std::sin(q)).epsilon(kExactTol).margin(kExactTol));
  }
}

TEST_CASE("reference: vertical prismatic joint", "[reference]") {
  const double m = 3.2;
  RobotModel model = empty_model(Convention::kDh, {0, 0, -kG});
  model.joints.push_back(make_joint({JointType::kPrismatic, 0, 0, 0, 0.4, 0.1}));
  model.links.push_back(make_link(m, {0.01, 0.02, -0.05}, diag3(0.01, 0.02, 0.03)));
  const ref::RefArm arm(model);
  const VectorXd q = VectorXd::Constant(1, 0.25);
  CHECK(ref::gravity(arm, q)(0) == Approx(m * kG).epsilon(kExactTol));
  CHECK(ref::mass_matrix(arm, q)(0, 0) == Approx(m).epsilon(kExactTol));
  const auto t = ref::transforms(arm, q);
  CHECK(t[0](2, 3) == Approx(0.35).epsilon(kExactTol));  // d = q + offset
  // The tool pressing down on its environment with 5 N: the joint must push down with 5 N.
  CHECK(ref::wrench_term(arm, q, {0, 0, -5}, {0, 0, 0})(0) == Approx(-5.0).epsilon(kExactTol));
  // Accelerating the base upwards at 2 m/s^2 costs m * 2 extra.
  CHECK(ref::base_acc_term(arm, q, {0, 0, 2})(0) == Approx(2 * m).epsilon(kExactTol));
}

TEST_CASE("reference: planar 2R closed-form M, V, G in both conventions", "[reference]") {
  const Planar2R p;
  for (Convention c : {Convention::kDh, Convention::kMdh}) {
    for (bool about_com : {true, false}) {
      INFO("convention " << (c == Convention::kDh ? "dh" : "mdh") << ", about_com " << about_com);
      const ref::RefArm arm(planar_2r(p, c, about_com));
      std::mt19937_64 rng(7);
      for (int k = 0; k < 20; ++k) {
        const VectorXd q = random_vec(rng, 2, kPi), qd = random_vec(rng, 2, 2.0);
        const double c2 = std::cos(q(1)), s2 = std::sin(q(1));
        MatrixXd m_exp(2, 2);
        m_exp(0, 0) = p.m1 * p.lc1 * p.lc1 + p.i1 +
                      p.m2 * (p.l1 * p.l1 + p.lc2 * p.lc2 + 2 * p.l1 * p.lc2 * c2) + p.i2;
        m_exp(0, 1) = m_exp(1, 0) = p.m2 * (p.lc2 * p.lc2 + p.l1 * p.lc2 * c2) + p.i2;
        m_exp(1, 1) = p.m2 * p.lc2 * p.lc2 + p.i2;
        const double h = p.m2 * p.l1 * p.lc2 * s2;
        const VectorXd v_exp =
            Eigen::Vector2d(-h * (2 * qd(0) * qd(1) + qd(1) * qd(1)), h * qd(0) * qd(0));
        const double c1 = std::cos(q(0)), c12 = std::cos(q(0) + q(1));
        const VectorXd g_exp =
            Eigen::Vector2d((p.m1 * p.lc1 + p.m2 * p.l1) * kG * c1 + p.m2 * p.lc2 * kG * c12,
                            p.m2 * p.lc2 * kG * c12);
        CHECK(ref::rel_error(ref::mass_matrix(arm, q), m_exp) < kExactTol);
        CHECK(ref::rel_error(ref::coriolis(arm, q, qd), v_exp) < kExactTol);
        CHECK(ref::rel_error(ref::gravity(arm, q), g_exp) < kExactTol);
        // Tip position, the same in both conventions.
        const Vector3d tip = ref::transforms(arm, q).back().topRightCorner<3, 1>();
        const Vector3d tip_exp(p.l1 * c1 + p.l2 * c12,
                               p.l1 * std::sin(q(0)) + p.l2 * std::sin(q(0) + q(1)), 0);
        CHECK(ref::rel_error(tip, tip_exp) < kExactTol);
      }
    }
  }
}

TEST_CASE("reference: planar RP arm (prismatic Coriolis) closed forms", "[reference]") {
  // Joint 1 about z0; joint 2 slides radially along z1 = [cos q1, sin q1, 0] (alpha_1 = -90deg,
  // offset -90deg). Link 2 is a point-like slider at the frame-2 origin with inertia I2 about the
  // vertical (the y axis of frames 1 and 2). Gravity along -y.
  const double m1 = 2.0, m2 = 0.8, i1 = 0.05, i2 = 0.01;
  RobotModel model = empty_model(Convention::kDh, {0, -kG, 0});
  model.joints.push_back(make_joint({JointType::kRevolute, 0, -kPi / 2, 0, 0, -kPi / 2}));
  model.joints.push_back(make_joint({JointType::kPrismatic, 0, 0, 0, 0, 0}));
  model.links.push_back(make_link(m1, {0, 0, 0}, diag3(0.02, i1, 0.03)));
  model.links.push_back(make_link(m2, {0, 0, 0}, diag3(0.004, i2, 0.006)));
  const ref::RefArm arm(model);
  std::mt19937_64 rng(11);
  for (int k = 0; k < 20; ++k) {
    VectorXd q = random_vec(rng, 2, kPi), qd = random_vec(rng, 2, 2.0);
    q(1) = 0.2 + 0.3 * std::abs(q(1));
    MatrixXd m_exp = MatrixXd::Zero(2, 2);
    m_exp(0, 0) = i1 + i2 + m2 * q(1) * q(1);
    m_exp(1, 1) = m2;
    const VectorXd v_exp =
        Eigen::Vector2d(2 * m2 * q(1) * qd(0) * qd(1), -m2 * q(1) * qd(0) * qd(0));
    const VectorXd g_exp =
        Eigen::Vector2d(m2 * kG * q(1) * std::cos(q(0)), m2 * kG * std::sin(q(0)));
    CHECK(ref::rel_error(ref::mass_matrix(arm, q), m_exp) < kExactTol);
    CHECK(ref::rel_error(ref::coriolis(arm, q, qd), v_exp) < kExactTol);
    CHECK(ref::rel_error(ref::gravity(arm, q), g_exp) < kExactTol);
  }
}

TEST_CASE("reference: friction model branches and default slope", "[reference]") {
  RobotModel model = empty_model(Convention::kDh, {0, 0, -kG});
  for (int i = 0; i < 4; ++i) {
    model.joints.push_back(make_joint({JointType::kRevolute, 0.1, 0.2, 0, 0, 0}));
    model.links.push_back(make_link(1, {0, 0, 0}, diag3(0.01, 0.01, 0.01)));
  }
  auto& f0 = model.joints[0].friction;  // band, default slope
  f0.present = f0.has_band = true;
  f0.viscous_pos = num(0.26);
  f0.viscous_neg = num(0.25);
  f0.coulomb_pos = num(0.4);
  f0.coulomb_neg = num(-0.38);
  f0.band_velocity = num(0.09);
  auto& f1 = model.joints[1].friction;  // band with an explicit slope
  f1 = f0;
  f1.band_slope = num(3.0);
  // A written slope has an expression; an unwritten one (null) takes the default.
  auto slope_expr = std::make_shared<gendyn::model::Expr>();
  slope_expr->value = 3.0;
  f1.band_slope.expr = slope_expr;
  auto& f2 = model.joints[2].friction;  // no band
  f2 = f0;
  f2.has_band = false;
  // joint 3: no friction at all
  const ref::RefArm arm(model);
  const double slope0 = (0.26 * 0.09 + 0.4) / 0.09;
  struct Case {
    double v, e0, e1, e2;
  };
  const Case cases[] = {
      {0.5, 0.26 * 0.5 + 0.4, 0.26 * 0.5 + 0.4, 0.26 * 0.5 + 0.4},
      {-0.5, -0.25 * 0.5 - 0.38, -0.25 * 0.5 - 0.38, -0.25 * 0.5 - 0.38},
      {0.05, slope0 * 0.05, 3.0 * 0.05, 0.26 * 0.05 + 0.4},
      {-0.05, -slope0 * 0.05, -3.0 * 0.05, -0.25 * 0.05 - 0.38},
      {0.0, 0.0, 0.0, 0.0},
  };
  for (const Case& c : cases) {
    INFO("qd = " << c.v);
    const VectorXd f = ref::friction(arm, VectorXd::Constant(4, c.v));
    CHECK(f(0) == Approx(c.e0).epsilon(kExactTol));
    CHECK(f(1) == Approx(c.e1).epsilon(kExactTol));
    CHECK(f(2) == Approx(c.e2).epsilon(kExactTol));
    CHECK(f(3) == 0.0);
  }
  // The default slope is continuous at +v_b.
  CHECK(ref::friction(arm, VectorXd::Constant(4, 0.09 + 1e-12))(0) ==
        Approx(ref::friction(arm, VectorXd::Constant(4, 0.09 - 1e-12))(0)).epsilon(1e-9));
}

TEST_CASE("reference: tool transform follows URDF rpy", "[reference]") {
  RobotModel model = empty_model(Convention::kDh, {0, 0, -kG});
  model.joints.push_back(make_joint({JointType::kRevolute, 0, 0, 0, 0, 0}));
  model.links.push_back(make_link(1, {0, 0, 0}, diag3(0.01, 0.01, 0.01)));
  model.tool.xyz = num3(0.1, 0.2, 0.3);
  model.tool.rpy = num3(0.4, -1.1, 2.5);
  const ref::RefArm arm(model);
  const auto t = ref::transforms(arm, VectorXd::Zero(1));
  REQUIRE(t.size() == 2);
  CHECK(ref::rel_error(t[1].topLeftCorner<3, 3>(), rpy_closed_form(0.4, -1.1, 2.5)) < kExactTol);
  CHECK(ref::rel_error(t[1].topRightCorner<3, 1>(), Vector3d(0.1, 0.2, 0.3)) < kExactTol);
  // Pure yaw of 90deg takes x to y.
  CHECK(ref::rel_error(ref::xyz_rpy(Vector3d::Zero(), {0, 0, kPi / 2}).topLeftCorner<3, 1>(),
                       Vector3d(0, 1, 0)) < kExactTol);
}

// ---- Identities on general spatial arms -------------------------------------------------------

TEST_CASE("reference: general arms satisfy energy, virtual-work and Lagrange identities",
          "[reference]") {
  for (Convention c : {Convention::kDh, Convention::kMdh}) {
    for (unsigned seed : {1u, 2u, 3u}) {
      INFO("convention " << (c == Convention::kDh ? "dh" : "mdh") << ", seed " << seed);
      const RobotModel model = general_arm(c, seed);
      const ref::RefArm arm(model);
      const int n = arm.dof;
      ref::StateSampler sampler(arm, 1000 + seed);
      for (int k = 0; k < 25; ++k) {
        const VectorXd q = sampler.q(), qd = sampler.qd(), qdd = sampler.qdd();
        const Vector3d f = sampler.vec3(3), m = sampler.vec3(3), a = sampler.vec3(3);

        // Transforms: cumulative products of the closed-form DH matrices, then the tool.
        const auto t = ref::transforms(arm, q);
        REQUIRE(t.size() == static_cast<std::size_t>(n + 1));
        Matrix4d acc = Matrix4d::Identity();
        for (int i = 0; i < n; ++i) {
          const auto& dh = model.joints[static_cast<std::size_t>(i)].dh;
          const bool pri = model.joints[static_cast<std::size_t>(i)].type == JointType::kPrismatic;
          const double theta = pri ? dh.theta.value : q(i) + dh.offset.value;
          const double d = pri ? q(i) + dh.offset.value : dh.d.value;
          acc =
              acc * (c == Convention::kDh ? dh_closed_form(dh.a.value, dh.alpha.value, d, theta)
                                          : mdh_closed_form(dh.a.value, dh.alpha.value, d, theta));
          CHECK(ref::rel_error(t[static_cast<std::size_t>(i)], acc) < kExactTol);
        }
        Matrix4d tool = Matrix4d::Identity();
        tool.topLeftCorner<3, 3>() = rpy_closed_form(0.3, -0.7, 1.1);
        tool.topRightCorner<3, 1>() = Vector3d(0.05, -0.02, 0.12);
        CHECK(ref::rel_error(t.back(), acc * tool) < kExactTol);

        // Mass matrix: symmetric, positive definite, and 1/2 qd^T M qd = kinetic energy.
        const MatrixXd mm = ref::mass_matrix(arm, q);
        CHECK(ref::rel_error(mm, mm.transpose()) < kExactTol);
        CHECK(Eigen::LLT<MatrixXd>(mm).info() == Eigen::Success);
        CHECK(0.5 * qd.dot(mm * qd) ==
              Approx(ref::kinetic_energy(arm, q, qd)).epsilon(kExactTol * 100));

        // One RNEA pass equals the sum of the pieces.
        const VectorXd tau = ref::inverse_dynamics(arm, q, qd, qdd);
        const VectorXd sum =
            mm * qdd + ref::coriolis(arm, q, qd) + ref::gravity(arm, q) + ref::friction(arm, qd);
        CHECK(ref::rel_error(tau, sum) < kExactTol * 100);

        // G = dP/dq; base-acceleration term = d/dq sum_i m_i a^T p_ci (gravity replaced by -a);
        // wrench term = J^T w by virtual work; V from Lagrange: Mdot qd - d/dq (1/2 qd^T M qd).
        ref::RefArm pseudo = arm;
        pseudo.gravity = -a;
        const Matrix4d tool_pose = t.back();
        const Vector3d f_base = tool_pose.topLeftCorner<3, 3>() * f;
        const Vector3d m_base = tool_pose.topLeftCorner<3, 3>() * m;
        VectorXd g_fd(n), base_fd(n), wrench_fd(n), v_lagrange(n);
        const MatrixXd mdot =
            (ref::mass_matrix(arm, q + kFdStep * qd) - ref::mass_matrix(arm, q - kFdStep * qd)) /
            (2 * kFdStep);
        v_lagrange = mdot * qd;
        for (int i = 0; i < n; ++i) {
          const VectorXd e = VectorXd::Unit(n, i) * kFdStep;
          g_fd(i) = (ref::potential_energy(arm, q + e) - ref::potential_energy(arm, q - e)) /
                    (2 * kFdStep);
          base_fd(i) =
              (ref::potential_energy(pseudo, q + e) - ref::potential_energy(pseudo, q - e)) /
              (2 * kFdStep);
          const Matrix4d tp = ref::transforms(arm, q + e).back(),
                         tm = ref::transforms(arm, q - e).back();
          const Matrix4d dt = (tp - tm) / (2 * kFdStep);
          const Vector3d dp = dt.topRightCorner<3, 1>();
          const Vector3d w =
              vee(dt.topLeftCorner<3, 3>() * tool_pose.topLeftCorner<3, 3>().transpose());
          wrench_fd(i) = f_base.dot(dp) + m_base.dot(w);
          const MatrixXd dm =
              (ref::mass_matrix(arm, q + e) - ref::mass_matrix(arm, q - e)) / (2 * kFdStep);
          v_lagrange(i) -= 0.5 * qd.dot(dm * qd);
        }
        CHECK(ref::rel_error(ref::gravity(arm, q), g_fd) < kFdTol);
        CHECK(ref::rel_error(ref::base_acc_term(arm, q, a), base_fd) < kFdTol);
        CHECK(ref::rel_error(ref::wrench_term(arm, q, f, m), wrench_fd) < kFdTol);
        CHECK(ref::rel_error(ref::coriolis(arm, q, qd), v_lagrange) < kFdTol);
        // F is exactly its three parts.
        CHECK(ref::rel_error(ref::force_term(arm, q, qd, a, f, m),
                             ref::friction(arm, qd) + ref::wrench_term(arm, q, f, m) +
                                 ref::base_acc_term(arm, q, a)) < kExactTol);
        // Base acceleration along -g is gravity.
        CHECK(ref::rel_error(ref::base_acc_term(arm, q, -arm.gravity), ref::gravity(arm, q)) <
              kExactTol);
      }
    }
  }
}

TEST_CASE("reference: inertia about the origin is converted with the parallel-axis theorem",
          "[reference]") {
  for (Convention c : {Convention::kDh, Convention::kMdh}) {
    RobotModel com_model = general_arm(c, 5);
    RobotModel origin_model = com_model;
    for (auto& l : origin_model.links) {
      const Vector3d cm(l.com[0].value, l.com[1].value, l.com[2].value);
      Matrix3d ic;
      ic << l.inertia.xx.value, l.inertia.xy.value, l.inertia.xz.value, l.inertia.xy.value,
          l.inertia.yy.value, l.inertia.yz.value, l.inertia.xz.value, l.inertia.yz.value,
          l.inertia.zz.value;
      const Matrix3d io =
          ic + l.mass.value * (cm.squaredNorm() * Matrix3d::Identity() - cm * cm.transpose());
      l = make_link(l.mass.value, cm, io, false);
    }
    const ref::RefArm a(com_model), b(origin_model);
    ref::StateSampler sampler(a, 99);
    for (int k = 0; k < 10; ++k) {
      const VectorXd q = sampler.q();
      CHECK(ref::rel_error(ref::mass_matrix(b, q), ref::mass_matrix(a, q)) < kExactTol);
    }
  }
}

TEST_CASE("reference: state sampler honours limits and avoids friction edges", "[reference]") {
  RobotModel model = general_arm(Convention::kDh, 4);
  model.joints[0].limits.has_position = true;
  model.joints[0].limits.lower = num(-0.2);
  model.joints[0].limits.upper = num(0.1);
  const ref::RefArm arm(model);
  ref::StateSampler sampler(arm, 3);
  for (int k = 0; k < 500; ++k) {
    const VectorXd q = sampler.q(), qd = sampler.qd();
    CHECK(q(0) >= -0.2);
    CHECK(q(0) <= 0.1);
    CHECK(q(2) >= 0.0);  // prismatic without limits: [0, 0.5]
    CHECK(q(2) <= 0.5);
    for (int i = 0; i < arm.dof; ++i) {
      CHECK(std::abs(qd(i)) <= 2.0);
      CHECK(std::abs(std::abs(qd(i)) - 0.05) >= ref::StateSampler::kEdgeGap);
    }
  }
}
