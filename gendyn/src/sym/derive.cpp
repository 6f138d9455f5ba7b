// The derivation, assembled: symbols for the inputs, the chain's coordinates (coupling.hpp),
// geometry (frames.hpp), link inertia (inertia.hpp) and its regrouping (regroup.hpp), then the
// frame list and Jacobians (jacobians.hpp), M by the composite rigid body algorithm (crba.hpp)
// and every split of τ by Newton–Euler (rnea.hpp). The order of the steps is part of the output:
// named constants are numbered as they are first made.
#include "gendyn/sym/derive.hpp"

#include "gendyn/sym/coupling.hpp"
#include "gendyn/sym/crba.hpp"
#include "gendyn/sym/frames.hpp"
#include "gendyn/sym/inertia.hpp"
#include "gendyn/sym/jacobians.hpp"
#include "gendyn/sym/quantities.hpp"
#include "gendyn/sym/regroup.hpp"
#include "gendyn/sym/rnea.hpp"
#include "gendyn/sym/spatial.hpp"

namespace gendyn::sym {

using GiNaC::ex;

Derivation derive(const model::RobotModel& m, const DeriveOptions& opt) {
  Derivation d;
  SymbolTable t(m);
  const int nf = m.dof();
  const std::vector<int> ind = m.independent_joints();
  const int n = static_cast<int>(ind.size());
  d.dof = n;
  d.coupled = m.coupled();
  d.tree = m.is_tree();
  for (int k = 0; k < n; ++k) {
    const std::string jn = m.joints[static_cast<std::size_t>(ind[static_cast<std::size_t>(k)])].name;
    d.q.push_back(t.input_symbol(ir::InputKind::kQ, k, jn, "q[" + std::to_string(k) + "]"));
    d.qd.push_back(t.input_symbol(ir::InputKind::kQd, k, "qd_" + jn, "qd[" + std::to_string(k) + "]"));
    d.qdd.push_back(t.input_symbol(ir::InputKind::kQdd, k, "qdd_" + jn, "qdd[" + std::to_string(k) + "]"));
  }
  const char* xyz[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    d.base_acc.push_back(t.input_symbol(ir::InputKind::kBaseAcc, k, std::string("base_acc_") + xyz[k], "base_acc[" + std::to_string(k) + "]"));
    d.f_ext.push_back(t.input_symbol(ir::InputKind::kForce, k, std::string("f_ext_") + xyz[k], "f_ext[" + std::to_string(k) + "]"));
    d.m_ext.push_back(t.input_symbol(ir::InputKind::kMoment, k, std::string("m_ext_") + xyz[k], "m_ext[" + std::to_string(k) + "]"));
  }
  const ChainCoordinates qf = chain_coordinates(t, d.q, d.qd, d.qdd);
  for (const auto& p : m.parameters)
    if (p.symbolic) t.runtime_param(p.name, p.value);

  const ChainGeometry g = chain_geometry(t, qf.q);
  LinkInertia in = link_inertia(t, g, opt.symbolic_inertial);
  if (opt.regroup) regroup(in, g);

  // Transform list, and the Jacobian of every frame of it: link frames, the tool, the named frames.
  const FrameList fl = frame_list(t, g);
  ToolJacobians tj = tool_jacobians(fl.axes, g.revolute, fl.frames[static_cast<std::size_t>(nf)], moving_joints(g, static_cast<int>(g.tool_link)));
  d.J = tj.base;
  d.J_tool = tj.tool;
  for (std::size_t k = 0; k < fl.frames.size(); ++k)
    d.J_frames.push_back(point_jacobian(fl.axes, g.revolute, fl.frames[k], moving_joints(g, fl.link_of[k])));
  for (const Frame& f : fl.frames) d.transforms.push_back(to_matrix(f));
  for (std::size_t i = 0; i < static_cast<std::size_t>(nf); ++i) {
    d.pre.push_back(to_matrix(g.pre[i]));
    d.post.push_back(to_matrix(g.post[i]));
  }
  d.offset = g.offset;
  d.tool = to_matrix(g.tool);

  const V3 z3{0, 0, 0};
  const V3 minus_g{-g.gravity[0], -g.gravity[1], -g.gravity[2]};
  const V3 ba{d.base_acc[0], d.base_acc[1], d.base_acc[2]};
  const V3 fe{d.f_ext[0], d.f_ext[1], d.f_ext[2]};
  const V3 me{d.m_ext[0], d.m_ext[1], d.m_ext[2]};
  const Vec zero(static_cast<std::size_t>(nf), ex(0));

  d.chain = chain_links(g, in);
  d.gravity = {g.gravity[0], g.gravity[1], g.gravity[2]};
  d.M = crba(d.chain);
  for (int i = 0; i < nf; ++i) {
    auto u = static_cast<unsigned>(i);
    d.M(u, u) = d.M(u, u) + in.rotor[static_cast<std::size_t>(i)];
  }
  // The tip: the tool wrench is seen from the tool link's F through its post · tool.
  const Frame tip = compose(g.post[g.tool_link], g.tool);
  const int tl = static_cast<int>(g.tool_link);
  d.V = rnea(d.chain, tip, qf.qd, zero, z3, z3, z3, tl);
  d.G = rnea(d.chain, tip, zero, zero, minus_g, z3, z3, tl);
  d.F_wrench = rnea(d.chain, tip, zero, zero, z3, fe, me, tl);
  d.F_base = rnea(d.chain, tip, zero, zero, ba, z3, z3, tl);
  d.tau = rnea(d.chain, tip, qf.qd, qf.qdd, minus_g, z3, z3, tl);
  for (int i = 0; i < nf; ++i) d.tau[static_cast<std::size_t>(i)] += in.rotor[static_cast<std::size_t>(i)] * qf.qdd[static_cast<std::size_t>(i)];
  if (d.coupled) project(d, qf.G);

  for (int ji : ind) {
    const model::Joint& j = m.joints[static_cast<std::size_t>(ji)];
    FrictionEx f;
    f.present = j.friction.present && opt.friction;
    f.has_band = j.friction.has_band;
    if (f.present) {
      // Friction coefficients never cancel symbolically, so even literal ones become named
      // constants: the generated code then says which joint and coefficient each number is.
      f.viscous_pos = t.named_field(j.friction.viscous_pos, j.name + ".viscous+");
      f.viscous_neg = t.named_field(j.friction.viscous_neg, j.name + ".viscous-");
      f.coulomb_pos = t.named_field(j.friction.coulomb_pos, j.name + ".coulomb+");
      f.coulomb_neg = t.named_field(j.friction.coulomb_neg, j.name + ".coulomb-");
      f.band_velocity = t.named_field(j.friction.band_velocity, j.name + ".band_velocity");
      f.band_slope = t.named_field(j.friction.band_slope, j.name + ".band_slope");
    }
    d.friction.push_back(f);
  }
  d.symbols = t.take_symbols();
  d.params = t.take_params();
  return d;
}

}  // namespace gendyn::sym
