// What real URDFs carry (tests/urdf/, written for these tests feature by feature): a chain cut
// out of a tree with the rest locked and lumped, mimic joints as coupled coordinates, named frames,
// the tool-frame rule, names that are not identifiers, 11-digit right angles snapped (and the
// same kernels as exact ones), fixed transforms exact at and near ±90° pitch, overrides before
// checks, and the errors. The independent oracles (a KDL tree built from the file, MuJoCo loading
// it) are in tests/oracles/test_urdf_chains.cpp.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "gendyn/driver.hpp"
#include "gendyn/ir/graph.hpp"
#include "gendyn/model/load.hpp"
#include "gendyn/passes/pipeline.hpp"
#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/lower.hpp"
#include "support/ir_kernels.hpp"

using namespace gendyn;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

const std::string kDir = GENDYN_TEST_URDF_DIR;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  std::size_t p = 0;
  int n = 0;
  while ((p = s.find(from, p)) != std::string::npos) {
    s.replace(p, from.size(), to);
    p += to.size();
    ++n;
  }
  REQUIRE(n > 0);
  return s;
}

bool has_note(const model::RobotModel& m, const std::string& fragment) {
  for (const auto& n : m.notes)
    if (n.find(fragment) != std::string::npos) return true;
  return false;
}

using Kernels = gendyn_test::IrKernels;

double rel(const MatrixXd& a, const MatrixXd& b) { return (a - b).norm() / std::max(1.0, b.norm()); }

model::LoadOptions with_tip(const std::string& tip) {
  model::LoadOptions o;
  o.tip = tip;
  return o;
}

model::ModelError error_of(const std::string& text, const model::LoadOptions& o) {
  try {
    model::load_urdf_from_string(text, "t.urdf", o);
  } catch (const model::ModelError& e) {
    return e;
  }
  return model::ModelError("", {}, "");
}

}  // namespace

