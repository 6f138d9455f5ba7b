// Floating-base physics (issue 16), on the kernels built in-process (derive, lower, the default
// pipeline, evaluated on the IR): the shipped Solo-12 and the test tree with its arm, loaded with
// --kinematic-tree --base floating. tests/oracles/test_floating_base.cpp compares τ, M, the bias,
// G, forward dynamics, poses and Jacobians with MuJoCo; here the dynamics are checked against
// mechanics that uses none of them but the poses and Jacobians and the model's link data:
//   * the kinetic energy ½ vᵀ M v is Σ ½ m|ċ|² + ½ ωᵀ I ω over every body, base included;
//   * in zero gravity, forward dynamics integrated (RK4, quaternion kinematics) under joint torques
//     alone keeps the world linear and angular momentum Σ m ċ, Σ (I ω + m c × ċ) constant;
//   * under gravity with no torques, T + P stays constant;
//   * M does not depend on the base pose, G on the base position; M is symmetric positive
//     definite, and the structural zeros between branches are exact.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <iostream>
#include <random>

#include "gendyn/model/load.hpp"
#include "support/ir_kernels.hpp"

namespace {

using namespace gendyn;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using Eigen::VectorXd;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

model::RobotModel floating_model(const std::string& file, bool gravity) {
  model::LoadOptions lo;
  lo.tree = true;
  lo.base = "floating";
  model::RobotModel m = model::load_urdf(file, lo);
  if (!gravity)
    for (model::Quantity& g : m.gravity) {
      g.expr = model::make_number(0);
      g.value = 0;
    }
  return m;
}

// Every body (each link, and a floating base) as the model gives it: its frame's index in transforms(),
// mass, centre of mass in its frame, inertia about the centre of mass in its frame's axes.
struct BodyData {
  std::size_t frame;
  double m;
  Vector3d c;
  Matrix3d Ic;
};

std::vector<BodyData> bodies_of(const model::RobotModel& m) {
  auto data = [](const model::Link& l, std::size_t frame) {
    BodyData b{frame, l.mass.value, Vector3d(l.com[0].value, l.com[1].value, l.com[2].value), Matrix3d()};
    const model::Inertia& in = l.inertia;
    b.Ic << in.xx.value, in.xy.value, in.xz.value, in.xy.value, in.yy.value, in.yz.value, in.xz.value, in.yz.value, in.zz.value;
    if (!l.inertia_about_com) b.Ic -= b.m * (b.c.squaredNorm() * Matrix3d::Identity() - b.c * b.c.transpose());
    return b;
  };
  std::vector<BodyData> r;
  for (std::size_t i = 0; i < m.links.size(); ++i) r.push_back(data(m.links[i], i));
  if (!m.floating()) return r;  // a fixed base's body does not move
  std::size_t base = m.links.size() + 1;
  while (m.frames[base - m.links.size() - 1].name != m.base_link.name) ++base;  // the base is a named frame
  r.push_back(data(m.base_link, base));
  return r;
}

// World momentum (linear; angular about the world origin), kinetic and potential energy.
struct Mechanics {
  Vector3d p = Vector3d::Zero(), L = Vector3d::Zero();
  double T = 0, P = 0;
};

Mechanics mechanics(const gendyn_test::IrKernels& k, const std::vector<BodyData>& bodies, const VectorXd& q, const VectorXd& v,
                    const Vector3d& g) {
  const int nv = k.d.dof;
  const std::vector<double> T = k.eval(k.T, q), J = k.eval(k.J, q);
  Mechanics r;
  for (const BodyData& b : bodies) {
    const MatrixXd pose = Eigen::Map<const RowMajor>(T.data() + 16 * b.frame, 4, 4);
    const Matrix3d R = pose.topLeftCorner<3, 3>();
    const Vector3d o = pose.topRightCorner<3, 1>();
    const MatrixXd Jf = Eigen::Map<const RowMajor>(J.data() + 6 * nv * b.frame, 6, nv);
    const Vector3d w = Jf.bottomRows<3>() * v, c = o + R * b.c;
    const Vector3d cd = Jf.topRows<3>() * v + w.cross(c - o);
    const Matrix3d Iw = R * b.Ic * R.transpose();
    r.p += b.m * cd;
    r.L += Iw * w + b.m * c.cross(cd);
    r.T += 0.5 * b.m * cd.squaredNorm() + 0.5 * w.dot(Iw * w);
    r.P -= b.m * g.dot(c);
  }
  return r;
}

// dq/dt: ṗ = R v, quat' = ½ quat ⊗ (ω, 0), the joints' velocities.
VectorXd configuration_rate(const VectorXd& q, const VectorXd& v) {
  VectorXd r(q.size());
  const Quaterniond quat(q(6), q(3), q(4), q(5));
  r.head<3>() = quat.toRotationMatrix() * v.head<3>();
  const Quaterniond dq = quat * Quaterniond(0, v(3), v(4), v(5));
  r.segment<4>(3) << 0.5 * dq.x(), 0.5 * dq.y(), 0.5 * dq.z(), 0.5 * dq.w();
  r.tail(q.size() - 7) = v.tail(v.size() - 6);
  return r;
}

struct Sampler {
  explicit Sampler(std::uint64_t seed) : rng(seed) {}
  std::mt19937_64 rng;
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> u{-1, 1};
  VectorXd q(const gendyn_test::IrKernels& k) {
    VectorXd r(k.d.nq);
    for (Eigen::Index i = 0; i < r.size(); ++i) r(i) = u(rng);
    Quaterniond quat(normal(rng), normal(rng), normal(rng), normal(rng));
    quat.normalize();
    r.segment<4>(3) << quat.x(), quat.y(), quat.z(), quat.w();
    return r;
  }
  VectorXd v(const gendyn_test::IrKernels& k) {
    VectorXd r(k.d.dof);
    for (Eigen::Index i = 0; i < r.size(); ++i) r(i) = u(rng);
    return r;
  }
};

const std::vector<std::string>& files() {
  static const std::vector<std::string> f = {std::string(GENDYN_MODELS_DIR) + "/urdf/solo12.urdf",
                                             std::string(GENDYN_TEST_URDF_DIR) + "/tree_solo_arm.urdf"};
  return f;
}

}  // namespace

