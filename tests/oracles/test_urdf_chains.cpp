// Issue 14, "every chain agrees with KDL and MuJoCo": each test URDF of tests/urdf/ is loaded with
// gendyn's URDF loader (gendyn::model::load_urdf), and its kernels (inverse_dynamics, mass_matrix,
// gravity, transforms; derived, lowered and run through the default pipeline, then evaluated
// in-process on the IR) are compared at kStates random states with two oracles that read the same
// file independently of the loader:
//
//  * Orocos KDL: a KDL::Tree built here straight from urdfdom (Debian 12 has no kdl_parser), with
//    every joint of the file: TreeIdSolver_RNE for τ, M (by columns) and G, and
//    TreeFkSolverPos_recursive for the pose of every frame the transforms kernel gives.
//  * MuJoCo 2.2.2: mj_loadXML of the URDF file itself (MuJoCo fuses the fixed joints and ignores
//    <mimic>): mj_inverse, mj_fullM, qfrc_bias and the poses of the links that survive as bodies;
//    and of a copy with <mujoco><compiler fusestatic="false"/></mujoco>, where every link is a
//    body, so every frame's pose is compared.
//
// Both oracles see the whole tree: chain joints at the state (a mimic joint at multiplier·q +
// offset of the joint it mimics, its rates scaled), the joints off the chain at their lock
// position (LoadOptions::locks, else 0; a mimic joint off the chain at its relation to its
// master) at rest. The kernels' coordinates are the independent chain joints, so the oracles'
// generalised forces are projected onto them: τ_k = Σ_j (∂q_j/∂q_k) τ_j, M = Gᵀ M_f G.
//
// Not compared: friction (URDF <dynamics damping friction> becomes MuJoCo's damping and
// frictionloss; the kernels are derived with friction off, MuJoCo's damping is zeroed and its
// constraints, frictionloss included, disabled), joint limits.
//
// Tolerances (relative, max norm; see oracle_support.hpp and Log below), against KDL and for
// MuJoCo's poses:
//  * LoadOptions::snap_tolerance = 0 (the file's values kept): 1e-12 at every state; the kernels
//    are the file's robot to rounding (measured worst ~3e-15).
//  * The default (angles within 1e-9 rad of a right angle snapped): the kernels' robot has exact
//    right angles where the file writes 11 digits, ~4.9e-12 rad away, so it is another robot by
//    that much: 1e-10 of each quantity's size over the sample (measured worst 2.0e-11, the UR5's
//    tool0 pose, four snapped angles deep). Per state, relative to the value at that state, the
//    same absolute difference is up to 4.4e-10 (gripper_arm G; UR5 G 1.0e-10) at poses where G is
//    nearly zero; printed, not checked.
// MuJoCo's τ, M and G: kMujocoDynTol (below) at every state, either setting.

#include <catch2/catch.hpp>
#include <kdl/frames.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <mujoco/mujoco.h>
#include <unistd.h>
#include <urdf_parser/urdf_parser.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "gendyn/ir/graph.hpp"
#include "gendyn/model/load.hpp"
#include "gendyn/passes/pipeline.hpp"
#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/lower.hpp"
#include "support/ir_kernels.hpp"
#include "oracles/oracle_support.hpp"

namespace {

using namespace gendyn;
using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::MatrixXd;
using Eigen::VectorXd;
namespace fs = std::filesystem;
namespace oracle = gendyn_test::oracle;

constexpr int kStates = oracle::kStates;  // 200
constexpr double kTolSnapped = 1e-10;     // default loading (right angles snapped)
constexpr double kTolExact = 1e-12;       // snap_tolerance = 0
// MuJoCo diagonalises every inertia tensor (the file's full tensors, and the sums of links fused
// through fixed joints) with an iterative eigen-solver (~3e-8 accurate in general) and keeps
// principal moments and a quaternion, so its τ, M and G agree only to that order: 1e-6 relative
// per state. Measured worst (200 states, every case, printed as the "MuJoCo" lines): 5.2e-10
// (gripper_arm τ; its links carry products of inertia and fused children), 2.4e-10 (its M); the
// UR5 and the finger, without products of inertia, agree to ~2e-15 with snapping off.
constexpr double kMujocoDynTol = 1e-6;

// A file of tests/urdf/, or (an absolute path) one named by GENDYN_ORACLE_URDFS.
std::string urdf_path(const std::string& file) { return file.front() == '/' ? file : std::string(GENDYN_TEST_URDF_DIR) + "/" + file; }

// ---------------------------------------------------------------------------------------------
// gendyn: the kernels of a loaded model, evaluated on the IR.

// The model as loaded, and its core kernels (tests/support/ir_kernels.hpp), friction off as the
// oracles have none.
struct Kernels : gendyn_test::IrKernels {
  explicit Kernels(model::RobotModel model) : IrKernels(model, {}, no_friction()), m(std::move(model)) {}
  static sym::DeriveOptions no_friction() {
    sym::DeriveOptions o;
    o.friction = false;
    return o;
  }
  model::RobotModel m;
};

std::shared_ptr<const Kernels> make_kernels(const std::string& file, const model::LoadOptions& opt) {
  return std::make_shared<Kernels>(model::load_urdf(urdf_path(file), opt));
}

std::string options_key(const std::string& file, const model::LoadOptions& opt) {
  std::ostringstream s;
  s.precision(17);
  s << file << "|tip=" << opt.tip << "|root=" << opt.root << "|snap=" << opt.snap_tolerance << "|tree=" << opt.tree;
  for (const auto& [j, v] : opt.locks) s << "|" << j << "=" << v;
  return s.str();
}

// Derivations are the slow part; each (file, options) is derived once per run.
std::shared_ptr<const Kernels> kernels_of(const std::string& file, const model::LoadOptions& opt) {
  static std::map<std::string, std::shared_ptr<const Kernels>> cache;
  const std::string key = options_key(file, opt);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, make_kernels(file, opt)).first;
  return it->second;
}