TEST_CASE("URDF real: a UR5 as ROS writes it (world link, base, flange, tool0, ee_link, 11-digit angles)", "[urdf]") {
  const model::RobotModel m = model::load_urdf(kDir + "/ur5_ros_style.urdf");
  REQUIRE(m.dof() == 6);
  CHECK(m.name == "ur5");
  CHECK(m.tool.name == "tool0");
  CHECK(has_note(m, "tool frame: link 'tool0' (of the links fixed to 'wrist_3_link': also 'ee_link'"));
  CHECK(has_note(m, "taken as exact (largest distance 4.9e-12)"));
  std::set<std::string> frames;
  for (const auto& f : m.frames) frames.insert(f.name);
  CHECK(frames == std::set<std::string>{"world", "base_link", "base", "flange", "ee_link"});
  // Snapped: every joint origin's rotation is a signed permutation, exactly.
  for (const auto& j : m.joints)
    for (const auto& row : j.origin.rotation)
      for (double v : row) CHECK((v == 0.0 || v == 1.0 || v == -1.0));
  for (const auto& row : m.tool.rotation)
    for (double v : row) CHECK((v == 0.0 || v == 1.0 || v == -1.0));

  SECTION("the same final operation counts as the arm written with exact right angles") {
    std::string exact = slurp(kDir + "/ur5_ros_style.urdf");
    exact = replace_all(exact, "1.57079632679", "1.5707963267948966");
    exact = replace_all(exact, "3.14159265359", "3.141592653589793");
    exact = replace_all(exact, "6.28318530718", "6.283185307179586");
    const model::RobotModel e = model::load_urdf_from_string(exact, "exact.urdf");
    CHECK_FALSE(has_note(e, "taken as exact"));  // full-precision doubles need no snapping
    // The same model, number for number ...
    REQUIRE(e.dof() == m.dof());
    for (int i = 0; i < m.dof(); ++i) {
      const auto ui = static_cast<std::size_t>(i);
      CHECK(e.joints[ui].origin.rotation == m.joints[ui].origin.rotation);
      for (int k = 0; k < 3; ++k) CHECK(e.joints[ui].origin.xyz[static_cast<std::size_t>(k)].value == m.joints[ui].origin.xyz[static_cast<std::size_t>(k)].value);
      const auto& a = e.links[ui].inertia;
      const auto& b = m.links[ui].inertia;
      CHECK(std::vector<double>{a.xx.value, a.yy.value, a.zz.value, a.xy.value, a.xz.value, a.yz.value} ==
            std::vector<double>{b.xx.value, b.yy.value, b.zz.value, b.xy.value, b.xz.value, b.yz.value});
    }
    CHECK(e.tool.rotation == m.tool.rotation);
    // ... so the same report, byte for byte, from two runs of the generator (each run's term order
    // is its own: in one process, GiNaC would order the second model's terms differently).
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "gendyn_test_ur5_exact";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "ur5.urdf") << exact;
    auto report = [&](const std::string& urdf, const std::string& out) {
      const std::string cmd = std::string(GENDYN_EXE) + " " + urdf + " --no-write --kernels=jacobian,forward_dynamics --report=json > " +
                              (dir / out).string() + " 2> /dev/null";
      REQUIRE(std::system(cmd.c_str()) == 0);
      return slurp((dir / out).string());
    };
    const std::string written = report(kDir + "/ur5_ros_style.urdf", "a.json"), exact_report = report((dir / "ur5.urdf").string(), "b.json");
    CHECK(written.size() > 100);
    CHECK(written == exact_report);
    std::filesystem::remove_all(dir);
  }
  SECTION("with the file's values kept, the kernels differ from the snapped ones by the angles' distance only") {
    model::LoadOptions keep;
    keep.snap_tolerance = 0;
    const model::RobotModel k = model::load_urdf(kDir + "/ur5_ros_style.urdf", keep);
    CHECK_FALSE(has_note(k, "taken as exact"));
    const Kernels ks(m), kk(k);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-2, 2);
    // Relative to each quantity's size over the sample (near-zero entries at some states
    // would magnify the 4.9e-12 rad shift without meaning).
    double d_tau = 0, d_M = 0, n_tau = 0, n_M = 0;
    for (int t = 0; t < 20; ++t) {
      VectorXd q(6), qd(6), qdd(6);
      for (int i = 0; i < 6; ++i) q(i) = u(rng), qd(i) = u(rng), qdd(i) = u(rng);
      const VectorXd a = kk.tau_at(q, qd, qdd), b = ks.tau_at(q, qd, qdd);
      const MatrixXd A = kk.M_at(q), B = ks.M_at(q);
      d_tau = std::max(d_tau, (a - b).cwiseAbs().maxCoeff());
      n_tau = std::max(n_tau, b.cwiseAbs().maxCoeff());
      d_M = std::max(d_M, (A - B).cwiseAbs().maxCoeff());
      n_M = std::max(n_M, B.cwiseAbs().maxCoeff());
    }
    const double worst = std::max(d_tau / n_tau, d_M / n_M);
    INFO("worst " << worst);
    CHECK(worst > 0);       // the geometry did change ...
    CHECK(worst < 1e-10);   // ... by the 4.9e-12 rad the file is off right angles
  }
}

