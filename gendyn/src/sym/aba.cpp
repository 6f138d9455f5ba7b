#include "gendyn/sym/aba.hpp"

#include <array>
#include <stdexcept>

#include "gendyn/ir/linear_solve.hpp"
#include "gendyn/sym/lower.hpp"

namespace gendyn::sym {
namespace {

using ir::NodeId;
using Vec6 = std::array<NodeId, 6>;
using Mat6 = std::array<Vec6, 6>;
using Vec3 = std::array<NodeId, 3>;

// Small linear algebra on nodes that skips structural zeros as it builds, so that a 6×6 product
// with a sparse transform does not first create dozens of products with 0.
class Alg {
 public:
  explicit Alg(ir::Graph& g) : g_(g), zero_(g.constant(0)) {}
  NodeId zero() const { return zero_; }
  bool is0(NodeId a) const { return g_.is_const(a, 0); }
  NodeId mul(NodeId a, NodeId b) {
    if (is0(a) || is0(b)) return zero_;
    if (g_.is_const(a, 1)) return b;
    if (g_.is_const(b, 1)) return a;
    return g_.mul({a, b});
  }
  NodeId sum(std::vector<NodeId> t) {
    std::erase_if(t, [&](NodeId x) { return is0(x); });
    return t.empty() ? zero_ : g_.add(t);
  }
  NodeId neg(NodeId a) { return is0(a) ? zero_ : g_.neg(a); }
  NodeId sub(NodeId a, NodeId b) { return sum({a, neg(b)}); }
  Vec3 cross(const Vec3& a, const Vec3& b) {
    return {sub(mul(a[1], b[2]), mul(a[2], b[1])), sub(mul(a[2], b[0]), mul(a[0], b[2])), sub(mul(a[0], b[1]), mul(a[1], b[0]))};
  }
  Vec6 mv(const Mat6& m, const Vec6& v) {
    Vec6 r;
    for (int i = 0; i < 6; ++i) {
      std::vector<NodeId> t;
      for (int k = 0; k < 6; ++k) t.push_back(mul(m[i][k], v[k]));
      r[i] = sum(t);
    }
    return r;
  }
  Vec6 mtv(const Mat6& m, const Vec6& v) {  // mᵀ v
    Vec6 r;
    for (int i = 0; i < 6; ++i) {
      std::vector<NodeId> t;
      for (int k = 0; k < 6; ++k) t.push_back(mul(m[k][i], v[k]));
      r[i] = sum(t);
    }
    return r;
  }
  Mat6 mm(const Mat6& a, const Mat6& b) {
    Mat6 r;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        std::vector<NodeId> t;
        for (int k = 0; k < 6; ++k) t.push_back(mul(a[i][k], b[k][j]));
        r[i][j] = sum(t);
      }
    return r;
  }
  Mat6 tm(const Mat6& a, const Mat6& b) {  // aᵀ b
    Mat6 r;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        std::vector<NodeId> t;
        for (int k = 0; k < 6; ++k) t.push_back(mul(a[k][i], b[k][j]));
        r[i][j] = sum(t);
      }
    return r;
  }
  Vec6 add(const Vec6& a, const Vec6& b) {
    Vec6 r;
    for (int i = 0; i < 6; ++i) r[i] = sum({a[i], b[i]});
    return r;
  }
  // Motion cross product v ×ₘ m and force cross product v ×* f, (ω; v) ordering.
  Vec6 crm(const Vec6& v, const Vec6& m) {
    Vec3 w{v[0], v[1], v[2]}, vl{v[3], v[4], v[5]}, mw{m[0], m[1], m[2]}, ml{m[3], m[4], m[5]};
    Vec3 a = cross(w, mw), b1 = cross(w, ml), b2 = cross(vl, mw);
    return {a[0], a[1], a[2], sum({b1[0], b2[0]}), sum({b1[1], b2[1]}), sum({b1[2], b2[2]})};
  }
  Vec6 crf(const Vec6& v, const Vec6& f) {
    Vec3 w{v[0], v[1], v[2]}, vl{v[3], v[4], v[5]}, n{f[0], f[1], f[2]}, fl{f[3], f[4], f[5]};
    Vec3 a1 = cross(w, n), a2 = cross(vl, fl), b = cross(w, fl);
    return {sum({a1[0], a2[0]}), sum({a1[1], a2[1]}), sum({a1[2], a2[2]}), b[0], b[1], b[2]};
  }

