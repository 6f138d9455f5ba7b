// Floating-base kernels (issue 16) against MuJoCo 2.2.2, which knows nothing of gendyn: the URDF
// itself, with a `world` link and a floating joint above its root (MuJoCo's free joint) and every
// link kept as a body, loaded by mj_loadXML. The kernels are built in-process (derive, lower, the
// default pipeline, evaluated on the IR) from the same URDF loaded with --kinematic-tree and
// --base floating.
//
// The conventions differ and are converted here (tests/support/mujoco_free_joint.hpp), not in the
// generator: qvel = T qd with T = diag(R, I, G), G the joints' map (a mimic joint is a joint of its
// own to MuJoCo, which ignores <mimic>), and qacc = T qdd + Ṫ qd. Generalised forces map by virtual
// work: τ = Tᵀ qfrc, M = Tᵀ M_mj T, the bias Tᵀ(qfrc_bias + M_mj Ṫ qd). Poses are MuJoCo's
// xpos/xmat of the body named like each frame; Jacobians mj_jacBody's, times T.
#include <catch2/catch.hpp>

#include <mujoco/mujoco.h>

#include <Eigen/Dense>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>

#include "gendyn/model/load.hpp"
#include "oracles/oracle_support.hpp"
#include "support/ir_kernels.hpp"
#include "support/mujoco_free_joint.hpp"

namespace {

namespace fs = std::filesystem;
namespace oracle = gendyn_test::oracle;
namespace mujoco_free = gendyn_test::mujoco_free;
using namespace gendyn;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using Eigen::VectorXd;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// The URDF with MuJoCo's free joint above `root` (tests/support/mujoco_free_joint.hpp), in a
// file of its own.
std::string floating_copy(const std::string& path, const std::string& root) {
  static std::atomic<int> counter{0};
  std::ifstream in(path);
  const std::string xml = mujoco_free::with_free_joint(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), root);
  REQUIRE(!xml.empty());
  const fs::path out = fs::temp_directory_path() /
                       ("gendyn_floating_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".urdf");
  std::ofstream(out) << xml;
  return out.string();
}

struct Case {
  std::string name, file, root;
  bool mimic = false;  // MuJoCo has a joint more than the kernels' coordinates
};

}  // namespace

