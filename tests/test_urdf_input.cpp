// URDF input (gendyn::model::load_urdf): every shipped model exported with to_urdf and read back
// must give the same dynamics — the generated IR kernels evaluated in-process, and the numeric
// reference on the URDF-loaded model — as the YAML model; models/ur3.urdf must agree with
// models/ur3.yaml; bad URDF gets file:line:col diagnostics.
//
// Not in URDF, hence compared without: friction, rotor inertia; gravity is URDF's default
// [0, 0, -9.81], so the YAML side is evaluated with that gravity too.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "gendyn/export/export.hpp"
#include "gendyn/model/load.hpp"
#include "gendyn/passes/pipeline.hpp"
#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/lower.hpp"
#include "reference/numeric_rnea.hpp"
#include "support/kernel_table.hpp"

using namespace gendyn;
namespace ref = gendyn_test::ref;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

constexpr int kStates = 100;
constexpr double kTol = 1e-9;

struct Kernels {
  sym::Derivation d;
  ir::Kernel tau, M, G, T;
};

Kernels kernels_of(const model::RobotModel& m, bool regroup) {
  sym::DeriveOptions opt;
  opt.regroup = regroup;
  Kernels k{sym::derive(m, opt), {}, {}, {}, {}};
  auto pipeline = passes::parse_pipeline(passes::kDefaultPipeline);
  sym::KernelSet ks = sym::lower(k.d);
  k.tau = passes::run_pipeline(ks.inverse_dynamics, pipeline);
  k.M = passes::run_pipeline(ks.mass_matrix, pipeline);
  k.G = passes::run_pipeline(ks.gravity, pipeline);
  k.T = passes::run_pipeline(ks.transforms, pipeline);
  return k;
}

std::vector<double> eval(const Kernels& k, const ir::Kernel& kernel, const VectorXd& q, const VectorXd& qd,
                         const VectorXd& qdd) {
  std::map<std::string, double> params(k.d.params.begin(), k.d.params.end());
  return ir::evaluate(kernel, [&](const ir::Input& in) {
    auto i = static_cast<Eigen::Index>(in.index);
    switch (in.kind) {
      case ir::InputKind::kQ: return q(i);
      case ir::InputKind::kQd: return qd(i);
      case ir::InputKind::kQdd: return qdd(i);
      case ir::InputKind::kParam: return params.at(in.name);
      default: return 0.0;
    }
  });
}

VectorXd vec(const std::vector<double>& v) { return Eigen::Map<const VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())); }

// The YAML model's rigid-body reference, with URDF's default gravity.
struct YamlRef {
  explicit YamlRef(const model::RobotModel& m) : arm(m) { arm.gravity = Eigen::Vector3d(0, 0, -9.81); }
  VectorXd tau(const VectorXd& q, const VectorXd& qd, const VectorXd& qdd) const {
    return ref::rnea(arm, q, qd, qdd, -arm.gravity, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  }
  MatrixXd M(const VectorXd& q) const {
    MatrixXd m = ref::mass_matrix(arm, q);
    for (int i = 0; i < arm.dof; ++i) m(i, i) -= arm.joints[static_cast<std::size_t>(i)].rotor_inertia_reflected;
    return m;
  }
  VectorXd G(const VectorXd& q) const { return ref::gravity(arm, q); }
  ref::RefArm arm;
};

struct Worst {
  double tau = 0, M = 0, G = 0, tool = 0, ref_tau = 0, ref_M = 0, ref_G = 0;
};

// Compares the URDF-loaded model `u` with the YAML-loaded `y` at kStates random states.
Worst compare(const model::RobotModel& y, const model::RobotModel& u, bool regroup, std::uint64_t seed) {
  const int n = y.dof();
  const YamlRef yr(y);
  const ref::RefArm ua(u);
  const Kernels k = kernels_of(u, regroup);
  ref::StateSampler s(yr.arm, seed);
  Worst w;
  for (int t = 0; t < kStates; ++t) {
    const VectorXd q = s.q(), qd = s.qd(), qdd = s.qdd();
    const VectorXd tau = yr.tau(q, qd, qdd), G = yr.G(q);
    const MatrixXd M = yr.M(q);
    w.tau = std::max(w.tau, ref::rel_error(vec(eval(k, k.tau, q, qd, qdd)), tau));
    w.M = std::max(w.M, ref::rel_error(ref::from_row_major(eval(k, k.M, q, qd, qdd).data(), n, n), M));
    w.G = std::max(w.G, ref::rel_error(vec(eval(k, k.G, q, qd, qdd)), G));
    const auto T = eval(k, k.T, q, qd, qdd);
    const auto frames = ref::transforms_from_buffer(T.data(), n + 1);
    w.tool = std::max(w.tool, ref::rel_error(frames.back(), ref::transforms(yr.arm, q).back()));
    // The reference on the URDF-loaded model.
    w.ref_tau = std::max(w.ref_tau, ref::rel_error(ref::rnea(ua, q, qd, qdd, -ua.gravity, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), tau));
    w.ref_M = std::max(w.ref_M, ref::rel_error(ref::mass_matrix(ua, q), M));
    w.ref_G = std::max(w.ref_G, ref::rel_error(ref::gravity(ua, q), G));
  }
  return w;
}

void check(const Worst& w) {
  CHECK(w.tau <= kTol);
  CHECK(w.M <= kTol);
  CHECK(w.G <= kTol);
  CHECK(w.tool <= kTol);
  CHECK(w.ref_tau <= kTol);
  CHECK(w.ref_M <= kTol);
  CHECK(w.ref_G <= kTol);
}

// The ModelError of loading `xml`, or an empty message.
model::ModelError error_of(const std::string& xml) {
  try {
    model::load_urdf_from_string(xml, "bad.urdf");
  } catch (const model::ModelError& e) {
    return e;
  }
  return model::ModelError("", {}, "");
}

const char* kLink = R"(  <link name="l1">
    <inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
)";

}  // namespace

