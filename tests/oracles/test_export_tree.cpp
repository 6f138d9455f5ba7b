// `--export mjcf|urdf` of kinematic trees, floating and planar bases (issue 16), against MuJoCo
// 2.2.2 on the MJCF gendyn::exporter::to_mjcf writes and against gendyn's own URDF loader reading
// the URDF to_urdf writes. Models: tests/urdf/tree_solo_arm.urdf (a tree on a fixed base, with a
// mimic finger; its kernels evaluated on the IR as tests/test_tree_kernels.cpp does),
// models/dual_ur3.yaml (a tree, fixed), models/solo12.yaml (floating) and models/mobile_ur3.yaml
// (planar), these three through their compiled kernels (the test model table).
//
// MuJoCo's free joint has qpos (p, w, x, y, z) and qvel (ṗ in world axes, ω in body axes);
// gendyn's q is (p, x, y, z, w, joints) and qd (v, ω, joints) with v = Rᵀṗ. So qvel = T qd with
// T = diag(R, 1, G), G the joints' map (a mimic joint is a joint of its own to MuJoCo; its
// equality constraint is off with the constraints), qacc = T qdd + Ṫ qd with Ṫ qd = (R(ω × v), 0,
// 0), and by virtual work τ = Tᵀ qfrc_inverse, M = Tᵀ M_mj T, the bias Tᵀ(qfrc_bias + M_mj Ṫ qd).
// Every frame is a MuJoCo body (the link frames) or site (the tool, the named frames); a planar
// base's carriages are not bodies: their origins are MuJoCo's anchors of the next joints.
//
// Tolerance: 1e-12 relative (max norm, oracle::rel_error) for every quantity; the conversions are
// exact but for rounding (poses as quaternions, inertias as principal axes), and the measured worst
// over the models and 200 states is 9.1e-15 (mobile_ur3's bias against MuJoCo; τ, M and poses
// below 2e-15 everywhere; the URDF read back below 6e-16). The CLI test runs the gendyn
// executable of the same build (build/gendyn/gendyn beside build/tests/; $GENDYN_EXE overrides).
#include <catch2/catch.hpp>

#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <unistd.h>

#include "gendyn/export/export.hpp"
#include "gendyn/model/load.hpp"
#include "oracles/oracle_support.hpp"
#include "support/ir_kernels.hpp"
#include "support/kernel_table.hpp"