TEST_CASE("floating base: kernels agree with MuJoCo's free joint at random states", "[oracle][mujoco][floating]") {
  const std::vector<Case> cases = {
      {"solo12", std::string(GENDYN_MODELS_DIR) + "/urdf/solo12.urdf", "base_link"},
      {"tree_solo_arm", std::string(GENDYN_TEST_URDF_DIR) + "/tree_solo_arm.urdf", "base_link", true},
      {"ur5 chain", std::string(GENDYN_TEST_URDF_DIR) + "/ur5_ros_style.urdf", "base_link"},
  };
  for (const Case& c : cases) {
    DYNAMIC_SECTION(c.name) {
      model::LoadOptions lo;
      lo.tree = true;
      lo.base = "floating";
      lo.root = c.root;
      const model::RobotModel m = model::load_urdf(c.file, lo);
      REQUIRE(m.floating());
      const gendyn_test::IrKernels k(m, {"frame_jacobians", "frame_jacobians_local", "forward_dynamics", "center_of_mass", "centroidal_momentum"});
      const int nv = k.d.dof, nq = k.d.nq;
      REQUIRE(nq == nv + 1);

      const std::string copy = floating_copy(c.file, c.root);
      char error[1000] = "";
      std::unique_ptr<mjModel, MjDeleter> mm(mj_loadXML(copy.c_str(), nullptr, error, sizeof error));
      fs::remove(copy);
      INFO("mj_loadXML: " << error);
      REQUIRE(mm);
      std::unique_ptr<mjData, MjDeleter> md(mj_makeData(mm.get()));
      mm->opt.gravity[2] = -9.81;
      mm->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_CONTACT | mjDSBL_FRICTIONLOSS | mjDSBL_LIMIT;
      for (int i = 0; i < mm->nv; ++i) mm->dof_damping[i] = mm->dof_armature[i] = 0.0;
      REQUIRE(mm->jnt_type[0] == mjJNT_FREE);
      REQUIRE(mm->nv == nv + (c.mimic ? 1 : 0));

      // MuJoCo's joints in terms of the kernels' coordinates: qpos address, dof address, and
      // (coordinate, multiplier, offset).
      const std::vector<int> ind = m.independent_joints();
      struct Map {
        int qadr, vadr, coord;
        double a, b;
      };
      std::vector<Map> joints;
      for (int j = 1; j < mm->njnt; ++j) {
        const std::string name = mj_id2name(mm.get(), mjOBJ_JOINT, j);
        const auto it = std::find_if(m.joints.begin(), m.joints.end(), [&](const model::Joint& mj) { return mj.name == name; });
        REQUIRE(it != m.joints.end());
        const int ji = static_cast<int>(it - m.joints.begin());
        const model::Coupling& cp = it->coupling;
        const int master = cp.master >= 0 ? cp.master : ji;
        const int coord = static_cast<int>(std::find(ind.begin(), ind.end(), master) - ind.begin());
        joints.push_back({mm->jnt_qposadr[j], mm->jnt_dofadr[j], 7 + coord, cp.master >= 0 ? cp.multiplier : 1.0, cp.master >= 0 ? cp.offset : 0.0});
      }

      std::mt19937_64 rng(oracle::kSeed);
      std::normal_distribution<double> normal;
      std::uniform_real_distribution<double> u(-1, 1);
      oracle::ErrorLog log("floating " + c.name);
      const std::size_t frames = k.d.transforms.size();
      std::vector<std::string> frame_names;
      for (const model::Link& l : m.links) frame_names.push_back(l.name);
      frame_names.push_back(m.tool.name);
      for (const model::NamedFrame& f : m.frames) frame_names.push_back(f.name);
      REQUIRE(frame_names.size() == frames);

      for (int s = 0; s < oracle::kStates; ++s) {
        VectorXd q(nq), v(nv), a(nv);
        for (int i = 0; i < 3; ++i) q(i) = u(rng);
        Quaterniond quat(normal(rng), normal(rng), normal(rng), normal(rng));
        quat.normalize();
        q.segment<4>(3) << quat.x(), quat.y(), quat.z(), quat.w();
        for (int i = 7; i < nq; ++i) {
          const model::Joint& j = m.joints[static_cast<std::size_t>(ind[static_cast<std::size_t>(i - 7)])];
          q(i) = j.type == model::JointType::kPrismatic ? 0.01 * u(rng) : 1.5 * u(rng);
        }
        for (int i = 0; i < nv; ++i) {
          v(i) = 2 * u(rng);
          a(i) = 5 * u(rng);
        }
        const Matrix3d R = quat.toRotationMatrix();
        // MuJoCo's state.
        const int nmj = mm->nv;
        MatrixXd T = MatrixXd::Zero(nmj, nv);
        T.topLeftCorner<6, 6>() = mujoco_free::base_velocity_map(R);
        mujoco_free::base_qpos(q.data(), md->qpos);
        for (const Map& j : joints) {
          md->qpos[j.qadr] = j.a * q(j.coord) + j.b;
          T(j.vadr, j.coord - 1) = j.a;
        }
        VectorXd Tdv = VectorXd::Zero(nmj);
        Tdv.head<3>() = mujoco_free::base_velocity_map_rate(R, v);
        const VectorXd qvel = T * v, qacc = T * a + Tdv;
        for (int i = 0; i < nmj; ++i) {
          md->qvel[i] = qvel(i);
          md->qacc[i] = qacc(i);
        }
        mj_inverse(mm.get(), md.get());
        std::vector<mjtNum> dense(static_cast<std::size_t>(nmj * nmj));
        mj_fullM(mm.get(), dense.data(), md->qM);
        const MatrixXd Mmj = Eigen::Map<RowMajor>(dense.data(), nmj, nmj);
        const VectorXd bias_mj = Eigen::Map<VectorXd>(md->qfrc_bias, nmj);
        const VectorXd inv_mj = Eigen::Map<VectorXd>(md->qfrc_inverse, nmj);

        const VectorXd tau = k.tau_at(q, v, a);
        const VectorXd bias = k.tau_at(q, v, VectorXd::Zero(nv));
        const MatrixXd M = k.M_at(q);
        log.add("tau", oracle::rel_error(tau, T.transpose() * inv_mj));
        log.add("M", oracle::rel_error(M, T.transpose() * Mmj * T));
        log.add("bias", oracle::rel_error(bias, T.transpose() * (bias_mj + Mmj * Tdv)));
        const std::vector<double> G = k.eval(k.G, q);
        // Gravity alone: MuJoCo's bias at rest.
        for (int i = 0; i < nmj; ++i) md->qvel[i] = 0;
        mj_inverse(mm.get(), md.get());
        log.add("G", oracle::rel_error(Eigen::Map<const VectorXd>(G.data(), nv), T.transpose() * Eigen::Map<VectorXd>(md->qfrc_bias, nmj)));
        for (int i = 0; i < nmj; ++i) md->qvel[i] = qvel(i);

        // Forward dynamics: MuJoCo's qacc under the applied forces that are τ (T is square without a mimic).
        if (!c.mimic) {
          const VectorXd tau_in = tau + 0.3 * VectorXd::Ones(nv);
          const std::vector<double> fd = k.eval(k.fd, q, v, tau_in);
          const VectorXd qfrc = T.transpose().fullPivLu().solve(tau_in);
          for (int i = 0; i < nmj; ++i) md->qfrc_applied[i] = qfrc(i);
          mj_forward(mm.get(), md.get());
          const VectorXd acc = T.fullPivLu().solve(Eigen::Map<VectorXd>(md->qacc, nmj) - Tdv);
          log.add("forward_dynamics", oracle::rel_error(Eigen::Map<const VectorXd>(fd.data(), nv), acc));
          for (int i = 0; i < nmj; ++i) md->qfrc_applied[i] = 0;
        }
        mj_fwdPosition(mm.get(), md.get());
        mj_fwdVelocity(mm.get(), md.get());
        mj_subtreeVel(mm.get(), md.get());
        // The centre of mass, its velocity and the momentum about it: MuJoCo's world-body subtree.
        {
          const std::vector<double> com = k.eval(k.com, q), h = k.eval(k.centroidal, q, v);
          const MatrixXd Jc = Eigen::Map<const RowMajor>(com.data() + 3, 3, nv);
          const MatrixXd A = Eigen::Map<const RowMajor>(h.data(), 6, nv);
          double mass = 0;
          for (int b = 0; b < mm->nbody; ++b) mass += mm->body_mass[b];
          log.add("com", oracle::rel_error(Eigen::Map<const Vector3d>(com.data()), Eigen::Map<const Vector3d>(md->subtree_com)));
          log.add("J_com", oracle::rel_error(Jc * v, Eigen::Map<const Vector3d>(md->subtree_linvel)));
          Eigen::Matrix<double, 6, 1> hg;
          hg << mass * Eigen::Map<const Vector3d>(md->subtree_linvel), Eigen::Map<const Vector3d>(md->subtree_angmom);
          log.add("centroidal momentum", oracle::rel_error(A * v, hg));
        }

        // Every frame that is a MuJoCo body: its pose and Jacobian (world axes, its origin), and
        // the local-axes Jacobian.
        const std::vector<double> Tk = k.eval(k.T, q), Jk = k.eval(k.J, q), Jl = k.eval(k.J_local, q);
        int seen = 0;
        for (std::size_t f = 0; f < frames; ++f) {
          const int b = mj_name2id(mm.get(), mjOBJ_BODY, frame_names[f].c_str());
          if (b < 0) continue;
          ++seen;
          const MatrixXd pose = Eigen::Map<const RowMajor>(Tk.data() + 16 * f, 4, 4);
          MatrixXd ref = MatrixXd::Identity(4, 4);
          ref.topLeftCorner<3, 3>() = Eigen::Map<const RowMajor>(md->xmat + 9 * b, 3, 3);
          ref.topRightCorner<3, 1>() = Eigen::Map<const Vector3d>(md->xpos + 3 * b);
          log.add("pose", oracle::rel_error(pose, ref));
          std::vector<mjtNum> jp(static_cast<std::size_t>(3 * nmj)), jr(static_cast<std::size_t>(3 * nmj));
          mj_jacBody(mm.get(), md.get(), jp.data(), jr.data(), b);
          MatrixXd Jmj(6, nmj);
          Jmj.topRows<3>() = Eigen::Map<RowMajor>(jp.data(), 3, nmj);
          Jmj.bottomRows<3>() = Eigen::Map<RowMajor>(jr.data(), 3, nmj);
          const MatrixXd J = Eigen::Map<const RowMajor>(Jk.data() + 6 * nv * f, 6, nv);
          log.add("J", oracle::rel_error(J, Jmj * T));
          MatrixXd Rt = MatrixXd::Zero(6, 6);
          Rt.topLeftCorner<3, 3>() = Rt.bottomRightCorner<3, 3>() = ref.topLeftCorner<3, 3>().transpose();
          log.add("J_local", oracle::rel_error(Eigen::Map<const RowMajor>(Jl.data() + 6 * nv * f, 6, nv), Rt * Jmj * T));
        }
        REQUIRE(seen >= static_cast<int>(m.links.size()));
      }
      log.print();
      for (const std::string& quantity : log.quantities()) {
        INFO(c.name << ": " << quantity);
        CHECK(log.max(quantity) < oracle::kTol);
      }
    }
  }
}