TEST_CASE("URDF input: every shipped model's URDF export reads back to the same dynamics", "[urdf]") {
  std::uint64_t seed = 101;
  for (const auto& t : gendyn_test::all_models()) {
    DYNAMIC_SECTION("model " << t.name) {
      const model::RobotModel y = model::load_model(t.yaml_path);
      const std::string xml = exporter::to_urdf(y);
      const model::RobotModel u = model::load_urdf_from_string(xml, t.name + ".urdf");
      REQUIRE(u.dof() == y.dof());
      CHECK(u.name == y.name);
      for (int i = 0; i < y.dof(); ++i) {
        const auto ui = static_cast<std::size_t>(i);
        CHECK(u.joints[ui].name == y.joints[ui].name);
        CHECK(u.joints[ui].type == y.joints[ui].type);
        CHECK(u.joints[ui].geometry == model::JointGeometry::kOrigin);
        CHECK(u.joints[ui].limits.has_position == y.joints[ui].limits.has_position);
        if (y.joints[ui].limits.has_position) {
          CHECK(u.joints[ui].limits.lower.value == y.joints[ui].limits.lower.value);
          CHECK(u.joints[ui].limits.upper.value == y.joints[ui].limits.upper.value);
        }
        CHECK(u.links[ui].name == y.links[ui].name);
        CHECK(u.links[ui].mass.value == y.links[ui].mass.value);
        CHECK_FALSE(u.joints[ui].friction.present);
      }
      for (bool regroup : {false, true}) {
        INFO("regroup " << regroup);
        const Worst w = compare(y, u, regroup, seed);
        INFO("worst tau " << w.tau << ", M " << w.M << ", G " << w.G << ", tool " << w.tool << ", reference tau "
                          << w.ref_tau << ", M " << w.ref_M << ", G " << w.ref_G);
        check(w);
      }
      ++seed;
    }
  }
}

