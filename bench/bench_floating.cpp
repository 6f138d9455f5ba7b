// bench_floating: the floating-base kernels of two shipped models against MuJoCo on the same URDF
// with a free joint, all timed in one run: the Solo-12 quadruped (models/solo12.yaml: 12 joints,
// 19 position and 18 velocity coordinates) and the TALOS humanoid (bench/humanoid/humanoid.yaml:
// 30 joints, 37 and 36):
//   gendyn   generated <model>_final kernels: inverse_dynamics; mass_matrix; the bias C(q, v) v + G
//            (the bias kernel: inverse dynamics at zero acceleration without the acceleration
//            terms); forward_dynamics (LTDL in the kernel)
//   mujoco   MuJoCo (Debian libmujoco 2.2.2), mj_loadXML of the URDF with a floating joint from the
//            world, contacts, constraints and limits off: mj_inverse; mj_kinematics + mj_comPos +
//            mj_crb + mj_fullM; mj_kinematics + mj_comPos + mj_comVel + mj_rne; mj_forward
//   numeric  the numeric tree baseline (rne_tree.hpp: RNEA, CRBA, the bias by RNEA without qdd, ABA
//            with the free base as the root, on fixed-size Eigen types, out of line) on the same
//            model (<model>.yaml, its numbers from gendyn's loader), in gendyn's coordinates
// MuJoCo's free joint has qvel = (ṗ in world axes, ω in body axes), gendyn's qd = (Rᵀṗ, ω)
// (tests/support/mujoco_free_joint.hpp, shared with the oracle test): the states are converted
// once before timing (qvel = T qd, qacc = T qdd + Ṫ qd, qfrc = T⁻ᵀ τ) and every timed call copies
// its state into mjData, as a user would. KDL is not here: its tree
// solvers have no floating base. 256 random states per model (unit quaternions), every iteration
// takes the next; before timing every output is converted back and compared with gendyn's
// (relative difference <= 1e-9, else exit status 1). The summary gives ns per call and the ratios.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <Eigen/Dense>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "floating_models.hpp"
#include "gendyn/model/load.hpp"
#include "rne_tree.hpp"
#include "support/mujoco_free_joint.hpp"

