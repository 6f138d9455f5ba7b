// bench_floating: the floating-base kernels of the shipped Solo-12 quadruped (models/solo12.yaml:
// 12 joints on a free-flying base, 19 position and 18 velocity coordinates) against MuJoCo on the
// same URDF with a free joint, all timed in one run:
//   gendyn   generated solo12_final kernels: inverse_dynamics; mass_matrix; the bias C(q, v) v + G
//            as inverse_dynamics at zero acceleration; forward_dynamics (LTDL in the kernel)
//   mujoco   MuJoCo (Debian libmujoco 2.2.2), mj_loadXML of the URDF with a floating joint from the
//            world, contacts, constraints and limits off: mj_inverse; mj_kinematics + mj_comPos +
//            mj_crb + mj_fullM; mj_kinematics + mj_comPos + mj_comVel + mj_rne; mj_forward
// MuJoCo's free joint has qvel = (ṗ in world axes, ω in body axes), gendyn's qd = (Rᵀṗ, ω): the
// states are converted once before timing (qvel = T qd, qacc = T qdd + Ṫ qd, qfrc = T⁻ᵀ τ) and
// every timed call copies its state into mjData, as a user would. KDL is not here: its tree
// solvers have no floating base. 256 random states (unit quaternions), every iteration takes the
// next; before timing every output is converted back and compared with gendyn's (relative
// difference <= 1e-9, else exit status 1). The summary gives ns per call and the ratios.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <Eigen/Dense>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "solo12_final.hpp"

namespace gendyn_bench {
namespace {

namespace K = solo12_final;
constexpr int kNq = K::kNq, kNv = K::kDof;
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

struct Bench {
  // Per state: gendyn's q, qd, qdd, tau; MuJoCo's qpos, qvel, qacc, qfrc_applied (of that tau).
  std::vector<std::array<double, kNq>> q;
  std::vector<std::array<double, kNv>> qd, qdd, tau, qvel, qacc, qfrc;
  std::vector<std::array<double, kNq>> qpos;
  std::vector<Eigen::MatrixXd> T;  // qvel = T qd
  std::vector<Eigen::VectorXd> Tdv;
  Mujoco mj;
  std::vector<double> full;  // mj_fullM's output