TEST_CASE("URDF input: models/ur3.urdf agrees with models/ur3.yaml", "[urdf]") {
  const model::RobotModel y = model::load_model(std::string(GENDYN_MODELS_DIR) + "/ur3.yaml");
  const model::RobotModel u = model::load_model(std::string(GENDYN_MODELS_DIR) + "/ur3.urdf");  // dispatch on .urdf
  REQUIRE(u.dof() == 6);
  CHECK(u.name == "ur3");
  for (std::size_t i = 0; i < 6; ++i) {
    CHECK(u.joints[i].name == y.joints[i].name);
    CHECK(u.joints[i].limits.has_velocity);
    CHECK(u.joints[i].limits.velocity.value == Approx(y.joints[i].limits.velocity.value).epsilon(1e-15));
    CHECK(u.joints[i].limits.effort.value == y.joints[i].limits.effort.value);
    CHECK(u.joints[i].limits.upper.value == Approx(y.joints[i].limits.upper.value).epsilon(1e-15));
  }
  CHECK(u.tool.xyz[2].value == 0.0819);  // tool0: DH frame 6
  for (bool regroup : {false, true}) {
    INFO("regroup " << regroup);
    const Worst w = compare(y, u, regroup, 7);
    INFO("worst tau " << w.tau << ", M " << w.M << ", G " << w.G << ", tool " << w.tool);
    check(w);
  }
}

TEST_CASE("URDF input: general axes, fixed joints merged, limits and dynamics", "[urdf]") {
  // A 2-DOF chain with a non-coordinate axis, a prismatic joint along -y, a fixed link between
  // them carrying mass and a fixed tool; against the same chain with the fixed mass written into
  // the parent link by hand.
  const std::string head = R"(<robot name="arm">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.7"/>
    <axis xyz="1 2 2"/>
    <limit lower="-1" upper="2" effort="10" velocity="3"/>
    <dynamics damping="0.5" friction="0.25"/>
  </joint>
)";
  const std::string tail = R"(  <joint name="j2" type="prismatic">
    <parent link="l1b"/><child link="l2"/>
    <origin xyz="0 0 0.4" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.5" effort="100" velocity="1"/>
  </joint>
  <link name="l2">
    <inertial><origin xyz="0.05 0 0.1" rpy="0.1 0.2 0.3"/><mass value="2"/><inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.03" iyz="0" izz="0.04"/></inertial>
  </link>
  <joint name="tool_joint" type="fixed"><parent link="l2"/><child link="tool"/><origin xyz="0 0 0.1" rpy="0 0 1.5707963267948966"/></joint>
  <link name="tool"/>