namespace gendyn_bench {
namespace {


constexpr std::size_t kStates = 256;  // a power of two: cycled with a mask
constexpr double kAgreement = 1e-9;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Mujoco {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  ~Mujoco() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

// The value of attribute `key` in the tag that starts at `tag` of `xml` (empty if absent).
std::string attribute(const std::string& xml, std::size_t tag, const std::string& key) {
  const auto end = xml.find('>', tag);
  const auto at = xml.find(" " + key + "=\"", tag);
  if (at == std::string::npos || at > end) return {};
  const auto from = at + key.size() + 3;
  return xml.substr(from, xml.find('"', from) - from);
}

// MuJoCo 2.2.2 diagonalises a full inertia tensor (products of inertia in all three planes, as
// TALOS's) with an iterative eigen-solver (tests/oracles/test_urdf_chains.cpp): TALOS's links come
// back off by up to 4e-7 of their tensor, which would hide any real disagreement below that. So
// each link's principal moments and axes are set again from the URDF's tensor by Eigen's exact
// symmetric solver; the timing is unaffected.
bool exact_inertias(mjModel* m, const std::string& xml) {
  for (std::size_t link = xml.find("<link "); link != std::string::npos; link = xml.find("<link ", link + 1)) {
    const auto open_end = xml.find('>', link);
    if (open_end == std::string::npos || xml[open_end - 1] == '/') continue;  // <link .../>: no inertia
    const auto close = xml.find("</link>", link), tensor = xml.find("<inertia ", link);
    if (tensor == std::string::npos || tensor > close) continue;
    const int body = mj_name2id(m, mjOBJ_BODY, attribute(xml, link, "name").c_str());
    if (body < 0) return false;
    auto get = [&](const char* key) { return std::stod(attribute(xml, tensor, key)); };
    Eigen::Matrix3d I;
    I << get("ixx"), get("ixy"), get("ixz"), get("ixy"), get("iyy"), get("iyz"), get("ixz"), get("iyz"), get("izz");
    // The inertial frame's rotation (URDF rpy: Rz(yaw) Ry(pitch) Rx(roll)), so I is in link axes.
    const auto origin = xml.find("<origin ", xml.find("<inertial", link));
    const std::string rpy = origin < tensor ? attribute(xml, origin, "rpy") : std::string();
    double r = 0, p = 0, y = 0;
    if (!rpy.empty()) std::sscanf(rpy.c_str(), "%lf %lf %lf", &r, &p, &y);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(R * I * R.transpose());
    Eigen::Matrix3d axes = es.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
    const Eigen::Quaterniond quat(axes);
    const auto b = static_cast<std::size_t>(body);
    for (std::size_t k = 0; k < 3; ++k) m->body_inertia[3 * b + k] = es.eigenvalues()[static_cast<Eigen::Index>(k)];
    m->body_iquat[4 * b] = quat.w(), m->body_iquat[4 * b + 1] = quat.x();
    m->body_iquat[4 * b + 2] = quat.y(), m->body_iquat[4 * b + 3] = quat.z();
  }
  return true;
}

template <class K>
struct Bench {
  static constexpr int kNq = K::kNq, kNv = K::kNv;
  // Per state: gendyn's q, qd, qdd, tau; MuJoCo's qpos, qvel, qacc, qfrc_applied (of that tau).
  std::vector<std::array<double, kNq>> q;
  std::vector<std::array<double, kNv>> qd, qdd, tau, qvel, qacc, qfrc;
  std::vector<std::array<double, kNq>> qpos;
  std::vector<Eigen::MatrixXd> T;  // qvel = T qd
  std::vector<Eigen::VectorXd> Tdv;
  Mujoco mj;
  std::vector<double> full;  // mj_fullM's output
  std::unique_ptr<NumericTree> num;  // the numeric baseline

  bool setup(const std::string& urdf, const std::string& yaml) {
    try {
      num = std::make_unique<NumericTree>(gendyn::model::load_model(yaml));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_floating: no numeric baseline for %s: %s\n", yaml.c_str(), e.what());
      return false;
    }
    if (num->nq() != kNq || num->nv() != kNv) {
      std::fprintf(stderr, "bench_floating: the numeric baseline of %s has nq %d, nv %d\n", yaml.c_str(), num->nq(), num->nv());
      return false;
    }
    // The URDF with MuJoCo's world above the root: a floating joint; every link a body.
    std::ifstream in(urdf);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string xml = gendyn_test::mujoco_free::with_free_joint(text, "base_link");
    const auto path = std::filesystem::temp_directory_path() / ("gendyn_bench_floating_" + std::to_string(::getpid()) + ".urdf");
    std::ofstream(path) << xml;
    char err[1000] = "";
    mj.m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
    std::filesystem::remove(path);
    if (!mj.m || mj.m->nv != kNv || mj.m->jnt_type[0] != mjJNT_FREE) {
      std::fprintf(stderr, "bench_floating: MuJoCo cannot load %s as the %s: %s\n", urdf.c_str(), K::kName, err);
      return false;
    }
    if (!exact_inertias(mj.m, text)) {
      std::fprintf(stderr, "bench_floating: a link of %s is not a MuJoCo body\n", urdf.c_str());
      return false;
    }
    mj.m->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_CONTACT | mjDSBL_FRICTIONLOSS | mjDSBL_LIMIT;
    for (int i = 0; i < kNv; ++i) mj.m->dof_damping[i] = mj.m->dof_armature[i] = 0;
    mj.d = mj_makeData(mj.m);
    full.resize(static_cast<std::size_t>(kNv * kNv));
    // MuJoCo's joints in gendyn's order, by name.
    std::array<int, kNv - 6> vadr{}, qadr{};
    for (int j = 0; j < kNv - 6; ++j) {
      const int id = mj_name2id(mj.m, mjOBJ_JOINT, K::kJointNames[j + 6]);
      if (id < 0) return false;
      vadr[static_cast<std::size_t>(j)] = mj.m->jnt_dofadr[id];
      qadr[static_cast<std::size_t>(j)] = mj.m->jnt_qposadr[id];
    }
    Random r(0x666c6f6174ull);  // "float"
    for (std::size_t s = 0; s < kStates; ++s) {
      std::array<double, kNq> qs{};
      std::array<double, kNv> v{}, a{}, t{};
      for (int i = 0; i < 3; ++i) qs[static_cast<std::size_t>(i)] = r.uniform(-1, 1);
      Eigen::Quaterniond quat(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1));
      quat.normalize();
      qs[3] = quat.x(), qs[4] = quat.y(), qs[5] = quat.z(), qs[6] = quat.w();
      for (int i = 7; i < kNq; ++i) qs[static_cast<std::size_t>(i)] = r.uniform(-1.5, 1.5);
      for (int i = 0; i < kNv; ++i) {
        v[static_cast<std::size_t>(i)] = r.uniform(-2, 2);
        a[static_cast<std::size_t>(i)] = r.uniform(-5, 5);
      }
      K::inverse_dynamics(qs.data(), v.data(), a.data(), t.data());
      const Eigen::Matrix3d R = quat.toRotationMatrix();
      Eigen::MatrixXd Ts = Eigen::MatrixXd::Zero(kNv, kNv);
      Ts.topLeftCorner<6, 6>() = gendyn_test::mujoco_free::base_velocity_map(R);
      std::array<double, kNq> pos{};
      gendyn_test::mujoco_free::base_qpos(qs.data(), pos.data());
      for (int j = 0; j < kNv - 6; ++j) {
        pos[static_cast<std::size_t>(qadr[static_cast<std::size_t>(j)])] = qs[static_cast<std::size_t>(j + 7)];
        Ts(vadr[static_cast<std::size_t>(j)], j + 6) = 1;
      }
      const Eigen::Map<const Eigen::VectorXd> ve(v.data(), kNv), ae(a.data(), kNv), te(t.data(), kNv);
      Eigen::VectorXd tdv = Eigen::VectorXd::Zero(kNv);
      tdv.head<3>() = gendyn_test::mujoco_free::base_velocity_map_rate(R, ve);
      std::array<double, kNv> vel{}, acc{}, frc{};
      Eigen::Map<Eigen::VectorXd>(vel.data(), kNv) = Ts * ve;
      Eigen::Map<Eigen::VectorXd>(acc.data(), kNv) = Ts * ae + tdv;
      Eigen::Map<Eigen::VectorXd>(frc.data(), kNv) = Ts.transpose().partialPivLu().solve(te);
      q.push_back(qs), qd.push_back(v), qdd.push_back(a), tau.push_back(t);
      qpos.push_back(pos), qvel.push_back(vel), qacc.push_back(acc), qfrc.push_back(frc);
      T.push_back(Ts), Tdv.push_back(tdv);
    }
    return true;
  }

  void put(std::size_t i, bool vel, bool acc, bool frc) const {
    mju_copy(mj.d->qpos, qpos[i].data(), kNq);
    if (vel) mju_copy(mj.d->qvel, qvel[i].data(), kNv);
    if (acc) mju_copy(mj.d->qacc, qacc[i].data(), kNv);
    if (frc) mju_copy(mj.d->qfrc_applied, qfrc[i].data(), kNv);
  }
  void mj_id(std::size_t i) const {
    put(i, true, true, false);
    mj_inverse(mj.m, mj.d);
  }
  void mj_mass(std::size_t i) {
    put(i, false, false, false);
    mj_kinematics(mj.m, mj.d);
    mj_comPos(mj.m, mj.d);
    mj_crb(mj.m, mj.d);
    mj_fullM(mj.m, full.data(), mj.d->qM);
  }
  void mj_bias(std::size_t i) const {
    put(i, true, false, false);
    mj_kinematics(mj.m, mj.d);
    mj_comPos(mj.m, mj.d);
    mj_comVel(mj.m, mj.d);
    mj_rne(mj.m, mj.d, 0, mj.d->qfrc_bias);
  }
  void mj_fd(std::size_t i) const {
    put(i, true, false, true);
    mj_forward(mj.m, mj.d);
  }

  // Every MuJoCo result, converted to gendyn's coordinates, and every numeric one against gendyn's.
  bool check() {
    double worst[4] = {0, 0, 0, 0}, worst_num[4] = {0, 0, 0, 0};
    auto err = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
      return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
    };
    for (std::size_t i = 0; i < kStates; ++i) {
      const Eigen::MatrixXd& Ts = T[i];
      std::array<double, kNv> b{}, f{};
      std::array<double, kNv * kNv> M{};
      K::mass_matrix(q[i].data(), M.data());
      K::bias(q[i].data(), qd[i].data(), b.data());
      K::forward_dynamics(q[i].data(), qd[i].data(), tau[i].data(), f.data());
      const Eigen::Map<const RowMajor> Mg(M.data(), kNv, kNv);
      mj_id(i);
      worst[0] = std::max(worst[0], err(Ts.transpose() * Eigen::Map<const Eigen::VectorXd>(mj.d->qfrc_inverse, kNv),
                                        Eigen::Map<const Eigen::VectorXd>(tau[i].data(), kNv)));
      mj_mass(i);
      const Eigen::Map<const RowMajor> Mm(full.data(), kNv, kNv);
      worst[1] = std::max(worst[1], err(Ts.transpose() * Mm * Ts, Mg));
      mj_bias(i);
      worst[2] = std::max(worst[2], err(Ts.transpose() * (Eigen::Map<const Eigen::VectorXd>(mj.d->qfrc_bias, kNv) + Mm * Tdv[i]),
                                        Eigen::Map<const Eigen::VectorXd>(b.data(), kNv)));
      mj_fd(i);
      worst[3] = std::max(worst[3], err(Ts.partialPivLu().solve(Eigen::Map<const Eigen::VectorXd>(mj.d->qacc, kNv) - Tdv[i]),
                                        Eigen::Map<const Eigen::VectorXd>(qdd[i].data(), kNv)));
      std::array<double, kNv> x{};
      std::array<double, kNv * kNv> Mn{};
      const auto vec = [](const std::array<double, kNv>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), kNv); };
      num->inverse_dynamics(q[i].data(), qd[i].data(), qdd[i].data(), x.data());
      worst_num[0] = std::max(worst_num[0], err(vec(x), vec(tau[i])));
      num->mass_matrix(q[i].data(), Mn.data());
      worst_num[1] = std::max(worst_num[1], err(Eigen::Map<const RowMajor>(Mn.data(), kNv, kNv), Mg));
      num->bias(q[i].data(), qd[i].data(), x.data());
      worst_num[2] = std::max(worst_num[2], err(vec(x), vec(b)));
      num->forward_dynamics(q[i].data(), qd[i].data(), tau[i].data(), x.data());
      worst_num[3] = std::max(worst_num[3], err(vec(x), vec(f)));
    }
    const char* names[] = {"inverse_dynamics", "mass_matrix", "bias", "forward_dynamics"};
    bool ok = true;
    for (int k = 0; k < 4; ++k) {
      std::printf("  %-8s %-17s mujoco %.1e  numeric %.1e\n", K::kName, names[k], worst[k], worst_num[k]);
      ok = ok && worst[k] <= kAgreement && worst_num[k] <= kAgreement;
    }
    // gendyn's forward dynamics returns the drawn accelerations too.
    return ok;
  }
};