// Frame f (4x4) of a transforms kernel's output.
Matrix4d frame_of(const std::vector<double>& t, std::size_t f) {
  Matrix4d r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r(i, j) = t[16 * f + static_cast<std::size_t>(4 * i + j)];
  return r;
}

VectorXd vec(const std::vector<double>& v) {
  return Eigen::Map<const VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

MatrixXd row_major(const std::vector<double>& v, int rows, int cols) {
  MatrixXd r(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) r(i, j) = v[static_cast<std::size_t>(i * cols + j)];
  return r;
}

// The names of the transforms kernel's frames, in its order: the link frame of every chain joint,
// the tool, the named frames.
std::vector<std::string> frame_names(const model::RobotModel& m) {
  std::vector<std::string> r;
  for (const auto& l : m.links) r.push_back(l.name);
  r.push_back(m.tool.name);
  for (const auto& f : m.frames) r.push_back(f.name);
  return r;
}

// Worst errors per quantity over the states: `rel`, the largest per-state relative error
// (oracle::rel_error: to the reference's max norm at that state), and `scaled`, the largest
// absolute error relative to the quantity's size over the whole sample (the largest max norm of
// the reference over the states). A change of the model's geometry (the loader's snapping of
// right angles) changes every kernel by about its size times the angle, so `scaled` is the
// measure for it; at a state where a quantity is nearly zero (G of an arm nearly upright) the
// per-state relative error of the same absolute change is larger.
class Log {
 public:
  explicit Log(std::string title) : title_(std::move(title)) {}
  void add(const std::string& quantity, const MatrixXd& got, const MatrixXd& want) {
    auto [it, inserted] = stats_.try_emplace(quantity);
    if (inserted) order_.push_back(quantity);
    Stat& st = it->second;
    st.rel = std::max(st.rel, finite_or_inf(oracle::rel_error(got, want)));
    const bool same_shape = got.rows() == want.rows() && got.cols() == want.cols() && want.size() > 0;
    st.abs = std::max(st.abs, same_shape ? finite_or_inf((got - want).cwiseAbs().maxCoeff())
                                         : std::numeric_limits<double>::infinity());
    if (same_shape) st.scale = std::max(st.scale, want.cwiseAbs().maxCoeff());
  }
  double rel(const std::string& quantity) const { return stats_.at(quantity).rel; }
  double scaled(const std::string& quantity) const {
    const Stat& st = stats_.at(quantity);
    return st.abs / std::max(st.scale, oracle::kFloor);
  }
  const std::vector<std::string>& quantities() const { return order_; }
  void print(const std::string& prefix) const {
    std::cout << prefix << title_ << " (per-state relative / relative to the sample's scale):";
    for (const auto& q : order_) std::cout << "  " << q << " " << rel(q) << " / " << scaled(q);
    std::cout << "\n";
  }

 private:
  struct Stat {
    double rel = 0.0, abs = 0.0, scale = 0.0;
  };
  static double finite_or_inf(double x) { return std::isfinite(x) ? x : std::numeric_limits<double>::infinity(); }
  std::string title_;
  std::map<std::string, Stat> stats_;
  std::vector<std::string> order_;
};

// ---------------------------------------------------------------------------------------------
// The file as urdfdom reads it: the chain the loader chose, located in the tree, and every
// moving joint's position at a state of the kernels' coordinates.

struct UrdfChain {
  urdf::ModelInterfaceSharedPtr u;
  std::vector<std::string> moving;  // every non-fixed joint of the file (URDF names)
  std::vector<std::string> chain;   // the model's chain joints, URDF names, in chain order
  // q_f = Gq q + b over the chain joints; Gq = ∂q_f/∂q (nf x n).
  MatrixXd Gq;
  VectorXd b;
  std::map<std::string, double> locked;  // joints off the chain: their position
  std::vector<bool> prismatic;           // per independent coordinate
  // The URDF link whose frame each frame of the transforms kernel is (frame_names order): the
  // link of the same name; a tool named "tool" (the tip is the last chain link itself, whose name
  // the link frame has) is that link.
  std::vector<std::string> frame_links;
};

bool is_moving(const urdf::Joint& j) { return j.type != urdf::Joint::FIXED; }

UrdfChain urdf_chain(const std::string& file, const model::RobotModel& m, const model::LoadOptions& opt) {
  UrdfChain c;
  c.u = urdf::parseURDFFile(urdf_path(file));
  REQUIRE(c.u != nullptr);
  for (const auto& [name, j] : c.u->joints_)
    if (is_moving(*j)) c.moving.push_back(name);
  const int nf = m.dof();
  REQUIRE(nf > 0);
  // The model's joint i is the file's joint whose child is link i (joint names in the model may
  // be sanitized, link names are not): for a chain the path up from its last link, for a tree
  // (LoadOptions::tree) every moving joint.
  for (int i = 0; i < nf; ++i) {
    const std::string& link = m.links[static_cast<std::size_t>(i)].name;
    std::string joint;
    for (const auto& [name, j] : c.u->joints_)
      if (j->child_link_name == link) joint = name;
    INFO("model link " << link);
    REQUIRE(!joint.empty());
    c.chain.push_back(joint);
  }
  REQUIRE(static_cast<int>(c.chain.size()) == nf);
  std::map<std::string, int> chain_index;
  for (int i = 0; i < nf; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const urdf::JointConstSharedPtr j = c.u->getJoint(c.chain[ui]);
    INFO("chain joint " << i << ": URDF '" << j->name << "', model '" << m.joints[ui].name << "'");
    CHECK(j->child_link_name == m.links[ui].name);
    CHECK((j->type == urdf::Joint::PRISMATIC) == (m.joints[ui].type == model::JointType::kPrismatic));
    chain_index[j->name] = i;
  }

  // Couplings, from the file's <mimic> (and checked against the model's).
  std::vector<int> slot(static_cast<std::size_t>(nf), -1);
  int n = 0;
  for (int i = 0; i < nf; ++i) {
    const urdf::JointConstSharedPtr j = c.u->getJoint(c.chain[static_cast<std::size_t>(i)]);
    if (!j->mimic || chain_index.count(j->mimic->joint_name) == 0) slot[static_cast<std::size_t>(i)] = n++;
  }
  REQUIRE(m.independent_joints().size() == static_cast<std::size_t>(n));
  c.Gq = MatrixXd::Zero(nf, n);
  c.b = VectorXd::Zero(nf);
  for (int i = 0; i < nf; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const urdf::JointConstSharedPtr j = c.u->getJoint(c.chain[ui]);
    const model::Coupling& mc = m.joints[ui].coupling;
    INFO("chain joint " << j->name);
    if (slot[ui] >= 0) {
      CHECK(mc.master < 0);
      CHECK(m.independent_joints()[static_cast<std::size_t>(slot[ui])] == i);
      c.Gq(i, slot[ui]) = 1.0;
      c.prismatic.push_back(j->type == urdf::Joint::PRISMATIC);
      continue;
    }
    const int master = chain_index.at(j->mimic->joint_name);
    REQUIRE(slot[static_cast<std::size_t>(master)] >= 0);  // no mimic of a mimic joint here
    CHECK(mc.master == master);
    CHECK(mc.multiplier == j->mimic->multiplier);
    CHECK(mc.offset == j->mimic->offset);
    c.Gq(i, slot[static_cast<std::size_t>(master)]) = j->mimic->multiplier;
    c.b(i) = j->mimic->offset;
  }

  // Everything off the chain is locked: at opt.locks, else 0; a mimic joint at its relation.
  std::function<double(const std::string&)> lock = [&](const std::string& name) -> double {
    const auto given = opt.locks.find(name);
    if (given != opt.locks.end()) return given->second;
    const urdf::JointConstSharedPtr j = c.u->getJoint(name);
    if (j->mimic) {
      REQUIRE(chain_index.count(j->mimic->joint_name) == 0);  // (no off-chain joint mimics the chain here)
      return j->mimic->multiplier * lock(j->mimic->joint_name) + j->mimic->offset;
    }
    return 0.0;
  };
  for (const auto& name : c.moving)
    if (chain_index.count(name) == 0) c.locked[name] = lock(name);

  for (const std::string& f : frame_names(m)) {
    if (c.u->getLink(f)) {
      c.frame_links.push_back(f);
      continue;
    }
    INFO("frame '" << f << "' is no link of the file");
    REQUIRE(f == m.tool.name);
    CHECK(f == "tool");
    c.frame_links.push_back(m.links[static_cast<std::size_t>(m.tool_link() - 1)].name);
  }
  return c;
}

// Every moving joint of the file at a state of the kernels' coordinates: name -> value.
struct TreeState {
  std::map<std::string, double> q, qd, qdd;
};

TreeState tree_state(const UrdfChain& c, const VectorXd& q, const VectorXd& qd, const VectorXd& qdd) {
  TreeState s;
  const VectorXd qf = c.Gq * q + c.b, qdf = c.Gq * qd, qddf = c.Gq * qdd;
  for (std::size_t i = 0; i < c.chain.size(); ++i) {
    const auto ei = static_cast<Eigen::Index>(i);
    s.q[c.chain[i]] = qf(ei);
    s.qd[c.chain[i]] = qdf(ei);
    s.qdd[c.chain[i]] = qddf(ei);
  }
  for (const auto& [name, v] : c.locked) {
    s.q[name] = v;
    s.qd[name] = 0.0;
    s.qdd[name] = 0.0;
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// KDL: the tree of the file, converted from urdfdom as kdl_parser does it.

KDL::Vector to_kdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }

KDL::Frame to_kdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    to_kdl(p.position));
}