</robot>
)";
  const std::string merged = head + R"(  <link name="l1">
    <inertial><origin xyz="0.1 0 0" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="fix" type="fixed"><parent link="l1"/><child link="l1b"/><origin xyz="0 0.2 0" rpy="0 0 0.5"/></joint>
  <link name="l1b">
    <inertial><origin xyz="0 0.1 0" rpy="0 0 0"/><mass value="3"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.07"/></inertial>
  </link>
)" + tail;
  const model::RobotModel u = model::load_urdf_from_string(merged, "arm.urdf");
  REQUIRE(u.dof() == 2);
  CHECK(u.joints[0].type == model::JointType::kRevolute);
  CHECK(u.joints[1].type == model::JointType::kPrismatic);
  CHECK(u.links[0].name == "l1");
  CHECK(u.links[0].mass.value == 4.0);
  CHECK(u.joints[0].limits.has_position);
  CHECK(u.joints[0].limits.lower.value == -1.0);
  CHECK(u.joints[0].limits.effort.value == 10.0);
  CHECK(u.joints[0].friction.present);
  CHECK(u.joints[0].friction.viscous_pos.value == 0.5);
  CHECK(u.joints[0].friction.viscous_neg.value == 0.5);
  CHECK(u.joints[0].friction.coulomb_pos.value == 0.25);
  CHECK(u.joints[0].friction.coulomb_neg.value == -0.25);
  CHECK(u.joints[0].origin.axis[0] == Approx(1.0 / 3));
  CHECK(u.joints[1].origin.axis[1] == -1.0);

  // The merged body by hand: l1b's mass at its COM in l1's frame (0.2 + 0.1 rotated by 0.5 rad).
  const double c5 = std::cos(0.5), s5 = std::sin(0.5);
  const Eigen::Vector3d c1(0.1, 0, 0), c2(0 - 0.1 * s5, 0.2 + 0.1 * c5, 0);
  const Eigen::Vector3d c = (1.0 * c1 + 3.0 * c2) / 4.0;
  Eigen::Matrix3d R5;
  R5 << c5, -s5, 0, s5, c5, 0, 0, 0, 1;
  const Eigen::Matrix3d I2 = R5 * Eigen::Vector3d(0.05, 0.06, 0.07).asDiagonal() * R5.transpose();
  auto pa = [](double m, const Eigen::Vector3d& d) { return m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()); };
  const Eigen::Matrix3d I = 0.1 * Eigen::Matrix3d::Identity() + pa(1, c1 - c) + I2 + pa(3, c2 - c);
  for (int k = 0; k < 3; ++k) CHECK(u.links[0].com[static_cast<std::size_t>(k)].value == Approx(c[k]).margin(1e-15));
  CHECK(u.links[0].inertia.xx.value == Approx(I(0, 0)).epsilon(1e-13));
  CHECK(u.links[0].inertia.xy.value == Approx(I(0, 1)).epsilon(1e-13));
  CHECK(u.links[0].inertia.yy.value == Approx(I(1, 1)).epsilon(1e-13));
  CHECK(u.links[0].inertia.zz.value == Approx(I(2, 2)).epsilon(1e-13));

  // The kernels against the numeric reference on this model: frames, tau with friction, M, G.
  const ref::RefArm arm(u);
  for (bool regroup : {false, true}) {
    const Kernels k = kernels_of(u, regroup);
    ref::StateSampler s(arm, 3);
    double worst = 0;
    for (int t = 0; t < kStates; ++t) {
      const VectorXd q = s.q(), qd = s.qd(), qdd = s.qdd();
      worst = std::max(worst, ref::rel_error(vec(eval(k, k.tau, q, qd, qdd)), ref::inverse_dynamics(arm, q, qd, qdd)));
      worst = std::max(worst, ref::rel_error(ref::from_row_major(eval(k, k.M, q, qd, qdd).data(), 2, 2), ref::mass_matrix(arm, q)));
      worst = std::max(worst, ref::rel_error(vec(eval(k, k.G, q, qd, qdd)), ref::gravity(arm, q)));
      const auto T = eval(k, k.T, q, qd, qdd);
      const auto frames = ref::transforms_from_buffer(T.data(), 3);
      const auto want = ref::transforms(arm, q);
      for (int f = 0; f < 3; ++f) worst = std::max(worst, ref::rel_error(frames[static_cast<std::size_t>(f)], want[static_cast<std::size_t>(f)]));
    }
    INFO("regroup " << regroup << ", worst " << worst);
    CHECK(worst <= kTol);
  }

  // Frames are the URDF ones, independent of the reference: link 1 at q = 0 is the j1 origin,
  // a rotation about the axis moves points off the axis but not on it.
  {
    const Kernels k = kernels_of(u, false);
    VectorXd q(2);
    q << 0.8, 0.2;
    const auto T = eval(k, k.T, q, VectorXd::Zero(2), VectorXd::Zero(2));
    const auto frames = ref::transforms_from_buffer(T.data(), 3);
    const Eigen::Matrix4d o = ref::xyz_rpy(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0.3, -0.2, 0.7));
    const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 2) / 3.0;
    Eigen::Matrix4d motion = Eigen::Matrix4d::Identity();
    motion.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.8, axis).toRotationMatrix();
    CHECK(ref::rel_error(frames[0], o * motion) <= 1e-12);
  }

  // The tool: l2's frame, then the fixed tool joint.
  CHECK(u.tool.xyz[2].value == 0.1);
  CHECK(u.tool.rpy[2].value == Approx(1.5707963267948966).epsilon(1e-15));
}