const char* const kOps[] = {"inverse_dynamics", "mass_matrix", "bias", "forward_dynamics"};

std::string full_name(const char* model, const char* op, const char* impl) {
  return std::string("floating/") + model + "/" + op + "/" + impl;
}

template <class K>
void register_all(Bench<K>& b) {
  constexpr int kNv = K::kNv;
  auto name = [](const char* op, const char* impl) { return full_name(K::kName, op, impl); };
  const auto loop = [](auto fn) { return cycling(kStates, fn); };
  static std::array<double, kNv> out;
  static std::array<double, kNv * kNv> M;
  add(name("inverse_dynamics", "gendyn"), loop([&b](std::size_t i) {
        K::inverse_dynamics(b.q[i].data(), b.qd[i].data(), b.qdd[i].data(), out.data());
        benchmark::DoNotOptimize(out);
      }));
  add(name("inverse_dynamics", "numeric"), loop([&b](std::size_t i) {
        b.num->inverse_dynamics(b.q[i].data(), b.qd[i].data(), b.qdd[i].data(), out.data());
        benchmark::DoNotOptimize(out);
      }));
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
        K::bias(b.q[i].data(), b.qd[i].data(), out.data());
        benchmark::DoNotOptimize(out);
      }));
  add(name("bias", "numeric"), loop([&b](std::size_t i) {
        b.num->bias(b.q[i].data(), b.qd[i].data(), out.data());
        benchmark::DoNotOptimize(out);
      }));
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