TEST_CASE("floating base: kinetic energy, structure and pose invariance of M", "[floating][physics]") {
  for (const std::string& file : files()) {
    DYNAMIC_SECTION(file) {
      const model::RobotModel m = floating_model(file, true);
      const gendyn_test::IrKernels k(m);
      const std::vector<BodyData> bodies = bodies_of(m);
      const Vector3d g(0, 0, -9.81);
      Sampler s(16);
      double worst_T = 0, worst_pose = 0, worst_G = 0;
      for (int trial = 0; trial < 50; ++trial) {
        const VectorXd q = s.q(k), v = s.v(k);
        const MatrixXd M = k.M_at(q);
        CHECK((M - M.transpose()).cwiseAbs().maxCoeff() == 0.0);
        CHECK(Eigen::LLT<MatrixXd>(M).info() == Eigen::Success);
        const Mechanics mech = mechanics(k, bodies, q, v, g);
        worst_T = std::max(worst_T, std::abs(0.5 * v.dot(M * v) - mech.T) / mech.T);
        // Another base pose: the same M; G the same for another base position.
        VectorXd q2 = s.q(k);
        q2.tail(q.size() - 7) = q.tail(q.size() - 7);
        worst_pose = std::max(worst_pose, (k.M_at(q2) - M).cwiseAbs().maxCoeff() / M.cwiseAbs().maxCoeff());
        q2.segment<4>(3) = q.segment<4>(3);
        const std::vector<double> G1 = k.eval(k.G, q), G2 = k.eval(k.G, q2);
        for (std::size_t i = 0; i < G1.size(); ++i) worst_G = std::max(worst_G, std::abs(G1[i] - G2[i]));
        // Gravity's force on the base: the whole robot's weight, in base axes.
        double mass = 0;
        for (const BodyData& b : bodies) mass += b.m;
        const Quaterniond quat(q(6), q(3), q(4), q(5));
        const Vector3d weight = -mass * (quat.toRotationMatrix().transpose() * g);
        CHECK((Eigen::Map<const Vector3d>(G1.data()) - weight).norm() < 1e-12 * mass * 9.81);
        // Joints on different branches: exact zeros.
        const std::vector<int> ind = m.independent_joints();
        for (std::size_t a = 0; a < ind.size(); ++a)
          for (std::size_t b = 0; b < ind.size(); ++b) {
            auto below = [&](int x, int y) {
              for (int j = y; j >= 0; j = m.parent(static_cast<std::size_t>(j)))
                if (j == x) return true;
              return false;
            };
            const bool related = below(ind[a], ind[b]) || below(ind[b], ind[a]);
            if (!related) CHECK(M(static_cast<Eigen::Index>(a + 6), static_cast<Eigen::Index>(b + 6)) == 0.0);
          }
      }
      std::cout << "floating " << m.name << ": kinetic energy " << worst_T << ", M over base poses " << worst_pose << ", G over base positions "
                << worst_G << "\n";
      CHECK(worst_T < 1e-12);
      CHECK(worst_pose < 1e-14);
      CHECK(worst_G < 1e-12);
    }
  }
}