TEST_CASE("URDF input: bad files give file:line:col and no model", "[urdf][diagnostics]") {
  SECTION("malformed XML: mismatched closing tag") {
    const auto e = error_of("<robot name=\"r\">\n  <link name=\"a\">\n  </joint>\n</robot>\n");
    CHECK(e.file() == "bad.urdf");
    CHECK(e.pos().line == 3);
    CHECK(e.pos().column == 3);
    CHECK_THAT(e.what(), Catch::Contains("bad.urdf:3:3: error:") && Catch::Contains("</joint>"));
  }
  SECTION("malformed XML: unquoted attribute, unclosed element") {
    auto e = error_of("<robot name=\"r\">\n  <link name=a/>\n</robot>\n");
    CHECK(e.pos().line == 2);
    CHECK(e.pos().column == 14);
    e = error_of("<robot name=\"r\">\n  <link name=\"a\">\n");
    CHECK(e.pos().line == 2);
    CHECK(e.pos().column == 3);
    CHECK_THAT(e.message(), Catch::Contains("never closed"));
  }
  const std::string head = "<robot name=\"r\">\n  <link name=\"base\"/>\n";
  const std::string j1 = "  <joint name=\"j1\" type=\"revolute\">\n    <parent link=\"base\"/><child link=\"l1\"/>\n"
                         "    <axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n  </joint>\n";
  SECTION("a good file loads") {
    CHECK(model::load_urdf_from_string(head + j1 + kLink + "</robot>\n", "ok.urdf").dof() == 1);
  }
  SECTION("missing <inertial>") {
    const auto e = error_of(head + j1 + "  <link name=\"l1\"/>\n</robot>\n");
    CHECK(e.pos().line == 7);
    CHECK(e.pos().column == 3);
    CHECK_THAT(e.message(), Catch::Contains("l1") && Catch::Contains("<inertial>"));
  }
  SECTION("unknown joint type") {
    std::string j = j1;
    j.replace(j.find("revolute"), 8, "hinge");
    const auto e = error_of(head + j + kLink + "</robot>\n");
    CHECK(e.pos().line == 3);
    CHECK(e.pos().column == 20);  // the type attribute
    CHECK_THAT(e.message(), Catch::Contains("unknown joint type 'hinge'"));
  }
  SECTION("floating joint") {
    std::string j = j1;
    j.replace(j.find("revolute"), 8, "floating");
    const auto e = error_of(head + j + kLink + "</robot>\n");
    CHECK(e.pos().line == 3);
    CHECK_THAT(e.message(), Catch::Contains("floating"));
  }
  SECTION("an inertia no rigid body has") {
    std::string l = kLink;
    l.replace(l.find("izz=\"0.1\""), 9, "izz=\"0.5\"");
    const auto e = error_of(head + j1 + l + "</robot>\n");
    CHECK(e.pos().line == 7);
    CHECK_THAT(e.message(), Catch::Contains("not that of a rigid body"));
  }
  SECTION("zero axis") {
    std::string j = j1;
    j.replace(j.find("0 0 1"), 5, "0 0 0");
    const auto e = error_of(head + j + kLink + "</robot>\n");
    CHECK(e.pos().line == 5);
    CHECK(e.pos().column == 5);
  }
  SECTION("branched tree") {
    const std::string j2 = "  <joint name=\"j2\" type=\"revolute\">\n    <parent link=\"base\"/><child link=\"l2\"/>\n"
                           "    <axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n  </joint>\n";
    std::string l2 = kLink;
    l2.replace(l2.find("l1"), 2, "l2");
    const auto e = error_of(head + j1 + kLink + j2 + l2 + "</robot>\n");
    CHECK(e.pos().line == 2);  // the link it branches at
    CHECK(e.pos().column == 3);
    CHECK_THAT(e.message(), Catch::Contains("branches at link 'base'") && Catch::Contains("'j1'") && Catch::Contains("'j2'"));
  }
  SECTION("urdfdom's own errors get the element's position") {
    std::string j = j1;
    j.replace(j.find("<child link=\"l1\"/>"), 18, "<child link=\"nope\"/>");
    const auto e = error_of(head + j + kLink + "</robot>\n");
    CHECK(e.pos().line >= 1);
    CHECK_THAT(e.message(), Catch::StartsWith("URDF: "));
  }
  SECTION("the CLI: exit code 2, the diagnostic, nothing written") {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "gendyn_test_urdf_cli";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::filesystem::path bad = dir / "bad.urdf";
    std::ofstream(bad) << head + j1 + "  <link name=\"l1\"/>\n</robot>\n";
    const std::filesystem::path out = dir / "out";
    const std::string cmd = std::string(GENDYN_EXE) + " " + bad.string() + " -o " + out.string() + " 2> " + (dir / "err.txt").string();
    const int rc = std::system(cmd.c_str());
    REQUIRE(WIFEXITED(rc));
    CHECK(WEXITSTATUS(rc) == 2);
    std::ifstream err(dir / "err.txt");
    const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
    CHECK_THAT(text, Catch::Contains(bad.string() + ":7:3: error:"));
    CHECK((!std::filesystem::exists(out) || std::filesystem::is_empty(out)));
    std::filesystem::remove_all(dir);
  }
}