// Checks the model against MuJoCo and registers its benchmarks; false if it cannot be loaded or
// disagrees. Static: the benchmarks keep a reference to it.
template <class K>
bool prepare() {
  static Bench<K> b;
  if (!b.setup(K::kUrdf, K::kYaml) || !b.check()) return false;
  register_all(b);
  return true;
}

}  // namespace
}  // namespace gendyn_bench

int main(int argc, char** argv) {
  using namespace gendyn_bench;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::printf("MuJoCo %d (Debian's SSE2 build); gendyn built %s\n", mj_version(),
#if defined(__AVX2__)
              "with AVX2 enabled (GENDYN_BENCH_NATIVE)"
#else
              "for baseline x86-64 (SSE2)"
#endif
  );
  std::printf("agreement over %zu random states per model (max |x - x_gendyn| / max(1, |x_gendyn|)):\n", kStates);
  if (!prepare<Solo12>() || !prepare<Humanoid>()) {
    std::fprintf(stderr, "bench_floating: MuJoCo or the numeric baseline disagrees with gendyn beyond %.0e (or a model failed to load)\n",
                 kAgreement);
    return 1;
  }
  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  const char* const models[] = {Solo12::kName, Humanoid::kName};
  std::printf("\nsummary: ns per call (real time), ratio = peer / gendyn (how many times gendyn is faster)\n");
  std::printf("%-9s %-17s %9s %9s %9s %8s %10s\n", "model", "operation", "gendyn", "numeric", "mujoco", "num/gen", "mujoco/gen");
  for (const char* m : models)
    for (const char* op : kOps) {
      const double g = reporter.ns(full_name(m, op, "gendyn")), n = reporter.ns(full_name(m, op, "numeric")),
                   mj = reporter.ns(full_name(m, op, "mujoco"));
      std::printf("%-9s %-17s %9s %9s %9s %8s %10s\n", m, op, fmt(g).c_str(), fmt(n).c_str(), fmt(mj).c_str(),
                  fmt(ratio(n, g), "%.1f").c_str(), fmt(ratio(mj, g), "%.1f").c_str());
    }
  std::printf("\ngoal (reported, not asserted): each >= 3x the numeric baseline\n");
  for (const char* m : models)
    for (const char* op : kOps) {
      const double r = ratio(reporter.ns(full_name(m, op, "numeric")), reporter.ns(full_name(m, op, "gendyn")));
      if (!std::isnan(r)) std::printf("  %-8s %-17s %6.1fx  %s\n", m, op, r, r >= 3 ? "met" : "not met");
    }
  std::printf("\ngoal (reported, not asserted): each >= 10x faster than MuJoCo\n");
  for (const char* m : models)
    for (const char* op : kOps) {
      const double r = ratio(reporter.ns(full_name(m, op, "mujoco")), reporter.ns(full_name(m, op, "gendyn")));
      if (!std::isnan(r)) std::printf("  %-8s %-17s %6.1fx  %s\n", m, op, r, r >= 10 ? "met" : "not met");
    }
  return 0;
}