namespace {

namespace fs = std::filesystem;
namespace oracle = gendyn_test::oracle;
using namespace gendyn;
using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::MatrixXd;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using Eigen::VectorXd;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

constexpr double kTol = 1e-12;

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDeleter>;

fs::path temp_path(const std::string& stem, const std::string& ext) {
  static std::atomic<int> counter{0};
  return fs::temp_directory_path() / (stem + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ext);
}

MjModelPtr load_mjcf(const std::string& xml, const std::string& name) {
  const fs::path file = temp_path("gendyn_export_tree_" + name, ".xml");
  std::ofstream(file) << xml;
  char error[1000] = "";
  MjModelPtr m(mj_loadXML(file.string().c_str(), nullptr, error, sizeof error));
  fs::remove(file);
  INFO("mj_loadXML: " << error);
  REQUIRE(m != nullptr);
  return m;
}

// A model's kernels at a state, whichever way they are built.
struct Kernels {
  int nv = 0, nq = 0;
  std::function<VectorXd(const VectorXd&, const VectorXd&, const VectorXd&)> tau;
  std::function<MatrixXd(const VectorXd&)> M;
  std::function<std::vector<Matrix4d>(const VectorXd&)> T;  // links, tool, named frames
};

std::size_t frame_count(const model::RobotModel& m) { return m.links.size() + 1 + m.frames.size(); }

std::vector<std::string> frame_names(const model::RobotModel& m) {
  std::vector<std::string> names;
  for (const auto& l : m.links) names.push_back(l.name);
  names.push_back(m.tool.name);
  for (const auto& f : m.frames) names.push_back(f.name);
  return names;
}

std::vector<Matrix4d> unpack(const std::vector<double>& t, std::size_t frames) {
  REQUIRE(t.size() == 16 * frames);
  std::vector<Matrix4d> out;
  for (std::size_t f = 0; f < frames; ++f) out.push_back(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(t.data() + 16 * f));
  return out;
}

Kernels compiled(const gendyn_test::KernelTable& kt, const model::RobotModel& m) {
  REQUIRE(kt.inverse_dynamics != nullptr);
  REQUIRE(kt.mass_matrix != nullptr);
  REQUIRE(kt.transforms != nullptr);
  Kernels k;
  k.nv = kt.dof;
  k.nq = kt.nq;
  const std::size_t frames = frame_count(m);
  k.tau = [&kt](const VectorXd& q, const VectorXd& v, const VectorXd& a) {
    VectorXd t(kt.dof);
    kt.inverse_dynamics(q.data(), v.data(), a.data(), t.data());
    return t;
  };
  k.M = [&kt](const VectorXd& q) {
    std::vector<double> b(static_cast<std::size_t>(kt.dof * kt.dof));
    kt.mass_matrix(q.data(), b.data());
    return MatrixXd(Eigen::Map<RowMajor>(b.data(), kt.dof, kt.dof));
  };
  k.T = [&kt, frames](const VectorXd& q) {
    std::vector<double> b(16 * frames);
    kt.transforms(q.data(), b.data());
    return unpack(b, frames);
  };
  return k;
}

Kernels on_ir(const gendyn_test::IrKernels& ir, const model::RobotModel& m) {
  Kernels k;
  k.nv = ir.d.dof;
  k.nq = ir.d.nq;
  const std::size_t frames = frame_count(m);
  k.tau = [&ir](const VectorXd& q, const VectorXd& v, const VectorXd& a) { return VectorXd(ir.tau_at(q, v, a)); };
  k.M = [&ir](const VectorXd& q) { return MatrixXd(ir.M_at(q)); };
  k.T = [&ir, frames](const VectorXd& q) { return unpack(ir.eval(ir.T, q), frames); };
  return k;
}

// A random state: base position in [-1, 1]^3, a random unit quaternion, joints in ±1.5 rad or
// ±1 cm (prismatic; a planar base's ±1 m).
struct State {
  VectorXd q, v, a;
  Quaterniond quat = Quaterniond::Identity();
};

State random_state(const model::RobotModel& m, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> u(-1, 1);
  const std::vector<int> ind = m.independent_joints();
  const int base_q = m.floating() ? 7 : 0;
  State s;
  s.q.resize(m.nq());
  s.v.resize(m.nv());
  s.a.resize(m.nv());
  if (m.floating()) {
    for (int i = 0; i < 3; ++i) s.q(i) = u(rng);
    s.quat = Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng));
    s.quat.normalize();
    s.q.segment<4>(3) << s.quat.x(), s.quat.y(), s.quat.z(), s.quat.w();
  }
  const bool planar = exporter::detail::planar_base(m);
  for (std::size_t c = 0; c < ind.size(); ++c) {
    const auto& j = m.joints[static_cast<std::size_t>(ind[c])];
    const bool carriage = planar && ind[c] < 2;
    s.q(base_q + static_cast<int>(c)) = j.type == model::JointType::kPrismatic && !carriage ? 0.01 * u(rng) : 1.5 * u(rng);
  }
  for (int i = 0; i < m.nv(); ++i) {
    s.v(i) = 2 * u(rng);
    s.a(i) = 5 * u(rng);
  }
  return s;
}

// MuJoCo's joints in terms of the kernels' coordinates.
struct JointMap {
  int qadr, vadr, coord;  // coord: the independent coordinate (0-based among the joints)
  double a, b;            // qpos = a q[coord] + b
};

