#include "gendyn/sym/centroidal.hpp"

#include "gendyn/sym/crba.hpp"

namespace gendyn::sym {

Centroidal centroidal(const std::vector<ChainLink>& chain, const Body* base) {
  const std::size_t n = chain.size();
  const unsigned off = base ? 6 : 0;
  const Composites cb = composites(chain, base);
  const GiNaC::ex& mass = cb.total.m;
  Centroidal r{scale(1 / mass, cb.total.h), GiNaC::matrix(3, static_cast<unsigned>(n) + off), GiNaC::matrix(6, static_cast<unsigned>(n) + off)};
  // A column: momentum (p; L about the base origin) in base axes, moved to the centre of mass.
  auto column = [&](unsigned col, const V3& p, const V3& L) {
    const V3 LG = add(L, cross(p, r.com));  // L − c × p
    for (unsigned k = 0; k < 3; ++k) {
      r.A(k, col) = p[k];
      r.A(k + 3, col) = LG[k];
      r.J_com(k, col) = p[k] / mass;
    }
  };
  if (base) {
    // The whole robot moving with the base: p = m v + ω × h, L = I ω + h × v.
    const Body& t = cb.total;
    for (unsigned k = 0; k < 3; ++k) {
      V3 e{0, 0, 0};
      e[k] = 1;
      column(k, scale(t.m, e), cross(t.h, e));
      column(k + 3, cross(e, t.h), V3{t.I[0][k], t.I[1][k], t.I[2][k]});
    }
  }
  // F_i in the base frame, parents first.
  std::vector<Frame> F(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int parent = chain[i].parent;
    F[i] = parent < 0 ? cb.X[i] : compose(F[static_cast<std::size_t>(parent)], cb.X[i]);
    const auto [f, nm] = unit_momentum(chain[i], cb.c[i]);
    const V3 p = mul(F[i].R, f);
    column(static_cast<unsigned>(i) + off, p, add(mul(F[i].R, nm), cross(F[i].p, p)));
  }
  return r;
}

}  // namespace gendyn::sym