TEST_CASE("floating base: momentum conserved in zero gravity, energy under gravity", "[floating][physics]") {
  for (const std::string& file : files()) {
    for (const bool gravity : {false, true}) {
      DYNAMIC_SECTION(file << (gravity ? " under gravity" : " in zero gravity")) {
        const model::RobotModel m = floating_model(file, gravity);
        const gendyn_test::IrKernels k(m);
        const std::vector<BodyData> bodies = bodies_of(m);
        const Vector3d g(0, 0, gravity ? -9.81 : 0);
        const int nv = k.d.dof;
        Sampler s(17);
        VectorXd q = s.q(k), v = 0.5 * s.v(k);
        // Joint torques that move the limbs (zero under gravity: a passive robot), none on the base.
        auto torque = [&](double t) {
          VectorXd tau = VectorXd::Zero(nv);
          if (!gravity)
            for (int i = 6; i < nv; ++i) tau(i) = 0.05 * std::sin(3.0 * t + i);
          return tau;
        };
        auto accel = [&](const VectorXd& qq, const VectorXd& vv, double t) {
          const std::vector<double> a = k.eval(k.fd, qq, vv, torque(t));
          return VectorXd(Eigen::Map<const VectorXd>(a.data(), nv));
        };
        const Mechanics start = mechanics(k, bodies, q, v, g);
        const double dt = 5e-4;
        double worst_p = 0, worst_L = 0, worst_E = 0, t = 0;
        // Power in: joint torques do work, so the energy check is for the passive robot only.
        for (int step = 0; step < 400; ++step, t += dt) {
          const VectorXd k1q = configuration_rate(q, v), k1v = accel(q, v, t);
          const VectorXd q2 = q + 0.5 * dt * k1q, v2 = v + 0.5 * dt * k1v;
          const VectorXd k2q = configuration_rate(q2, v2), k2v = accel(q2, v2, t + 0.5 * dt);
          const VectorXd q3 = q + 0.5 * dt * k2q, v3 = v + 0.5 * dt * k2v;
          const VectorXd k3q = configuration_rate(q3, v3), k3v = accel(q3, v3, t + 0.5 * dt);
          const VectorXd q4 = q + dt * k3q, v4 = v + dt * k3v;
          const VectorXd k4q = configuration_rate(q4, v4), k4v = accel(q4, v4, t + dt);
          q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
          v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
          q.segment<4>(3).normalize();
          const Mechanics now = mechanics(k, bodies, q, v, g);
          const double scale = std::max(1.0, start.p.norm() + start.L.norm());
          if (!gravity) {
            worst_p = std::max(worst_p, (now.p - start.p).norm() / scale);
            worst_L = std::max(worst_L, (now.L - start.L).norm() / scale);
          } else {
            worst_E = std::max(worst_E, std::abs(now.T + now.P - start.T - start.P) / std::max(1.0, start.T + std::abs(start.P)));
          }
        }
        std::cout << "floating " << m.name << (gravity ? " under gravity" : " in zero gravity") << ": linear momentum " << worst_p
                  << ", angular momentum " << worst_L << ", energy " << worst_E << "\n";
        CHECK(worst_p < 1e-10);
        CHECK(worst_L < 1e-10);
        CHECK(worst_E < 1e-9);
      }
    }
  }
}