 private:
  ir::Graph& g_;
  NodeId zero_;
};

}  // namespace

std::vector<ir::NodeId> articulated_body(const Derivation& d, ir::Graph& g, const std::vector<ir::NodeId>& applied) {
  const std::size_t n = d.chain.size(), bv = d.floating ? 6 : 0;
  for (std::size_t i = 0; i < n; ++i)
    if (d.chain[i].parent >= static_cast<int>(i)) throw std::logic_error("articulated_body: a link listed before its parent");
  Alg A(g);
  auto L = [&](const GiNaC::ex& e) { return lower_expr(d, e, g); };
  auto zero6 = [&] {
    Vec6 z;
    z.fill(A.zero());
    return z;
  };
  // Rigid-body inertia about the frame's origin: [[I, h×], [−h×, m E]].
  auto inertia = [&](const ChainLink& cl) {
    Mat6 I;
    for (auto& row : I) row.fill(A.zero());
    NodeId h0 = L(cl.h(0, 0)), h1 = L(cl.h(1, 0)), h2 = L(cl.h(2, 0)), m = L(cl.mass);
    std::array<std::array<NodeId, 3>, 3> hx = {{{A.zero(), A.neg(h2), h1}, {h2, A.zero(), A.neg(h0)}, {A.neg(h1), h0, A.zero()}}};
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) {
        I[r][k] = L(cl.I(static_cast<unsigned>(r), static_cast<unsigned>(k)));
        I[r][k + 3] = hx[r][k];
        I[r + 3][k] = A.neg(hx[r][k]);
      }
    for (int r = 0; r < 3; ++r) I[r + 3][r + 3] = m;
    return I;
  };
  // The floating base is the root body, of six degrees of freedom: its twist (ω; v) from qd's
  // (v, ω), its bias force less the applied wrench (τ's first six rows: force, then moment).
  Vec6 v0 = zero6(), pA0 = zero6();
  Mat6 IA0{};
  if (d.floating) {
    for (std::size_t k = 0; k < 3; ++k) {
      v0[k] = L(d.qd[k + 3]);
      v0[k + 3] = L(d.qd[k]);
    }
    IA0 = inertia(d.base);
    pA0 = A.crf(v0, A.mv(IA0, v0));
    for (std::size_t k = 0; k < 3; ++k) {
      pA0[k] = A.sub(pA0[k], applied[k + 3]);
      pA0[k + 3] = A.sub(pA0[k + 3], applied[k]);
    }
  }
  std::vector<Mat6> X(n), IA(n);
  std::vector<Vec6> v(n), c(n), pA(n), U(n);
  std::vector<NodeId> Dinv(n), u(n), qd(n);
  std::vector<int> axis(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ChainLink& cl = d.chain[i];
    const int parent = cl.parent;
    qd[i] = L(d.qd[i + bv]);
    axis[i] = cl.revolute ? 2 : 5;
    // X_i: motion vectors F_parent → F_i = [[Rᵀ, 0], [−Rᵀ p×, Rᵀ]].
    Mat6 x;
    for (auto& row : x) row.fill(A.zero());
    std::array<std::array<NodeId, 3>, 3> Rt, px;
    for (unsigned r = 0; r < 3; ++r)
      for (unsigned k = 0; k < 3; ++k) Rt[r][k] = L(cl.R(k, r));
    NodeId p0 = L(cl.p(0, 0)), p1 = L(cl.p(1, 0)), p2 = L(cl.p(2, 0));
    px = {{{A.zero(), A.neg(p2), p1}, {p2, A.zero(), A.neg(p0)}, {A.neg(p1), p0, A.zero()}}};
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) {
        x[r][k] = Rt[r][k];
        x[r + 3][k + 3] = Rt[r][k];
        std::vector<NodeId> t;
        for (int j = 0; j < 3; ++j) t.push_back(A.mul(Rt[r][j], px[j][k]));
        x[r + 3][k] = A.neg(A.sum(t));
      }
    X[i] = x;
    const Mat6 I = inertia(cl);
    IA[i] = I;
    // Velocity, velocity-product acceleration and bias force.
    Vec6 s = zero6();
    s[static_cast<std::size_t>(axis[i])] = qd[i];
    const Vec6& vp = parent >= 0 ? v[static_cast<std::size_t>(parent)] : v0;
    v[i] = A.add(A.mv(X[i], vp), s);
    c[i] = A.crm(v[i], s);
    pA[i] = A.crf(v[i], A.mv(I, v[i]));
  }
  // Leaves first: each articulated body handed to its parent (a tree's branches meet there).
  for (std::size_t i = n; i-- > 0;) {
    const int ax = axis[i], parent = d.chain[i].parent;
    for (int r = 0; r < 6; ++r) U[i][static_cast<std::size_t>(r)] = IA[i][r][ax];
    NodeId D = A.sum({U[i][static_cast<std::size_t>(ax)], L(d.chain[i].rotor)});
    Dinv[i] = g.div(g.constant(1), D);
    u[i] = A.sub(applied[i + bv], pA[i][static_cast<std::size_t>(ax)]);
    if (parent < 0 && !d.floating) continue;  // the fixed base takes it
    Mat6 Ia = IA[i];
    for (int r = 0; r < 6; ++r)
      for (int k = 0; k < 6; ++k)
        Ia[r][k] = A.sub(Ia[r][k], A.mul(A.mul(U[i][static_cast<std::size_t>(r)], U[i][static_cast<std::size_t>(k)]), Dinv[i]));
    Vec6 pa = A.add(pA[i], A.mv(Ia, c[i]));
    const NodeId uD = A.mul(u[i], Dinv[i]);
    for (int r = 0; r < 6; ++r) pa[static_cast<std::size_t>(r)] = A.sum({pa[static_cast<std::size_t>(r)], A.mul(U[i][static_cast<std::size_t>(r)], uD)});
    const Mat6 up = A.tm(X[i], A.mm(Ia, X[i]));  // Xᵀ Iᵃ X
    Mat6& IAp = parent >= 0 ? IA[static_cast<std::size_t>(parent)] : IA0;
    Vec6& pAp = parent >= 0 ? pA[static_cast<std::size_t>(parent)] : pA0;
    for (int r = 0; r < 6; ++r)
      for (int k = 0; k < 6; ++k) IAp[r][k] = A.sum({IAp[r][k], up[r][k]});
    pAp = A.add(pAp, A.mtv(X[i], pa));
  }
  // The root's acceleration less gravity's, a' = a − (0; g): the fixed base's is −(0; g); the
  // floating base's solves its articulated inertia, Iᴬ a' = −pᴬ (LDLᵀ of the 6×6).
  Vec6 a0 = zero6();
  if (d.floating) {
    std::vector<NodeId> Ia0, rhs;
    for (int r = 0; r < 6; ++r) {
      rhs.push_back(A.neg(pA0[static_cast<std::size_t>(r)]));
      for (int k = 0; k < 6; ++k) Ia0.push_back(IA0[r][k]);
    }
    const std::vector<NodeId> sol = ir::ldlt_solve(g, ir::ldlt_factor(g, Ia0, 6), rhs);
    for (std::size_t k = 0; k < 6; ++k) a0[k] = sol[k];
  } else {
    for (std::size_t k = 0; k < 3; ++k) a0[k + 3] = A.neg(L(d.gravity[k]));
  }
  std::vector<NodeId> qdd(n + bv);
  std::vector<Vec6> a(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto ax = static_cast<std::size_t>(axis[i]);
    const int parent = d.chain[i].parent;
    a[i] = A.add(A.mv(X[i], parent >= 0 ? a[static_cast<std::size_t>(parent)] : a0), c[i]);
    std::vector<NodeId> t{u[i]};
    for (std::size_t r = 0; r < 6; ++r) t.push_back(A.neg(A.mul(U[i][r], a[i][r])));
    qdd[i + bv] = A.mul(A.sum(t), Dinv[i]);
    a[i][ax] = A.sum({a[i][ax], qdd[i + bv]});
  }
  // The base's (v̇, ω̇): the body-axes twist's rate is its spatial acceleration, a' + (0; Rᵀg).
  if (d.floating)
    for (std::size_t k = 0; k < 3; ++k) {
      qdd[k] = A.sum({a0[k + 3], L(d.gravity_base[k])});
      qdd[k + 3] = a0[k];
    }
  return qdd;
}

}  // namespace gendyn::sym
