// Forward dynamics two ways (M and the bias with an unrolled LDLᵀ in the kernel, or the
// articulated-body algorithm; the driver keeps the cheaper), and the derivatives of inverse and
// forward dynamics by forward-mode differentiation on the IR.
#include "gendyn/sym/kernel_lowering.hpp"

#include "gendyn/ir/derivative.hpp"
#include "gendyn/ir/linear_solve.hpp"
#include "gendyn/sym/aba.hpp"

namespace gendyn::sym {
namespace {

// τ(q, q̇, q̈) with friction, the bias (q̈ = 0) and q̈ = M⁻¹(τ_in − bias).
struct ForwardDynamics {
  std::vector<ir::NodeId> tau, bias, qdd, M;
  ir::Ldlt f;
};

ForwardDynamics forward(KernelBuilder& b) {
  ir::Graph& g = b.graph();
  const int n = b.dof();
  ForwardDynamics r;
  for (int i = 0; i < n; ++i) r.tau.push_back(b.tau(i));
  r.bias = at_zero_acceleration(g, r.tau);
  r.M = b.mass_matrix();
  // A tree or a floating base (the root of every branch): leaves first, skipping the zeros between branches.
  r.f = ir::ldlt_factor(g, r.M, n, b.derivation().tree || b.derivation().floating);
  std::vector<ir::NodeId> rhs;
  for (int i = 0; i < n; ++i) rhs.push_back(g.add({b.input(ir::InputKind::kTau, i), g.neg(r.bias[static_cast<std::size_t>(i)])}));
  r.qdd = ir::ldlt_solve(g, r.f, rhs);
  return r;
}

// ∂τ/∂q (along each velocity coordinate's tangent: tangent_seed) and ∂τ/∂q̇ of the nodes `tau`
// at fixed q̈, per column j.
std::pair<std::vector<std::vector<ir::NodeId>>, std::vector<std::vector<ir::NodeId>>> tau_jacobians(KernelBuilder& b,
                                                                                                    const std::vector<ir::NodeId>& tau) {
  ir::Graph& g = b.graph();
  std::vector<std::vector<ir::NodeId>> dq, dqd;
  for (int j = 0; j < b.dof(); ++j) {
    dq.push_back(ir::derivative(g, tau, tangent_seed(b, j)));
    dqd.push_back(ir::derivative(g, tau, ir::unit_seed(g, ir::InputKind::kQd, j)));
  }
  return {dq, dqd};
}

// Row-major [i*n + j] = cols[j][i].
void matrix_outputs(KernelBuilder& b, const char* name, const std::vector<std::vector<ir::NodeId>>& cols) {
  const auto n = static_cast<unsigned>(b.dof());
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) b.output(name, static_cast<int>(i * n + j), cols[j][i]);
}

}  // namespace

void lower_forward_dynamics(KernelBuilder& b) {
  const ForwardDynamics f = forward(b);
  for (int i = 0; i < b.dof(); ++i) b.output("qdd", i, f.qdd[static_cast<std::size_t>(i)]);
}

void lower_forward_dynamics_aba(KernelBuilder& b) {
  ir::Graph& g = b.graph();
  std::vector<ir::NodeId> applied;
  for (int i = 0; i < b.dof(); ++i) applied.push_back(g.add({b.input(ir::InputKind::kTau, i), g.neg(b.friction(i))}));
  const std::vector<ir::NodeId> qdd = articulated_body(b.derivation(), g, applied);
  for (int i = 0; i < b.dof(); ++i) b.output("qdd", i, qdd[static_cast<std::size_t>(i)]);
}

void lower_inverse_dynamics_derivatives(KernelBuilder& b) {
  std::vector<ir::NodeId> tau;
  for (int i = 0; i < b.dof(); ++i) tau.push_back(b.tau(i));
  auto [dq, dqd] = tau_jacobians(b, tau);
  matrix_outputs(b, "dtau_dq", dq);
  matrix_outputs(b, "dtau_dqd", dqd);
}

// From τ(q, q̇, q̈(q, q̇, τ)) = τ_in: ∂q̈/∂x = −M⁻¹ ∂τ/∂x at the forward-dynamics q̈, and ∂q̈/∂τ = M⁻¹.
void lower_forward_dynamics_derivatives(KernelBuilder& b) {
  ir::Graph& g = b.graph();
  const int n = b.dof();
  const ForwardDynamics f = forward(b);
  auto [dq, dqd] = tau_jacobians(b, f.tau);
  auto at_qdd = [&](const std::vector<ir::NodeId>& v) {
    return ir::substitute(g, v, [&](const ir::Input& in, ir::NodeId self) {
      return in.kind == ir::InputKind::kQdd ? f.qdd[static_cast<std::size_t>(in.index)] : self;
    });
  };
  auto neg_all = [&](std::vector<ir::NodeId> v) {
    for (ir::NodeId& x : v) x = g.neg(x);
    return v;
  };
  for (int i = 0; i < n; ++i) b.output("qdd", i, f.qdd[static_cast<std::size_t>(i)]);
  std::vector<std::vector<ir::NodeId>> xq, xqd, minv;
  for (int j = 0; j < n; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    xq.push_back(ir::ldlt_solve(g, f.f, neg_all(at_qdd(dq[uj]))));
    xqd.push_back(ir::ldlt_solve(g, f.f, neg_all(at_qdd(dqd[uj]))));
    std::vector<ir::NodeId> e;
    for (int i = 0; i < n; ++i) e.push_back(g.constant(i == j ? 1 : 0));
    minv.push_back(ir::ldlt_solve(g, f.f, e));
  }
  matrix_outputs(b, "dqdd_dq", xq);
  matrix_outputs(b, "dqdd_dqd", xqd);
  matrix_outputs(b, "Minv", minv);
}

}  // namespace gendyn::sym
