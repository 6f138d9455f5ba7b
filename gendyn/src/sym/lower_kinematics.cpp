// The kinematic kernels: the transform list, the tool Jacobian (base and tool axes), every
// frame's Jacobian (base axes, and each in its own frame's axes), and J̇ by one forward-mode pass.
#include "gendyn/sym/kernel_lowering.hpp"

#include <array>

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

std::vector<ir::NodeId> configuration_rate(KernelBuilder& b) {
  ir::Graph& g = b.graph();
  std::vector<ir::NodeId> r;
  const int base = b.derivation().floating ? 6 : 0;
  if (base) {
    // ṗ = R(quat) v, and quat' = ½ quat ⊗ (ω, 0) for ω in base axes: (w ω + u × ω, −u·ω) / 2, u = (x, y, z).
    std::vector<ir::NodeId> c;  // x, y, z, w
    for (int k = 3; k < 7; ++k) c.push_back(b.input(ir::InputKind::kQ, k));
    std::vector<ir::NodeId> v, w;
    for (int k = 0; k < 3; ++k) {
      v.push_back(b.input(ir::InputKind::kQd, k));
      w.push_back(b.input(ir::InputKind::kQd, k + 3));
    }
    const auto [x, y, z, s] = std::array<ir::NodeId, 4>{c[0], c[1], c[2], c[3]};
    const ir::NodeId two = g.constant(2), half = g.constant(0.5), one = g.constant(1);
    auto sq = [&](ir::NodeId a, ir::NodeId b2) { return g.add({g.mul({a, a}), g.mul({b2, b2})}); };
    auto twice = [&](ir::NodeId a, ir::NodeId b2, ir::NodeId c2, ir::NodeId d2, bool minus) {  // 2(ab ± cd)
      const ir::NodeId cd = g.mul({c2, d2});
      return g.mul({two, g.add({g.mul({a, b2}), minus ? g.neg(cd) : cd})});
    };
    const ir::NodeId R[3][3] = {{g.add({one, g.neg(g.mul({two, sq(y, z)}))}), twice(x, y, z, s, true), twice(x, z, y, s, false)},
                                {twice(x, y, z, s, false), g.add({one, g.neg(g.mul({two, sq(x, z)}))}), twice(y, z, x, s, true)},
                                {twice(x, z, y, s, true), twice(y, z, x, s, false), g.add({one, g.neg(g.mul({two, sq(x, y)}))})}};
    for (int i = 0; i < 3; ++i) r.push_back(g.add({g.mul({R[i][0], v[0]}), g.mul({R[i][1], v[1]}), g.mul({R[i][2], v[2]})}));
    const std::array<ir::NodeId, 3> u{x, y, z};
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      r.push_back(g.mul({half, g.add({g.mul({s, w[static_cast<std::size_t>(i)]}), g.mul({u[static_cast<std::size_t>(j)], w[static_cast<std::size_t>(k)]}),
                                      g.neg(g.mul({u[static_cast<std::size_t>(k)], w[static_cast<std::size_t>(j)]}))})}));
    }
    r.push_back(g.neg(g.mul({half, g.add({g.mul({x, w[0]}), g.mul({y, w[1]}), g.mul({z, w[2]})})})));
  }
  for (int i = base; i < b.dof(); ++i) r.push_back(b.input(ir::InputKind::kQd, i));
  return r;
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
  const std::vector<ir::NodeId> rate = configuration_rate(b);
  std::vector<ir::NodeId> Jd = ir::derivative(g, J, [&](const ir::Input& in) {
    return in.kind == ir::InputKind::kQ ? rate[static_cast<std::size_t>(in.index)] : g.constant(0);
  });
  for (std::size_t i = 0; i < Jd.size(); ++i) b.output("Jd", static_cast<int>(i), Jd[i]);
  for (unsigned r = 0; r < 6; ++r) {
    std::vector<ir::NodeId> terms;
    for (unsigned c = 0; c < un; ++c) terms.push_back(g.mul({Jd[r * un + c], qd[c]}));
    b.output("Jdqd", static_cast<int>(r), g.add(terms));
  }
}

}  // namespace gendyn::sym
