#include "gendyn/sym/coupling.hpp"

#include <string>

namespace gendyn::sym {

using GiNaC::ex;

ChainCoordinates chain_coordinates(SymbolTable& t, const std::vector<GiNaC::symbol>& q, const std::vector<GiNaC::symbol>& qd,
                                   const std::vector<GiNaC::symbol>& qdd) {
  const model::RobotModel& m = t.model();
  const int nf = m.dof();
  const std::vector<int> ind = m.independent_joints();
  const int n = static_cast<int>(ind.size());
  std::vector<int> slot(static_cast<std::size_t>(nf), -1);
  for (int k = 0; k < n; ++k) slot[static_cast<std::size_t>(ind[static_cast<std::size_t>(k)])] = k;
  ChainCoordinates c;
  c.G.assign(static_cast<std::size_t>(nf), std::vector<ex>(static_cast<std::size_t>(n), ex(0)));
  // ±1 stays exact; other multipliers are named constants.
  auto coefficient = [&](double v, const std::string& label) {
    return v == 1.0 || v == -1.0 ? ex(static_cast<int>(v)) : ex(t.constant_symbol(label, v));
  };
  for (int i = 0; i < nf; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const model::Joint& j = m.joints[ui];
    ex qi = 0, qdi = 0, qddi = 0;
    auto term = [&](int joint, const ex& a) {
      const auto k = static_cast<std::size_t>(slot[static_cast<std::size_t>(joint)]);
      qi += a * q[k];
      qdi += a * qd[k];
      qddi += a * qdd[k];
      c.G[ui][k] += a;
    };
    if (j.coupling.master < 0) {
      term(i, 1);
    } else {
      term(j.coupling.master, coefficient(j.coupling.multiplier, j.name + ".mimic_multiplier"));
      if (j.coupling.offset != 0.0) qi += t.constant_symbol(j.name + ".mimic_offset", j.coupling.offset);
    }
    for (const auto& [k, a] : j.coupling.plus) term(k, coefficient(a, j.name + ".coupling." + m.joints[static_cast<std::size_t>(k)].name));
    c.q.push_back(qi);
    c.qd.push_back(qdi);
    c.qdd.push_back(qddi);
  }
  return c;
}

void project(Derivation& d, const std::vector<std::vector<ex>>& G) {
  const std::size_t nf = G.size();
  const int n = d.dof;
  auto vec = [&](const Vec& v) {
    Vec r(static_cast<std::size_t>(n), ex(0));
    for (std::size_t i = 0; i < nf; ++i)
      for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k)
        if (!G[i][k].is_zero()) r[k] += G[i][k] * v[i];
    return r;
  };
  auto cols = [&](const GiNaC::matrix& J) {
    GiNaC::matrix r(J.rows(), static_cast<unsigned>(n));
    for (unsigned row = 0; row < J.rows(); ++row)
      for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k) {
        ex e = 0;
        for (std::size_t i = 0; i < nf; ++i)
          if (!G[i][k].is_zero()) e += J(row, static_cast<unsigned>(i)) * G[i][k];
        r(row, static_cast<unsigned>(k)) = e;
      }
    return r;
  };
  GiNaC::matrix MG = cols(d.M), M(static_cast<unsigned>(n), static_cast<unsigned>(n));
  for (std::size_t a = 0; a < static_cast<std::size_t>(n); ++a)
    for (std::size_t b = 0; b < static_cast<std::size_t>(n); ++b) {
      ex e = 0;
      for (std::size_t i = 0; i < nf; ++i)
        if (!G[i][a].is_zero()) e += G[i][a] * MG(static_cast<unsigned>(i), static_cast<unsigned>(b));
      M(static_cast<unsigned>(a), static_cast<unsigned>(b)) = e;
    }
  d.M = M;
  d.V = vec(d.V);
  d.G = vec(d.G);
  d.F_wrench = vec(d.F_wrench);
  d.F_base = vec(d.F_base);
  d.tau = vec(d.tau);
  d.J = cols(d.J);
  d.J_tool = cols(d.J_tool);
  for (GiNaC::matrix& J : d.J_frames) J = cols(J);
  for (GiNaC::matrix& J : d.J_frames_body) J = cols(J);
  d.J_com = cols(d.J_com);
  d.A_G = cols(d.A_G);
}

}  // namespace gendyn::sym
