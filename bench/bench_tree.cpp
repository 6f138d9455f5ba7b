// bench_tree: the kernels of the shipped dual-arm torso (models/dual_ur3.yaml: a kinematic tree of
// 13 joints, a waist and two UR3-class arms, fixed base) against the peers that take a tree, on
// the same URDF (models/urdf/dual_ur3.urdf), all timed in one run:
//   gendyn   generated dual_ur3_final kernels: inverse_dynamics; mass_matrix; the bias C(q, v) v + G
//            as inverse_dynamics at zero acceleration; forward_dynamics
//   numeric  the numeric tree baseline (rne_tree.hpp: RNEA, CRBA, the bias by RNEA without qdd, ABA
//            on fixed-size Eigen types, out of line) on the same model (dual_ur3.yaml, its numbers
//            from gendyn's loader), built with the benchmark flags
//   kdl      Orocos KDL 1.5.1 (Debian), a KDL::Tree built from urdfdom as kdl_parser builds it:
//            TreeIdSolver_RNE for inverse dynamics and the bias (KDL has no tree mass matrix or
//            forward dynamics solver)
//   mujoco   MuJoCo 2.2.2, mj_loadXML of the URDF, every link a body, contacts, constraints and
//            limits off: mj_inverse; mj_kinematics + mj_comPos + mj_crb + mj_fullM;
//            mj_kinematics + mj_comPos + mj_comVel + mj_rne; mj_forward
// 256 random states; each timed call copies its state in, as a user would. Before timing, every
// peer's result is compared with gendyn's (relative difference <= 1e-9, else exit status 1). This
// file includes KDL, so it is built for baseline x86-64 whatever GENDYN_BENCH_NATIVE says (Debian's
// KDL is an SSE2 build); the generated kernels it calls are built with the benchmark flags.
#include <benchmark/benchmark.h>
#include <kdl/tree.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>

#include <array>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "dual_ur3_final.hpp"
#include "gendyn/model/load.hpp"
#include "rne_tree.hpp"

namespace gendyn_bench {
namespace {

namespace K = dual_ur3_final;
constexpr int kN = K::kDof;
constexpr std::size_t kStates = 256;  // a power of two: cycled with a mask
constexpr double kAgreement = 1e-9;
using Vec = std::array<double, kN>;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

KDL::Vector kdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }
KDL::Frame kdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w), kdl(p.position));
}
// The joint's axis and origin in the parent link's frame; its origin transform follows the motion.
KDL::Joint kdl(const urdf::Joint& j) {
  const KDL::Frame o = kdl(j.parent_to_joint_origin_transform);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS: return KDL::Joint(j.name, o.p, o.M * kdl(j.axis), KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC: return KDL::Joint(j.name, o.p, o.M * kdl(j.axis), KDL::Joint::TransAxis);
    default: return KDL::Joint(j.name, KDL::Joint::None);
  }
}
// Mass, COM and the inertia about the COM in the link frame (R I Rᵀ by the inertial origin's R).
KDL::RigidBodyInertia kdl(const urdf::InertialSharedPtr& in) {
  if (!in) return KDL::RigidBodyInertia::Zero();
  const KDL::Frame o = kdl(in->origin);
  Eigen::Matrix3d r, ic;
  for (unsigned a = 0; a < 3; ++a)
    for (unsigned b = 0; b < 3; ++b) r(a, b) = o.M(a, b);
  ic << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
  const Eigen::Matrix3d i = r * ic * r.transpose();
  return KDL::RigidBodyInertia(in->mass, o.p, KDL::RotationalInertia(i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2), i(1, 2)));
}

struct Bench {
  std::vector<Vec> q, qd, qdd, tau;
  // KDL: the tree, its solvers, the states in its joint order.
  std::unique_ptr<KDL::Tree> tree;
  std::unique_ptr<KDL::TreeIdSolver_RNE> rne;
  std::vector<KDL::JntArray> kq, kqd, kqdd;
  KDL::JntArray kzero, kout;
  KDL::WrenchMap f_ext;
  std::array<unsigned, kN> kdl_index{};
  // MuJoCo, the states in its order (the URDF's joints are its qpos/qvel one for one).
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::array<int, kN> mj_index{};
  std::vector<Vec> mq, mqd, mqdd, mfrc;
  std::vector<double> full;
  // The numeric baseline.
  std::unique_ptr<NumericTree> num;

