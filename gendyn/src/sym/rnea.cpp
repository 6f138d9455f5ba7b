#include "gendyn/sym/rnea.hpp"

#include <stdexcept>

namespace gendyn::sym {

Vec rnea(const std::vector<ChainLink>& chain, const Frame& tip, const Vec& qd, const Vec& qdd, const V3& a0, const V3& f_tip,
         const V3& n_tip, int tip_link) {
  BaseMotion base;
  base.a = a0;
  return rnea(chain, tip, qd, qdd, base, f_tip, n_tip, tip_link);
}

Vec rnea(const std::vector<ChainLink>& chain, const Frame& tip, const Vec& qd, const Vec& qdd, const BaseMotion& base, const V3& f_tip,
         const V3& n_tip, int tip_link) {
  const std::size_t n = chain.size();
  const auto tool = static_cast<std::size_t>(tip_link < 0 ? static_cast<int>(n) - 1 : tip_link);
  std::vector<V3> w(n), wd(n), a(n), f(n), nn(n);
  std::vector<Frame> X(n);  // parent's F -> F_i
  const V3 zero{0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const int parent = chain[i].parent;
    if (parent >= static_cast<int>(i)) throw std::logic_error("rnea: a link before its parent");
    const auto up = static_cast<std::size_t>(parent);
    const V3& w_prev = parent < 0 ? base.w : w[up];
    const V3& wd_prev = parent < 0 ? base.wd : wd[up];
    const V3& a_prev = parent < 0 ? base.a : a[up];
    X[i] = step_of(chain[i]);
    const Body b = body_of(chain[i]);
    const M3& R = X[i].R;
    const V3& p = X[i].p;
    V3 wr = mul_t(R, w_prev);
    V3 wdr = mul_t(R, wd_prev);
    V3 acc = mul_t(R, add(add(a_prev, cross(wd_prev, p)), cross(w_prev, cross(w_prev, p))));
    if (chain[i].revolute) {
      w[i] = add(wr, V3{0, 0, qd[i]});
      wd[i] = add(add(wdr, cross(wr, V3{0, 0, qd[i]})), V3{0, 0, qdd[i]});
      a[i] = acc;
    } else {
      w[i] = wr;
      wd[i] = wdr;
      a[i] = add(add(acc, cross(scale(2, w[i]), V3{0, 0, qd[i]})), V3{0, 0, qdd[i]});
    }
    const V3& h = b.h;
    f[i] = add(add(scale(b.m, a[i]), cross(wd[i], h)), cross(w[i], cross(w[i], h)));
    nn[i] = add(add(mul(b.I, wd[i]), cross(w[i], mul(b.I, w[i]))), cross(h, a[i]));
  }
  // Inward: each link's own force plus what its children (and the tool) hand it, about F_i.
  std::vector<V3> ft(n, zero), nt(n, zero);
  {
    const V3 f_tool = mul(tip.R, f_tip);  // the tool wrench seen from the tool link's F
    ft[tool] = f_tool;
    nt[tool] = add(mul(tip.R, n_tip), cross(tip.p, f_tool));
  }
  // The floating base's own force and moment, and what the links on it hand it.
  V3 fb = zero, nb = zero;
  if (base.body) {
    const Body& b = *base.body;
    fb = add(add(scale(b.m, base.a), cross(base.wd, b.h)), cross(base.w, cross(base.w, b.h)));
    nb = add(add(mul(b.I, base.wd), cross(base.w, mul(b.I, base.w))), cross(b.h, base.a));
  }
  Vec tau(n);
  for (std::size_t k = n; k-- > 0;) {
    ft[k] = add(f[k], ft[k]);
    nt[k] = add(nn[k], nt[k]);
    tau[k] = chain[k].revolute ? nt[k][2] : ft[k][2];
    if (chain[k].parent >= 0) {
      const auto up = static_cast<std::size_t>(chain[k].parent);
      const Frame& Xk = X[k];
      const V3 fp = mul(Xk.R, ft[k]);
      ft[up] = add(ft[up], fp);
      nt[up] = add(nt[up], add(mul(Xk.R, nt[k]), cross(Xk.p, fp)));
    } else if (base.body) {
      const Frame& Xk = X[k];
      const V3 fp = mul(Xk.R, ft[k]);
      fb = add(fb, fp);
      nb = add(nb, add(mul(Xk.R, nt[k]), cross(Xk.p, fp)));
    }
  }
  if (base.body) tau.insert(tau.begin(), {fb[0], fb[1], fb[2], nb[0], nb[1], nb[2]});
  return tau;
}

}  // namespace gendyn::sym