std::vector<JointMap> joint_map(const mjModel* mm, const model::RobotModel& m) {
  const std::vector<int> ind = m.independent_joints();
  std::vector<JointMap> out;
  for (int j = m.floating() ? 1 : 0; j < mm->njnt; ++j) {
    const std::string name = mj_id2name(mm, mjOBJ_JOINT, j);
    const auto it = std::find_if(m.joints.begin(), m.joints.end(), [&](const model::Joint& mj) { return mj.name == name; });
    INFO("MuJoCo joint " << name);
    REQUIRE(it != m.joints.end());
    const model::Coupling& cp = it->coupling;
    const int master = cp.master >= 0 ? cp.master : static_cast<int>(it - m.joints.begin());
    const int coord = static_cast<int>(std::find(ind.begin(), ind.end(), master) - ind.begin());
    out.push_back({mm->jnt_qposadr[j], mm->jnt_dofadr[j], coord, cp.master >= 0 ? cp.multiplier : 1.0, cp.master >= 0 ? cp.offset : 0.0});
  }
  return out;
}

Matrix4d mj_pose(const mjtNum* pos, const mjtNum* mat) {
  Matrix4d t = Matrix4d::Identity();
  t.topLeftCorner<3, 3>() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
  t.topRightCorner<3, 1>() = Eigen::Map<const Vector3d>(pos);
  return t;
}

