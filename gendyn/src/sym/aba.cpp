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
using Mat3 = std::array<Vec3, 3>;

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
  Vec3 mv(const Mat3& m, const Vec3& v) {
    Vec3 r;
    for (std::size_t i = 0; i < 3; ++i) r[i] = sum({mul(m[i][0], v[0]), mul(m[i][1], v[1]), mul(m[i][2], v[2])});
    return r;
  }
  Vec3 mtv(const Mat3& m, const Vec3& v) {  // mᵀ v
    Vec3 r;
    for (std::size_t i = 0; i < 3; ++i) r[i] = sum({mul(m[0][i], v[0]), mul(m[1][i], v[1]), mul(m[2][i], v[2])});
    return r;
  }
  Vec3 add(const Vec3& a, const Vec3& b) { return {sum({a[0], b[0]}), sum({a[1], b[1]}), sum({a[2], b[2]})}; }
  // R B Rᵀ (B symmetric: the upper triangle is computed and mirrored).
  Mat3 rotate(const Mat3& R, const Mat3& B, bool symmetric) {
    Mat3 BRt, r;
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t k = 0; k < 3; ++k) BRt[i][k] = sum({mul(B[i][0], R[k][0]), mul(B[i][1], R[k][1]), mul(B[i][2], R[k][2])});
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t k = symmetric ? i : 0; k < 3; ++k) {
        r[i][k] = sum({mul(R[i][0], BRt[0][k]), mul(R[i][1], BRt[1][k]), mul(R[i][2], BRt[2][k])});
        if (symmetric) r[k][i] = r[i][k];
      }
    return r;
  }
  static Mat3 transpose(const Mat3& B) {
    Mat3 r;
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t k = 0; k < 3; ++k) r[i][k] = B[k][i];
    return r;
  }
  // p× B (p×: the cross-product matrix of p).
  Mat3 cross_left(const Vec3& p, const Mat3& B) {
    Mat3 r;
    for (std::size_t k = 0; k < 3; ++k) {
      const Vec3 col = cross(p, Vec3{B[0][k], B[1][k], B[2][k]});
      for (std::size_t i = 0; i < 3; ++i) r[i][k] = col[i];
    }
    return r;
  }

 private:
  ir::Graph& g_;
  NodeId zero_;
};

// A joint's transform from its parent's frame: rotation R and origin p of F_i in F_parent. As a
// motion transform X = [[Rᵀ, 0], [−Rᵀ p×, Rᵀ]]; applied block by block (a rotation of each 3-vector
// or 3×3 block, then a shift by p) rather than as a 6×6 product, and on the articulated inertias'
// upper triangles only, as in the compact spatial arithmetic of Featherstone's RBDA (appendix A).
struct Transform {
  Mat3 R;
  Vec3 p;
};

// X m for a motion vector m = (ω; v) of F_parent: (Rᵀ ω; Rᵀ (v + ω × p)).
Vec6 motion_to_child(Alg& A, const Transform& X, const Vec6& m) {
  const Vec3 w{m[0], m[1], m[2]}, v{m[3], m[4], m[5]};
  const Vec3 a = A.mtv(X.R, w), b = A.mtv(X.R, A.add(v, A.cross(w, X.p)));
  return {a[0], a[1], a[2], b[0], b[1], b[2]};
}

// Xᵀ f for a force f = (n; f) of F_i: (R n + p × R f; R f).
Vec6 force_to_parent(Alg& A, const Transform& X, const Vec6& f) {
  const Vec3 fl = A.mv(X.R, Vec3{f[3], f[4], f[5]});
  const Vec3 n = A.add(A.mv(X.R, Vec3{f[0], f[1], f[2]}), A.cross(X.p, fl));
  return {n[0], n[1], n[2], fl[0], fl[1], fl[2]};
}

