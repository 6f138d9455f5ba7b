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
#include "gendyn/ir/graph.hpp"
#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/ik.hpp"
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
  kernels::KernelSet ks = sym::lower(k.d);
  k.tau = passes::run_pipeline(ks["inverse_dynamics"], pipeline);
  k.M = passes::run_pipeline(ks["mass_matrix"], pipeline);
  k.G = passes::run_pipeline(ks["gravity"], pipeline);
  k.T = passes::run_pipeline(ks["transforms"], pipeline);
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

TEST_CASE("URDF input: closed-form IK is derived for models/ur3.urdf's general origins too", "[urdf][ik]") {
  // Joint frames from xyz/rpy origins, not DH rows: the same search finds the same order of
  // joints, and every candidate set (after the default passes) holds the configuration a pose
  // came from. Evaluated on the IR, against the reference's forward kinematics.
  const model::RobotModel u = model::load_model(std::string(GENDYN_MODELS_DIR) + "/ur3.urdf");
  const sym::Derivation d = sym::derive(u);
  const sym::IkPlan plan = sym::derive_ik(u, d);
  REQUIRE(plan.solved);
  CHECK(plan.solutions == 8);
  CHECK_FALSE(plan.position_only);
  const ir::Kernel ik = passes::run_pipeline(sym::lower_ik(d, plan), passes::parse_pipeline(passes::kDefaultPipeline));
  const gendyn_test::ref::RefArm arm(u);
  gendyn_test::ref::StateSampler sampler(arm, 99);
  int found = 0;
  const int states = 100;
  for (int s = 0; s < states; ++s) {
    const Eigen::VectorXd truth = sampler.q();
    const Eigen::Matrix4d pose = gendyn_test::ref::transforms(arm, truth).back();
    const std::vector<double> out = ir::evaluate(ik, [&](const ir::Input& in) { return pose(in.index / 4, in.index % 4); });
    bool hit = false;
    for (int k = 0; k < 8 && !hit; ++k) {  // outputs: q_sol (8 x 6), then reach
      double worst = 0;
      for (int j = 0; j < 6; ++j) worst = std::max(worst, std::abs(std::remainder(out[static_cast<std::size_t>(6 * k + j)] - truth(j), 2 * M_PI)));
      hit = worst < 1e-7;
    }
    found += hit;
  }
  CHECK(found >= states - 1);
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
  SECTION("an inertia no rigid body has: negative, an error; the triangle inequality violated, a note") {
    std::string l = kLink;
    l.replace(l.find("izz=\"0.1\""), 9, "izz=\"-0.1\"");
    const auto e = error_of(head + j1 + l + "</robot>\n");
    CHECK(e.pos().line == 7);
    CHECK_THAT(e.message(), Catch::Contains("not that of a rigid body"));
    l = kLink;
    l.replace(l.find("izz=\"0.1\""), 9, "izz=\"0.5\"");
    const auto m = model::load_urdf_from_string(head + j1 + l + "</robot>\n", "tri.urdf");
    REQUIRE(m.notes.size() == 1);
    CHECK_THAT(m.notes[0], Catch::StartsWith("tri.urdf:7:3: the inertia of link 'l1' violates the triangle inequality by 60 %"));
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

namespace {

// A temporary directory, removed at the end of the scope.
struct TempDir {
  explicit TempDir(const std::string& name) : path(std::filesystem::temp_directory_path() / name) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::filesystem::path path;
};

// The ModelError of loading the YAML `text` (as file `file`), or an empty message.
model::ModelError yaml_error_of(const std::string& text, const std::string& file) {
  try {
    model::load_model_from_string(text, file);
  } catch (const model::ModelError& e) {
    return e;
  }
  return model::ModelError("", {}, "");
}

// Evaluates `kernel` with the symbolic parameters at their defaults except those in `over`.
std::vector<double> eval_at(const Kernels& k, const ir::Kernel& kernel, const VectorXd& q, const VectorXd& qd,
                            const VectorXd& qdd, const std::map<std::string, double>& over) {
  std::map<std::string, double> params(k.d.params.begin(), k.d.params.end());
  for (const auto& [n, v] : over) params[n] = v;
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

}  // namespace

TEST_CASE("URDF input: a YAML model on a URDF adds friction, a motor and a symbolic payload", "[urdf]") {
  const TempDir dir("gendyn_test_yaml_on_urdf");
  const std::filesystem::path urdf = std::filesystem::path(GENDYN_MODELS_DIR) / "ur3.urdf";
  // The URDF named relative to the YAML file.
  const std::string rel = std::filesystem::relative(urdf, dir.path).string();
  const std::string text = "urdf: " + rel + "\n" + R"(name: ur3_payload
parameters:
  payload: 0.5
  m6: 0.35 + payload
symbolic: [payload]
joints:
  - name: shoulder_lift
    friction: {viscous: 0.3, coulomb: 0.2}
  - name: elbow
    friction: {viscous: [0.2, 0.25], coulomb: [0.1, -0.12], band: 0.05}
    motor: {gear_ratio: 100, rotor_inertia: 3e-6}
    limits: {effort: 20}
links:
  - name: wrist_3
    mass: m6
    com: [0, 0, 0.01]
)";
  const std::filesystem::path yaml = dir.path / "ur3_payload.yaml";
  std::ofstream(yaml) << text;
  const model::RobotModel m = model::load_model(yaml.string());
  const model::RobotModel u = model::load_urdf(urdf.string());
  REQUIRE(m.dof() == 6);
  CHECK(m.name == "ur3_payload");
  CHECK(m.source_file == yaml.string());
  for (std::size_t i = 0; i < 6; ++i) {
    CHECK(m.joints[i].name == u.joints[i].name);
    CHECK(m.joints[i].geometry == model::JointGeometry::kOrigin);
    CHECK(m.joints[i].friction.present == (i == 1 || i == 2));
    CHECK(m.joints[i].motor.present == (i == 2));
    CHECK(m.links[i].mass.depends_on_symbolic == (i == 5));
    if (i != 5) CHECK(m.links[i].mass.value == u.links[i].mass.value);
  }
  CHECK(m.joints[1].friction.viscous_neg.value == 0.3);
  CHECK(m.joints[1].friction.coulomb_neg.value == -0.2);
  CHECK(m.joints[2].friction.has_band);
  CHECK(m.joints[2].motor.rotor_inertia.value == 3e-6);
  // Limits merge key by key: the effort is the YAML's, position and velocity the URDF's.
  CHECK(m.joints[2].limits.effort.value == 20.0);
  CHECK(m.joints[2].limits.has_position);
  CHECK(m.joints[2].limits.velocity.value == u.joints[2].limits.velocity.value);
  CHECK(m.links[5].mass.value == Approx(0.85).epsilon(1e-15));
  CHECK(m.links[5].com[2].value == 0.01);
  CHECK(m.links[5].inertia.xx.value == u.links[5].inertia.xx.value);

  const ref::RefArm arm(m);
  model::RobotModel heavy = m;  // the same arm with payload = 2 (what the Params input must reproduce)
  heavy.links[5].mass.value = 0.35 + 2.0;
  const ref::RefArm heavy_arm(heavy);
  auto pipeline = passes::parse_pipeline(passes::kDefaultPipeline);
  for (bool regroup : {false, true}) {
    const Kernels k = kernels_of(m, regroup);
    // The payload is a Params input of the kernels.
    REQUIRE(k.d.params.size() == 1);
    CHECK(k.d.params[0].first == "payload");
    CHECK(k.d.params[0].second == 0.5);
    bool param_input = false;
    for (const auto& in : k.tau.graph.inputs()) param_input = param_input || (in.kind == ir::InputKind::kParam && in.name.find("payload") != std::string::npos);
    CHECK(param_input);
    const ir::Kernel dyn = passes::run_pipeline(sym::lower(k.d)["dynamics"], pipeline);
    ref::StateSampler s(arm, 17);
    double worst = 0, worst_heavy = 0, worst_F = 0;
    bool friction_seen = false;
    for (int t = 0; t < kStates; ++t) {
      const VectorXd q = s.q(), qd = s.qd(), qdd = s.qdd();
      worst = std::max(worst, ref::rel_error(vec(eval(k, k.tau, q, qd, qdd)), ref::inverse_dynamics(arm, q, qd, qdd)));
      worst = std::max(worst, ref::rel_error(ref::from_row_major(eval(k, k.M, q, qd, qdd).data(), 6, 6), ref::mass_matrix(arm, q)));
      worst = std::max(worst, ref::rel_error(vec(eval(k, k.G, q, qd, qdd)), ref::gravity(arm, q)));
      const std::map<std::string, double> p2{{"payload", 2.0}};
      worst_heavy = std::max(worst_heavy, ref::rel_error(vec(eval_at(k, k.tau, q, qd, qdd, p2)), ref::inverse_dynamics(heavy_arm, q, qd, qdd)));
      worst_heavy = std::max(worst_heavy, ref::rel_error(vec(eval_at(k, k.G, q, qd, qdd, p2)), ref::gravity(heavy_arm, q)));
      // F (no base acceleration, no external wrench) is the friction alone.
      const auto out = eval(k, dyn, q, qd, qdd);
      VectorXd F = VectorXd::Zero(6);
      for (std::size_t o = 0; o < dyn.outputs.size(); ++o)
        if (dyn.outputs[o].array == "F") F(dyn.outputs[o].index) = out[o];
      const VectorXd want = ref::friction(arm, qd);
      worst_F = std::max(worst_F, ref::rel_error(F, want));
      friction_seen = friction_seen || (F(1) != 0 && F(2) != 0);
      CHECK(F(0) == 0.0);
      CHECK(F(5) == 0.0);
    }
    INFO("regroup " << regroup << ", worst " << worst << ", with payload 2 " << worst_heavy << ", F " << worst_F);
    CHECK(worst <= kTol);
    CHECK(worst_heavy <= kTol);
    CHECK(worst_F <= kTol);
    CHECK(friction_seen);
  }
}

TEST_CASE("URDF input: a YAML model on a URDF gets YAML positions, the URDF's errors URDF positions", "[urdf][diagnostics]") {
  const TempDir dir("gendyn_test_yaml_on_urdf_errors");
  const std::string file = (dir.path / "m.yaml").string();
  const std::string head = "urdf: " + (std::filesystem::path(GENDYN_MODELS_DIR) / "ur3.urdf").string() + "\n";
  SECTION("a good one loads; name, gravity and tool default to the URDF's") {
    const model::RobotModel m = model::load_model_from_string(head, file);
    CHECK(m.name == "ur3");
    CHECK(m.gravity[2].value == -9.81);
    CHECK(m.tool.xyz[2].value == 0.0819);
  }
  SECTION("unknown joint name") {
    const auto e = yaml_error_of(head + "joints:\n  - name: elbow\n    friction: {viscous: 1}\n  - name: elbo\n    friction: {viscous: 1}\n", file);
    CHECK(e.file() == file);
    CHECK(e.pos().line == 5);
    CHECK(e.pos().column == 11);
    CHECK_THAT(e.message(), Catch::Contains("unknown joint 'elbo'") && Catch::Contains("shoulder_pan, shoulder_lift, elbow, wrist_1"));
  }
  SECTION("unknown link name") {
    const auto e = yaml_error_of(head + "links:\n  - {name: tool0, mass: 1}\n", file);
    CHECK(e.pos().line == 3);
    CHECK(e.pos().column == 12);
    CHECK_THAT(e.message(), Catch::Contains("unknown link 'tool0'") && Catch::Contains("wrist_3"));
  }
  SECTION("a dh key: geometry comes from the URDF") {
    const auto e = yaml_error_of(head + "joints:\n  - name: elbow\n    dh: {a: 0.1}\n", file);
    CHECK(e.pos().line == 4);
    CHECK(e.pos().column == 5);
    CHECK_THAT(e.message(), Catch::Contains("geometry comes from the URDF"));
    const auto c = yaml_error_of("convention: mdh\n" + head, file);
    CHECK(c.pos().line == 1);
    CHECK_THAT(c.message(), Catch::Contains("geometry comes from the URDF"));
  }
  SECTION("an unknown key of a joint entry") {
    const auto e = yaml_error_of(head + "joints:\n  - name: elbow\n    frction: {viscous: 1}\n", file);
    CHECK(e.pos().line == 4);
    CHECK_THAT(e.message(), Catch::Contains("unknown key 'frction'"));
  }
  SECTION("an undefined parameter in an override") {
    const auto e = yaml_error_of(head + "links:\n  - name: wrist_3\n    mass: M3\n", file);
    CHECK(e.pos().line == 4);
    CHECK(e.pos().column == 11);
    CHECK_THAT(e.message(), Catch::Contains("undefined parameter 'M3'"));
  }
  SECTION("missing URDF file: the position of the urdf key") {
    const auto e = yaml_error_of("name: x\nurdf: nope.urdf\n", file);
    CHECK(e.file() == file);
    CHECK(e.pos().line == 2);
    CHECK(e.pos().column == 1);
    CHECK_THAT(e.message(), Catch::Contains("cannot open URDF file") && Catch::Contains("nope.urdf"));
  }
  SECTION("an error inside the URDF keeps the URDF's file:line:col") {
    const std::filesystem::path bad = dir.path / "bad.urdf";
    std::ofstream(bad) << "<robot name=\"r\">\n  <link name=\"a\">\n  </joint>\n</robot>\n";
    const auto e = yaml_error_of("urdf: bad.urdf\n", file);
    CHECK(e.file() == bad.string());
    CHECK(e.pos().line == 3);
    CHECK(e.pos().column == 3);
  }
}