TEST_CASE("URDF real: fixed transforms are exact at and near 90 degrees pitch", "[urdf]") {
  // hand_tcp: pitch exactly pi/2 (gimbal lock) with roll 0.4 and yaw -0.2; marker: pitch
  // 2.7e-8 rad off -pi/2. Composed through flange_joint, hand_joint (file values kept exactly),
  // the loader's rotation must equal the product of the file's elementary rotations.
  model::LoadOptions keep;
  keep.snap_tolerance = 0;
  keep.tip = "hand_tcp";
  const model::RobotModel m = model::load_urdf(kDir + "/gripper_arm.urdf", keep);
  using M3 = Eigen::Matrix<long double, 3, 3>;
  auto rpy = [](long double r, long double p, long double y) {
    M3 rx, ry, rz;
    rx << 1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r);
    ry << std::cos(p), 0, std::sin(p), 0, 1, 0, -std::sin(p), 0, std::cos(p);
    rz << std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1;
    return M3(rz * ry * rx);
  };
  // link3 -> flange (0, 1.57079632679, 0) -> hand (0, 0, -0.785398163397) -> hand_tcp / marker.
  const M3 hand = rpy(0, 1.57079632679L, 0) * rpy(0, 0, -0.785398163397L);
  const M3 tcp = hand * rpy(0.4L, 1.5707963267948966L, -0.2L);
  const M3 marker = hand * rpy(0.3L, -1.5707963L, 0.1L);
  double e_tcp = 0, e_marker = 0;
  const model::NamedFrame* mk = nullptr;
  for (const auto& f : m.frames)
    if (f.name == "marker") mk = &f;
  REQUIRE(mk != nullptr);
  CHECK(mk->link == 3);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      e_tcp = std::max(e_tcp, static_cast<double>(std::abs(m.tool.rotation[r][c] - tcp(r, c))));
      e_marker = std::max(e_marker, static_cast<double>(std::abs(mk->rotation[r][c] - marker(r, c))));
    }
  CHECK(m.tool.name == "hand_tcp");
  CHECK(e_tcp < 1e-15);
  CHECK(e_marker < 1e-15);
  // And the transforms kernel reproduces them (tool and named frame) at q = 0.
  const Kernels k(m);
  const auto T = k.eval(k.T, VectorXd::Zero(m.dof()));
  const int nf = m.dof();
  auto frame_rot = [&](int f) {
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = T[static_cast<std::size_t>(16 * f + 4 * r + c)];
    return R;
  };
  const Eigen::Matrix3d base_to_link3 = frame_rot(nf - 1);
  Eigen::Matrix3d want_tcp = base_to_link3 * tcp.cast<double>();
  CHECK((frame_rot(nf) - want_tcp).norm() < 1e-15);
}