// The segment's joint: KDL's axis and origin are in the parent link's frame (the joint's origin
// transform f_tip follows the motion).
KDL::Joint to_kdl(const urdf::Joint& j) {
  const KDL::Frame o = to_kdl(j.parent_to_joint_origin_transform);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS: return KDL::Joint(j.name, o.p, o.M * to_kdl(j.axis), KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC: return KDL::Joint(j.name, o.p, o.M * to_kdl(j.axis), KDL::Joint::TransAxis);
    case urdf::Joint::FIXED: return KDL::Joint(j.name, KDL::Joint::None);
    default: FAIL("joint '" << j.name << "': type " << j.type << " not in the test files"); return KDL::Joint();
  }
}

// Mass, COM in the link frame, and the inertia about the COM rotated from the inertial frame into
// the link frame (R I Rᵀ, R the inertial origin's rotation).
KDL::RigidBodyInertia to_kdl(const urdf::InertialSharedPtr& in) {
  if (!in) return KDL::RigidBodyInertia::Zero();
  const KDL::Frame o = to_kdl(in->origin);
  Matrix3d r, ic;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) r(a, b) = o.M(static_cast<unsigned>(a), static_cast<unsigned>(b));
  ic << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
  const Matrix3d i = r * ic * r.transpose();
  return KDL::RigidBodyInertia(in->mass, o.p,
                               KDL::RotationalInertia(i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2), i(1, 2)));
}