TEST_CASE("floating base: centroidal momentum is the bodies' momentum, and its rate the weight", "[floating][physics][centroidal]") {
  for (const std::string& file : files()) {
    DYNAMIC_SECTION(file) {
      const model::RobotModel m = floating_model(file, true);
      const gendyn_test::IrKernels k(m, {"frame_jacobians", "forward_dynamics", "center_of_mass", "centroidal_momentum"});
      const std::vector<BodyData> bodies = bodies_of(m);
      const Vector3d g(0, 0, -9.81);
      const int nv = k.d.dof;
      double mass = 0;
      for (const BodyData& b : bodies) mass += b.m;
      Sampler s(18);
      double worst_h = 0, worst_rate = 0, worst_com = 0;
      for (int trial = 0; trial < 50; ++trial) {
        const VectorXd q = s.q(k), v = s.v(k);
        const std::vector<double> com = k.eval(k.com, q), cm = k.eval(k.centroidal, q, v);
        const MatrixXd A = Eigen::Map<const RowMajor>(cm.data(), 6, nv);
        const Eigen::Map<const Eigen::Matrix<double, 6, 1>> Adqd(cm.data() + 6 * nv);
        // The bodies' momentum (mechanics()): p, and L about the world origin moved to the centre of mass.
        const Mechanics mech = mechanics(k, bodies, q, v, g);
        const Vector3d c = Eigen::Map<const Vector3d>(com.data());
        Eigen::Matrix<double, 6, 1> h;
        h << mech.p, mech.L - c.cross(mech.p);
        worst_h = std::max(worst_h, (A * v - h).cwiseAbs().maxCoeff() / std::max(1.0, h.cwiseAbs().maxCoeff()));
        worst_com = std::max(worst_com, (Eigen::Map<const RowMajor>(com.data() + 3, 3, nv) * v - mech.p / mass).norm());
        // A free-flying robot under joint torques: the only external wrench is its weight, through the centre of mass.
        VectorXd tau = VectorXd::Zero(nv);
        for (int i = 6; i < nv; ++i) tau(i) = s.u(s.rng);
        const std::vector<double> a = k.eval(k.fd, q, v, tau);
        Eigen::Matrix<double, 6, 1> rate = A * Eigen::Map<const VectorXd>(a.data(), nv) + Adqd, weight;
        weight << mass * g, Vector3d::Zero();
        worst_rate = std::max(worst_rate, (rate - weight).cwiseAbs().maxCoeff() / (mass * 9.81));
      }
      std::cout << "floating " << m.name << ": centroidal momentum " << worst_h << ", com velocity " << worst_com << ", momentum rate "
                << worst_rate << "\n";
      CHECK(worst_h < 1e-12);
      CHECK(worst_com < 1e-12);
      CHECK(worst_rate < 1e-11);
    }
  }
}

