// The kinematic kernels: the transform list, the tool Jacobian (base and tool axes), every
// frame's Jacobian (base axes, and each in its own frame's axes), and J̇ by one forward-mode pass.
#include "gendyn/sym/kernel_lowering.hpp"

#include <array>
#include <functional>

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

// Block k in frame k's axes: (R_kᵀ v; R_kᵀ ω), R_k from the transform list (on a floating base,
// from the base-axes Jacobian and the frame's rotation in the base: no quaternion).
void lower_frame_jacobians_local(KernelBuilder& b) {
  const Derivation& d = b.derivation();
  ir::Graph& g = b.graph();
  const auto n = static_cast<unsigned>(b.dof());
  int idx = 0;
  const std::vector<GiNaC::matrix>& Js = d.floating ? d.J_frames_body : d.J_frames;
  const std::vector<GiNaC::matrix>& Ts = d.floating ? d.transforms_body : d.transforms;
  for (std::size_t f = 0; f < Js.size(); ++f) {
    const GiNaC::matrix& J = Js[f];
    const GiNaC::matrix& T = Ts[f];
    for (unsigned r = 0; r < 6; ++r)
      for (unsigned c = 0; c < n; ++c) {
        const unsigned base = r < 3 ? 0 : 3, rr = r - base;
        std::vector<ir::NodeId> terms;
        for (unsigned m = 0; m < 3; ++m) terms.push_back(g.mul({b(T(m, rr)), b(J(base + m, c))}));
        b.output("J", idx++, g.add(std::move(terms)));
      }
  }
}

namespace {

std::vector<ir::NodeId> rate_nodes(KernelBuilder& b) {
  std::vector<ir::NodeId> rate;
  for (const GiNaC::ex& r : b.derivation().q_rate) rate.push_back(b(r));
  return rate;
}

}  // namespace

std::vector<ir::NodeId> rate_derivative(KernelBuilder& b, const std::vector<ir::NodeId>& f) {
  ir::Graph& g = b.graph();
  const std::vector<ir::NodeId> rate = rate_nodes(b);
  return ir::derivative(g, f, [&](const ir::Input& in) {
    return in.kind == ir::InputKind::kQ ? rate[static_cast<std::size_t>(in.index)] : g.constant(0);
  });
}

std::function<ir::NodeId(const ir::Input&)> tangent_seed(KernelBuilder& b, int j) {
  ir::Graph& g = b.graph();
  const Derivation& d = b.derivation();
  if (!d.floating) return ir::unit_seed(g, ir::InputKind::kQ, j);
  if (j >= 6) return ir::unit_seed(g, ir::InputKind::kQ, j + 1);  // a joint: q has the quaternion's extra entry
  // The base: dq/dε at q ⊕ ε e_j, the configuration's rate at the unit twist e_j.
  const std::vector<ir::NodeId> dq = ir::substitute(g, rate_nodes(b), [&](const ir::Input& in, ir::NodeId self) {
    return in.kind == ir::InputKind::kQd ? g.constant(in.index == j ? 1 : 0) : self;
  });
  return [dq, &g](const ir::Input& in) { return in.kind == ir::InputKind::kQ ? dq[static_cast<std::size_t>(in.index)] : g.constant(0); };
}

// J̇ = Σ_k ∂J/∂q_k q̇_k: one forward-mode pass with tangent q → q̇ (the configuration's rate).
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
  const std::vector<ir::NodeId> Jd = rate_derivative(b, J);
  for (std::size_t i = 0; i < Jd.size(); ++i) b.output("Jd", static_cast<int>(i), Jd[i]);
  for (unsigned r = 0; r < 6; ++r) {
    std::vector<ir::NodeId> terms;
    for (unsigned c = 0; c < un; ++c) terms.push_back(g.mul({Jd[r * un + c], qd[c]}));
    b.output("Jdqd", static_cast<int>(r), g.add(terms));
  }
}

// J̇_f q̇ of every frame: d/dt (J_f q̇) with q̇ held, one forward-mode pass over all the frames'
// J_f q̇ (6 each), which share their kinematics.
void lower_frame_jacobians_dot(KernelBuilder& b) {
  ir::Graph& g = b.graph();
  const auto n = static_cast<unsigned>(b.dof());
  std::vector<ir::NodeId> Jqd;
  for (const GiNaC::matrix& J : b.derivation().J_frames)
    for (unsigned r = 0; r < 6; ++r) {
      std::vector<ir::NodeId> terms;
      for (unsigned c = 0; c < n; ++c) terms.push_back(g.mul({b(J(r, c)), b.input(ir::InputKind::kQd, static_cast<int>(c))}));
      Jqd.push_back(g.add(std::move(terms)));
    }
  const std::vector<ir::NodeId> d = rate_derivative(b, Jqd);
  for (std::size_t i = 0; i < d.size(); ++i) b.output("Jdqd", static_cast<int>(i), d[i]);
}

}  // namespace gendyn::sym