// The MJCF export against the kernels at kStates random states.
void check_mjcf(const model::RobotModel& m, const Kernels& k, const std::string& title) {
  const std::string xml = exporter::to_mjcf(m);
  CHECK(xml == exporter::to_mjcf(m));  // deterministic
  MjModelPtr mm = load_mjcf(xml, m.name);
  INFO(title);
  const bool planar = exporter::detail::planar_base(m);
  REQUIRE(k.nv == m.nv());
  REQUIRE(k.nq == m.nq());
  const int mimics = static_cast<int>(m.joints.size() - m.independent_joints().size());
  REQUIRE(mm->nv == m.nv() + mimics);
  REQUIRE(mm->nbody == 1 + (m.floating() ? 1 : 0) + static_cast<int>(m.links.size()) - (planar ? 2 : 0));
  REQUIRE(mm->nsite == 1 + static_cast<int>(m.frames.size()));
  if (m.floating()) REQUIRE(mm->jnt_type[0] == mjJNT_FREE);
  if (planar) {  // the three joints in one body
    REQUIRE(mm->jnt_bodyid[0] == mm->jnt_bodyid[2]);
    REQUIRE(mm->jnt_bodyid[1] == mm->jnt_bodyid[2]);
  }
  REQUIRE(mm->neq == mimics);
  mm->opt.disableflags |= mjDSBL_CONSTRAINT;  // no limit or equality forces in qfrc_inverse
  MjDataPtr md(mj_makeData(mm.get()));
  const std::vector<JointMap> joints = joint_map(mm.get(), m);
  const int bq = m.floating() ? 7 : 0, bv = m.floating() ? 6 : 0;

  // Every frame: a body or a site of its name (both are checked where both exist); the carriages
  // of a planar base by the next joints' anchors.
  const std::vector<std::string> names = frame_names(m);
  REQUIRE(names.size() == frame_count(m));
  std::size_t covered = 0;
  for (std::size_t f = 0; f < names.size(); ++f) {
    const bool found = mj_name2id(mm.get(), mjOBJ_BODY, names[f].c_str()) >= 0 || mj_name2id(mm.get(), mjOBJ_SITE, names[f].c_str()) >= 0;
    if (found || (planar && f < 2)) ++covered;
  }
  CHECK(covered == names.size());

  std::mt19937_64 rng(oracle::kSeed);
  oracle::ErrorLog log("MJCF export " + title);
  const int nmj = mm->nv;
  for (int s = 0; s < oracle::kStates; ++s) {
    const State st = random_state(m, rng);
    const Matrix3d R = st.quat.toRotationMatrix();
    MatrixXd T = MatrixXd::Zero(nmj, k.nv);
    VectorXd Tdv = VectorXd::Zero(nmj);
    if (m.floating()) {
      T.block<3, 3>(0, 0) = R;
      T.block<3, 3>(3, 3).setIdentity();
      for (int i = 0; i < 3; ++i) md->qpos[i] = st.q(i);
      md->qpos[3] = st.quat.w();
      md->qpos[4] = st.quat.x();
      md->qpos[5] = st.quat.y();
      md->qpos[6] = st.quat.z();
      Tdv.head<3>() = R * st.v.segment<3>(3).cross(st.v.head<3>());
    }
    for (const JointMap& j : joints) {
      md->qpos[j.qadr] = j.a * st.q(bq + j.coord) + j.b;
      T(j.vadr, bv + j.coord) = j.a;
    }
    const VectorXd qvel = T * st.v, qacc = T * st.a + Tdv;
    for (int i = 0; i < nmj; ++i) {
      md->qvel[i] = qvel(i);
      md->qacc[i] = qacc(i);
    }
    mj_inverse(mm.get(), md.get());
    std::vector<mjtNum> dense(static_cast<std::size_t>(nmj * nmj));
    mj_fullM(mm.get(), dense.data(), md->qM);
    const MatrixXd Mmj = Eigen::Map<RowMajor>(dense.data(), nmj, nmj);
    log.add("tau", oracle::rel_error(k.tau(st.q, st.v, st.a), T.transpose() * Eigen::Map<VectorXd>(md->qfrc_inverse, nmj)));
    log.add("M", oracle::rel_error(k.M(st.q), T.transpose() * Mmj * T));
    log.add("bias", oracle::rel_error(k.tau(st.q, st.v, VectorXd::Zero(k.nv)),
                                      T.transpose() * (Eigen::Map<VectorXd>(md->qfrc_bias, nmj) + Mmj * Tdv)));

    const std::vector<Matrix4d> frames = k.T(st.q);
    for (std::size_t f = 0; f < names.size(); ++f) {
      const int b = mj_name2id(mm.get(), mjOBJ_BODY, names[f].c_str());
      if (b >= 0) log.add("body pose", oracle::rel_error(frames[f], mj_pose(md->xpos + 3 * b, md->xmat + 9 * b)));
      const int site = mj_name2id(mm.get(), mjOBJ_SITE, names[f].c_str());
      if (site >= 0) log.add("site pose", oracle::rel_error(frames[f], mj_pose(md->site_xpos + 3 * site, md->site_xmat + 9 * site)));
      if (planar && f < 2) {  // carriage f: joint f + 1's anchor is its origin's offset (explicit origins) in it
        const auto& next = m.joints[f + 1];
        REQUIRE(next.geometry == model::JointGeometry::kOrigin);
        const Vector3d o(next.origin.xyz[0].value, next.origin.xyz[1].value, next.origin.xyz[2].value);
        log.add("carriage anchor", oracle::rel_error(frames[f].topLeftCorner<3, 3>() * o + frames[f].topRightCorner<3, 1>(),
                                                     Eigen::Map<const Vector3d>(md->xanchor + 3 * static_cast<int>(f + 1))));
      }
    }
  }
  log.print();
  for (const std::string& quantity : log.quantities()) {
    INFO(title << ": " << quantity << " " << log.max(quantity));
    CHECK(log.max(quantity) < kTol);
  }
}