TEST_CASE("fixed base: centroidal momentum and centre of mass are the links'", "[physics][centroidal]") {
  for (const bool tree : {true, false}) {
    DYNAMIC_SECTION((tree ? "tree_solo_arm" : "ur5_ros_style")) {
      model::LoadOptions lo;
      lo.tree = tree;
      const model::RobotModel m =
          model::load_urdf(std::string(GENDYN_TEST_URDF_DIR) + (tree ? "/tree_solo_arm.urdf" : "/ur5_ros_style.urdf"), lo);
      const gendyn_test::IrKernels k(m, {"frame_jacobians", "center_of_mass", "centroidal_momentum"});
      const std::vector<BodyData> bodies = bodies_of(m);  // the links: a fixed base's body does not move
      const int nv = k.d.dof;
      double mass = 0;
      Vector3d first = Vector3d::Zero();
      Sampler s(19);
      double worst = 0;
      for (int trial = 0; trial < 50; ++trial) {
        VectorXd q(k.d.nq), v = s.v(k);
        for (Eigen::Index i = 0; i < q.size(); ++i) q(i) = 0.01 * s.u(s.rng);
        const std::vector<double> com = k.eval(k.com, q), cm = k.eval(k.centroidal, q, v), T = k.eval(k.T, q);
        const Mechanics mech = mechanics(k, bodies, q, v, Vector3d::Zero());
        mass = 0;
        first.setZero();
        for (const BodyData& b : bodies) {
          const MatrixXd pose = Eigen::Map<const RowMajor>(T.data() + 16 * b.frame, 4, 4);
          mass += b.m;
          first += b.m * (pose.topRightCorner<3, 1>() + pose.topLeftCorner<3, 3>() * b.c);
        }
        const Vector3d c = Eigen::Map<const Vector3d>(com.data());
        Eigen::Matrix<double, 6, 1> h;
        h << mech.p, mech.L - c.cross(mech.p);
        worst = std::max({worst, (c - first / mass).norm(), (Eigen::Map<const RowMajor>(cm.data(), 6, nv) * v - h).cwiseAbs().maxCoeff()});
      }
      std::cout << "fixed " << m.name << ": centre of mass and centroidal momentum " << worst << "\n";
      CHECK(worst < 1e-13);
    }
  }
}

