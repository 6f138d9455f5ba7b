// The kinematic kernels: the transform list, the tool Jacobian (base and tool axes), every
// frame's Jacobian (base axes, and each in its own frame's axes), and J̇ by one forward-mode pass.
#include "gendyn/sym/kernel_lowering.hpp"

#include "gendyn/ir/derivative.hpp"

namespace gendyn::sym {
namespace {

void jacobian_outputs(KernelBuilder& b, const GiNaC::matrix& J) {
  const auto n = static_cast<unsigned>(b.dof());
  for (unsigned r = 0; r < 6; ++r)
    for (unsigned c = 0; c < n; ++c) b.output("J", static_cast<int>(r * n + c), b(J(r, c)));
}

std::vector<GiNaC::ex> raw_jacobian_of(const GiNaC::matrix& J, unsigned n) {
  std::vector<GiNaC::ex> outs;
  for (unsigned i = 0; i < 6 * n; ++i) outs.push_back(J(i / n, i % n));
  return outs;
}

}  // namespace

void lower_transforms(KernelBuilder& b) {
  int idx = 0;
  for (const auto& T : b.derivation().transforms)
    for (unsigned r = 0; r < 4; ++r)
      for (unsigned c = 0; c < 4; ++c) b.output("T", idx++, b(T(r, c)));
}

// The 12 entries of each pose that are not the constant last row.
std::vector<GiNaC::ex> raw_transforms(const Derivation& d) {
  std::vector<GiNaC::ex> outs;
  for (const auto& T : d.transforms)
    for (unsigned i = 0; i < 12; ++i) outs.push_back(T(i / 4, i % 4));
  return outs;
}

void lower_jacobian(KernelBuilder& b) { jacobian_outputs(b, b.derivation().J); }
void lower_jacobian_tool(KernelBuilder& b) { jacobian_outputs(b, b.derivation().J_tool); }
std::vector<GiNaC::ex> raw_jacobian(const Derivation& d) { return raw_jacobian_of(d.J, static_cast<unsigned>(d.dof)); }
std::vector<GiNaC::ex> raw_jacobian_tool(const Derivation& d) { return raw_jacobian_of(d.J_tool, static_cast<unsigned>(d.dof)); }

void lower_frame_jacobians(KernelBuilder& b) {
  const auto n = static_cast<unsigned>(b.dof());
  int idx = 0;
  for (const GiNaC::matrix& J : b.derivation().J_frames)
    for (unsigned r = 0; r < 6; ++r)
      for (unsigned c = 0; c < n; ++c) b.output("J", idx++, b(J(r, c)));
}

// Block k in frame k's axes: (R_kᵀ v; R_kᵀ ω), R_k from the transform list.
void lower_frame_jacobians_local(KernelBuilder& b) {
  const Derivation& d = b.derivation();
  ir::Graph& g = b.graph();
  const auto n = static_cast<unsigned>(b.dof());
  int idx = 0;
  for (std::size_t f = 0; f < d.J_frames.size(); ++f) {
    const GiNaC::matrix& J = d.J_frames[f];
    const GiNaC::matrix& T = d.transforms[f];
    for (unsigned r = 0; r < 6; ++r)
      for (unsigned c = 0; c < n; ++c) {
        const unsigned base = r < 3 ? 0 : 3, rr = r - base;
        std::vector<ir::NodeId> terms;
        for (unsigned m = 0; m < 3; ++m) terms.push_back(g.mul({b(T(m, rr)), b(J(base + m, c))}));
        b.output("J", idx++, g.add(std::move(terms)));
      }
  }
}

// J̇ = Σ_k ∂J/∂q_k q̇_k: one forward-mode pass with tangent q → q̇.
void lower_jacobian_dot(KernelBuilder& b) {
  const Derivation& d = b.derivation();
  ir::Graph& g = b.graph();
  const int n = b.dof();
  const auto un = static_cast<unsigned>(n);
  std::vector<ir::NodeId> J;
  for (unsigned r = 0; r < 6; ++r)
    for (unsigned c = 0; c < un; ++c) J.push_back(b(d.J(r, c)));
  std::vector<ir::NodeId> qd;
  for (int i = 0; i < n; ++i) qd.push_back(b.input(ir::InputKind::kQd, i));
  std::vector<ir::NodeId> Jd = ir::derivative(g, J, [&](const ir::Input& in) {
    return in.kind == ir::InputKind::kQ ? qd[static_cast<std::size_t>(in.index)] : g.constant(0);
  });
  for (std::size_t i = 0; i < Jd.size(); ++i) b.output("Jd", static_cast<int>(i), Jd[i]);
  for (unsigned r = 0; r < 6; ++r) {
    std::vector<ir::NodeId> terms;
    for (unsigned c = 0; c < un; ++c) terms.push_back(g.mul({Jd[r * un + c], qd[c]}));
    b.output("Jdqd", static_cast<int>(r), g.add(terms));
  }
}

}  // namespace gendyn::sym