// The URDF export: urdfdom parses it; gendyn's loader reads it back (tree / base as `opt`, the
// tip the exported tool link) to the same joints, and the reloaded model's kernels (on the IR)
// agree with `k` on τ, M and every frame of the original (by name).
void check_urdf(const model::RobotModel& m, const Kernels& k, model::LoadOptions opt, const std::string& title) {
  INFO(title);
  const std::string xml = exporter::to_urdf(m);
  CHECK(xml == exporter::to_urdf(m));
  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(xml);
  REQUIRE(u != nullptr);
  std::size_t root_frames = 0;  // named frames that are the root link itself
  for (const auto& f : m.frames) root_frames += exporter::detail::is_root_frame(m, f) ? 1 : 0;
  CHECK(u->links_.size() == m.links.size() + 2 + m.frames.size() - root_frames);  // root, links, tool, frames
  CHECK(u->joints_.size() == m.joints.size() + 1 + m.frames.size() - root_frames);
  if (m.floating()) {
    REQUIRE(u->getRoot()->name == m.base_link.name);
    REQUIRE(u->getRoot()->inertial != nullptr);
    CHECK(u->getRoot()->inertial->mass == m.base_link.mass.value);
    CHECK(xml.find("--base floating") != std::string::npos);
  }
  for (const auto& j : m.joints)
    if (j.coupling.master >= 0) {
      REQUIRE(u->getJoint(j.name)->mimic != nullptr);
      CHECK(u->getJoint(j.name)->mimic->joint_name == m.joints[static_cast<std::size_t>(j.coupling.master)].name);
    }

  opt.tip = m.tool.name == "tool" ? m.name + "_tool" : m.tool.name;
  const model::RobotModel r = model::load_urdf_from_string(xml, m.name + ".urdf", opt);
  REQUIRE(r.nv() == m.nv());
  REQUIRE(r.nq() == m.nq());
  REQUIRE(r.dof() == m.dof());
  CHECK(r.floating() == m.floating());
  for (std::size_t i = 0; i < m.joints.size(); ++i) {
    INFO("joint " << m.joints[i].name);
    CHECK(r.joints[i].name == m.joints[i].name);
    CHECK(r.links[i].name == m.links[i].name);
    CHECK(r.parent(i) == m.parent(i));
    CHECK(r.joints[i].type == m.joints[i].type);
    CHECK(r.joints[i].coupling.master == m.joints[i].coupling.master);
    CHECK(r.links[i].mass.value == m.links[i].mass.value);
  }
  CHECK(r.tool.name == opt.tip);
  if (m.floating()) CHECK(r.base_link.mass.value == m.base_link.mass.value);

  const gendyn_test::IrKernels ir(r, {});
  const Kernels rk = on_ir(ir, r);
  // The original's frames among the reloaded ones, by name (the tool by its link's name; the
  // reloaded model has the root link too as a frame on a fixed base).
  std::vector<std::string> names = frame_names(m), rnames = frame_names(r);
  names[m.links.size()] = opt.tip;
  std::vector<std::size_t> at;
  for (const std::string& n : names) {
    const auto it = std::find(rnames.begin(), rnames.end(), n);
    INFO("frame " << n);
    REQUIRE(it != rnames.end());
    at.push_back(static_cast<std::size_t>(it - rnames.begin()));
  }
  std::mt19937_64 rng(oracle::kSeed + 1);
  oracle::ErrorLog log("URDF export read back " + title);
  for (int s = 0; s < oracle::kStates; ++s) {
    const State st = random_state(m, rng);
    log.add("tau", oracle::rel_error(rk.tau(st.q, st.v, st.a), k.tau(st.q, st.v, st.a)));
    log.add("M", oracle::rel_error(rk.M(st.q), k.M(st.q)));
    const std::vector<Matrix4d> a = k.T(st.q), b = rk.T(st.q);
    double err = 0;
    for (std::size_t f = 0; f < names.size(); ++f) err = std::max(err, oracle::rel_error(b[at[f]], a[f]));
    log.add("frames", err);
  }
  log.print();
  for (const std::string& quantity : log.quantities()) {
    INFO(title << ": " << quantity << " " << log.max(quantity));
    CHECK(log.max(quantity) < kTol);
  }
}

model::LoadOptions tree_options() {
  model::LoadOptions lo;
  lo.tree = true;
  return lo;
}

}  // namespace

