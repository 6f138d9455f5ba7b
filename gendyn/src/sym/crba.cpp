#include "gendyn/sym/crba.hpp"

#include "gendyn/sym/spatial.hpp"

#include <stdexcept>

namespace gendyn::sym {

GiNaC::matrix crba(const std::vector<ChainLink>& chain) {
  const std::size_t n = chain.size();
  std::vector<Frame> X(n);
  std::vector<Body> c(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (chain[i].parent >= static_cast<int>(i)) throw std::logic_error("crba: a link before its parent");
    X[i] = step_of(chain[i]);
    c[i] = body_of(chain[i]);
  }
  for (std::size_t k = n; k-- > 0;)  // fold body k into its parent
    if (chain[k].parent >= 0) accumulate(c[static_cast<std::size_t>(chain[k].parent)], moved(c[k], X[k]));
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
    // Seen from each ancestor j in turn: through the step of the link below it on the path.
    for (std::size_t below = i; chain[below].parent >= 0;) {
      const Frame& Xb = X[below];
      f = mul(Xb.R, f);
      nm = add(mul(Xb.R, nm), cross(Xb.p, f));
      const auto j = static_cast<std::size_t>(chain[below].parent);
      auto uj = static_cast<unsigned>(j);
      M(uj, ui) = chain[j].revolute ? nm[2] : f[2];
      M(ui, uj) = M(uj, ui);
      below = j;
    }
  }
  return M;
}

}  // namespace gendyn::sym