TEST_CASE("URDF real: the gripper arm: trunk, locks, named frames, names, notes", "[urdf]") {
  const model::RobotModel m = model::load_urdf(kDir + "/gripper_arm.urdf");
  REQUIRE(m.dof() == 3);
  CHECK(m.name == "robot_3dof_gripper_arm");
  CHECK(m.joints[0].name == "base_yaw");
  CHECK(m.joints[1].name == "shoulder");
  CHECK(m.joints[2].name == "elbow_joint");
  CHECK(m.tool.name == "tool0");
  CHECK(has_note(m, "robot name '3dof gripper-arm' is not a C++ identifier; the kernels are named 'robot_3dof_gripper_arm'"));
  CHECK(has_note(m, "the chain follows joint 'shoulder' (the longest branch); 'sensor_pan' locked"));
  CHECK(has_note(m, "joints off the chain locked (their links lumped into the chain): finger_joint1 = 0, finger_joint2 = 0, sensor_pan = 0"));
  CHECK(has_note(m, "joint name 'elbow-joint' is not a C++ identifier; the kernels call it 'elbow_joint'"));
  CHECK(has_note(m, "gripper_arm.urdf:56:37 (1.5708 of joint 'camera_joint', 3.67e-06 rad away)"));
  CHECK(has_note(m, "--snap-angles=1e-05 takes them as exact"));
  std::map<std::string, int> frames;
  for (const auto& f : m.frames) frames[f.name] = f.link;
  CHECK(frames == std::map<std::string, int>{{"base_link", 0}, {"sensor_mount", 1}, {"sensor_optical", 1}, {"camera_link", 2},
                                             {"flange", 3}, {"hand", 3}, {"hand_tcp", 3}, {"marker", 3}, {"left_finger", 3},
                                             {"right_finger", 3}});
  // Lumped: the chain links carry the locked and fixed links' masses.
  CHECK(m.links[0].mass.value == Approx(1.2 + 0.3).epsilon(1e-15));
  CHECK(m.links[1].mass.value == Approx(1.0 + 0.1).epsilon(1e-15));
  CHECK(m.links[2].mass.value == Approx(0.6 + 0.4 + 0.05 + 0.05).epsilon(1e-15));

  SECTION("--name replaces the robot's name before it is checked") {
    model::LoadOptions o;
    o.name = "desk_arm";
    const model::RobotModel n = model::load_urdf(kDir + "/gripper_arm.urdf", o);
    CHECK(n.name == "desk_arm");
    CHECK_FALSE(has_note(n, "robot name"));
  }
  SECTION("locked positions lump exactly: the same dynamics as the locked joints written as fixed ones") {
    model::LoadOptions o;
    o.locks = {{"sensor_pan", 0.4}, {"finger_joint1", 0.02}};
    const model::RobotModel locked = model::load_urdf(kDir + "/gripper_arm.urdf", o);
    CHECK(has_note(locked, "finger_joint1 = 0.02, finger_joint2 = 0.02, sensor_pan = 0.40000000000000002"));
    std::string t = slurp(kDir + "/gripper_arm.urdf");
    t = replace_all(t, R"(<joint name="sensor_pan" type="revolute">
    <parent link="link1"/>
    <child link="sensor_mount"/>
    <origin xyz="0.05 0 0.06" rpy="0 0 0"/>)", R"(<joint name="sensor_pan" type="fixed">
    <parent link="link1"/>
    <child link="sensor_mount"/>
    <origin xyz="0.05 0 0.06" rpy="0 0 0.4"/>)");
    t = replace_all(t, R"(<joint name="finger_joint1" type="prismatic">
    <parent link="hand"/>
    <child link="left_finger"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>)", R"(<joint name="finger_joint1" type="fixed">
    <parent link="hand"/>
    <child link="left_finger"/>
    <origin xyz="0 0.02 0.06" rpy="0 0 0"/>)");
    t = replace_all(t, R"(<joint name="finger_joint2" type="prismatic">
    <parent link="hand"/>
    <child link="right_finger"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>)", R"(<joint name="finger_joint2" type="fixed">
    <parent link="hand"/>
    <child link="right_finger"/>
    <origin xyz="0 -0.02 0.06" rpy="0 0 0"/>)");
    const model::RobotModel fixed = model::load_urdf_from_string(t, "fixed.urdf");
    const Kernels a(locked), b(fixed);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-2, 2);
    for (int s = 0; s < 20; ++s) {
      VectorXd q(3), qd(3), qdd(3);
      for (int i = 0; i < 3; ++i) q(i) = u(rng), qd(i) = u(rng), qdd(i) = u(rng);
      CHECK(rel(a.tau_at(q, qd, qdd), b.tau_at(q, qd, qdd)) < 1e-13);
      CHECK(rel(a.M_at(q), b.M_at(q)) < 1e-13);
    }
  }
  SECTION("a tip in the middle of the chain locks what lies beyond") {
    const model::RobotModel t = model::load_urdf(kDir + "/gripper_arm.urdf", with_tip("link2"));
    REQUIRE(t.dof() == 2);
    CHECK(t.tool.name == "tool");  // the tip is the last link itself
    CHECK(has_note(t, "elbow-joint = 0"));
    CHECK(t.links[1].mass.value == Approx(1.0 + 0.1 + 0.6 + 0.4 + 0.05 + 0.05).epsilon(1e-15));
  }
  SECTION("--root starts the chain further out") {
    model::LoadOptions o = with_tip("tool0");
    o.root = "link1";
    const model::RobotModel r = model::load_urdf(kDir + "/gripper_arm.urdf", o);
    REQUIRE(r.dof() == 2);
    CHECK(r.joints[0].name == "shoulder");
  }
}

