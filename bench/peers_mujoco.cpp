// bench_peers' MuJoCo peer (see peers_glue.hpp). The model is gendyn's own MJCF export
// (gendyn::exporter::to_mjcf), written to a temporary file and loaded with mj_loadXML. Contacts
// are disabled after loading (m->opt.disableflags |= mjDSBL_CONTACT): the other peers compute
// free-space dynamics, and the agreement check also requires that no constraint row is active.
// Each timed call starts by copying its state into mjData, as a user has to.

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "gendyn/export/export.hpp"
#include "peers_glue.hpp"

namespace gendyn_bench {

struct MujocoPeer::Impl {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int n = 0;
  std::vector<double> q, qd, qdd, tau;
  std::vector<double> mfull;  // n x n, from mj_fullM

  Impl(const gendyn::model::RobotModel& model, const PeerStates& s) {
    const std::string xml = gendyn::exporter::to_mjcf(model);
    const auto path = std::filesystem::temp_directory_path() /
                      ("gendyn_bench_peers_" + model.name + "_" + std::to_string(::getpid()) + ".xml");
    {
      std::ofstream f(path);
      f << xml;
      if (!f) throw std::runtime_error("cannot write " + path.string());
    }
    char err[1000] = "";
    m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
    std::error_code ec;
    std::filesystem::remove(path, ec);
    if (!m) throw std::runtime_error("mj_loadXML(" + model.name + "): " + err);
    m->opt.disableflags |= mjDSBL_CONTACT;
    d = mj_makeData(m);
    n = m->nv;
    if (n != model.dof() || m->nq != n) {
      mj_deleteData(d);
      mj_deleteModel(m);
      throw std::runtime_error("MuJoCo model of " + model.name + " has nq = " + std::to_string(m->nq) +
                               ", nv = " + std::to_string(n) + ", expected " + std::to_string(model.dof()));
    }
    const std::size_t len = s.count * static_cast<std::size_t>(n);
    q.assign(s.q, s.q + len);
    qd.assign(s.qd, s.qd + len);
    qdd.assign(s.qdd, s.qdd + len);
    tau.assign(s.tau, s.tau + len);
    mfull.assign(static_cast<std::size_t>(n * n), 0.0);
  }
  ~Impl() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

MujocoPeer::MujocoPeer(const gendyn::model::RobotModel& model, const PeerStates& states)
    : impl_(std::make_unique<Impl>(model, states)) {}
MujocoPeer::~MujocoPeer() = default;

int MujocoPeer::inverse_dynamics(std::size_t i) {
  Impl& p = *impl_;
  const std::size_t o = i * static_cast<std::size_t>(p.n);
  mju_copy(p.d->qpos, &p.q[o], p.n);
  mju_copy(p.d->qvel, &p.qd[o], p.n);
  mju_copy(p.d->qacc, &p.qdd[o], p.n);
  mj_inverse(p.m, p.d);
  return 0;
}

int MujocoPeer::mass_matrix(std::size_t i) {
  Impl& p = *impl_;
  mju_copy(p.d->qpos, &p.q[i * static_cast<std::size_t>(p.n)], p.n);
  mj_kinematics(p.m, p.d);
  mj_comPos(p.m, p.d);
  mj_crb(p.m, p.d);
  mj_fullM(p.m, p.mfull.data(), p.d->qM);
  return 0;
}

int MujocoPeer::gravity(std::size_t i) {
  Impl& p = *impl_;
  mju_copy(p.d->qpos, &p.q[i * static_cast<std::size_t>(p.n)], p.n);
  mju_zero(p.d->qvel, p.n);
  mj_kinematics(p.m, p.d);
  mj_comPos(p.m, p.d);
  mj_comVel(p.m, p.d);
  mj_rne(p.m, p.d, 0, p.d->qfrc_bias);
  return 0;
}

int MujocoPeer::forward_dynamics(std::size_t i) {
  Impl& p = *impl_;
  const std::size_t o = i * static_cast<std::size_t>(p.n);
  mju_copy(p.d->qpos, &p.q[o], p.n);
  mju_copy(p.d->qvel, &p.qd[o], p.n);
  mju_copy(p.d->qfrc_applied, &p.tau[o], p.n);
  mj_forward(p.m, p.d);
  return 0;
}

void MujocoPeer::result(PeerOp op, double* out) const {
  const Impl& p = *impl_;
  switch (op) {
    case PeerOp::kInverseDynamics: mju_copy(out, p.d->qfrc_inverse, p.n); break;
    case PeerOp::kGravity: mju_copy(out, p.d->qfrc_bias, p.n); break;
    case PeerOp::kForwardDynamics: mju_copy(out, p.d->qacc, p.n); break;
    case PeerOp::kMassMatrix: mju_copy(out, p.mfull.data(), p.n * p.n); break;
  }
}

int MujocoPeer::constraint_rows() const { return impl_->d->nefc; }

std::string MujocoPeer::version() {
  const int v = mj_version();
  return std::to_string(v / 100) + "." + std::to_string(v / 10 % 10) + "." + std::to_string(v % 10);
}

}  // namespace gendyn_bench