  ~Bench() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }

  bool setup(const std::string& urdf_path, const std::string& yaml_path) {
    try {
      num = std::make_unique<NumericTree>(gendyn::model::load_model(yaml_path));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_tree: no numeric baseline for %s: %s\n", yaml_path.c_str(), e.what());
      return false;
    }
    if (num->nv() != kN) {
      std::fprintf(stderr, "bench_tree: the numeric baseline of %s has %d coordinates\n", yaml_path.c_str(), num->nv());
      return false;
    }
    std::ifstream in(urdf_path);
    std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(xml);
    if (!u) return false;
    tree = std::make_unique<KDL::Tree>(u->getRoot()->name);
    std::function<bool(const urdf::LinkConstSharedPtr&)> add = [&](const urdf::LinkConstSharedPtr& link) {
      for (const urdf::LinkSharedPtr& child : link->child_links) {
        const urdf::Joint& j = *child->parent_joint;
        if (!tree->addSegment(KDL::Segment(child->name, kdl(j), kdl(j.parent_to_joint_origin_transform), kdl(child->inertial)), link->name))
          return false;
        if (!add(child)) return false;
      }
      return true;
    };
    if (!add(u->getRoot()) || tree->getNrOfJoints() != static_cast<unsigned>(kN)) {
      std::fprintf(stderr, "bench_tree: KDL tree of %s has %u joints\n", urdf_path.c_str(), tree->getNrOfJoints());
      return false;
    }
    std::map<std::string, unsigned> nr;
    for (const auto& [name, element] : tree->getSegments()) {
      const KDL::Joint& j = GetTreeElementSegment(element).getJoint();
      if (j.getType() != KDL::Joint::None) nr[j.getName()] = GetTreeElementQNr(element);
      f_ext[name] = KDL::Wrench::Zero();
    }
    for (int i = 0; i < kN; ++i) {
      const auto it = nr.find(K::kJointNames[i]);
      if (it == nr.end()) return false;
      kdl_index[static_cast<std::size_t>(i)] = it->second;
    }
    rne = std::make_unique<KDL::TreeIdSolver_RNE>(*tree, KDL::Vector(0, 0, -9.81));
    kzero = KDL::JntArray(kN);
    kout = KDL::JntArray(kN);

    const std::string copy = std::string("/tmp/gendyn_bench_tree_") + std::to_string(::getpid()) + ".urdf";
    {
      std::string mjxml = xml;
      const auto end = mjxml.find('>', mjxml.find("<robot"));
      mjxml.insert(end + 1, "<mujoco><compiler fusestatic=\"false\" discardvisual=\"true\"/></mujoco>");
      std::ofstream(copy) << mjxml;
    }
    char err[1000] = "";
    m = mj_loadXML(copy.c_str(), nullptr, err, sizeof err);
    std::remove(copy.c_str());
    if (!m || m->nv != kN) {
      std::fprintf(stderr, "bench_tree: MuJoCo cannot load %s: %s\n", urdf_path.c_str(), err);
      return false;
    }
    m->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_CONTACT | mjDSBL_FRICTIONLOSS | mjDSBL_LIMIT;
    for (int i = 0; i < kN; ++i) m->dof_damping[i] = m->dof_armature[i] = 0;
    m->opt.gravity[2] = -9.81;
    d = mj_makeData(m);
    full.resize(static_cast<std::size_t>(kN * kN));
    for (int i = 0; i < kN; ++i) {
      const int id = mj_name2id(m, mjOBJ_JOINT, K::kJointNames[i]);
      if (id < 0) return false;
      mj_index[static_cast<std::size_t>(i)] = m->jnt_dofadr[id];
    }

    Random r(0x74726565ull);  // "tree"
    for (std::size_t s = 0; s < kStates; ++s) {
      Vec a{}, b{}, c{}, t{};
      for (std::size_t i = 0; i < kN; ++i) {
        a[i] = r.uniform(-3, 3);
        b[i] = r.uniform(-2, 2);
        c[i] = r.uniform(-5, 5);
      }
      K::inverse_dynamics(a.data(), b.data(), c.data(), t.data());
      q.push_back(a), qd.push_back(b), qdd.push_back(c), tau.push_back(t);
      KDL::JntArray x(kN), y(kN), z(kN);
      Vec mx{}, my{}, mz{}, mt{};
      for (std::size_t i = 0; i < kN; ++i) {
        x(kdl_index[i]) = a[i], y(kdl_index[i]) = b[i], z(kdl_index[i]) = c[i];
        const auto j = static_cast<std::size_t>(mj_index[i]);
        mx[j] = a[i], my[j] = b[i], mz[j] = c[i], mt[j] = t[i];
      }
      kq.push_back(x), kqd.push_back(y), kqdd.push_back(z);
      mq.push_back(mx), mqd.push_back(my), mqdd.push_back(mz), mfrc.push_back(mt);
    }
    return true;
  }

  void kdl_id(std::size_t i) { rne->CartToJnt(kq[i], kqd[i], kqdd[i], f_ext, kout); }
  void kdl_bias(std::size_t i) { rne->CartToJnt(kq[i], kqd[i], kzero, f_ext, kout); }
  void put(std::size_t i, bool vel, bool acc, bool frc) const {
    mju_copy(d->qpos, mq[i].data(), kN);
    if (vel) mju_copy(d->qvel, mqd[i].data(), kN);
    if (acc) mju_copy(d->qacc, mqdd[i].data(), kN);
    if (frc) mju_copy(d->qfrc_applied, mfrc[i].data(), kN);
  }
  void mj_id(std::size_t i) const {
    put(i, true, true, false);
    mj_inverse(m, d);
  }
  void mj_mass(std::size_t i) {
    put(i, false, false, false);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);
    mj_fullM(m, full.data(), d->qM);
  }
  void mj_bias(std::size_t i) const {
    put(i, true, false, false);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_comVel(m, d);
    mj_rne(m, d, 0, d->qfrc_bias);
  }
  void mj_fd(std::size_t i) const {
    put(i, true, false, true);
    mj_forward(m, d);
  }

  // Every peer's result, in gendyn's joint order, against gendyn's.
  bool check() {
    constexpr int kChecks = 10;
    double worst[kChecks] = {};
    auto err = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
      return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
    };
    for (std::size_t s = 0; s < kStates; ++s) {
      Vec b{}, zero{}, f{};
      std::array<double, kN * kN> M{};
      K::mass_matrix(q[s].data(), M.data());
      K::inverse_dynamics(q[s].data(), qd[s].data(), zero.data(), b.data());
      K::forward_dynamics(q[s].data(), qd[s].data(), tau[s].data(), f.data());
      Eigen::VectorXd v(kN);
      auto from_kdl = [&] {
        for (std::size_t i = 0; i < kN; ++i) v(static_cast<Eigen::Index>(i)) = kout(kdl_index[i]);
        return v;
      };
      auto from_mj = [&](const double* x) {
        for (std::size_t i = 0; i < kN; ++i) v(static_cast<Eigen::Index>(i)) = x[mj_index[i]];
        return v;
      };
      const Eigen::Map<const Eigen::VectorXd> t(tau[s].data(), kN), bg(b.data(), kN), fg(f.data(), kN), a(qdd[s].data(), kN);
      kdl_id(s);
      worst[0] = std::max(worst[0], err(from_kdl(), t));
      kdl_bias(s);
      worst[1] = std::max(worst[1], err(from_kdl(), bg));
      mj_id(s);
      worst[2] = std::max(worst[2], err(from_mj(d->qfrc_inverse), t));
      mj_mass(s);
      Eigen::MatrixXd Mm(kN, kN);
      for (std::size_t r = 0; r < kN; ++r)
        for (std::size_t c = 0; c < kN; ++c)
          Mm(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = full[static_cast<std::size_t>(mj_index[r] * kN + mj_index[c])];
      worst[3] = std::max(worst[3], err(Mm, Eigen::Map<const RowMajor>(M.data(), kN, kN)));
      mj_bias(s);
      worst[4] = std::max(worst[4], err(from_mj(d->qfrc_bias), bg));
      mj_fd(s);
      worst[5] = std::max(worst[5], err(from_mj(d->qacc), fg));
      worst[5] = std::max(worst[5], err(fg, a));
      Vec x{};
      std::array<double, kN * kN> Mn{};
      num->inverse_dynamics(q[s].data(), qd[s].data(), qdd[s].data(), x.data());
      worst[6] = std::max(worst[6], err(Eigen::Map<const Eigen::VectorXd>(x.data(), kN), t));
      num->mass_matrix(q[s].data(), Mn.data());
      worst[7] = std::max(worst[7], err(Eigen::Map<const RowMajor>(Mn.data(), kN, kN), Eigen::Map<const RowMajor>(M.data(), kN, kN)));
      num->bias(q[s].data(), qd[s].data(), x.data());
      worst[8] = std::max(worst[8], err(Eigen::Map<const Eigen::VectorXd>(x.data(), kN), bg));
      num->forward_dynamics(q[s].data(), qd[s].data(), tau[s].data(), x.data());
      worst[9] = std::max(worst[9], err(Eigen::Map<const Eigen::VectorXd>(x.data(), kN), fg));
    }
    const char* names[kChecks] = {"kdl inverse_dynamics", "kdl bias", "mujoco inverse_dynamics", "mujoco mass_matrix",
                                  "mujoco bias", "mujoco forward_dynamics", "numeric inverse_dynamics",
                                  "numeric mass_matrix", "numeric bias", "numeric forward_dynamics"};
    bool ok = true;
    for (int k = 0; k < kChecks; ++k) {
      std::printf("  dual_ur3 %-24s %.1e\n", names[k], worst[k]);
      ok = ok && worst[k] <= kAgreement;
    }
    return ok;
  }
};

