// Kinematic trees written in YAML (issue 16): `parent:` on a joint, explicit `origin:`/`axis:`
// geometry, `frames:` on any link and the tool on a named link. A YAML tree must be the robot the
// same tree written as a URDF is (both loaded, derived and evaluated on the IR: τ, M and every
// frame's pose by name, at random states), a modified-DH tree the robot of its rows written as
// origins, and the loader's errors must say where and what was expected.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <string>

#include "gendyn/model/load.hpp"
#include "support/ir_kernels.hpp"

namespace {

using namespace gendyn;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// A torso turning about z with two arms of two joints (one prismatic) and a hand frame on each.
const char* const kYamlTree = R"(name: yaml_tree
gravity: [0, 0, -9.81]
parameters: {arm: 0.3}
joints:
  - {name: waist, type: revolute, origin: {xyz: [0, 0, 0.5]}, axis: [0, 0, 1]}
  - {name: l_shoulder, type: revolute, parent: torso, origin: {xyz: [0, 0.2, 0.3], rpy: [0.3, 0, 0.1]}, axis: [0, 1, 0]}
  - {name: l_elbow, type: prismatic, origin: {xyz: [arm, 0, 0]}, axis: [1, 0, 0.5]}
  - {name: r_shoulder, type: revolute, parent: torso, origin: {xyz: [0, -0.2, 0.3], rpy: [-0.3, 0.2, 0]}, axis: [0, 1, 0]}
  - {name: r_elbow, type: revolute, parent: r_upper, origin: {xyz: [arm, 0, 0]}, axis: [0, 0, 1]}
links:
  - {name: torso, mass: 5, com: [0, 0, 0.2], inertia: {xx: 0.2, yy: 0.2, zz: 0.1, xy: 0.01}}
  - {name: l_upper, mass: 1.2, com: [0.15, 0, 0], inertia: {xx: 0.002, yy: 0.01, zz: 0.01}}
  - {name: l_fore, mass: 0.8, com: [0.1, 0.01, 0], inertia: {xx: 0.001, yy: 0.005, zz: 0.005, yz: 0.0002}}
  - {name: r_upper, mass: 1.2, com: [0.15, 0, 0], inertia: {xx: 0.002, yy: 0.01, zz: 0.01}}
  - {name: r_fore, mass: 0.7, com: [0.12, 0, 0.01], inertia: {xx: 0.001, yy: 0.004, zz: 0.004}}
tool: {link: r_fore, name: r_tool, xyz: [0.25, 0, 0]}
frames:
  - {name: l_hand, link: l_fore, xyz: [0.2, 0, 0], rpy: [0, 0.5, 0]}
  - {name: head, link: torso, xyz: [0, 0, 0.6]}
)";

// The same robot as a URDF (inertial origins at the COM, the tensors about it).
const char* const kUrdfTree = R"(<robot name="urdf_tree">
  <link name="world"/>
  <link name="torso"><inertial><origin xyz="0 0 0.2"/><mass value="5"/><inertia ixx="0.2" iyy="0.2" izz="0.1" ixy="0.01" ixz="0" iyz="0"/></inertial></link>
  <link name="l_upper"><inertial><origin xyz="0.15 0 0"/><mass value="1.2"/><inertia ixx="0.002" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l_fore"><inertial><origin xyz="0.1 0.01 0"/><mass value="0.8"/><inertia ixx="0.001" iyy="0.005" izz="0.005" ixy="0" ixz="0" iyz="0.0002"/></inertial></link>
  <link name="r_upper"><inertial><origin xyz="0.15 0 0"/><mass value="1.2"/><inertia ixx="0.002" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="r_fore"><inertial><origin xyz="0.12 0 0.01"/><mass value="0.7"/><inertia ixx="0.001" iyy="0.004" izz="0.004" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l_hand"/><link name="head"/><link name="r_tool"/>
  <joint name="waist" type="continuous"><parent link="world"/><child link="torso"/><origin xyz="0 0 0.5"/><axis xyz="0 0 1"/></joint>
  <joint name="l_shoulder" type="continuous"><parent link="torso"/><child link="l_upper"/><origin xyz="0 0.2 0.3" rpy="0.3 0 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="l_elbow" type="prismatic"><parent link="l_upper"/><child link="l_fore"/><origin xyz="0.3 0 0"/><axis xyz="1 0 0.5"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="r_shoulder" type="continuous"><parent link="torso"/><child link="r_upper"/><origin xyz="0 -0.2 0.3" rpy="-0.3 0.2 0"/><axis xyz="0 1 0"/></joint>
  <joint name="r_elbow" type="continuous"><parent link="r_upper"/><child link="r_fore"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="l_hand_joint" type="fixed"><parent link="l_fore"/><child link="l_hand"/><origin xyz="0.2 0 0" rpy="0 0.5 0"/></joint>
  <joint name="head_joint" type="fixed"><parent link="torso"/><child link="head"/><origin xyz="0 0 0.6"/></joint>
  <joint name="r_tool_joint" type="fixed"><parent link="r_fore"/><child link="r_tool"/><origin xyz="0.25 0 0"/></joint>
