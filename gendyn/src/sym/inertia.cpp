#include "gendyn/sym/inertia.hpp"

#include <string>

namespace gendyn::sym {

using GiNaC::ex;

namespace {

// A link's inertial parameters as runtime inputs m_n, mx_n .. mz_n, Ixx_n .. Izz_n (suffix n), in
// its frame about its origin.
Body params_of(SymbolTable& t, const model::Link& l, const std::string& n) {
  double mv = l.mass.value;
  double c[3] = {l.com[0].value, l.com[1].value, l.com[2].value};
  const model::Inertia& in = l.inertia;
  double J[3][3] = {{in.xx.value, in.xy.value, in.xz.value}, {in.xy.value, in.yy.value, in.yz.value}, {in.xz.value, in.yz.value, in.zz.value}};
  if (l.inertia_about_com) {  // to the frame origin
    double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) J[a][b] += mv * ((a == b ? cc : 0.0) - c[a] * c[b]);
  }
  ex m = t.runtime_param("m_" + n, mv);
  V3 h0{t.runtime_param("mx_" + n, mv * c[0]), t.runtime_param("my_" + n, mv * c[1]), t.runtime_param("mz_" + n, mv * c[2])};
  ex xx = t.runtime_param("Ixx_" + n, J[0][0]), xy = t.runtime_param("Ixy_" + n, J[0][1]), xz = t.runtime_param("Ixz_" + n, J[0][2]);
  ex yy = t.runtime_param("Iyy_" + n, J[1][1]), yz = t.runtime_param("Iyz_" + n, J[1][2]), zz = t.runtime_param("Izz_" + n, J[2][2]);
  return {m, h0, M3{V3{xx, xy, xz}, V3{xy, yy, yz}, V3{xz, yz, zz}}};
}

// Link i's, moved into F_i.
Body inertial_params(SymbolTable& t, const ChainGeometry& g, std::size_t i) {
  const Body b0 = params_of(t, t.model().links[i], std::to_string(i + 1));
  Body b = moved(b0, g.post[i]);  // F_i sees frame i through B_i
  return {b0.m, b.h, b.I};
}

}  // namespace

ex rotor_term(SymbolTable& t, std::size_t i) {
  const model::Joint& j = t.model().joints[i];
  const model::Motor& mo = j.motor;
  if (!mo.present || (mo.rotor_inertia.value == 0.0 && !mo.rotor_inertia.depends_on_symbolic)) return 0;
  const std::string jn = j.name;
  ex N = t.field(mo.gear_ratio, jn + ".gear_ratio");
  return N * N * t.field(mo.rotor_inertia, jn + ".rotor_inertia");
}

namespace {

// A link's inertial data as named constants, about its centre of mass in the link frame's axes.
struct LinkData {
  ex m;
  V3 c;
  M3 Ic;
};

LinkData link_data(SymbolTable& t, const model::Link& l) {
  const std::string ln = l.name;
  ex m = t.field(l.mass, ln + ".mass");
  V3 c{t.field(l.com[0], ln + ".com.x"), t.field(l.com[1], ln + ".com.y"), t.field(l.com[2], ln + ".com.z")};
  const model::Inertia& in = l.inertia;
  ex xx = t.field(in.xx, ln + ".Ixx"), yy = t.field(in.yy, ln + ".Iyy"), zz = t.field(in.zz, ln + ".Izz"),
     xy = t.field(in.xy, ln + ".Ixy"), xz = t.field(in.xz, ln + ".Ixz"), yz = t.field(in.yz, ln + ".Iyz");
  M3 I{V3{xx, xy, xz}, V3{xy, yy, yz}, V3{xz, yz, zz}};
  if (!l.inertia_about_com) I = shift(I, m, c, -1);  // to the centre of mass
  return {m, c, I};
}

}  // namespace

Body base_body(SymbolTable& t, bool symbolic) {
  if (symbolic) return params_of(t, t.model().base_link, "0");  // the base frame is its link's
  const LinkData l = link_data(t, t.model().base_link);
  return {l.m, scale(l.m, l.c), shift(l.Ic, l.m, l.c, +1)};
}

LinkInertia link_inertia(SymbolTable& t, const ChainGeometry& g, bool symbolic) {
  const model::RobotModel& model = t.model();
  LinkInertia r;
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    if (symbolic) {
      r.body.push_back(inertial_params(t, g, i));
      r.rotor.push_back(rotor_term(t, i));
      continue;
    }
    const auto [m, c, I] = link_data(t, model.links[i]);
    // Into the joint frame F_i: frame i = F_i * B_i.
    const Frame& B = g.post[i];
    V3 cF = add(mul(B.R, c), B.p);
    M3 IcF = mul(mul(B.R, I), transpose(B.R));
    r.body.push_back({m, scale(m, cF), shift(IcF, m, cF, +1)});  // about the F_i origin
    r.rotor.push_back(rotor_term(t, i));
  }
  return r;
}

std::vector<ChainLink> chain_links(const ChainGeometry& g, const LinkInertia& in) {
  std::vector<ChainLink> chain;
  for (std::size_t i = 0; i < g.pre.size(); ++i) {
    ChainLink c;
    c.parent = g.parent[i];
    Frame X = joint_step(g, i);
    const Body& b = in.body[i];
    for (unsigned r = 0; r < 3; ++r) {
      c.p(r, 0) = X.p[r];
      c.h(r, 0) = b.h[r];
      for (unsigned k = 0; k < 3; ++k) {
        c.R(r, k) = X.R[r][k];
        c.I(r, k) = b.I[r][k];
      }
    }
    c.mass = b.m;
    c.revolute = g.revolute[i];
    c.rotor = in.rotor[i];
    chain.push_back(c);
  }
  return chain;
}

}  // namespace gendyn::sym