struct KdlOracle {
  explicit KdlOracle(const urdf::ModelInterface& u) : tree(u.getRoot()->name) {
    std::function<void(const urdf::LinkConstSharedPtr&)> add = [&](const urdf::LinkConstSharedPtr& link) {
      for (const urdf::LinkSharedPtr& child : link->child_links) {
        const urdf::Joint& j = *child->parent_joint;
        REQUIRE(tree.addSegment(KDL::Segment(child->name, to_kdl(j), to_kdl(j.parent_to_joint_origin_transform),
                                             to_kdl(child->inertial)),
                                link->name));
        add(child);
      }
    };
    add(u.getRoot());
    for (const auto& [name, element] : tree.getSegments()) {
      const KDL::Joint& j = GetTreeElementSegment(element).getJoint();
      if (j.getType() != KDL::Joint::None) q_nr[j.getName()] = GetTreeElementQNr(element);
      f_ext[name] = KDL::Wrench::Zero();
    }
    REQUIRE(q_nr.size() == tree.getNrOfJoints());
    rne_g = std::make_unique<KDL::TreeIdSolver_RNE>(tree, KDL::Vector(0, 0, -9.81));
    rne_0 = std::make_unique<KDL::TreeIdSolver_RNE>(tree, KDL::Vector::Zero());
    fk = std::make_unique<KDL::TreeFkSolverPos_recursive>(tree);
  }
  KdlOracle(const KdlOracle&) = delete;
  KdlOracle& operator=(const KdlOracle&) = delete;

  KDL::JntArray array(const std::map<std::string, double>& v) const {
    KDL::JntArray a(tree.getNrOfJoints());
    REQUIRE(v.size() == q_nr.size());
    for (const auto& [name, x] : v) a(q_nr.at(name)) = x;
    return a;
  }
  // Joint torques of every moving joint, by name.
  std::map<std::string, double> tau(const TreeState& s, bool gravity) {
    KDL::JntArray t(tree.getNrOfJoints());
    REQUIRE((gravity ? rne_g : rne_0)->CartToJnt(array(s.q), array(s.qd), array(s.qdd), f_ext, t) >= 0);
    std::map<std::string, double> r;
    for (const auto& [name, i] : q_nr) r[name] = t(i);
    return r;
  }
  Matrix4d pose(const TreeState& s, const std::string& segment) {
    KDL::Frame f;
    const int rc = fk->JntToCart(array(s.q), f, segment);
    INFO("KDL pose of '" << segment << "'");
    REQUIRE(rc >= 0);
    Matrix4d t = Matrix4d::Identity();
    for (unsigned r = 0; r < 3; ++r) {
      for (unsigned cc = 0; cc < 3; ++cc) t(r, cc) = f.M(r, cc);
      t(r, 3) = f.p(r);
    }
    return t;
  }