</robot>)";

// Frame name → 4×4 pose, from the transforms kernel.
std::map<std::string, MatrixXd> poses(const gendyn_test::IrKernels& k, const model::RobotModel& m, const VectorXd& q) {
  std::vector<std::string> names;
  for (const model::Link& l : m.links) names.push_back(l.name);
  names.push_back(m.tool.name);
  for (const model::NamedFrame& f : m.frames) names.push_back(f.name);
  const std::vector<double> T = k.eval(k.T, q);
  REQUIRE(T.size() == 16 * names.size());
  std::map<std::string, MatrixXd> r;
  for (std::size_t f = 0; f < names.size(); ++f)
    r[names[f]] = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(T.data() + 16 * f);
  return r;
}

double rel(const MatrixXd& a, const MatrixXd& b) { return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff()); }

// τ, M and the frames of two models of one robot, with the joints in the same order.
void check_same_robot(const model::RobotModel& a, const model::RobotModel& b, const std::vector<std::string>& frames) {
  REQUIRE(a.dof() == b.dof());
  for (int i = 0; i < a.dof(); ++i) REQUIRE(a.joints[static_cast<std::size_t>(i)].name == b.joints[static_cast<std::size_t>(i)].name);
  const gendyn_test::IrKernels ka(a, {}), kb(b, {});
  std::mt19937_64 rng(0x7a31);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst_tau = 0, worst_M = 0, worst_T = 0;
  for (int s = 0; s < 100; ++s) {
    VectorXd q(a.dof()), qd(a.dof()), qdd(a.dof());
    for (int i = 0; i < a.dof(); ++i) {
      q(i) = 1.5 * u(rng);
      qd(i) = 2 * u(rng);
      qdd(i) = 5 * u(rng);
    }
    worst_tau = std::max(worst_tau, rel(ka.tau_at(q, qd, qdd), kb.tau_at(q, qd, qdd)));
    worst_M = std::max(worst_M, rel(ka.M_at(q), kb.M_at(q)));
    const auto pa = poses(ka, a, q), pb = poses(kb, b, q);
    for (const std::string& f : frames) {
      INFO("frame " << f);
      REQUIRE(pa.count(f));
      REQUIRE(pb.count(f));
      worst_T = std::max(worst_T, rel(pa.at(f), pb.at(f)));
    }
  }
  INFO("tau " << worst_tau << ", M " << worst_M << ", poses " << worst_T);
  CHECK(worst_tau < 1e-12);
  CHECK(worst_M < 1e-12);
  CHECK(worst_T < 1e-12);
}

}  // namespace

TEST_CASE("YAML tree: parent, origin and axis, frames and the tool's link give the robot the URDF gives", "[tree][yaml]") {
  const model::RobotModel y = model::load_model_from_string(kYamlTree, "yaml_tree.yaml");
  REQUIRE(y.is_tree());
  CHECK(y.parent(1) == 0);
  CHECK(y.parent(3) == 0);
  CHECK(y.parent(4) == 3);
  CHECK(y.tool.link == 5);
  CHECK(y.tool.name == "r_tool");
  REQUIRE(y.frames.size() == 2);
  CHECK(y.frames[0].link == 3);
  CHECK(y.frames[1].link == 1);
  model::LoadOptions lo;
  lo.tree = true;
  lo.tip = "r_tool";
  const model::RobotModel u = model::load_urdf_from_string(kUrdfTree, "urdf_tree.urdf", lo);
  check_same_robot(y, u, {"torso", "l_upper", "l_fore", "r_upper", "r_fore", "r_tool", "l_hand", "head"});
}

