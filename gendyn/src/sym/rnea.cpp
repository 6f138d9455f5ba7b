#include "gendyn/sym/rnea.hpp"

namespace gendyn::sym {

Vec rnea(const std::vector<ChainLink>& chain, const Frame& tip, const Vec& qd, const Vec& qdd, const V3& a0, const V3& f_tip,
         const V3& n_tip) {
  const std::size_t n = chain.size();
  std::vector<V3> w(n), wd(n), a(n), f(n), nn(n);
  std::vector<Frame> X(n);  // F_{i-1} -> F_i
  V3 w_prev{0, 0, 0}, wd_prev{0, 0, 0}, a_prev = a0;
  for (std::size_t i = 0; i < n; ++i) {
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
    w_prev = w[i];
    wd_prev = wd[i];
    a_prev = a[i];
  }
  Vec tau(n);
  // The tip: the tool wrench seen from F_n.
  V3 f_next = mul(tip.R, f_tip);
  V3 n_next = add(mul(tip.R, n_tip), cross(tip.p, f_next));
  for (std::size_t k = n; k-- > 0;) {
    V3 ft = add(f[k], f_next);
    V3 nt = add(nn[k], n_next);
    tau[k] = chain[k].revolute ? nt[2] : ft[2];
    if (k > 0) {
      const Frame& Xk = X[k];
      f_next = mul(Xk.R, ft);
      n_next = add(mul(Xk.R, nt), cross(Xk.p, f_next));
    }
  }
  return tau;
}

}  // namespace gendyn::sym
