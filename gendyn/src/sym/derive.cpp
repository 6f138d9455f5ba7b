// The derivation, assembled: symbols for the inputs, the chain's coordinates (coupling.hpp),
// geometry (frames.hpp), link inertia (inertia.hpp) and its regrouping (regroup.hpp), then the
// frame list and Jacobians (jacobians.hpp), M by the composite rigid body algorithm (crba.hpp)
// and every split of τ by Newton–Euler (rnea.hpp). The order of the steps is part of the output:
// named constants are numbered as they are first made.
#include "gendyn/sym/derive.hpp"

#include <algorithm>
#include <functional>
#include <map>

#include "gendyn/sym/centroidal.hpp"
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

namespace {

// Mirrored limbs, by the tree's shape alone: two subtrees on the same parent whose joints have the
// same types and the same shape below (a humanoid's legs, its arms; a quadruped's legs, two by two
// in order) are twins, and so are their joints, one to one. Returns, per independent joint (in
// q's order), its twin's index or -1. Any pairing is correct (passes/pair_lanes.hpp pairs only
// subexpressions of equal shape); a good one makes the twins' expressions alike.
std::vector<int> mirrored_joints(const model::RobotModel& m) {
  const int nj = static_cast<int>(m.joints.size());
  std::vector<std::vector<int>> children(static_cast<std::size_t>(nj) + 1);
  for (int j = 0; j < nj; ++j) children[static_cast<std::size_t>(m.parent(static_cast<std::size_t>(j)) + 1)].push_back(j);
  std::vector<std::uint64_t> shape(static_cast<std::size_t>(nj), 0);
  for (int j = nj - 1; j >= 0; --j) {  // joints are listed parents first
    std::vector<std::uint64_t> below;
    for (int c : children[static_cast<std::size_t>(j) + 1]) below.push_back(shape[static_cast<std::size_t>(c)]);
    std::sort(below.begin(), below.end());
    std::uint64_t h = 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(m.joints[static_cast<std::size_t>(j)].type) + 1);
    for (std::uint64_t b : below) h = (h ^ b) * 0x100000001B3ull + below.size();
    shape[static_cast<std::size_t>(j)] = h;
  }
  std::vector<int> twin(static_cast<std::size_t>(nj), -1);
  auto by_shape = [&](std::vector<int> v) {
    std::stable_sort(v.begin(), v.end(), [&](int a, int b) { return shape[static_cast<std::size_t>(a)] < shape[static_cast<std::size_t>(b)]; });
    return v;
  };
  std::function<void(int, int)> pair_up = [&](int a, int b) {
    twin[static_cast<std::size_t>(a)] = b;
    twin[static_cast<std::size_t>(b)] = a;
    const std::vector<int> ca = by_shape(children[static_cast<std::size_t>(a) + 1]), cb = by_shape(children[static_cast<std::size_t>(b) + 1]);
    for (std::size_t i = 0; i < ca.size(); ++i) pair_up(ca[i], cb[i]);
  };
  std::function<void(int)> scan = [&](int parent) {
    std::map<std::uint64_t, std::vector<int>> alike;
    for (int c : children[static_cast<std::size_t>(parent + 1)]) alike[shape[static_cast<std::size_t>(c)]].push_back(c);
    std::vector<int> alone;
    for (const auto& [h, v] : alike) {
      for (std::size_t i = 0; i + 1 < v.size(); i += 2) pair_up(v[i], v[i + 1]);
      if (v.size() % 2) alone.push_back(v.back());
    }
    std::sort(alone.begin(), alone.end());
    for (int c : alone) scan(c);
  };
  scan(-1);
  const std::vector<int> ind = m.independent_joints();
  std::vector<int> column(static_cast<std::size_t>(nj), -1);
  for (std::size_t k = 0; k < ind.size(); ++k) column[static_cast<std::size_t>(ind[k])] = static_cast<int>(k);
  std::vector<int> r;
  for (int j : ind) {
    const int t = twin[static_cast<std::size_t>(j)];
    r.push_back(t < 0 ? -1 : column[static_cast<std::size_t>(t)]);
  }
  return r;
}