TEST_CASE("export of a kinematic tree (tree_solo_arm): MJCF agrees with MuJoCo, the URDF reads back", "[export][oracle][mujoco][urdf]") {
  const model::RobotModel m = model::load_urdf(std::string(GENDYN_TEST_URDF_DIR) + "/tree_solo_arm.urdf", tree_options());
  REQUIRE(m.is_tree());
  REQUIRE(m.coupled());
  const gendyn_test::IrKernels ir(m, {});
  const Kernels k = on_ir(ir, m);
  check_mjcf(m, k, "tree_solo_arm");
  check_urdf(m, k, tree_options(), "tree_solo_arm");
}

TEST_CASE("export of a planar base with offset and tilted joints: MJCF agrees with MuJoCo, the URDF reads back", "[export][oracle][mujoco][urdf]") {
  // The shipped planar base has its three joints at the origin along x, y, z; here each has an
  // offset and a rotation, and base_y a tilted axis, so the MJCF's one body has to move each joint
  // back through the fixed transforms after it.
  const std::string xml = R"(<robot name="offset_planar">
  <link name="world_link"/>
  <joint name="px" type="prismatic"><parent link="world_link"/><child link="cx"/>
    <origin xyz="0.1 -0.2 0.05" rpy="0 0 0.3"/><axis xyz="1 0 0"/><limit lower="-5" upper="5" effort="1" velocity="1"/></joint>
  <link name="cx"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="py" type="prismatic"><parent link="cx"/><child link="cy"/>
    <origin xyz="0.02 0.03 0" rpy="0.1 0 0"/><axis xyz="0 0.6 0.8"/><limit lower="-5" upper="5" effort="1" velocity="1"/></joint>
  <link name="cy"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="yaw" type="continuous"><parent link="cy"/><child link="body"/>
    <origin xyz="0 0.04 0.1" rpy="0 0.2 0"/><axis xyz="0 0 1"/></joint>
  <link name="body"><inertial><origin xyz="0.05 0 0.1" rpy="0.1 0.2 0.3"/><mass value="20"/>
    <inertia ixx="1" ixy="0.01" ixz="0" iyy="2" iyz="0.02" izz="2.5"/></inertial></link>
  <joint name="arm" type="revolute"><parent link="body"/><child link="l1"/>
    <origin xyz="0.2 0 0.3" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
  <link name="l1"><inertial><origin xyz="0 0 0.2" rpy="0 0 0"/><mass value="2"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.02"/></inertial></link>
  <joint name="tip_joint" type="fixed"><parent link="l1"/><child link="tip"/><origin xyz="0 0 0.4" rpy="0 0 0"/></joint>
  <link name="tip"/>
</robot>
)";
  const model::RobotModel m = model::load_urdf_from_string(xml, "offset_planar.urdf");
  REQUIRE(exporter::detail::planar_base(m));
  const gendyn_test::IrKernels ir(m, {});
  const Kernels k = on_ir(ir, m);
  check_mjcf(m, k, "offset_planar");
  check_urdf(m, k, {}, "offset_planar");
}

TEST_CASE("export of the shipped trees and bases: MJCF agrees with MuJoCo, the URDF reads back", "[export][oracle][mujoco][urdf]") {
  struct Case {
    std::string name;
    bool tree, floating, planar;
  };
  for (const Case& c : {Case{"dual_ur3", true, false, false}, Case{"solo12", true, true, false}, Case{"mobile_ur3", false, false, true}}) {
    DYNAMIC_SECTION(c.name) {
      const gendyn_test::KernelTable& kt = gendyn_test::model_table(c.name);
      const model::RobotModel m = model::load_model(kt.yaml_path);
      REQUIRE(m.is_tree() == c.tree);
      REQUIRE(m.floating() == c.floating);
      REQUIRE(exporter::detail::planar_base(m) == c.planar);
      for (const auto& j : m.joints) REQUIRE_FALSE(j.friction.present);  // τ is the rigid body's
      const Kernels k = compiled(kt, m);
      check_mjcf(m, k, c.name);
      model::LoadOptions lo;
      lo.tree = c.tree;
      if (c.floating) lo.base = "floating";  // a planar base's joints are in the URDF
      check_urdf(m, k, lo, c.name);
    }
  }
}