TEST_CASE("URDF real: a mimic joint on the chain is a coupled coordinate", "[urdf]") {
  // dip = 0.8 pip + 0.1: the kernels take (mcp, pip) and τ is the generalised force on them,
  // checked against the uncoupled chain (the <mimic> removed) projected by hand.
  const model::RobotModel c = model::load_urdf(kDir + "/mimic_chain.urdf");
  REQUIRE(c.dof() == 3);
  REQUIRE(c.independent_joints() == std::vector<int>{0, 1});
  CHECK(c.joints[2].coupling.master == 1);
  CHECK(c.joints[2].coupling.multiplier == 0.8);
  CHECK(c.joints[2].coupling.offset == 0.1);
  const std::string text = replace_all(slurp(kDir + "/mimic_chain.urdf"), R"(<mimic joint="pip" multiplier="0.8" offset="0.1"/>)", "");
  const model::RobotModel f = model::load_urdf_from_string(text, "free.urdf");
  REQUIRE(f.independent_joints().size() == 3);
  const Kernels kc(c), kf(f);
  MatrixXd G = MatrixXd::Zero(3, 2);  // ∂q_f/∂q
  G(0, 0) = 1;
  G(1, 1) = 1;
  G(2, 1) = 0.8;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int s = 0; s < 50; ++s) {
    VectorXd q(2), qd(2), qdd(2);
    for (int i = 0; i < 2; ++i) q(i) = u(rng), qd(i) = u(rng), qdd(i) = u(rng);
    VectorXd off(3);
    off << 0, 0, 0.1;
    const VectorXd qf = G * q + off, qdf = G * qd, qddf = G * qdd;
    CHECK(rel(kc.tau_at(q, qd, qdd), G.transpose() * kf.tau_at(qf, qdf, qddf)) < 1e-13);
    CHECK(rel(kc.M_at(q), G.transpose() * kf.M_at(qf) * G) < 1e-13);
    // Every frame's pose (three link frames, the tool, the palm) is the uncoupled chain's at q_f.
    const auto Tc = kc.eval(kc.T, q), Tf = kf.eval(kf.T, qf);
    REQUIRE(Tc.size() == Tf.size());
    for (std::size_t i = 0; i < Tc.size(); ++i) CHECK(std::abs(Tc[i] - Tf[i]) < 1e-14);
    // Frame Jacobians: J = J_f G.
    const auto Jc = kc.eval(kc.J, q), Jf = kf.eval(kf.J, qf);
    const std::size_t frames = Tc.size() / 16;
    REQUIRE(Jc.size() == frames * 12);
    for (std::size_t b = 0; b < frames; ++b) {
      const Eigen::Map<const Eigen::Matrix<double, 6, 2, Eigen::RowMajor>> jc(Jc.data() + b * 12);
      const Eigen::Map<const Eigen::Matrix<double, 6, 3, Eigen::RowMajor>> jf(Jf.data() + b * 18);
      CHECK((jc - jf * G).norm() < 1e-14);
    }
  }
}

