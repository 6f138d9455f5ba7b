// bench_peers' KDL peer (see peers_glue.hpp). Compiled for baseline x86-64 whatever
// GENDYN_BENCH_NATIVE says: Debian's liborocos-kdl is built for SSE2, and glue compiled with
// -march=native disagrees with it about the alignment of Eigen members (it crashes freeing them).
// The chain comes from the tests' converter tests/support/kdl_chain.hpp (DH rows -> segments).

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/config.h>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <stdexcept>
#include <vector>

#include "peers_glue.hpp"
#include "support/kdl_chain.hpp"

namespace gendyn_bench {

namespace {
std::vector<KDL::JntArray> rows(const double* a, std::size_t count, unsigned n) {
  std::vector<KDL::JntArray> v(count, KDL::JntArray(n));
  for (std::size_t k = 0; k < count; ++k)
    for (unsigned j = 0; j < n; ++j) v[k](j) = a[k * n + j];
  return v;
}
}  // namespace

struct KdlPeer::Impl {
  // The solvers keep a reference to (ChainFdSolver_RNE) or a copy of the chain: it lives here,
  // declared first, so it outlives them.
  KDL::Chain chain;
  unsigned n;
  KDL::Vector gravity;
  KDL::ChainIdSolver_RNE id;
  KDL::ChainDynParam dyn;
  KDL::ChainFdSolver_RNE fd;
  std::vector<KDL::JntArray> q, qd, qdd, tau;
  KDL::Wrenches zero_wrenches;
  KDL::JntArray tau_out, g_out, qdd_out;
  KDL::JntSpaceInertiaMatrix m_out;

  Impl(const gendyn::model::RobotModel& model, const PeerStates& s)
      : chain(gendyn_test::kdl_chain(model)),
        n(chain.getNrOfJoints()),
        gravity(model.gravity[0].value, model.gravity[1].value, model.gravity[2].value),
        id(chain, gravity),
        dyn(chain, gravity),
        fd(chain, gravity),
        q(rows(s.q, s.count, n)),
        qd(rows(s.qd, s.count, n)),
        qdd(rows(s.qdd, s.count, n)),
        tau(rows(s.tau, s.count, n)),
        zero_wrenches(chain.getNrOfSegments(), KDL::Wrench::Zero()),
        tau_out(n),
        g_out(n),
        qdd_out(n),
        m_out(n) {
    if (static_cast<int>(n) != model.dof())
      throw std::runtime_error("KDL chain of " + model.name + " has " + std::to_string(n) + " joints");
  }
};

KdlPeer::KdlPeer(const gendyn::model::RobotModel& model, const PeerStates& states)
    : impl_(std::make_unique<Impl>(model, states)) {}
KdlPeer::~KdlPeer() = default;

int KdlPeer::inverse_dynamics(std::size_t i) {
  Impl& p = *impl_;
  return p.id.CartToJnt(p.q[i], p.qd[i], p.qdd[i], p.zero_wrenches, p.tau_out);
}
int KdlPeer::mass_matrix(std::size_t i) { return impl_->dyn.JntToMass(impl_->q[i], impl_->m_out); }
int KdlPeer::gravity(std::size_t i) { return impl_->dyn.JntToGravity(impl_->q[i], impl_->g_out); }
int KdlPeer::forward_dynamics(std::size_t i) {
  Impl& p = *impl_;
  return p.fd.CartToJnt(p.q[i], p.qd[i], p.tau[i], p.zero_wrenches, p.qdd_out);
}

void KdlPeer::result(PeerOp op, double* out) const {
  const Impl& p = *impl_;
  const unsigned n = p.n;
  for (unsigned r = 0; r < n; ++r) {
    switch (op) {
      case PeerOp::kInverseDynamics: out[r] = p.tau_out(r); break;
      case PeerOp::kGravity: out[r] = p.g_out(r); break;
      case PeerOp::kForwardDynamics: out[r] = p.qdd_out(r); break;
      case PeerOp::kMassMatrix:
        for (unsigned c = 0; c < n; ++c) out[r * n + c] = p.m_out(r, c);
        break;
    }
  }
}

std::string KdlPeer::version() { return KDL_VERSION_STRING; }

}  // namespace gendyn_bench