  KDL::Tree tree;
  std::map<std::string, unsigned> q_nr;
  KDL::WrenchMap f_ext;
  std::unique_ptr<KDL::TreeIdSolver_RNE> rne_g, rne_0;
  std::unique_ptr<KDL::TreeFkSolverPos_recursive> fk;
};

// Generalised forces on the kernels' coordinates: Gqᵀ τ_chain.
VectorXd project(const UrdfChain& c, const std::map<std::string, double>& tau) {
  VectorXd t(static_cast<Eigen::Index>(c.chain.size()));
  for (std::size_t i = 0; i < c.chain.size(); ++i) t(static_cast<Eigen::Index>(i)) = tau.at(c.chain[i]);
  return c.Gq.transpose() * t;
}

// ---------------------------------------------------------------------------------------------
// MuJoCo.

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, DataDeleter>;

MjModelPtr mj_load(const std::string& path) {
  char error[1000] = "";
  MjModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  INFO("mj_loadXML(" << path << "): " << error);
  REQUIRE(m != nullptr);
  return m;
}

// A copy of the URDF for MuJoCo, in the temp directory, removed with this object: without its
// <visual> and <collision> elements (the meshes of a public description are not here; no oracle
// quantity depends on them) and, when `unfused`, with every link kept as a body (MuJoCo's
// <mujoco> extension element).
class MujocoCopy {
 public:
  MujocoCopy(const std::string& file, bool unfused) {
    static std::atomic<int> counter{0};
    std::ifstream in(urdf_path(file));
    std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const char* tag : {"visual", "collision"}) {
      const std::string open = std::string("<") + tag, close = std::string("</") + tag + ">";
      for (std::size_t b; (b = xml.find(open + ">")) != std::string::npos || (b = xml.find(open + " ")) != std::string::npos;) {
        const std::size_t gt = xml.find('>', b);
        REQUIRE(gt != std::string::npos);
        const std::size_t e = xml[gt - 1] == '/' ? gt + 1 : xml.find(close, b) + close.size();
        REQUIRE(e > b);
        xml.erase(b, e - b);
      }
    }
    if (unfused) {
      const auto robot = xml.find("<robot");
      REQUIRE(robot != std::string::npos);
      const auto end = xml.find('>', robot);
      REQUIRE(end != std::string::npos);
      xml.insert(end + 1, "<mujoco><compiler fusestatic=\"false\" discardvisual=\"true\"/></mujoco>");
    }
    path_ = fs::temp_directory_path() / ("gendyn_mujoco_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" +
                                         fs::path(file).filename().string());
    std::ofstream(path_) << xml;
  }
  ~MujocoCopy() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  MujocoCopy(const MujocoCopy&) = delete;
  MujocoCopy& operator=(const MujocoCopy&) = delete;
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

struct MujocoOracle {
  MujocoOracle(const std::string& path, const UrdfChain& c) : m(mj_load(path)) {
    REQUIRE(m->nq == static_cast<int>(c.moving.size()));
    REQUIRE(m->nv == m->nq);
    CHECK(m->neq == 0);  // MuJoCo 2.2.2 ignores <mimic>: the coupling is imposed here
    for (const auto& name : c.moving) {
      const int id = mj_name2id(m.get(), mjOBJ_JOINT, name.c_str());
      INFO("MuJoCo joint '" << name << "'");
      REQUIRE(id >= 0);
      qadr[name] = m->jnt_qposadr[id];
      vadr[name] = m->jnt_dofadr[id];
    }
    for (std::size_t i = 0; i < c.chain.size(); ++i) chain_dofs.push_back(vadr.at(c.chain[i]));
    m->opt.gravity[0] = 0.0;
    m->opt.gravity[1] = 0.0;
    m->opt.gravity[2] = -9.81;
    m->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_CONTACT | mjDSBL_FRICTIONLOSS | mjDSBL_LIMIT;
    for (int i = 0; i < m->nv; ++i) {
      m->dof_damping[i] = 0.0;  // the kernels are compared without friction
      m->dof_frictionloss[i] = 0.0;
      m->dof_armature[i] = 0.0;
    }
    for (int j = 0; j < m->njnt; ++j) m->jnt_stiffness[j] = 0.0;
    d.reset(mj_makeData(m.get()));
  }