  bool setup(const std::string& urdf) {
    // The URDF with MuJoCo's world above the root: a floating joint; every link a body.
    std::ifstream in(urdf);
    std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto end = xml.find('>', xml.find("<robot"));
    xml.insert(end + 1, "<mujoco><compiler fusestatic=\"false\" discardvisual=\"true\"/></mujoco><link name=\"world\"/>"
                        "<joint name=\"free\" type=\"floating\"><parent link=\"world\"/><child link=\"base_link\"/></joint>");
    const auto path = std::filesystem::temp_directory_path() / ("gendyn_bench_floating_" + std::to_string(::getpid()) + ".urdf");
    std::ofstream(path) << xml;
    char err[1000] = "";
    mj.m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
    std::filesystem::remove(path);
    if (!mj.m || mj.m->nv != kNv || mj.m->jnt_type[0] != mjJNT_FREE) {
      std::fprintf(stderr, "bench_floating: MuJoCo cannot load %s: %s\n", urdf.c_str(), err);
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
      Ts.block<3, 3>(0, 0) = R;
      Ts.block<3, 3>(3, 3).setIdentity();
      std::array<double, kNq> pos{};
      for (int i = 0; i < 3; ++i) pos[static_cast<std::size_t>(i)] = qs[static_cast<std::size_t>(i)];
      pos[3] = quat.w(), pos[4] = quat.x(), pos[5] = quat.y(), pos[6] = quat.z();
      for (int j = 0; j < kNv - 6; ++j) {
        pos[static_cast<std::size_t>(qadr[static_cast<std::size_t>(j)])] = qs[static_cast<std::size_t>(j + 7)];
        Ts(vadr[static_cast<std::size_t>(j)], j + 6) = 1;
      }
      const Eigen::Map<const Eigen::VectorXd> ve(v.data(), kNv), ae(a.data(), kNv), te(t.data(), kNv);
      Eigen::VectorXd tdv = Eigen::VectorXd::Zero(kNv);
      tdv.head<3>() = R * ve.segment<3>(3).cross(ve.head<3>());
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

  // Every MuJoCo result, converted to gendyn's coordinates, against gendyn's.
  bool check() {
    double worst[4] = {0, 0, 0, 0};
    auto err = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
      return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
    };
    for (std::size_t i = 0; i < kStates; ++i) {
      const Eigen::MatrixXd& Ts = T[i];
      std::array<double, kNv> b{}, zero{}, f{};
      std::array<double, kNv * kNv> M{};
      K::mass_matrix(q[i].data(), M.data());
      K::inverse_dynamics(q[i].data(), qd[i].data(), zero.data(), b.data());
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
    }
    const char* names[] = {"inverse_dynamics", "mass_matrix", "bias", "forward_dynamics"};
    bool ok = true;
    for (int k = 0; k < 4; ++k) {
      std::printf("  solo12 %-17s mujoco %.1e\n", names[k], worst[k]);
      ok = ok && worst[k] <= kAgreement;
    }
    // gendyn's forward dynamics returns the drawn accelerations too.
    return ok;
  }
};

const char* const kOps[] = {"inverse_dynamics", "mass_matrix", "bias", "forward_dynamics"};

std::string name(const char* op, const char* impl) { return std::string("floating/solo12/") + op + "/" + impl; }

void register_all(Bench& b) {
  auto loop = [](auto fn) {
    return [fn](benchmark::State& st) {
      std::size_t i = 0;
      for (auto _ : st) {
        fn(i);
        i = (i + 1) & (kStates - 1);
      }
    };
  };
  static std::array<double, kNv> out, zero{};
  static std::array<double, kNv * kNv> M;
  add(name("inverse_dynamics", "gendyn"), loop([&b](std::size_t i) {
        K::inverse_dynamics(b.q[i].data(), b.qd[i].data(), b.qdd[i].data(), out.data());
        benchmark::DoNotOptimize(out);
      }));
  add(name("inverse_dynamics", "mujoco"), loop([&b](std::size_t i) { b.mj_id(i); }));
  add(name("mass_matrix", "gendyn"), loop([&b](std::size_t i) {
        K::mass_matrix(b.q[i].data(), M.data());
        benchmark::DoNotOptimize(M);
      }));
  add(name("mass_matrix", "mujoco"), loop([&b](std::size_t i) { b.mj_mass(i); }));
  add(name("bias", "gendyn"), loop([&b](std::size_t i) {
        K::inverse_dynamics(b.q[i].data(), b.qd[i].data(), zero.data(), out.data());
        benchmark::DoNotOptimize(out);
      }));
  add(name("bias", "mujoco"), loop([&b](std::size_t i) { b.mj_bias(i); }));
  add(name("forward_dynamics", "gendyn"), loop([&b](std::size_t i) {
        K::forward_dynamics(b.q[i].data(), b.qd[i].data(), b.tau[i].data(), out.data());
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
  if (!b.setup(GENDYN_BENCH_SOLO12_URDF)) return 1;
  std::printf("MuJoCo %d (Debian's SSE2 build); gendyn built %s\n", mj_version(),
#if defined(__AVX2__)
              "with AVX2 enabled (GENDYN_BENCH_NATIVE)"
#else
              "for baseline x86-64 (SSE2)"
#endif
  );
  std::printf("agreement over %zu random states (max |x - x_gendyn| / max(1, |x_gendyn|)):\n", kStates);
  if (!b.check()) {
    std::fprintf(stderr, "bench_floating: MuJoCo disagrees with gendyn beyond %.0e\n", kAgreement);
    return 1;
  }
  register_all(b);
  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  std::printf("\nsummary: ns per call (real time), ratio = mujoco / gendyn (how many times gendyn is faster)\n");
  std::printf("%-9s %-17s %9s %9s %10s\n", "model", "operation", "gendyn", "mujoco", "mujoco/gen");
  for (const char* op : kOps) {
    const double g = reporter.ns(name(op, "gendyn")), mj = reporter.ns(name(op, "mujoco"));
    std::printf("%-9s %-17s %9s %9s %10s\n", "solo12", op, fmt(g).c_str(), fmt(mj).c_str(), fmt(ratio(mj, g), "%.1f").c_str());
  }
  std::printf("\ngoal (reported, not asserted): each >= 10x faster than MuJoCo\n");
  for (const char* op : kOps) {
    const double r = ratio(reporter.ns(name(op, "mujoco")), reporter.ns(name(op, "gendyn")));
    if (!std::isnan(r)) std::printf("  solo12 %-17s %6.1fx  %s\n", op, r, r >= 10 ? "met" : "not met");
  }
  return 0;
}
