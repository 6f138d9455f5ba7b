#include "gendyn/sym/crba.hpp"

#include "gendyn/sym/spatial.hpp"

namespace gendyn::sym {

GiNaC::matrix crba(const std::vector<ChainLink>& chain) {
  const std::size_t n = chain.size();
  std::vector<Frame> X(n);
  std::vector<Body> c(n);
  for (std::size_t i = 0; i < n; ++i) {
    X[i] = step_of(chain[i]);
    c[i] = body_of(chain[i]);
  }
  for (std::size_t k = n; k-- > 1;) accumulate(c[k - 1], moved(c[k], X[k]));  // fold body k into its parent k-1
  GiNaC::matrix M(static_cast<unsigned>(n), static_cast<unsigned>(n));
  for (std::size_t i = 0; i < n; ++i) {
    // The force and moment (about F_i's origin) that a unit acceleration of joint i needs.
    V3 f, nm;
    if (chain[i].revolute) {
      f = V3{-c[i].h[1], c[i].h[0], 0};
      nm = V3{c[i].I[0][2], c[i].I[1][2], c[i].I[2][2]};
    } else {
      f = V3{0, 0, c[i].m};
      nm = V3{c[i].h[1], -c[i].h[0], 0};
    }
    auto ui = static_cast<unsigned>(i);
    M(ui, ui) = chain[i].revolute ? nm[2] : f[2];
    for (std::size_t j = i; j-- > 0;) {
      const Frame& Xj = X[j + 1];
      f = mul(Xj.R, f);
      nm = add(mul(Xj.R, nm), cross(Xj.p, f));
      auto uj = static_cast<unsigned>(j);
      M(uj, ui) = chain[j].revolute ? nm[2] : f[2];
      M(ui, uj) = M(uj, ui);
    }
  }
  return M;
}

}  // namespace gendyn::sym