  void inverse(const TreeState& s) {
    for (const auto& [name, a] : qadr) d->qpos[a] = s.q.at(name);
    for (const auto& [name, a] : vadr) {
      d->qvel[a] = s.qd.at(name);
      d->qacc[a] = s.qdd.at(name);
    }
    mj_inverse(m.get(), d.get());
  }
  // A per-dof vector restricted to the chain dofs, projected on the kernels' coordinates.
  VectorXd project(const UrdfChain& c, const mjtNum* v) const {
    VectorXd t(static_cast<Eigen::Index>(chain_dofs.size()));
    for (std::size_t i = 0; i < chain_dofs.size(); ++i) t(static_cast<Eigen::Index>(i)) = v[chain_dofs[i]];
    return c.Gq.transpose() * t;
  }
  MatrixXd mass(const UrdfChain& c) const {
    std::vector<mjtNum> dense(static_cast<std::size_t>(m->nv * m->nv));
    mj_fullM(m.get(), dense.data(), d->qM);
    const auto nf = static_cast<Eigen::Index>(chain_dofs.size());
    MatrixXd mf(nf, nf);
    for (Eigen::Index r = 0; r < nf; ++r)
      for (Eigen::Index cc = 0; cc < nf; ++cc)
        mf(r, cc) = dense[static_cast<std::size_t>(chain_dofs[static_cast<std::size_t>(r)] * m->nv +
                                                   chain_dofs[static_cast<std::size_t>(cc)])];
    return c.Gq.transpose() * mf * c.Gq;
  }
  // The body's pose, or false when the link is not a body of this model.
  bool pose(const std::string& body, Matrix4d& t) const {
    const int id = mj_name2id(m.get(), mjOBJ_BODY, body.c_str());
    if (id <= 0) return false;
    t = Matrix4d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int cc = 0; cc < 3; ++cc) t(r, cc) = d->xmat[9 * id + 3 * r + cc];
      t(r, 3) = d->xpos[3 * id + r];
    }
    return true;
  }

  MjModelPtr m;
  MjDataPtr d;
  std::map<std::string, int> qadr, vadr;
  std::vector<int> chain_dofs;
};

// ---------------------------------------------------------------------------------------------
// The comparison of one (file, options) case.

struct Case {
  std::string label;
  std::string file;
  model::LoadOptions opt;
  bool mujoco_may_refuse = false;  // a public file MuJoCo rejects (massless moving bodies, A + B < C)
};

std::vector<Case> cases() {
  std::vector<Case> r;
  r.push_back({"ur5_ros_style", "ur5_ros_style.urdf", {}});
  r.push_back({"gripper_arm", "gripper_arm.urdf", {}});
  {
    model::LoadOptions o;
    o.locks = {{"sensor_pan", 0.4}, {"finger_joint1", 0.02}};
    r.push_back({"gripper_arm locks sensor_pan=0.4 finger_joint1=0.02", "gripper_arm.urdf", o});
  }
  {
    model::LoadOptions o;
    o.tip = "hand_tcp";
    r.push_back({"gripper_arm tip=hand_tcp", "gripper_arm.urdf", o});
  }
  {
    model::LoadOptions o;
    o.tip = "link2";
    r.push_back({"gripper_arm tip=link2", "gripper_arm.urdf", o});
  }
  r.push_back({"mimic_chain", "mimic_chain.urdf", {}});
  {
    // A kinematic tree (issue 16): two legs and an arm with a mimic finger, every joint kept.
    model::LoadOptions o;
    o.tree = true;
    r.push_back({"tree_solo_arm (tree)", "tree_solo_arm.urdf", o});
    o.tip = "tool0";
    r.push_back({"tree_solo_arm (tree) tip=tool0", "tree_solo_arm.urdf", o});
  }
  // Descriptions that are not ours to ship (the public robots of issue 14), for a local run:
  // GENDYN_ORACLE_URDFS="/abs/panda.urdf,/abs/baxter.urdf:left_gripper,/abs/solo12.urdf+tree" (an
  // optional :TIP; +tree loads the whole kinematic tree).
  if (const char* extra = std::getenv("GENDYN_ORACLE_URDFS")) {
    std::stringstream ss(extra);
    for (std::string item; std::getline(ss, item, ',');) {
      if (item.empty()) continue;
      model::LoadOptions o;
      if (item.size() > 5 && item.compare(item.size() - 5, 5, "+tree") == 0) {
        o.tree = true;
        item.resize(item.size() - 5);
      }
      const auto colon = item.find(':');
      if (colon != std::string::npos) o.tip = item.substr(colon + 1);
      r.push_back({item + (o.tree ? " (tree)" : ""), item.substr(0, colon), o, true});
    }
  }
  return r;
}

struct Sampler {
  explicit Sampler(std::uint64_t seed) : rng(seed) {}
  VectorXd q(const std::vector<bool>& prismatic) {
    VectorXd v(static_cast<Eigen::Index>(prismatic.size()));
    for (std::size_t i = 0; i < prismatic.size(); ++i)
      v(static_cast<Eigen::Index>(i)) = prismatic[i] ? uniform(-0.5, 0.5) : uniform(-M_PI, M_PI);
    return v;
  }
  VectorXd uniform_vec(std::size_t n, double a) {
    VectorXd v(static_cast<Eigen::Index>(n));
    for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = uniform(-a, a);
    return v;
  }
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  std::mt19937_64 rng;
};