TEST_CASE("the serial chains on a fixed base export one body per link, the tool site, no mimic", "[export][oracle][mujoco]") {
  // The tree writer writes a serial chain as before: one body per joint (but a planar base's
  // carriages, mobile_ur3's), the tool site and one per named frame (YAML models have none).
  for (const auto& kt : gendyn_test::all_models()) {
    const model::RobotModel m = model::load_model(kt.yaml_path);
    INFO(kt.name);
    const bool planar = exporter::detail::planar_base(m);
    CHECK(planar == (m.joints[0].name == "base_x"));
    MjModelPtr mm = load_mjcf(exporter::to_mjcf(m), m.name);
    CHECK(mm->nbody == m.dof() + 1 - (planar ? 2 : 0));
    CHECK(mm->nsite == 1 + static_cast<int>(m.frames.size()));
    CHECK(exporter::to_urdf(m).find("<mimic") == std::string::npos);
  }
}

namespace {

// The gendyn executable: $GENDYN_EXE, else next to this test's build directory (build/gendyn/gendyn
// beside build/tests/oracle_tests).
std::string gendyn_exe() {
  if (const char* e = std::getenv("GENDYN_EXE")) return e;
  return (fs::read_symlink("/proc/self/exe").parent_path().parent_path() / "gendyn" / "gendyn").string();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("the CLI's --export writes trees, floating and planar bases", "[export][cli]") {
  const std::string exe = gendyn_exe();
  INFO("gendyn: " << exe << " (set GENDYN_EXE to another)");
  REQUIRE(fs::exists(exe));
  const fs::path dir = temp_path("gendyn_export_tree_cli", "");
  struct Case {
    std::string input, options, file;
    model::RobotModel model;
  };
  const std::string models = GENDYN_MODELS_DIR, urdfs = GENDYN_TEST_URDF_DIR;
  model::LoadOptions floating_tree = tree_options();
  floating_tree.base = "floating";
  const std::vector<Case> cases = {
      {models + "/dual_ur3.yaml", "--export mjcf", "dual_ur3.xml", model::load_model(models + "/dual_ur3.yaml")},
      {models + "/solo12.yaml", "--export urdf", "solo12.urdf", model::load_model(models + "/solo12.yaml")},
      {models + "/mobile_ur3.yaml", "--export mjcf", "mobile_ur3.xml", model::load_model(models + "/mobile_ur3.yaml")},
      {urdfs + "/tree_solo_arm.urdf", "--kinematic-tree --base floating --export mjcf", "solo_arm.xml",
       model::load_urdf(urdfs + "/tree_solo_arm.urdf", floating_tree)},
  };
  for (const Case& c : cases) {
    INFO(c.input << " " << c.options);
    const fs::path out = dir / fs::path(c.input).stem();
    const std::string cmd = exe + " " + c.input + " " + c.options + " -o " + out.string() + " 2>/dev/null";
    REQUIRE(std::system(cmd.c_str()) == 0);
    const fs::path written = out / c.file;
    REQUIRE(fs::exists(written));
    const bool mjcf = written.extension() == ".xml";
    CHECK(slurp(written) == (mjcf ? exporter::to_mjcf(c.model) : exporter::to_urdf(c.model)));
    if (mjcf) {
      MjModelPtr mm = load_mjcf(slurp(written), "cli");
      CHECK(mm->nbody > 1);
      if (c.model.floating()) CHECK(mm->jnt_type[0] == mjJNT_FREE);
    }
  }
  fs::remove_all(dir);
}