const char* const kOps[] = {"inverse_dynamics", "mass_matrix", "bias", "forward_dynamics"};
std::string name(const char* op, const char* impl) { return std::string("tree/dual_ur3/") + op + "/" + impl; }

void register_all(Bench& b) {
  const auto loop = [](auto fn) { return cycling(kStates, fn); };
  static Vec out, zero{};
  static std::array<double, kN * kN> M;
  add(name("inverse_dynamics", "gendyn"), loop([&b](std::size_t i) {
        K::inverse_dynamics(b.q[i].data(), b.qd[i].data(), b.qdd[i].data(), out.data());
        benchmark::DoNotOptimize(out);
      }));
  add(name("inverse_dynamics", "numeric"), loop([&b](std::size_t i) {
        b.num->inverse_dynamics(b.q[i].data(), b.qd[i].data(), b.qdd[i].data(), out.data());
        benchmark::DoNotOptimize(out);
      }));
  add(name("inverse_dynamics", "kdl"), loop([&b](std::size_t i) { b.kdl_id(i); }));
  add(name("inverse_dynamics", "mujoco"), loop([&b](std::size_t i) { b.mj_id(i); }));
  add(name("mass_matrix", "gendyn"), loop([&b](std::size_t i) {
        K::mass_matrix(b.q[i].data(), M.data());
        benchmark::DoNotOptimize(M);
      }));
  add(name("mass_matrix", "numeric"), loop([&b](std::size_t i) {
        b.num->mass_matrix(b.q[i].data(), M.data());
        benchmark::DoNotOptimize(M);
      }));
  add(name("mass_matrix", "mujoco"), loop([&b](std::size_t i) { b.mj_mass(i); }));
  add(name("bias", "gendyn"), loop([&b](std::size_t i) {
        K::inverse_dynamics(b.q[i].data(), b.qd[i].data(), zero.data(), out.data());
        benchmark::DoNotOptimize(out);
      }));
  add(name("bias", "numeric"), loop([&b](std::size_t i) {
        b.num->bias(b.q[i].data(), b.qd[i].data(), out.data());
        benchmark::DoNotOptimize(out);
      }));
  add(name("bias", "kdl"), loop([&b](std::size_t i) { b.kdl_bias(i); }));
  add(name("bias", "mujoco"), loop([&b](std::size_t i) { b.mj_bias(i); }));
  add(name("forward_dynamics", "gendyn"), loop([&b](std::size_t i) {
        K::forward_dynamics(b.q[i].data(), b.qd[i].data(), b.tau[i].data(), out.data());
        benchmark::DoNotOptimize(out);
      }));
  add(name("forward_dynamics", "numeric"), loop([&b](std::size_t i) {
        b.num->forward_dynamics(b.q[i].data(), b.qd[i].data(), b.tau[i].data(), out.data());
        benchmark::DoNotOptimize(out);
      }));
  add(name("forward_dynamics", "mujoco"), loop([&b](std::size_t i) { b.mj_fd(i); }));
}

}  // namespace
}  // namespace gendyn_bench