TEST_CASE("YAML tree: a modified-DH tree is the robot of its rows written as origins", "[tree][yaml]") {
  // Craig's A = Rx(α) Tx(a) Rz(θ) Tz(d) = [Rx(α); (a, −d sin α, d cos α)] · Rz(θ) for a revolute joint.
  // The same links for both.
  const char* const kLinks = R"(links:
  - {name: l1, mass: 3, com: [0, 0, 0.1], inertia: {xx: 0.05, yy: 0.05, zz: 0.02}}
  - {name: l2, mass: 1, com: [0.1, 0, 0], inertia: {xx: 0.001, yy: 0.01, zz: 0.01}}
  - {name: l3, mass: 1.5, com: [0.1, 0.02, 0], inertia: {xx: 0.002, yy: 0.01, zz: 0.01, xz: 0.0005}}
  - {name: l4, mass: 0.5, com: [0.05, 0, 0.01], inertia: {xx: 0.001, yy: 0.002, zz: 0.002}}
)";
  const std::string mdh = R"(name: mdh_tree
convention: mdh
joints:
  - {name: j1, type: revolute, dh: {d: 0.4}}
  - {name: j2, type: revolute, dh: {alpha: 1.2, a: 0.1, d: 0.05}}
  - {name: j3, type: revolute, parent: l1, dh: {alpha: -0.7, a: 0.2, d: -0.1}}
  - {name: j4, type: revolute, parent: l3, dh: {alpha: 0.4, a: 0.25}}
)" + std::string(kLinks);
  auto full = [](double x) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", x);
    return std::string(b);
  };
  auto origin_full = [&](double alpha, double a, double d) {
    return "origin: {xyz: [" + full(a) + ", " + full(-d * std::sin(alpha)) + ", " + full(d * std::cos(alpha)) + "], rpy: [" + full(alpha) +
           ", 0, 0]}, axis: [0, 0, 1]";
  };
  const std::string explicit_form = std::string(R"(name: origin_tree
joints:
  - {name: j1, type: revolute, )") + origin_full(0, 0, 0.4) + R"(}
  - {name: j2, type: revolute, )" + origin_full(1.2, 0.1, 0.05) + R"(}
  - {name: j3, type: revolute, parent: l1, )" + origin_full(-0.7, 0.2, -0.1) + R"(}
  - {name: j4, type: revolute, parent: l3, )" + origin_full(0.4, 0.25, 0) + "}\n" + kLinks;
  const model::RobotModel a = model::load_model_from_string(mdh, "mdh_tree.yaml");
  const model::RobotModel b = model::load_model_from_string(explicit_form, "origin_tree.yaml");
  REQUIRE(a.is_tree());
  check_same_robot(a, b, {"l1", "l2", "l3", "l4"});
}

