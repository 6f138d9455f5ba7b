#pragma once
// Small fixed-size GiNaC algebra for the derivation: 3-vectors, 3x3 matrices, rigid frames
// (rotation and translation) and a rigid body's inertial parameters about a frame origin. The
// algorithms write their recursions with these instead of GiNaC::matrix because the entries are
// kept unexpanded: each product is built once, term by term, so shared subtrees stay shared and
// exact zeros (from right-angle twists, zero offsets) vanish as soon as they are multiplied.

#include <ginac/ginac.h>

#include <array>

#include "gendyn/sym/derive.hpp"

namespace gendyn::sym {

using V3 = std::array<GiNaC::ex, 3>;
using M3 = std::array<V3, 3>;

struct Frame {  // rigid transform: rotation and translation
  M3 R;
  V3 p;
};

inline M3 identity3() { return {V3{1, 0, 0}, V3{0, 1, 0}, V3{0, 0, 1}}; }
inline Frame identity_frame() { return {identity3(), V3{0, 0, 0}}; }

inline M3 mul(const M3& a, const M3& b) {
  M3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return r;
}
inline V3 mul(const M3& a, const V3& v) {
  V3 r;
  for (int i = 0; i < 3; ++i) r[i] = a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2];
  return r;
}
inline V3 mul_t(const M3& a, const V3& v) {  // aᵀ v
  V3 r;
  for (int i = 0; i < 3; ++i) r[i] = a[0][i] * v[0] + a[1][i] * v[1] + a[2][i] * v[2];
  return r;
}
inline M3 transpose(const M3& a) {
  M3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[j][i];
  return r;
}
inline V3 add(const V3& a, const V3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline V3 scale(const GiNaC::ex& s, const V3& a) { return {s * a[0], s * a[1], s * a[2]}; }
inline V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Frame compose(const Frame& a, const Frame& b) { return {mul(a.R, b.R), add(a.p, mul(a.R, b.p))}; }
// The inverse transform: (Rᵀ, −Rᵀ p).
inline Frame inverse(const Frame& a) {
  const V3 p = mul_t(a.R, a.p);
  return {transpose(a.R), V3{-p[0], -p[1], -p[2]}};
}

inline M3 rot_x(const GiNaC::ex& c, const GiNaC::ex& s) { return {V3{1, 0, 0}, V3{0, c, -s}, V3{0, s, c}}; }
inline M3 rot_y(const GiNaC::ex& c, const GiNaC::ex& s) { return {V3{c, 0, s}, V3{0, 1, 0}, V3{-s, 0, c}}; }
inline M3 rot_z(const GiNaC::ex& c, const GiNaC::ex& s) { return {V3{c, -s, 0}, V3{s, c, 0}, V3{0, 0, 1}}; }
inline Frame rot_frame(const M3& R) { return {R, V3{0, 0, 0}}; }
inline Frame trans(const V3& p) { return {identity3(), p}; }

// A frame as a 4x4 homogeneous transform, and back (the bottom row is not read).
inline GiNaC::matrix to_matrix(const Frame& f) {
  GiNaC::matrix t(4, 4);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t(static_cast<unsigned>(r), static_cast<unsigned>(c)) = f.R[r][c];
    t(static_cast<unsigned>(r), 3) = f.p[r];
  }
  t(3, 3) = 1;
  return t;
}
inline Frame frame_of(const GiNaC::matrix& t) {
  Frame f;
  for (unsigned r = 0; r < 3; ++r) {
    for (unsigned c = 0; c < 3; ++c) f.R[r][c] = t(r, c);
    f.p[r] = t(r, 3);
  }
  return f;
}

// Parallel-axis theorem: I ± m (cᵀc E − c cᵀ).
inline M3 shift(const M3& I, const GiNaC::ex& m, const V3& c, int sign) {
  M3 r = I;
  GiNaC::ex cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      GiNaC::ex term = (a == b ? cc : GiNaC::ex(0)) - c[static_cast<std::size_t>(a)] * c[static_cast<std::size_t>(b)];
      r[a][b] = r[a][b] + sign * m * term;
    }
  return r;
}

// A body's inertial parameters about a frame's origin, in that frame's axes.
struct Body {
  GiNaC::ex m;
  V3 h;  // first moment m·c
  M3 I;  // about the origin
};

// The same body seen from a frame X in which its frame has rotation R and origin p:
// h' = R h + m p,  I' = R I Rᵀ + m(pᵀp E − p pᵀ) + 2(pᵀh_R)E − p h_Rᵀ − h_R pᵀ  with h_R = R h.
inline Body moved(const Body& b, const Frame& X) {
  const V3& p = X.p;
  V3 hr = mul(X.R, b.h);
  M3 I = shift(mul(mul(X.R, b.I), transpose(X.R)), b.m, p, +1);
  GiNaC::ex ph = p[0] * hr[0] + p[1] * hr[1] + p[2] * hr[2];
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c)
      I[a][c] = I[a][c] + (a == c ? 2 * ph : GiNaC::ex(0)) - p[static_cast<std::size_t>(a)] * hr[static_cast<std::size_t>(c)] -
                hr[static_cast<std::size_t>(a)] * p[static_cast<std::size_t>(c)];
  return {b.m, add(hr, scale(b.m, p)), I};
}

// Adds body b (already in the same frame) onto body into: masses, first moments and inertias.
inline void accumulate(Body& into, const Body& b) {
  into.m = into.m + b.m;
  into.h = add(into.h, b.h);
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c) into.I[a][c] = into.I[a][c] + b.I[a][c];
}

// A chain link's step F_{i-1} -> F_i and its body, as the recursions read them.
inline Frame step_of(const ChainLink& c) {
  Frame f;
  for (unsigned r = 0; r < 3; ++r) {
    for (unsigned k = 0; k < 3; ++k) f.R[r][k] = c.R(r, k);
    f.p[r] = c.p(r, 0);
  }
  return f;
}
inline Body body_of(const ChainLink& c) {
  Body b{c.mass, {}, {}};
  for (unsigned r = 0; r < 3; ++r) {
    b.h[r] = c.h(r, 0);
    for (unsigned k = 0; k < 3; ++k) b.I[r][k] = c.I(r, k);
  }
  return b;
}

}  // namespace gendyn::sym