int main(int argc, char** argv) {
  using namespace gendyn_bench;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  Bench b;
  if (!b.setup(GENDYN_BENCH_DUAL_UR3_URDF, GENDYN_BENCH_DUAL_UR3_YAML)) return 1;
  std::printf("KDL 1.5.1 and MuJoCo %d (Debian builds); this program built for baseline x86-64\n", mj_version());
  std::printf("agreement over %zu random states (max |x - x_gendyn| / max(1, |x_gendyn|)):\n", kStates);
  if (!b.check()) {
    std::fprintf(stderr, "bench_tree: a peer disagrees with gendyn beyond %.0e\n", kAgreement);
    return 1;
  }
  register_all(b);
  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  std::printf("\nsummary: ns per call (real time), ratio = peer / gendyn (how many times gendyn is faster)\n");
  std::printf("%-9s %-17s %9s %9s %9s %9s %8s %8s %10s\n", "model", "operation", "gendyn", "numeric", "kdl", "mujoco",
              "num/gen", "kdl/gen", "mujoco/gen");
  for (const char* op : kOps) {
    const double g = reporter.ns(name(op, "gendyn")), n = reporter.ns(name(op, "numeric")), k = reporter.ns(name(op, "kdl")),
                 mj = reporter.ns(name(op, "mujoco"));
    std::printf("%-9s %-17s %9s %9s %9s %9s %8s %8s %10s\n", "dual_ur3", op, fmt(g).c_str(), fmt(n).c_str(), fmt(k).c_str(),
                fmt(mj).c_str(), fmt(ratio(n, g), "%.1f").c_str(), fmt(ratio(k, g), "%.1f").c_str(),
                fmt(ratio(mj, g), "%.1f").c_str());
  }
  std::printf("\ngoal (reported, not asserted): each >= 3x the numeric baseline\n");
  for (const char* op : kOps) {
    const double r = ratio(reporter.ns(name(op, "numeric")), reporter.ns(name(op, "gendyn")));
    if (!std::isnan(r)) std::printf("  dual_ur3 %-17s vs %-7s %6.1fx  %s\n", op, "numeric", r, r >= 3 ? "met" : "not met");
  }
  std::printf("\ngoal (reported, not asserted): each >= 10x faster than KDL and MuJoCo\n");
  for (const char* op : kOps)
    for (const char* peer : {"kdl", "mujoco"}) {
      const double r = ratio(reporter.ns(name(op, peer)), reporter.ns(name(op, "gendyn")));
      if (!std::isnan(r)) std::printf("  dual_ur3 %-17s vs %-6s %6.1fx  %s\n", op, peer, r, r >= 10 ? "met" : "not met");
    }
  return 0;
}