struct Result {
  Log kdl{"KDL"}, mj{"MuJoCo"}, mj_unfused{"MuJoCo unfused"};
  int mj_frames = 0, mj_unfused_frames = 0;  // frames compared per state
};

Result compare(const Case& cs, bool exact) {
  model::LoadOptions opt = cs.opt;
  if (exact) opt.snap_tolerance = 0.0;
  const auto k = kernels_of(cs.file, opt);
  const model::RobotModel& m = k->m;
  const UrdfChain c = urdf_chain(cs.file, m, opt);
  const int n = static_cast<int>(c.Gq.cols());
  const std::vector<std::string> frames = frame_names(m);
  REQUIRE(k->T.outputs.size() == 16 * frames.size());
  std::string locked;
  for (const auto& [j, v] : c.locked) locked += " " + j + "=" + std::to_string(v);
  INFO("joints off the chain:" << locked);

  KdlOracle kdl(*c.u);
  const MujocoCopy fused_file(cs.file, false), unfused_file(cs.file, true);
  // MuJoCo refuses some public files (massless moving bodies, A + B < C): KDL alone then.
  std::vector<std::unique_ptr<MujocoOracle>> mujoco;
  bool refused = false;
  if (cs.mujoco_may_refuse) {
    char error[1000] = "";
    MjModelPtr probe(mj_loadXML(fused_file.str().c_str(), nullptr, error, sizeof error));
    refused = !probe;
    if (refused) WARN("MuJoCo refuses " << cs.file << " (" << error << "): KDL only");
  }
  if (!refused) {
    mujoco.push_back(std::make_unique<MujocoOracle>(fused_file.str(), c));
    mujoco.push_back(std::make_unique<MujocoOracle>(unfused_file.str(), c));
  }

  Result r;
  std::uint64_t seed = oracle::kSeed;  // a different sample per case (FNV-1a of its key)
  for (const char ch : options_key(cs.file, cs.opt)) seed = (seed ^ static_cast<unsigned char>(ch)) * 0x100000001b3ULL;
  Sampler s(seed);
  const VectorXd zero = VectorXd::Zero(n);
  for (int t = 0; t < kStates; ++t) {
    const VectorXd q = s.q(c.prismatic), qd = s.uniform_vec(static_cast<std::size_t>(n), 2.0),
                   qdd = s.uniform_vec(static_cast<std::size_t>(n), 5.0);
    const VectorXd tau = vec(k->eval(k->tau, q, qd, qdd));
    const MatrixXd M = row_major(k->eval(k->M, q, qd, qdd), n, n);
    const VectorXd G = vec(k->eval(k->G, q, qd, qdd));
    const std::vector<double> T = k->eval(k->T, q, qd, qdd);
    auto frame = [&](std::size_t f) { return frame_of(T, f); };
    const TreeState full = tree_state(c, q, qd, qdd), rest = tree_state(c, q, zero, zero);

    // KDL.
    r.kdl.add("tau", project(c, kdl.tau(full, true)), tau);
    r.kdl.add("G", project(c, kdl.tau(rest, true)), G);
    MatrixXd Mk(n, n);
    for (int col = 0; col < n; ++col)
      Mk.col(col) = project(c, kdl.tau(tree_state(c, q, zero, VectorXd::Unit(n, col)), false));
    r.kdl.add("M", Mk, M);
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const Matrix4d p = kdl.pose(full, c.frame_links[f]);
      r.kdl.add("T " + frames[f], p, frame(f));
      r.kdl.add("T", p, frame(f));
    }

    // MuJoCo, on the file and on the unfused copy.
    for (const auto& oracle : mujoco) {
      MujocoOracle* o = oracle.get();
      const bool fused = oracle == mujoco.front();
      Log& log = fused ? r.mj : r.mj_unfused;
      o->inverse(full);
      log.add("tau", o->project(c, o->d->qfrc_inverse), tau);
      log.add("M", o->mass(c), M);
      int compared = 0;
      for (std::size_t f = 0; f < frames.size(); ++f) {
        Matrix4d p;
        if (!o->pose(c.frame_links[f], p)) continue;
        ++compared;
        log.add("T " + frames[f], p, frame(f));
        log.add("T", p, frame(f));
      }
      (fused ? r.mj_frames : r.mj_unfused_frames) = compared;
      o->inverse(rest);
      log.add("G", o->project(c, o->d->qfrc_bias), G);
    }
  }
  if (refused) r.mj_frames = r.mj_unfused_frames = -1;
  return r;
}

}  // namespace