TEST_CASE("URDF real: a YAML model's overrides reach the URDF before its checks", "[urdf]") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "gendyn_test_urdf_overrides";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // A robot name that is not an identifier and a link that violates the triangle inequality.
  std::string t = slurp(kDir + "/mimic_chain.urdf");
  t = replace_all(t, R"(<robot name="coupled_finger">)", R"(<robot name="2dof finger">)");
  t = replace_all(t, R"(<inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.000005" iyz="0" izz="0.000005"/>)",
                  R"(<inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.000001" iyz="0" izz="0.000005"/>)");
  std::ofstream(dir / "bad.urdf") << t;
  CHECK(has_note(model::load_urdf((dir / "bad.urdf").string()), "the inertia of link 'proximal' violates the triangle inequality"));
  std::ofstream(dir / "fixed.yaml") << "urdf: bad.urdf\nname: finger\nlinks:\n  - name: proximal\n"
                                       "    inertia: {xx: 1e-6, yy: 5e-6, zz: 5e-6, xy: 0, xz: 0, yz: 0, about: com}\n";
  const model::RobotModel m = model::load_model((dir / "fixed.yaml").string());
  CHECK(m.name == "finger");
  CHECK(m.links[0].inertia.yy.value == 5e-6);
  CHECK_FALSE(has_note(m, "robot name"));
  CHECK_FALSE(has_note(m, "triangle inequality"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("URDF real: bad chains get file:line:col", "[urdf][diagnostics]") {
  const std::string t = slurp(kDir + "/gripper_arm.urdf");
  auto pos = [&](const std::string& token) {
    const auto p = t.find(token);
    REQUIRE(p != std::string::npos);
    const int line = 1 + static_cast<int>(std::count(t.begin(), t.begin() + static_cast<long>(p), '\n'));
    const int col = static_cast<int>(p - t.rfind('\n', p));
    return std::pair{line, col};
  };
  const auto robot = pos("<robot");
  auto check = [&](const model::LoadOptions& o, std::pair<int, int> at, const std::string& msg) {
    const model::ModelError e = error_of(t, o);
    CHECK(e.pos().line == at.first);
    CHECK(e.pos().column == at.second);
    CHECK_THAT(e.message(), Catch::Contains(msg));
  };
  check(with_tip("nope"), robot, "URDF: tip link 'nope' is not a link of robot '3dof gripper-arm'");
  model::LoadOptions o = with_tip("tool0");
  o.root = "link3";
  check(o, robot, "no moving joint between root link 'link3'");
  o = with_tip("link1");
  o.root = "link2";
  check(o, robot, "URDF: tip link 'link1' is not below root link 'link2'");
  o = {};
  o.locks = {{"shoulder", 0.1}};
  check(o, robot, "URDF: --lock shoulder: 'shoulder' is a joint of the chain");
  o.locks = {{"nothing", 0.1}};
  check(o, robot, "URDF: --lock nothing: no joint 'nothing'");
  o.locks = {{"camera_joint", 0.1}};
  check(o, pos("<joint name=\"camera_joint\""), "joint 'camera_joint' is fixed");
  // A tip on a finger puts finger_joint1 on the chain; finger_joint2 follows it off the chain.
  check(with_tip("left_finger"), pos("<joint name=\"finger_joint2\""),
        "URDF: joint 'finger_joint2' mimics joint 'finger_joint1' of the chain but is not on it");
}

TEST_CASE("URDF real: the CLI takes --tip, --lock, --snap-angles, --name and --kernels=all,-NAME", "[urdf][cli]") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "gendyn_test_urdf_cli_real";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto run = [&](const std::string& args) {
    const std::string cmd = std::string(GENDYN_EXE) + " " + args + " > " + (dir / "out.txt").string() + " 2> " + (dir / "err.txt").string();
    const int rc = std::system(cmd.c_str());
    REQUIRE(WIFEXITED(rc));
    return std::pair{WEXITSTATUS(rc), slurp((dir / "err.txt").string())};
  };
  const std::string arm = kDir + "/gripper_arm.urdf";
  auto [rc, err] = run(arm + " --no-write --kernels=all,-inverse_kinematics,-regressor --snap-angles=1e-5 --lock sensor_pan=0.2 --name desk");
  CHECK(rc == 0);
  CHECK_THAT(err, Catch::Contains("sensor_pan = 0.20000000000000001"));
  CHECK_THAT(err, Catch::Contains("(1.5708 of joint 'camera_joint', 3.67e-06 rad away)"));  // now snapped
  CHECK_THAT(err, !Catch::Contains("kept as written"));
  // Without IK in the list, no IK note; the kernels file lists no inverse_kinematics.
  std::tie(rc, err) = run(arm + " -o " + (dir / "gen").string() + " --kernels=-inverse_kinematics --name desk");
  CHECK(rc == 0);
  CHECK_THAT(slurp((dir / "gen" / "desk_kinematics.hpp").string()), !Catch::Contains("inverse_kinematics(") && Catch::Contains("frame_jacobians("));
  CHECK_THAT(slurp((dir / "gen" / "desk_model.hpp").string()), Catch::Contains("inline constexpr int tool0 = 3;") &&
                                                                    Catch::Contains("inline constexpr int camera_link ="));
  std::tie(rc, err) = run(arm + " --no-write --lock sensor_pan");
  CHECK(rc == 1);
  CHECK_THAT(err, Catch::Contains("--lock takes JOINT=VALUE"));
  std::tie(rc, err) = run(arm + " --no-write --kernels=all,-nosuch");
  CHECK(rc == 1);
  std::tie(rc, err) = run(std::string(GENDYN_MODELS_DIR) + "/report_rrr.yaml --no-write --tip tool0");
  CHECK(rc == 1);
  std::tie(rc, err) = run(arm + " --no-write --tip nope");
  CHECK(rc == 2);
  CHECK_THAT(err, Catch::Contains("gripper_arm.urdf:8:1: error: URDF: tip link 'nope'"));
  std::filesystem::remove_all(dir);
}