// A planar base (--base planar: joints base_x, base_y along the world's axes and base_yaw, the
// root link on it) is three ordinary joints: MuJoCo gets them written into the URDF as slide, slide
// and hinge joints above the root, and every coordinate is the same on both sides.
TEST_CASE("planar base: kernels agree with MuJoCo on the URDF with the three joints written out", "[oracle][mujoco][floating]") {
  const std::string file = std::string(GENDYN_TEST_URDF_DIR) + "/tree_solo_arm.urdf";
  model::LoadOptions lo;
  lo.tree = true;
  lo.base = "planar";
  const model::RobotModel m = model::load_urdf(file, lo);
  REQUIRE(m.joints.size() == 13);
  REQUIRE(m.joints[2].name == "base_yaw");
  const gendyn_test::IrKernels k(m, {"frame_jacobians", "forward_dynamics"});
  const int n = k.d.dof;

  std::ifstream in(file);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto end = xml.find('>', xml.find("<robot"));
  const std::string carriage = "<inertial><mass value=\"1e-12\"/><inertia ixx=\"1e-12\" iyy=\"1e-12\" izz=\"1e-12\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>";
  xml.insert(end + 1, "<mujoco><compiler fusestatic=\"false\" discardvisual=\"true\"/></mujoco><link name=\"world\"/>"
                      // MuJoCo wants mass on every moving body: 1e-12 kg carriages, which no figure below can see.
                      "<link name=\"cx\">" + carriage + "</link><link name=\"cy\">" + carriage + "</link>"
                      "<joint name=\"base_x\" type=\"prismatic\"><parent link=\"world\"/><child link=\"cx\"/><axis xyz=\"1 0 0\"/>"
                      "<limit lower=\"-10\" upper=\"10\" effort=\"1\" velocity=\"1\"/></joint>"
                      "<joint name=\"base_y\" type=\"prismatic\"><parent link=\"cx\"/><child link=\"cy\"/><axis xyz=\"0 1 0\"/>"
                      "<limit lower=\"-10\" upper=\"10\" effort=\"1\" velocity=\"1\"/></joint>"
                      "<joint name=\"base_yaw\" type=\"continuous\"><parent link=\"cy\"/><child link=\"base_link\"/><axis xyz=\"0 0 1\"/></joint>");
  const fs::path copy = fs::temp_directory_path() / ("gendyn_planar_" + std::to_string(::getpid()) + ".urdf");
  std::ofstream(copy) << xml;
  char error[1000] = "";
  std::unique_ptr<mjModel, MjDeleter> mm(mj_loadXML(copy.c_str(), nullptr, error, sizeof error));
  fs::remove(copy);
  INFO("mj_loadXML: " << error);
  REQUIRE(mm);
  std::unique_ptr<mjData, MjDeleter> md(mj_makeData(mm.get()));
  mm->opt.gravity[2] = -9.81;
  mm->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_CONTACT | mjDSBL_FRICTIONLOSS | mjDSBL_LIMIT;
  for (int i = 0; i < mm->nv; ++i) mm->dof_damping[i] = mm->dof_armature[i] = 0.0;
  REQUIRE(mm->nv == n + 1);  // MuJoCo's mimic finger is a joint of its own
  // T: MuJoCo's velocities from the kernels' (by joint name; the mimic follows its master).
  const std::vector<int> ind = m.independent_joints();
  MatrixXd T = MatrixXd::Zero(mm->nv, n);
  struct QMap {
    int qadr, coord;
    double a, b;  // qpos = a q[coord] + b
  };
  std::vector<QMap> qmap;
  for (int j = 0; j < mm->njnt; ++j) {
    const std::string name = mj_id2name(mm.get(), mjOBJ_JOINT, j);
    const auto it = std::find_if(m.joints.begin(), m.joints.end(), [&](const model::Joint& mj) { return mj.name == name; });
    REQUIRE(it != m.joints.end());
    const model::Coupling& cp = it->coupling;
    const int master = cp.master >= 0 ? cp.master : static_cast<int>(it - m.joints.begin());
    const int coord = static_cast<int>(std::find(ind.begin(), ind.end(), master) - ind.begin());
    T(mm->jnt_dofadr[j], coord) = cp.master >= 0 ? cp.multiplier : 1.0;
    qmap.push_back({mm->jnt_qposadr[j], coord, cp.master >= 0 ? cp.multiplier : 1.0, cp.master >= 0 ? cp.offset : 0.0});
  }
  std::mt19937_64 rng(oracle::kSeed);
  std::uniform_real_distribution<double> u(-1, 1);
  oracle::ErrorLog log("planar tree_solo_arm");
  for (int s = 0; s < oracle::kStates; ++s) {
    VectorXd q(n), v(n), a(n);
    for (int i = 0; i < n; ++i) {
      q(i) = (m.joints[static_cast<std::size_t>(ind[static_cast<std::size_t>(i)])].type == model::JointType::kPrismatic && i > 1 ? 0.01 : 1.5) * u(rng);
      v(i) = 2 * u(rng);
      a(i) = 5 * u(rng);
    }
    for (const QMap& j : qmap) md->qpos[j.qadr] = j.a * q(j.coord) + j.b;
    const VectorXd qvel = T * v, qacc = T * a;
    for (int i = 0; i < mm->nv; ++i) {
      md->qvel[i] = qvel(i);
      md->qacc[i] = qacc(i);
    }
    mj_inverse(mm.get(), md.get());
    std::vector<mjtNum> dense(static_cast<std::size_t>(mm->nv * mm->nv));
    mj_fullM(mm.get(), dense.data(), md->qM);
    const MatrixXd Mmj = Eigen::Map<RowMajor>(dense.data(), mm->nv, mm->nv);
    log.add("tau", oracle::rel_error(k.tau_at(q, v, a), T.transpose() * Eigen::Map<VectorXd>(md->qfrc_inverse, mm->nv)));
    log.add("M", oracle::rel_error(k.M_at(q), T.transpose() * Mmj * T));
    const std::vector<double> Tk = k.eval(k.T, q);
    for (std::size_t f = 0; f < k.d.transforms.size(); ++f) {
      const std::string fname = f < m.links.size() ? m.links[f].name : f == m.links.size() ? m.tool.name : m.frames[f - m.links.size() - 1].name;
      const int b = mj_name2id(mm.get(), mjOBJ_BODY, fname.c_str());
      if (b < 0) continue;
      MatrixXd ref = MatrixXd::Identity(4, 4);
      ref.topLeftCorner<3, 3>() = Eigen::Map<const RowMajor>(md->xmat + 9 * b, 3, 3);
      ref.topRightCorner<3, 1>() = Eigen::Map<const Vector3d>(md->xpos + 3 * b);
      log.add("pose", oracle::rel_error(Eigen::Map<const RowMajor>(Tk.data() + 16 * f, 4, 4), ref));
    }
  }
  log.print();
  for (const std::string& quantity : log.quantities()) {
    INFO(quantity);
    CHECK(log.max(quantity) < oracle::kTol);
  }
}
