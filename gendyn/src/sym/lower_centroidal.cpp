// The centroidal kernels: the centre of mass with its Jacobian, and the centroidal momentum matrix
// A_G with Ȧ_G q̇ (A_G q̇ differentiated along the configuration's rate by one forward-mode pass,
// q̇ held: the momentum's rate is A_G q̈ + Ȧ_G q̇).
#include "gendyn/sym/kernel_lowering.hpp"

namespace gendyn::sym {

void lower_center_of_mass(KernelBuilder& b) {
  const Derivation& d = b.derivation();
  const auto n = static_cast<unsigned>(b.dof());
  for (unsigned k = 0; k < 3; ++k) b.output("com", static_cast<int>(k), b(d.com[k]));
  for (unsigned r = 0; r < 3; ++r)
    for (unsigned c = 0; c < n; ++c) b.output("J", static_cast<int>(r * n + c), b(d.J_com(r, c)));
}

std::vector<GiNaC::ex> raw_center_of_mass(const Derivation& d) {
  std::vector<GiNaC::ex> outs = d.com;
  for (unsigned i = 0; i < 3 * d.J_com.cols(); ++i) outs.push_back(d.J_com(i / d.J_com.cols(), i % d.J_com.cols()));
  return outs;
}

void lower_centroidal_momentum(KernelBuilder& b) {
  const Derivation& d = b.derivation();
  ir::Graph& g = b.graph();
  const auto n = static_cast<unsigned>(b.dof());
  std::vector<ir::NodeId> h;  // A_G q̇
  for (unsigned r = 0; r < 6; ++r) {
    std::vector<ir::NodeId> terms;
    for (unsigned c = 0; c < n; ++c) {
      const ir::NodeId a = b(d.A_G(r, c));
      b.output("A", static_cast<int>(r * n + c), a);
      terms.push_back(g.mul({a, b.input(ir::InputKind::kQd, static_cast<int>(c))}));
    }
    h.push_back(g.add(std::move(terms)));
  }
  const std::vector<ir::NodeId> hd = rate_derivative(b, h);
  for (std::size_t r = 0; r < 6; ++r) b.output("Adqd", static_cast<int>(r), hd[r]);
}

}  // namespace gendyn::sym