TEST_CASE("YAML tree: bad parents and frames are errors where they are written", "[tree][yaml][diagnostics]") {
  auto error_of = [](const std::string& yaml) {
    try {
      (void)model::load_model_from_string(yaml, "bad.yaml");
    } catch (const model::ModelError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = "name: bad\nconvention: mdh\njoints:\n  - {name: a, type: revolute}\n";
  const std::string links2 = "links:\n  - {name: la, mass: 1, inertia: {xx: 1, yy: 1, zz: 1}}\n  - {name: lb, mass: 1, inertia: {xx: 1, yy: 1, zz: 1}}\n";
  // An unknown link, at the parent's value, with the links that exist.
  std::string e = error_of(head + "  - {name: b, type: revolute, parent: lx}\n" + links2);
  CHECK(e.find("bad.yaml:5:") != std::string::npos);
  CHECK(e.find("unknown link 'lx' (expected one of: base, la, lb)") != std::string::npos);
  // A parent listed after its child.
  e = error_of(head + "  - {name: b, type: revolute, parent: lb}\n" + links2);
  CHECK(e.find("bad.yaml:5:") != std::string::npos);
  CHECK(e.find("parents first") != std::string::npos);
  // A standard-DH branch.
  e = error_of("name: bad\njoints:\n  - {name: a, type: revolute}\n  - {name: b, type: revolute}\n  - {name: c, type: revolute, parent: la}\n"
               "links:\n  - {name: la, mass: 1, inertia: {xx: 1, yy: 1, zz: 1}}\n  - {name: lb, mass: 1, inertia: {xx: 1, yy: 1, zz: 1}}\n"
               "  - {name: lc, mass: 1, inertia: {xx: 1, yy: 1, zz: 1}}\n");
  CHECK(e.find("bad.yaml:5:") != std::string::npos);
  CHECK(e.find("expected convention: mdh, or origin and axis") != std::string::npos);
  // Both a DH row and an origin; a zero axis.
  e = error_of(head + "  - {name: b, type: revolute, dh: {a: 1}, origin: {xyz: [0, 0, 1]}}\n" + links2);
  CHECK(e.find("expected one of dh or origin/axis") != std::string::npos);
  e = error_of(head + "  - {name: b, type: revolute, axis: [0, 0, 0]}\n" + links2);
  CHECK(e.find("expected a non-zero vector") != std::string::npos);
  // A frame on an unknown link, and one named like a link.
  e = error_of(head + "  - {name: b, type: revolute}\n" + links2 + "frames:\n  - {name: foot, link: lz}\n");
  CHECK(e.find("bad.yaml:10:") != std::string::npos);
  CHECK(e.find("frame 'foot': unknown link 'lz'") != std::string::npos);
  e = error_of(head + "  - {name: b, type: revolute}\n" + links2 + "frames:\n  - {name: la, link: lb}\n");
  CHECK(e.find("duplicate frame name 'la'") != std::string::npos);
}

TEST_CASE("YAML tree: the example of docs/model_format.md loads as the tree it describes", "[tree][yaml][docs]") {
  std::ifstream in(std::string(GENDYN_SOURCE_DIR) + "/docs/model_format.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto section = doc.find("## Trees, explicit geometry and frames");
  REQUIRE(section != std::string::npos);
  const auto begin = doc.find("```yaml\n", section), end = doc.find("```\n", begin + 8);
  REQUIRE(begin != std::string::npos);
  REQUIRE(end != std::string::npos);
  const model::RobotModel m = model::load_model_from_string(doc.substr(begin + 8, end - begin - 8), "model_format.md");
  CHECK(m.is_tree());
  CHECK(m.parent(1) == 0);
  CHECK(m.parent(2) == 0);
  CHECK(m.tool.name == "r_hand");
  CHECK(m.tool.link == 3);
  REQUIRE(m.frames.size() == 1);
  CHECK(m.frames[0].link == 2);
  // Its kernels: M has the structural zero between the arms.
  const gendyn_test::IrKernels k(m, {});
  const Eigen::MatrixXd M = k.M_at(Eigen::Vector3d(0.3, -0.4, 0.8));
  CHECK(M(1, 2) == 0.0);
  CHECK(M(2, 1) == 0.0);
  CHECK(M(0, 1) != 0.0);
}

TEST_CASE("YAML tree: a frame's right angles are exact, as the tool's and a URDF's", "[tree][yaml]") {
  const model::RobotModel m = model::load_model_from_string(
      "name: f\njoints:\n  - {name: a, type: revolute}\nlinks:\n  - {name: la, mass: 1, inertia: {xx: 1, yy: 1, zz: 1}}\n"
      "frames:\n  - {name: side, link: la, rpy: [0, 1.5707963267948966, -3.141592653589793]}\n  - {name: tilt, link: la, rpy: [0.3, 0, 0]}\n",
      "f.yaml");
  REQUIRE(m.frames.size() == 2);
  // Ry(π/2) then Rz(−π): every entry 0 or ±1 exactly.
  for (const auto& row : m.frames[0].rotation)
    for (double v : row) CHECK((v == 0.0 || v == 1.0 || v == -1.0));
  CHECK(m.frames[0].rotation[2][0] == -1.0);
  CHECK(m.frames[1].rotation[1][1] == std::cos(0.3));  // not a right angle: as written
}
