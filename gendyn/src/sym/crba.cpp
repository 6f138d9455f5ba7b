#include "gendyn/sym/crba.hpp"

#include "gendyn/sym/spatial.hpp"

#include <algorithm>
#include <stdexcept>

namespace gendyn::sym {

Composites composites(const std::vector<ChainLink>& chain, const Body* base) {
  const std::size_t n = chain.size();
  Composites r;
  r.X.resize(n);
  r.c.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (chain[i].parent >= static_cast<int>(i)) throw std::logic_error("crba: a link before its parent");
    r.X[i] = step_of(chain[i]);
    r.c[i] = body_of(chain[i]);
  }
  r.total = base ? *base : Body{};
  for (std::size_t k = n; k-- > 0;) {  // fold body k into its parent
    if (chain[k].parent >= 0) accumulate(r.c[static_cast<std::size_t>(chain[k].parent)], moved(r.c[k], r.X[k]));
    else accumulate(r.total, moved(r.c[k], r.X[k]));
  }
  return r;
}

std::pair<V3, V3> unit_momentum(const ChainLink& link, const Body& c) {
  if (link.revolute) return {V3{-c.h[1], c.h[0], 0}, V3{c.I[0][2], c.I[1][2], c.I[2][2]}};
  return {V3{0, 0, c.m}, V3{c.h[1], -c.h[0], 0}};
}

namespace {

GiNaC::matrix crba_with(const std::vector<ChainLink>& chain, const Body* base) {
  const std::size_t n = chain.size();
  const unsigned off = base ? 6 : 0;
  const Composites cb = composites(chain, base);
  const std::vector<Frame>& X = cb.X;
  const Body& total = cb.total;
  GiNaC::matrix M(static_cast<unsigned>(n) + off, static_cast<unsigned>(n) + off);
  if (base) {
    const V3& h = total.h;
    const M3 hx{V3{0, -h[2], h[1]}, V3{h[2], 0, -h[0]}, V3{-h[1], h[0], 0}};  // [h]×
    for (unsigned r = 0; r < 3; ++r) {
      M(r, r) = total.m;
      for (unsigned k = 0; k < 3; ++k) {
        M(r, k + 3) = -hx[r][k];
        M(r + 3, k) = hx[r][k];
        M(r + 3, k + 3) = total.I[std::min(r, k)][std::max(r, k)];  // one expression for both halves: M exactly symmetric
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    // The force and moment (about F_i's origin) that a unit acceleration of joint i needs.
    auto [f, nm] = unit_momentum(chain[i], cb.c[i]);
    auto ui = static_cast<unsigned>(i) + off;
    M(ui, ui) = chain[i].revolute ? nm[2] : f[2];
    // Seen from each ancestor j in turn: through the step of the link below it on the path.
    std::size_t below = i;
    for (; chain[below].parent >= 0;) {
      const Frame& Xb = X[below];
      f = mul(Xb.R, f);
      nm = add(mul(Xb.R, nm), cross(Xb.p, f));
      const auto j = static_cast<std::size_t>(chain[below].parent);
      auto uj = static_cast<unsigned>(j) + off;
      M(uj, ui) = chain[j].revolute ? nm[2] : f[2];
      M(ui, uj) = M(uj, ui);
      below = j;
    }
    if (base) {  // and from the base: the whole wrench
      const Frame& Xb = X[below];
      f = mul(Xb.R, f);
      nm = add(mul(Xb.R, nm), cross(Xb.p, f));
      for (unsigned r = 0; r < 3; ++r) {
        M(r, ui) = M(ui, r) = f[r];
        M(r + 3, ui) = M(ui, r + 3) = nm[r];
      }
    }
  }
  return M;
}

}  // namespace

GiNaC::matrix crba(const std::vector<ChainLink>& chain) { return crba_with(chain, nullptr); }
GiNaC::matrix crba(const std::vector<ChainLink>& chain, const Body& base) { return crba_with(chain, &base); }

}  // namespace gendyn::sym