TEST_CASE("floating base: loading from a URDF and a YAML on it, and its errors", "[floating][urdf]") {
  const std::string dir = GENDYN_TEST_URDF_DIR;
  // The YAML's base: and tree:, and a link override that reaches the base's inertia.
  const std::string yaml =
      "name: solo_arm_free\nurdf: tree_solo_arm.urdf\ntree: true\nbase: floating\n"
      "links:\n  - {name: base_link, mass: 2.5, com: [0.01, 0, 0], inertia: {xx: 0.01, yy: 0.02, zz: 0.025, xy: 0, xz: 0, yz: 0, about: com}}\n";
  const model::RobotModel m = model::load_model_from_string(yaml, dir + "/solo_arm_free.yaml");
  CHECK(m.floating());
  CHECK(m.nv() == 6 + 9);
  CHECK(m.nq() == m.nv() + 1);
  CHECK(m.base_link.name == "base_link");
  CHECK(m.base_link.mass.value == 2.5);
  CHECK(m.base_link.com[0].value == 0.01);
  // As the URDF has it: the base link with the IMU fixed to it (massless), the URDF's numbers.
  model::LoadOptions lo;
  lo.tree = true;
  lo.base = "floating";
  const model::RobotModel u = model::load_urdf(dir + "/tree_solo_arm.urdf", lo);
  CHECK(u.base_link.mass.value == 1.16115091);
  CHECK(u.base_link.inertia.yy.value == 0.01938108);
  // A serial chain floats as well; base: fixed is the default.
  model::LoadOptions chain;
  chain.base = "floating";
  chain.root = "base_link";
  CHECK(model::load_urdf(dir + "/ur5_ros_style.urdf", chain).nq() == 13);
  chain.base = "fixed";
  CHECK_FALSE(model::load_urdf(dir + "/ur5_ros_style.urdf", chain).floating());

  auto error_of = [&](const std::string& text, const std::string& name) {
    try {
      (void)model::load_model_from_string(text, dir + "/" + name);
    } catch (const model::ModelError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(error_of("name: x\nurdf: tree_solo_arm.urdf\nbase: wobbly\n", "bad.yaml"),
             Catch::Contains("bad.yaml:3:7: error: base: expected fixed, floating or planar (got 'wobbly')"));
  // A floating base needs its inertia: here its root link (with nothing fixed to it) has none.
  const std::string arm = R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="link1"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="link1"/><axis xyz="0 0 1"/></joint>
</robot>
)";
  model::LoadOptions free;
  free.base = "floating";
  try {
    (void)model::load_urdf_from_string(arm, "arm.urdf", free);
    FAIL("a massless floating base was accepted");
  } catch (const model::ModelError& e) {
    CHECK(e.pos().line == 3);
    CHECK_THAT(e.message(), Catch::Contains("URDF: link 'base' (the floating base) has no <inertial>"));
  }
  free.base = "fixed";
  CHECK(model::load_urdf_from_string(arm, "arm.urdf", free).dof() == 1);
}

// --symbolic inertial on a floating base: the base body's ten parameters (m_0, mx_0 .. Izz_0, in
// the base frame about its origin) are runtime inputs beside the links'. At their defaults the
// kernels are the numeric model's; a heavier base (first moments held) weighs more on the base's
// force rows by exactly Δm g and changes nothing else of G.
TEST_CASE("floating base: --symbolic inertial makes the base's inertia parameters too", "[floating][symbolic]") {
  const model::RobotModel m = model::load_model(std::string(GENDYN_MODELS_DIR) + "/solo12.yaml");
  sym::DeriveOptions so;
  so.symbolic_inertial = true;
  const gendyn_test::IrKernels ks(m, {}, so), kn(m, {});
  std::map<std::string, double> params(ks.d.params.begin(), ks.d.params.end());
  for (const char* p : {"m_0", "mx_0", "my_0", "mz_0", "Ixx_0", "Ixy_0", "Ixz_0", "Iyy_0", "Iyz_0", "Izz_0"}) REQUIRE(params.count(p));
  CHECK(params.at("m_0") == m.base_link.mass.value);
  std::mt19937_64 rng(0x5b0);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int s = 0; s < 50; ++s) {
    VectorXd q(ks.d.nq), v(ks.d.dof), a(ks.d.dof);
    for (int i = 0; i < ks.d.nq; ++i) q(i) = u(rng);
    q.segment<4>(3) = Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().coeffs();
    for (int i = 0; i < ks.d.dof; ++i) v(i) = 2 * u(rng), a(i) = 5 * u(rng);
    worst = std::max(worst, (ks.tau_at(q, v, a) - kn.tau_at(q, v, a)).cwiseAbs().maxCoeff());
    worst = std::max(worst, (ks.M_at(q) - kn.M_at(q)).cwiseAbs().maxCoeff());
  }
  INFO("worst difference at the defaults " << worst);
  CHECK(worst < 1e-12);
  // Level base: gravity's force on it is (0, 0, m g) in its axes.
  VectorXd q = VectorXd::Zero(ks.d.nq);
  q(6) = 1;
  for (int i = 7; i < ks.d.nq; ++i) q(i) = 0.3 * u(rng);
  auto G_with = [&](double dm) {
    std::map<std::string, double> p = params;
    p["m_0"] += dm;
    const std::vector<double> g = ir::evaluate(ks.G, [&](const ir::Input& in) {
      if (in.kind == ir::InputKind::kQ) return q(in.index);
      if (in.kind == ir::InputKind::kParam) return p.at(in.name);
      return 0.0;
    });
    return VectorXd(Eigen::Map<const VectorXd>(g.data(), ks.d.dof));
  };
  const VectorXd dG = G_with(0.5) - G_with(0);
  VectorXd expect = VectorXd::Zero(ks.d.dof);
  expect(2) = 0.5 * 9.81;
  INFO("dG " << dG.transpose());
  CHECK((dG - expect).cwiseAbs().maxCoeff() < 1e-12);
}