// Xᵀ I X for a symmetric 6×6 I = [[Â, B], [Bᵀ, C]] of F_i, symmetric again. Rotated first,
// J = diag(R, R) I diag(Rᵀ, Rᵀ), then shifted by T = [[1, 0], [−p×, 1]]:
// Tᵀ J T = [[Â + p×Bᵀ − B' p×, B'], [B'ᵀ, C]] with B' = B + p× C.
Mat6 inertia_to_parent(Alg& A, const Transform& X, const Mat6& I) {
  Mat3 a, b, c;
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t k = 0; k < 3; ++k) {
      a[r][k] = I[r][k];
      b[r][k] = I[r][k + 3];
      c[r][k] = I[r + 3][k + 3];
    }
  a = A.rotate(X.R, a, true);
  b = A.rotate(X.R, b, false);
  c = A.rotate(X.R, c, true);
  const Mat3 pc = A.cross_left(X.p, c);
  Mat3 b2;
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t k = 0; k < 3; ++k) b2[r][k] = A.sum({b[r][k], pc[r][k]});
  const Mat3 pbt = A.cross_left(X.p, Alg::transpose(b));  // p× Bᵀ
  // B' p× = −(p× B'ᵀ)ᵀ, so entry (r, k) of B' p× is −(p× B'ᵀ)(k, r).
  const Mat3 pb2t = A.cross_left(X.p, Alg::transpose(b2));
  Mat6 out;
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t k = 0; k < 3; ++k) {
      out[r][k + 3] = b2[r][k];
      out[k + 3][r] = b2[r][k];
      if (k < r) continue;
      out[r][k] = out[k][r] = A.sum({a[r][k], pbt[r][k], pb2t[k][r]});
      out[r + 3][k + 3] = out[k + 3][r + 3] = c[r][k];
    }
  return out;
}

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
        I[r][k] = k < r ? I[k][r] : L(cl.I(static_cast<unsigned>(r), static_cast<unsigned>(k)));
        I[r][k + 3] = hx[r][k];
        I[r + 3][k] = A.neg(hx[r][k]);
      }
    for (int r = 0; r < 3; ++r) I[r + 3][r + 3] = m;
    return I;
  };
  // The floating base is the root body, of six degrees of freedom: its twist (ω; v) from qd's
  // (v, ω), its bias force less the applied wrench (τ's first six rows: force, then moment).
  Vec6 v0 = zero6(), pA0 = zero6();
  Mat6 I0{};
  if (d.floating) {
    for (std::size_t k = 0; k < 3; ++k) {
      v0[k] = L(d.qd[k + 3]);
      v0[k + 3] = L(d.qd[k]);
    }
    I0 = inertia(d.base);
    pA0 = A.crf(v0, A.mv(I0, v0));
    for (std::size_t k = 0; k < 3; ++k) {
      pA0[k] = A.sub(pA0[k], applied[k + 3]);
      pA0[k + 3] = A.sub(pA0[k + 3], applied[k]);
    }
  }
  std::vector<Transform> X(n);
  std::vector<Mat6> IA(n);
  std::vector<Vec6> v(n), c(n), pA(n), U(n);
  std::vector<NodeId> Dinv(n), u(n), qd(n);
  std::vector<int> axis(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ChainLink& cl = d.chain[i];
    const int parent = cl.parent;
    qd[i] = L(d.qd[i + bv]);
    axis[i] = cl.revolute ? 2 : 5;
    for (unsigned r = 0; r < 3; ++r) {
      for (unsigned k = 0; k < 3; ++k) X[i].R[r][k] = L(cl.R(r, k));
      X[i].p[r] = L(cl.p(r, 0));
    }
    // Velocity, velocity-product acceleration and bias force.
    Vec6 s = zero6();
    s[static_cast<std::size_t>(axis[i])] = qd[i];
    v[i] = A.add(motion_to_child(A, X[i], parent >= 0 ? v[static_cast<std::size_t>(parent)] : v0), s);
    c[i] = A.crm(v[i], s);
    pA[i] = A.crf(v[i], A.mv(inertia(cl), v[i]));
  }
  // Leaves first: each articulated body is handed to its parent, where the branches meet; each
  // body's inertia and bias force are summed once, when all its children are in.
  std::vector<std::vector<Mat6>> inertia_in(n + 1);
  std::vector<std::vector<Vec6>> force_in(n + 1);  // [n]: the floating base's
  auto gather = [&](std::size_t i, const Mat6& own, const Vec6 own_force, Mat6& I, Vec6& p) {
    for (std::size_t r = 0; r < 6; ++r) {
      std::vector<NodeId> f{own_force[r]};
      for (const Vec6& x : force_in[i]) f.push_back(x[r]);
      p[r] = A.sum(f);
      for (std::size_t k = r; k < 6; ++k) {
        std::vector<NodeId> t{own[r][k]};
        for (const Mat6& x : inertia_in[i]) t.push_back(x[r][k]);
        I[r][k] = I[k][r] = A.sum(t);
      }
    }
  };
  for (std::size_t i = n; i-- > 0;) {
    const auto ax = static_cast<std::size_t>(axis[i]);
    const int parent = d.chain[i].parent;
    gather(i, inertia(d.chain[i]), pA[i], IA[i], pA[i]);
    for (std::size_t r = 0; r < 6; ++r) U[i][r] = IA[i][r][ax];
    const NodeId rotor = L(d.chain[i].rotor);
    NodeId D = A.sum({U[i][ax], rotor});
    Dinv[i] = g.div(g.constant(1), D);
    u[i] = A.sub(applied[i + bv], pA[i][ax]);
    if (parent < 0 && !d.floating) continue;  // the fixed base takes it
    // Iᵃ = Iᴬ − U Uᵀ / D and pᵃ = pᴬ + Iᵃ c + U u / D, handed to the parent as Xᵀ Iᵃ X and Xᵀ pᵃ.
    // Along the joint's own axis they are exact in closed form, as U's entry there is D less the
    // rotor's inertia: Iᵃ's row is U (rotor / D) (zero without a rotor, so that the transform to
    // the parent skips a row and a column; computed, it would be a difference rounding to about
    // 1e-16 of the inertia) and pᵃ's entry is τ + (rotor / D) (U·c − u), i.e. τ + (Iᵃ c)'s entry
    // − (rotor / D) u.
    const NodeId kept = A.mul(rotor, Dinv[i]);  // rotor / D
    Vec6 W;
    for (std::size_t r = 0; r < 6; ++r) W[r] = A.mul(U[i][r], Dinv[i]);
    Mat6 Ia;
    for (std::size_t r = 0; r < 6; ++r)
      for (std::size_t k = r; k < 6; ++k)
        Ia[r][k] = Ia[k][r] = r == ax   ? A.mul(U[i][k], kept)
                              : k == ax ? A.mul(U[i][r], kept)
                                        : A.sub(IA[i][r][k], A.mul(U[i][r], W[k]));
    const Vec6 Iac = A.mv(Ia, c[i]);
    Vec6 pa;
    for (std::size_t r = 0; r < 6; ++r)  // along the axis pᴬ + u is τ, and W's entry is 1 − rotor / D
      pa[r] = r == ax ? A.sum({applied[i + bv], Iac[r], A.neg(A.mul(kept, u[i]))}) : A.sum({pA[i][r], Iac[r], A.mul(W[r], u[i])});
    const std::size_t to = parent >= 0 ? static_cast<std::size_t>(parent) : n;
    inertia_in[to].push_back(inertia_to_parent(A, X[i], Ia));
    force_in[to].push_back(force_to_parent(A, X[i], pa));
  }
  // The root's acceleration less gravity's, a' = a − (0; g): the fixed base's is −(0; g); the
  // floating base's solves its articulated inertia, Iᴬ a' = −pᴬ (LDLᵀ of the 6×6).
  Vec6 a0 = zero6();
  if (d.floating) {
    Mat6 IA0;
    gather(n, I0, pA0, IA0, pA0);
    std::vector<NodeId> Ia0, rhs;
    for (std::size_t r = 0; r < 6; ++r) {
      rhs.push_back(A.neg(pA0[r]));
      for (std::size_t k = 0; k < 6; ++k) Ia0.push_back(IA0[r][k]);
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
    a[i] = A.add(motion_to_child(A, X[i], parent >= 0 ? a[static_cast<std::size_t>(parent)] : a0), c[i]);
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