TEST_CASE("URDF chains: kernels agree with KDL and MuJoCo on every test URDF", "[oracle][urdf]") {
  for (const Case& cs : cases()) {
    for (bool exact : {false, true}) {
      DYNAMIC_SECTION(cs.label << (exact ? ", snap_tolerance 0" : ", default snapping")) {
        const Result r = compare(cs, exact);
        const std::string prefix = "URDF chain " + cs.label + (exact ? " (snap 0), " : " (default), ");
        r.kdl.print(prefix);
        r.mj.print(prefix);
        r.mj_unfused.print(prefix);
        // Snapping off: the kernels are the file's robot, to rounding (per state). Default: the
        // kernels' robot has exact right angles, ~5e-12 rad from the file's, measured against
        // each quantity's size over the sample (see Log).
        auto error = [&](const Log& log, const std::string& quantity) {
          return exact ? log.rel(quantity) : log.scaled(quantity);
        };
        const double tol = exact ? kTolExact : kTolSnapped;
        for (const auto& quantity : r.kdl.quantities()) {
          INFO("KDL, " << quantity << ": per state " << r.kdl.rel(quantity) << ", to the sample's scale "
                       << r.kdl.scaled(quantity));
          CHECK(error(r.kdl, quantity) <= tol);
        }
        for (const Log* log : {&r.mj, &r.mj_unfused}) {
          for (const auto& quantity : log->quantities()) {
            INFO((log == &r.mj ? "MuJoCo, " : "MuJoCo unfused, ")
                 << quantity << ": per state " << log->rel(quantity) << ", to the sample's scale " << log->scaled(quantity));
            if (quantity.rfind("T", 0) == 0)
              CHECK(error(*log, quantity) <= tol);
            else
              CHECK(log->rel(quantity) <= kMujocoDynTol);
          }
        }
        // The chain's link frames survive fusing; with fusestatic off every frame is a body but
        // the file's root (MuJoCo's world).
        const auto k = kernels_of(cs.file, cs.opt);
        if (r.mj_frames < 0) continue;  // MuJoCo refused the file (a public one, see Case)
        CHECK(r.mj_frames >= k->m.dof());
        CHECK(r.mj_unfused_frames >= static_cast<int>(frame_names(k->m).size()) - 1);
      }
    }
  }
}

TEST_CASE("URDF chains: default snapping and snap_tolerance 0 give kernels within 1e-10", "[oracle][urdf]") {
  for (const Case& cs : cases()) {
    DYNAMIC_SECTION(cs.label) {
      model::LoadOptions exact_opt = cs.opt;
      exact_opt.snap_tolerance = 0.0;
      const auto a = kernels_of(cs.file, cs.opt);
      const auto b = kernels_of(cs.file, exact_opt);
      REQUIRE(a->d.dof == b->d.dof);
      REQUIRE(a->T.outputs.size() == b->T.outputs.size());
      const int n = a->d.dof;
      std::vector<bool> prismatic;
      for (int i : a->m.independent_joints())
        prismatic.push_back(a->m.joints[static_cast<std::size_t>(i)].type == model::JointType::kPrismatic);
      Sampler s(oracle::kSeed ^ 0x5a5a);
      Log log("snapped vs exact");
      for (int t = 0; t < kStates; ++t) {
        const VectorXd q = s.q(prismatic), qd = s.uniform_vec(static_cast<std::size_t>(n), 2.0),
                       qdd = s.uniform_vec(static_cast<std::size_t>(n), 5.0);
        log.add("tau", vec(a->eval(a->tau, q, qd, qdd)), vec(b->eval(b->tau, q, qd, qdd)));
        log.add("M", row_major(a->eval(a->M, q, qd, qdd), n, n), row_major(b->eval(b->M, q, qd, qdd), n, n));
        log.add("G", vec(a->eval(a->G, q, qd, qdd)), vec(b->eval(b->G, q, qd, qdd)));
        const auto ta = a->eval(a->T, q, qd, qdd), tb = b->eval(b->T, q, qd, qdd);
        for (std::size_t f = 0; f < ta.size() / 16; ++f) log.add("T", frame_of(ta, f), frame_of(tb, f));
      }
      log.print("URDF chain " + cs.label + ", ");
      for (const auto& quantity : log.quantities()) {
        INFO(quantity << ": per state " << log.rel(quantity) << ", to the sample's scale " << log.scaled(quantity));
        CHECK(log.scaled(quantity) < 1e-10);
      }
      // The files with 11-digit right angles do snap something.
      CHECK(log.scaled("T") > 0.0);
    }
  }
}

TEST_CASE("URDF chains: gripper_arm.urdf's loader notes", "[oracle][urdf]") {
  const model::RobotModel m = model::load_urdf(urdf_path("gripper_arm.urdf"));
  std::string all;
  for (const auto& note : m.notes) all += note + "\n";
  INFO("notes:\n" << all);
  for (const char* fragment : {"robot_3dof_gripper_arm", "sensor_pan", "elbow_joint", "tool0", "1.5708", "--snap-angles=1e-05"}) {
    INFO("fragment '" << fragment << "'");
    CHECK(all.find(fragment) != std::string::npos);
  }
}