// The rotation of a unit quaternion (x, y, z, w); for any other it is what the same polynomial gives.
M3 quaternion_rotation(const ex& x, const ex& y, const ex& z, const ex& w) {
  return {V3{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
          V3{2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
          V3{2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
}

// A frame's Jacobian on a floating base, in base axes: the base twist (v; ω) moves a point r of
// the base frame by v + ω × r and turns it by ω, then the joints' columns J (6 x nf, base axes).
GiNaC::matrix with_base(const GiNaC::matrix& J, const V3& r) {
  GiNaC::matrix B(6, J.cols() + 6);
  const M3 minus_rx{V3{0, r[2], -r[1]}, V3{-r[2], 0, r[0]}, V3{r[1], -r[0], 0}};  // −[r]×
  for (unsigned a = 0; a < 3; ++a) {
    B(a, a) = 1;
    B(a + 3, a + 3) = 1;
    for (unsigned b = 0; b < 3; ++b) B(a, b + 3) = minus_rx[a][b];
  }
  for (unsigned row = 0; row < 6; ++row)
    for (unsigned c = 0; c < J.cols(); ++c) B(row, c + 6) = J(row, c);
  return B;
}

// (R J_1; R J_2; ...): a matrix of stacked 3-vectors (a Jacobian's rows, a CoM Jacobian) in other axes.
GiNaC::matrix rotated(const GiNaC::matrix& J, const M3& R) {
  GiNaC::matrix r(J.rows(), J.cols());
  for (unsigned c = 0; c < J.cols(); ++c)
    for (unsigned block = 0; block + 3 <= J.rows(); block += 3) {
      const V3 v = mul(R, V3{J(block, c), J(block + 1, c), J(block + 2, c)});
      for (unsigned k = 0; k < 3; ++k) r(block + k, c) = v[k];
    }
  return r;
}

}  // namespace

Derivation derive(const model::RobotModel& m, const DeriveOptions& opt) {
  Derivation d;
  SymbolTable t(m);
  const int nf = m.dof();
  const std::vector<int> ind = m.independent_joints();
  const int n = static_cast<int>(ind.size());
  const bool floating = m.floating();
  const int bq = floating ? 7 : 0, bv = floating ? 6 : 0;  // the base's position and velocity coordinates
  d.dof = n + bv;
  d.nq = n + bq;
  d.floating = floating;
  d.coupled = m.coupled();
  d.tree = m.is_tree();
  if (floating) {
    for (int k = 0; k < 7; ++k) d.q.push_back(t.input_symbol(ir::InputKind::kQ, k, model::kBasePoseNames[static_cast<std::size_t>(k)], "q[" + std::to_string(k) + "]"));
    for (int k = 0; k < 6; ++k) {
      const std::string twist = model::kBaseTwistNames[static_cast<std::size_t>(k)];
      d.qd.push_back(t.input_symbol(ir::InputKind::kQd, k, "qd_" + twist, "qd[" + std::to_string(k) + "]"));
      d.qdd.push_back(t.input_symbol(ir::InputKind::kQdd, k, "qdd_" + twist, "qdd[" + std::to_string(k) + "]"));
    }
  }
  const std::vector<int> twin = d.tree ? mirrored_joints(m) : std::vector<int>(static_cast<std::size_t>(n), -1);
  for (int k = 0; k < n; ++k) {
    const std::string jn = m.joints[static_cast<std::size_t>(ind[static_cast<std::size_t>(k)])].name;
    const std::string iq = std::to_string(k + bq), iv = std::to_string(k + bv);
    const int tw = twin[static_cast<std::size_t>(k)];
    d.q.push_back(t.input_symbol(ir::InputKind::kQ, k + bq, jn, "q[" + iq + "]", tw < 0 ? -1 : tw + bq));
    d.qd.push_back(t.input_symbol(ir::InputKind::kQd, k + bv, "qd_" + jn, "qd[" + iv + "]", tw < 0 ? -1 : tw + bv));
    d.qdd.push_back(t.input_symbol(ir::InputKind::kQdd, k + bv, "qdd_" + jn, "qdd[" + iv + "]", tw < 0 ? -1 : tw + bv));
  }
  const char* xyz[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    d.base_acc.push_back(t.input_symbol(ir::InputKind::kBaseAcc, k, std::string("base_acc_") + xyz[k], "base_acc[" + std::to_string(k) + "]"));
    d.f_ext.push_back(t.input_symbol(ir::InputKind::kForce, k, std::string("f_ext_") + xyz[k], "f_ext[" + std::to_string(k) + "]"));
    d.m_ext.push_back(t.input_symbol(ir::InputKind::kMoment, k, std::string("m_ext_") + xyz[k], "m_ext[" + std::to_string(k) + "]"));
  }
  auto joints_of = [](const std::vector<GiNaC::symbol>& v, int from) { return std::vector<GiNaC::symbol>(v.begin() + from, v.end()); };
  const ChainCoordinates qf = chain_coordinates(t, joints_of(d.q, bq), joints_of(d.qd, bv), joints_of(d.qdd, bv));
  for (const auto& p : m.parameters)
    if (p.symbolic) t.runtime_param(p.name, p.value);

  const ChainGeometry g = chain_geometry(t, qf.q);
  LinkInertia in = link_inertia(t, g, opt.symbolic_inertial);
  Body base = floating ? base_body(t, opt.symbolic_inertial) : Body{};
  if (opt.regroup) regroup(in, g, floating ? &base : nullptr);

  // The base pose (floating): frames and Jacobians go from base to world through it.
  Frame Tb = identity_frame();
  if (floating) Tb = {quaternion_rotation(d.q[3], d.q[4], d.q[5], d.q[6]), V3{d.q[0], d.q[1], d.q[2]}};

  // ṗ = R(quat) v, and quat' = ½ quat ⊗ (ω, 0) for ω in base axes: (w ω + u × ω, −u·ω) / 2, u = (x, y, z).
  if (floating) {
    const V3 v{d.qd[0], d.qd[1], d.qd[2]}, w{d.qd[3], d.qd[4], d.qd[5]}, u{d.q[3], d.q[4], d.q[5]};
    const V3 pd = mul(Tb.R, v), uw = cross(u, w);
    d.q_rate.assign(pd.begin(), pd.end());
    // Held, so that the ½ multiplies the sum once instead of being spread over its terms.
    const auto half = [](const ex& sum) { return ex(GiNaC::dynallocate<GiNaC::mul>(GiNaC::numeric(1, 2), sum).hold()); };
    for (unsigned k = 0; k < 3; ++k) d.q_rate.push_back(half(d.q[6] * w[k] + uw[k]));
    d.q_rate.push_back(half(-(u[0] * w[0] + u[1] * w[1] + u[2] * w[2])));
  }
  for (int k = 0; k < n; ++k) d.q_rate.push_back(d.qd[static_cast<std::size_t>(k + bv)]);

  // Transform list, and the Jacobian of every frame of it: link frames, the tool, the named frames.
  const FrameList fl = frame_list(t, g);
  const Frame& tool_frame = fl.frames[static_cast<std::size_t>(nf)];
  ToolJacobians tj = tool_jacobians(fl.axes, g.revolute, tool_frame, moving_joints(g, static_cast<int>(g.tool_link)));
  if (floating) {
    const GiNaC::matrix Jb = with_base(tj.base, tool_frame.p);
    d.J = rotated(Jb, Tb.R);
    d.J_tool = rotated(Jb, transpose(tool_frame.R));
  } else {
    d.J = tj.base;
    d.J_tool = tj.tool;
  }
  for (std::size_t k = 0; k < fl.frames.size(); ++k) {
    const GiNaC::matrix J = point_jacobian(fl.axes, g.revolute, fl.frames[k], moving_joints(g, fl.link_of[k]));
    if (!floating) {
      d.J_frames.push_back(J);
      continue;
    }
    d.J_frames_body.push_back(with_base(J, fl.frames[k].p));
    d.J_frames.push_back(rotated(d.J_frames_body.back(), Tb.R));
  }
  for (const Frame& f : fl.frames) {
    d.transforms.push_back(to_matrix(floating ? compose(Tb, f) : f));
    if (floating) d.transforms_body.push_back(to_matrix(f));
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(nf); ++i) {
    d.pre.push_back(to_matrix(g.pre[i]));
    d.post.push_back(to_matrix(g.post[i]));
  }
  d.offset = g.offset;
  d.tool = to_matrix(g.tool);

  const V3 z3{0, 0, 0};
  const V3 ba{d.base_acc[0], d.base_acc[1], d.base_acc[2]};
  const V3 fe{d.f_ext[0], d.f_ext[1], d.f_ext[2]};
  const V3 me{d.m_ext[0], d.m_ext[1], d.m_ext[2]};
  const Vec zero(static_cast<std::size_t>(nf), ex(0));

  d.chain = chain_links(g, in);
  d.gravity = {g.gravity[0], g.gravity[1], g.gravity[2]};
  // The tip: the tool wrench is seen from the tool link's F through its post · tool.
  const Frame tip = compose(g.post[g.tool_link], g.tool);
  const int tl = static_cast<int>(g.tool_link);
  if (!floating) {
    const V3 minus_g{-g.gravity[0], -g.gravity[1], -g.gravity[2]};
    d.M = crba(d.chain);
    d.V = rnea(d.chain, tip, qf.qd, zero, z3, z3, z3, tl);
    d.G = rnea(d.chain, tip, zero, zero, minus_g, z3, z3, tl);
    d.F_wrench = rnea(d.chain, tip, zero, zero, z3, fe, me, tl);
    d.F_base = rnea(d.chain, tip, zero, zero, ba, z3, z3, tl);
    d.tau = rnea(d.chain, tip, qf.qd, qf.qdd, minus_g, z3, z3, tl);
  } else {
    // In base axes: gravity Rᵀg, the base origin's acceleration v̇ + ω × v (v and ω in base axes).
    const V3 gb = mul_t(Tb.R, V3{g.gravity[0], g.gravity[1], g.gravity[2]});
    d.gravity_base = {gb[0], gb[1], gb[2]};
    d.base.mass = base.m;
    for (unsigned r = 0; r < 3; ++r) {
      d.base.h(r, 0) = base.h[r];
      for (unsigned c = 0; c < 3; ++c) d.base.I(r, c) = base.I[r][c];
    }
    const V3 minus_gb{-gb[0], -gb[1], -gb[2]};
    const V3 v{d.qd[0], d.qd[1], d.qd[2]}, w{d.qd[3], d.qd[4], d.qd[5]};
    const V3 vd{d.qdd[0], d.qdd[1], d.qdd[2]}, wd{d.qdd[3], d.qdd[4], d.qdd[5]};
    d.M = crba(d.chain, base);
    d.V = rnea(d.chain, tip, qf.qd, zero, BaseMotion{w, z3, cross(w, v), &base}, z3, z3, tl);
    d.G = rnea(d.chain, tip, zero, zero, BaseMotion{z3, z3, minus_gb, &base}, z3, z3, tl);
    d.F_wrench = rnea(d.chain, tip, zero, zero, BaseMotion{z3, z3, z3, &base}, fe, me, tl);
    d.F_base = Vec(static_cast<std::size_t>(nf + 6), ex(0));  // base_acc is not read: the base's acceleration is qdd's
    d.tau = rnea(d.chain, tip, qf.qd, qf.qdd, BaseMotion{w, wd, add(add(vd, cross(w, v)), minus_gb), &base}, z3, z3, tl);
  }
  {
    const Centroidal c = centroidal(d.chain, floating ? &base : nullptr);
    const V3 com = add(Tb.p, mul(Tb.R, c.com));
    d.com = {com[0], com[1], com[2]};
    d.A_G = floating ? rotated(c.A, Tb.R) : c.A;
    d.J_com = floating ? rotated(c.J_com, Tb.R) : c.J_com;
  }
  // A motor's rotor spins with its own coordinate (N q̇ₖ): a transmission (`coupling: plus`) moves
  // the joint, not the motor, so that rotor is added after the projection. A mimic joint has no
  // coordinate: its rotor, if it has one, spins with the joint and is projected with the links.
  auto add_rotor = [&](unsigned u, const ex& J, const ex& qdd) {
    d.M(u, u) = d.M(u, u) + J;
    d.tau[u] += J * qdd;
  };
  for (int i = 0; i < nf; ++i)
    if (m.joints[static_cast<std::size_t>(i)].coupling.master >= 0)
      add_rotor(static_cast<unsigned>(i + bv), in.rotor[static_cast<std::size_t>(i)], qf.qdd[static_cast<std::size_t>(i)]);
  if (d.coupled) {
    // The base's coordinates are their own.
    std::vector<std::vector<ex>> G(static_cast<std::size_t>(nf + bv), std::vector<ex>(static_cast<std::size_t>(n + bv), ex(0)));
    for (int k = 0; k < bv; ++k) G[static_cast<std::size_t>(k)][static_cast<std::size_t>(k)] = 1;
    for (int i = 0; i < nf; ++i)
      for (int k = 0; k < n; ++k) G[static_cast<std::size_t>(i + bv)][static_cast<std::size_t>(k + bv)] = qf.G[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
    project(d, G);
  }
  for (int k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(ind[static_cast<std::size_t>(k)]);
    add_rotor(static_cast<unsigned>(k + bv), in.rotor[i], d.qdd[static_cast<std::size_t>(k + bv)]);
  }

  d.friction.resize(static_cast<std::size_t>(bv));  // the base's coordinates: none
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
