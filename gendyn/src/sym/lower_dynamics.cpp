// The joint-space dynamics' kernels: M, V, G and F together (dynamics), τ with friction
// (inverse_dynamics), M and G alone, and the Coriolis matrix from the Christoffel symbols of M.
#include "gendyn/sym/kernel_lowering.hpp"

#include "gendyn/ir/derivative.hpp"

namespace gendyn::sym {
namespace {

void mass_matrix_outputs(KernelBuilder& b) {
  const std::vector<ir::NodeId> M = b.mass_matrix();
  for (std::size_t i = 0; i < M.size(); ++i) b.output("M", static_cast<int>(i), M[i]);
}

void gravity_outputs(KernelBuilder& b) {
  for (int i = 0; i < b.dof(); ++i) b.output("G", i, b(b.derivation().G[static_cast<std::size_t>(i)]));
}

// M's lower triangle (the rest is the same numbers).
std::vector<GiNaC::ex> raw_mass_matrix_of(const Derivation& d) {
  const auto n = static_cast<unsigned>(d.dof);
  std::vector<GiNaC::ex> outs;
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j <= i; ++j) outs.push_back(d.M(i, j));
  return outs;
}

}  // namespace

void lower_dynamics(KernelBuilder& b) {
  const Derivation& d = b.derivation();
  const int n = b.dof();
  mass_matrix_outputs(b);
  for (int i = 0; i < n; ++i) b.output("V", i, b(d.V[static_cast<std::size_t>(i)]));
  gravity_outputs(b);
  for (int i = 0; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    b.output("F", i, b.graph().add({b.friction(i), b(d.F_wrench[u]), b(d.F_base[u])}));
  }
}

std::vector<GiNaC::ex> raw_dynamics(const Derivation& d) {
  std::vector<GiNaC::ex> outs = raw_mass_matrix_of(d);
  outs.insert(outs.end(), d.V.begin(), d.V.end());
  for (int i = 0; i < d.dof; ++i) {
    const auto u = static_cast<std::size_t>(i);
    outs.push_back(d.F_wrench[u] + d.F_base[u]);  // F, but for friction
  }
  outs.insert(outs.end(), d.G.begin(), d.G.end());
  return outs;
}

void lower_inverse_dynamics(KernelBuilder& b) {
  for (int i = 0; i < b.dof(); ++i) b.output("tau", i, b.tau(i));
}

std::vector<GiNaC::ex> raw_inverse_dynamics(const Derivation& d) { return d.tau; }

void lower_mass_matrix(KernelBuilder& b) { mass_matrix_outputs(b); }
std::vector<GiNaC::ex> raw_mass_matrix(const Derivation& d) { return raw_mass_matrix_of(d); }

void lower_gravity(KernelBuilder& b) { gravity_outputs(b); }
std::vector<GiNaC::ex> raw_gravity(const Derivation& d) { return d.G; }

std::vector<ir::NodeId> christoffel_coriolis(ir::Graph& g, const std::vector<ir::NodeId>& M, const std::vector<ir::NodeId>& qd) {
  const std::size_t n = qd.size();
  std::vector<std::vector<ir::NodeId>> dM;  // dM[i][r*n+c] = ∂M_rc/∂q_i
  for (std::size_t i = 0; i < n; ++i)
    dM.push_back(ir::derivative(g, M, ir::unit_seed(g, ir::InputKind::kQ, static_cast<int>(i))));
  auto at = [n](std::size_t r, std::size_t c) { return r * n + c; };
  const ir::NodeId half = g.constant(0.5);
  std::vector<ir::NodeId> C;
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < n; ++c) {
      std::vector<ir::NodeId> terms;
      for (std::size_t i = 0; i < n; ++i) {
        ir::NodeId gamma = g.add({dM[i][at(r, c)], dM[c][at(r, i)], g.neg(dM[r][at(i, c)])});
        terms.push_back(g.mul({half, gamma, qd[i]}));
      }
      C.push_back(g.add(terms));
    }
  return C;
}

void lower_coriolis(KernelBuilder& b) {
  std::vector<ir::NodeId> qd;
  for (int i = 0; i < b.dof(); ++i) qd.push_back(b.input(ir::InputKind::kQd, i));
  const std::vector<ir::NodeId> C = christoffel_coriolis(b.graph(), b.mass_matrix(), qd);
  for (std::size_t i = 0; i < C.size(); ++i) b.output("C", static_cast<int>(i), C[i]);
}

}  // namespace gendyn::sym
