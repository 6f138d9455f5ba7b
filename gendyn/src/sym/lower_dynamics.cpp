// The joint-space dynamics' kernels: M, V, G and F together (dynamics), τ with friction
// (inverse_dynamics), the bias (τ at q̈ = 0), M and G alone, and the Coriolis matrix from the
// Christoffel symbols of M.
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

// Zero accelerations put in, so that the fold pass drops every term they carried (what calling
// inverse_dynamics with q̈ = 0 computes at run time).
std::vector<ir::NodeId> at_zero_acceleration(ir::Graph& g, const std::vector<ir::NodeId>& tau) {
  return ir::substitute(g, tau, [&](const ir::Input& in, ir::NodeId self) {
    return in.kind == ir::InputKind::kQdd ? g.constant(0) : self;
  });
}

void lower_bias(KernelBuilder& b) {
  std::vector<ir::NodeId> tau;
  for (int i = 0; i < b.dof(); ++i) tau.push_back(b.tau(i));
  const std::vector<ir::NodeId> h = at_zero_acceleration(b.graph(), tau);
  for (int i = 0; i < b.dof(); ++i) b.output("h", i, h[static_cast<std::size_t>(i)]);
}

std::vector<GiNaC::ex> raw_bias(const Derivation& d) {
  GiNaC::exmap zero;
  for (const GiNaC::symbol& a : d.qdd) zero[a] = 0;
  std::vector<GiNaC::ex> h;
  for (const GiNaC::ex& t : d.tau) h.push_back(t.subs(zero));
  return h;
}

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

std::vector<ir::NodeId> base_coadjoint(ir::Graph& g, const std::vector<ir::NodeId>& mu) {
  const ir::NodeId zero = g.constant(0);
  // [a×] of a = mu[o], mu[o+1], mu[o+2], entry (r, c).
  auto cross = [&](std::size_t o, std::size_t r, std::size_t c) {
    if (r == c) return zero;
    const std::size_t k = 3 - r - c;                   // the third axis
    const bool plus = (c + 3 - r) % 3 == 2;            // (r, c) = (0, 2), (1, 0), (2, 1): +a_k
    return plus ? mu[o + k] : g.neg(mu[o + k]);
  };
  std::vector<ir::NodeId> A(36, zero);
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < 3; ++c) {
      A[r * 6 + 3 + c] = cross(0, r, c);        // (v, ω): [μ_v×]
      A[(3 + r) * 6 + c] = cross(0, r, c);      // (ω, v): [μ_v×]
      A[(3 + r) * 6 + 3 + c] = cross(3, r, c);  // (ω, ω): [μ_ω×]
    }
  return A;
}

void lower_coriolis(KernelBuilder& b) {
  ir::Graph& g = b.graph();
  const auto n = static_cast<std::size_t>(b.dof());
  std::vector<ir::NodeId> qd;
  for (std::size_t i = 0; i < n; ++i) qd.push_back(b.input(ir::InputKind::kQd, static_cast<int>(i)));
  const std::vector<ir::NodeId> M = b.mass_matrix();
  if (!b.derivation().floating) {
    const std::vector<ir::NodeId> C = christoffel_coriolis(g, M, qd);
    for (std::size_t i = 0; i < C.size(); ++i) b.output("C", static_cast<int>(i), C[i]);
    return;
  }
  // Hamel's equations. The Christoffel sum along each velocity coordinate's tangent, regrouped by
  // M's symmetry: C_Γ = ½ (Ṁ + W − Wᵀ), W_rc = D_c (M q̇)_r with q̇ held (one pass along the motion
  // over M and one per coordinate over the n entries of M q̇, instead of one per coordinate over
  // all n² of M and n³ terms). The base twist's coordinate fields do not commute, which adds
  // −ad*_ν(M ν) to V: its skew part −A(μ), μ the base rows of M q̇, keeps Ṁ − 2C skew.
  std::vector<ir::NodeId> h;  // M q̇
  for (std::size_t r = 0; r < n; ++r) {
    std::vector<ir::NodeId> terms;
    for (std::size_t c = 0; c < n; ++c) terms.push_back(g.mul({M[r * n + c], qd[c]}));
    h.push_back(g.add(std::move(terms)));
  }
  const std::vector<ir::NodeId> Md = rate_derivative(b, M);
  std::vector<std::vector<ir::NodeId>> W;  // W[c][r] = D_c h_r
  for (std::size_t c = 0; c < n; ++c) W.push_back(ir::derivative(g, h, tangent_seed(b, static_cast<int>(c))));
  const std::vector<ir::NodeId> A = base_coadjoint(g, {h.begin(), h.begin() + 6});
  const ir::NodeId half = g.constant(0.5);
  std::vector<ir::NodeId> C;
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < n; ++c) {
      ir::NodeId x = g.mul({half, g.add({Md[r * n + c], W[c][r], g.neg(W[r][c])})});
      if (r < 6 && c < 6) x = g.add({x, g.neg(A[r * 6 + c])});
      C.push_back(x);
    }
  for (std::size_t i = 0; i < C.size(); ++i) b.output("C", static_cast<int>(i), C[i]);
}

}  // namespace gendyn::sym
