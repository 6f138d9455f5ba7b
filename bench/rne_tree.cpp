// Numeric rigid-body dynamics over a tree (see rne_tree.hpp): RNEA (Featherstone ch. 5) in each
// body's own frame, CRBA (ch. 6) and ABA (ch. 7) in the root frame. Body i's frame is its parent's ·
// (R0, p0) · motion about / along z, so the joint transform is two column blends (or one
// translation) and the local S = (e_z; 0) or (0; e_z) turns every S-product into picking a component.

#include "rne_tree.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace gendyn_bench {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using spatial::ArticulatedInertia;
using spatial::Force;
using spatial::Inertia;
using spatial::Motion;

// A rigid transform (rotation, translation): x_parent = R x_child + p.
struct Pose {
  Matrix3d R = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
};
Pose operator*(const Pose& a, const Pose& b) { return {a.R * b.R, a.p + a.R * b.p}; }

// cos and sin of an angle, exact at a right angle within the model's snap tolerance (as the
// generator takes them).
std::pair<double, double> cos_sin(double a, double tol) {
  const gendyn::model::RightAngle r = gendyn::model::nearest_right_angle(a);
  if (tol > 0 && r.distance <= tol) return {r.cos, r.sin};
  return {std::cos(a), std::sin(a)};
}
Matrix3d rot_x(double a, double tol) {
  const auto [c, s] = cos_sin(a, tol);
  Matrix3d R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}
Matrix3d rot_y(double a, double tol) {
  const auto [c, s] = cos_sin(a, tol);
  Matrix3d R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}
Matrix3d rot_z(double a, double tol) {
  const auto [c, s] = cos_sin(a, tol);
  Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

Vector3d value3(const std::array<gendyn::model::Quantity, 3>& v) { return {v[0].value, v[1].value, v[2].value}; }

// A rotation taking e_z to the unit `axis`, exact (a permutation with signs) for ±x, ±y, ±z.
Matrix3d z_to(const Vector3d& axis) {
  Eigen::Index k;
  axis.cwiseAbs().minCoeff(&k);  // the coordinate axis least aligned with it
  const Vector3d u = Vector3d::Unit(k);
  Matrix3d A;
  A.col(2) = axis;
  A.col(0) = (u - u.dot(axis) * axis).normalized();
  A.col(1) = axis.cross(A.col(0));
  return A;
}

// Link inertial data (frame L of the model) about the origin of frame F, where L = F · K; and by
// its centre of mass (in F) and its rotational inertia about it (F axes).
struct Body {
  Inertia inertia;
  Vector3d com;
  Matrix3d I_com;
};
Body body_of(const gendyn::model::Link& l, const Pose& K) {
  Body b;
  const double m = l.mass.value;
  const Vector3d c = value3(l.com);
  const auto& t = l.inertia;
  Matrix3d I;
  I << t.xx.value, t.xy.value, t.xz.value, t.xy.value, t.yy.value, t.yz.value, t.xz.value, t.yz.value, t.zz.value;
  if (!l.inertia_about_com) I -= m * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
  b.com = K.R * c + K.p;
  b.I_com = K.R * I * K.R.transpose();
  b.inertia.m = m;
  b.inertia.h = m * b.com;
  b.inertia.I = b.I_com + m * (b.com.squaredNorm() * Matrix3d::Identity() - b.com * b.com.transpose());
  return b;
}

// ---- spatial algebra --------------------------------------------------------------------------
// Small enough to inline everywhere. At -O2 GCC keeps Eigen's 3x3 product loops and some of these
// helpers out of line (a call per product), which no numeric library built for speed pays; so the
// products are written as column blends and dot products, and the helpers forced inline.
#define GENDYN_BENCH_INLINE [[gnu::always_inline]] inline

// R x and a × b entry by entry, Rᵀ x by Eigen's (vectorised) column dot products: of the forms
// tried, the fastest at -O2 (Rᵀ x entry by entry made the RNEA 1.8 times slower).
GENDYN_BENCH_INLINE Vector3d mul(const Matrix3d& R, const Vector3d& x) {
  return {R(0, 0) * x.x() + R(0, 1) * x.y() + R(0, 2) * x.z(), R(1, 0) * x.x() + R(1, 1) * x.y() + R(1, 2) * x.z(),
          R(2, 0) * x.x() + R(2, 1) * x.y() + R(2, 2) * x.z()};
}
GENDYN_BENCH_INLINE Vector3d mul_t(const Matrix3d& R, const Vector3d& x) {
  return {R.col(0).dot(x), R.col(1).dot(x), R.col(2).dot(x)};
}
GENDYN_BENCH_INLINE Vector3d cross(const Vector3d& a, const Vector3d& b) {
  return {a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(), a.x() * b.y() - a.y() * b.x()};
}
// A B and R S Rᵀ.
GENDYN_BENCH_INLINE Matrix3d mul(const Matrix3d& A, const Matrix3d& B) {
  Matrix3d C;
  C.col(0) = mul(A, Vector3d(B.col(0)));
  C.col(1) = mul(A, Vector3d(B.col(1)));
  C.col(2) = mul(A, Vector3d(B.col(2)));
  return C;
}
GENDYN_BENCH_INLINE Matrix3d congruence(const Matrix3d& R, const Matrix3d& S) {
  const Matrix3d T = mul(R, S);
  Matrix3d C;
  C.col(0) = mul(T, Vector3d(R.row(0).transpose()));
  C.col(1) = mul(T, Vector3d(R.row(1).transpose()));
  C.col(2) = mul(T, Vector3d(R.row(2).transpose()));
  return C;
}
// A -= a bᵀ.
GENDYN_BENCH_INLINE void sub_outer(Matrix3d& A, const Vector3d& a, const Vector3d& b) {
  A.col(0) -= a * b.x();
  A.col(1) -= a * b.y();
  A.col(2) -= a * b.z();
}

// e_z × x and x × e_z.
GENDYN_BENCH_INLINE Vector3d z_cross(const Vector3d& x) { return {-x.y(), x.x(), 0.0}; }
GENDYN_BENCH_INLINE Vector3d cross_z(const Vector3d& x) { return {x.y(), -x.x(), 0.0}; }

// A parent-frame motion in the child's frame (child axes -> parent axes R, child origin p).
GENDYN_BENCH_INLINE Motion to_child(const Matrix3d& R, const Vector3d& p, const Motion& m) {
  return {mul_t(R, m.w), mul_t(R, Vector3d(m.v + cross(m.w, p)))};
}
// A child-frame force in the parent's frame, accumulated into `out`.
GENDYN_BENCH_INLINE void add_to_parent(const Matrix3d& R, const Vector3d& p, const Force& f, Force& out) {
  const Vector3d fp = mul(R, f.f);
  out.f += fp;
  out.n += mul(R, f.n) + cross(p, fp);
}
// I m.
GENDYN_BENCH_INLINE Force times(const Inertia& I, const Motion& m) {
  return {mul(I.I, m.w) + cross(I.h, m.v), I.m * m.v + cross(m.w, I.h)};
}
GENDYN_BENCH_INLINE Force times(const ArticulatedInertia& I, const Motion& m) {
  return {mul(I.A, m.w) + mul(I.B, m.v), mul_t(I.B, m.w) + mul(I.C, m.v)};
}
// v × m and v ×* f.
GENDYN_BENCH_INLINE Motion cross_motion(const Motion& v, const Motion& m) {
  return {cross(v.w, m.w), cross(v.w, m.v) + cross(v.v, m.w)};
}
GENDYN_BENCH_INLINE Force cross_force(const Motion& v, const Force& f) {
  return {cross(v.w, f.n) + cross(v.v, f.f), cross(v.w, f.f)};
}
// The power of f along m.
GENDYN_BENCH_INLINE double dot(const Motion& m, const Force& f) { return m.w.dot(f.n) + m.v.dot(f.f); }
// I a + v ×* I v.
GENDYN_BENCH_INLINE Force body_force(const Inertia& I, const Motion& a, const Motion& v) {
  Force f = times(I, a);
  const Force b = cross_force(v, times(I, v));
  f.n += b.n;
  f.f += b.f;
  return f;
}
GENDYN_BENCH_INLINE void add(const Inertia& c, Inertia& out) {
  out.m += c.m;
  out.h += c.h;
  out.I += c.I;
}
GENDYN_BENCH_INLINE void add(const Force& f, Force& out) {
  out.n += f.n;
  out.f += f.f;
}
GENDYN_BENCH_INLINE Matrix3d skew(const Vector3d& v) {
  Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}
GENDYN_BENCH_INLINE ArticulatedInertia articulated(const Inertia& I) {
  return {I.I, skew(I.h), I.m * Matrix3d::Identity()};
}

#undef GENDYN_BENCH_INLINE

}  // namespace

NumericTree::NumericTree(const gendyn::model::RobotModel& model)
    : floating_(model.floating()), n_(model.dof()), gravity_(value3(model.gravity)) {
  using gendyn::model::Convention;
  using gendyn::model::JointGeometry;
  using gendyn::model::JointType;
  if (model.coupled())
    throw std::invalid_argument("NumericTree: model " + model.name + " has coupled joints (mimic or transmission)");
  if (model.links.size() != model.joints.size())
    throw std::invalid_argument("NumericTree: model " + model.name + " has links and joints in different numbers");
  joint_q_ = floating_ ? 7 : 0;
  joint_v_ = floating_ ? 6 : 0;
  nq_ = joint_q_ + n_;
  nv_ = joint_v_ + n_;
  const double tol = model.snap_tolerance;
  const auto n = static_cast<std::size_t>(n_);
  joints_.resize(n);
  work_.resize(n);
  // K[i]: model link frame i in body frame i (L_i = F_i · K_i).
  std::vector<Pose> K(n);
  for (std::size_t i = 0; i < n; ++i) {
    const gendyn::model::Joint& mj = model.joints[i];
    Joint& j = joints_[i];
    j.parent = model.parent(i);
    if (j.parent >= static_cast<int>(i))
      throw std::invalid_argument("NumericTree: joint " + mj.name + " is listed before its parent");
    j.prismatic = mj.type == JointType::kPrismatic;
    j.offset = mj.dh.offset.value;
    // L_i = L_parent · before · motion(axis) · after.
    Pose before, after;
    Vector3d axis = Vector3d::UnitZ();
    if (mj.geometry == JointGeometry::kOrigin) {
      axis = Vector3d(mj.origin.axis[0], mj.origin.axis[1], mj.origin.axis[2]);
      if (!(axis.norm() > 0)) throw std::invalid_argument("NumericTree: joint " + mj.name + " has a zero axis");
      axis.normalize();
      if (mj.origin.has_rotation) {
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
            before.R(r, c) = mj.origin.rotation[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
      } else {
        const Vector3d rpy = value3(mj.origin.rpy);
        before.R = rot_z(rpy.z(), tol) * rot_y(rpy.y(), tol) * rot_x(rpy.x(), tol);
      }
      before.p = value3(mj.origin.xyz);
    } else {
      // DH: A = Rz(θ) Tz(d) Tx(a) Rx(α); MDH: A = Rx(α) Tx(a) Rz(θ) Tz(d); the joint variable
      // replaces θ or d, and the other z factor is fixed.
      Pose fixed_z;
      if (j.prismatic)
        fixed_z.R = rot_z(mj.dh.theta.value, tol);
      else
        fixed_z.p = Vector3d(0, 0, mj.dh.d.value);
      const Pose x{rot_x(mj.dh.alpha.value, tol), Vector3d(mj.dh.a.value, 0, 0)};  // Tx(a) Rx(α) = Rx(α) Tx(a)
      if (model.convention == Convention::kDh) {
        before = fixed_z;
        after = x;
      } else {
        before = x * fixed_z;
      }
    }
    // motion(axis) = A motion_z Aᵀ: F_i = F_parent · K_parent · before · A · motion_z, L_i = F_i · Aᵀ · after.
    const Pose A{z_to(axis), Vector3d::Zero()};
    const Pose At{A.R.transpose(), Vector3d::Zero()};
    const Pose Kp = j.parent < 0 ? Pose{} : K[static_cast<std::size_t>(j.parent)];
    const Pose fixed = Kp * before * A;
    j.R0 = fixed.R;
    j.p0 = fixed.p;
    K[i] = At * after;
    const Body body = body_of(model.links[i], K[i]);
    j.body = body.inertia;
    j.com = body.com;
    j.I_com = body.I_com;

    j.drive = JointDrive::of(mj);
  }
  if (floating_) base_ = body_of(model.base_link, Pose{}).inertia;
  base_R_.setIdentity();
  base_vel_ = {Vector3d::Zero(), Vector3d::Zero()};
  base_acc_ = base_vel_;
  base_force_ = {Vector3d::Zero(), Vector3d::Zero()};
}

void NumericTree::kinematics(const double* q) noexcept {
  for (int i = 0; i < n_; ++i) {
    const Joint& j = joints_[static_cast<std::size_t>(i)];
    Work& w = work_[static_cast<std::size_t>(i)];
    const double x = q[joint_q_ + i] + j.offset;
    if (j.prismatic) {
      w.R = j.R0;
      w.p = j.p0 + x * j.R0.col(2);
    } else {
      // R0 Rz(x), column by column.
      const double c = std::cos(x), s = std::sin(x);
      w.R.col(0) = c * j.R0.col(0) + s * j.R0.col(1);
      w.R.col(1) = c * j.R0.col(1) - s * j.R0.col(0);
      w.R.col(2) = j.R0.col(2);
      w.p = j.p0;
    }
  }
  if (floating_) base_R_ = Eigen::Quaterniond(q[6], q[3], q[4], q[5]).toRotationMatrix();
}

template <bool kAcc>
void NumericTree::rnea(const double* q, const double* qd, const double* qdd, double* tau) noexcept {
  kinematics(q);
  // The base: gravity as an upward acceleration of the whole tree (base axes).
  if (floating_) {
    base_vel_ = {Vector3d(qd[3], qd[4], qd[5]), Vector3d(qd[0], qd[1], qd[2])};
    if constexpr (kAcc)
      base_acc_ = {Vector3d(qdd[3], qdd[4], qdd[5]), Vector3d(qdd[0], qdd[1], qdd[2])};
    else
      base_acc_ = {Vector3d::Zero(), Vector3d::Zero()};
    base_acc_.v -= mul_t(base_R_, gravity_);
    base_force_ = body_force(base_, base_acc_, base_vel_);
  } else {
    base_vel_ = {Vector3d::Zero(), Vector3d::Zero()};
    base_acc_ = {Vector3d::Zero(), -gravity_};
  }
  for (int i = 0; i < n_; ++i) {
    const Joint& j = joints_[static_cast<std::size_t>(i)];
    Work& w = work_[static_cast<std::size_t>(i)];
    const Motion& vp = j.parent < 0 ? base_vel_ : work_[static_cast<std::size_t>(j.parent)].v;
    const Motion& ap = j.parent < 0 ? base_acc_ : work_[static_cast<std::size_t>(j.parent)].a;
    const double v = qd[joint_v_ + i];
    w.v = to_child(w.R, w.p, vp);
    w.a = to_child(w.R, w.p, ap);
    // a = X a_parent + S qdd + v × S qd.
    if (j.prismatic) {
      w.a.v += v * cross_z(w.v.w);
      w.v.v.z() += v;
      if constexpr (kAcc) w.a.v.z() += qdd[joint_v_ + i];
    } else {
      w.a.w += v * cross_z(w.v.w);
      w.a.v += v * cross_z(w.v.v);
      w.v.w.z() += v;
      if constexpr (kAcc) w.a.w.z() += qdd[joint_v_ + i];
    }
    w.f = body_force(j.body, w.a, w.v);
  }
  for (int i = n_ - 1; i >= 0; --i) {
    const Joint& j = joints_[static_cast<std::size_t>(i)];
    const Work& w = work_[static_cast<std::size_t>(i)];
    const int k = joint_v_ + i;
    double t = j.prismatic ? w.f.f.z() : w.f.n.z();
    t += j.drive.friction_at(qd[k]);
    if constexpr (kAcc) t += j.drive.rotor * qdd[k];
    tau[k] = t;
    if (j.parent >= 0)
      add_to_parent(w.R, w.p, w.f, work_[static_cast<std::size_t>(j.parent)].f);
    else if (floating_)
      add_to_parent(w.R, w.p, w.f, base_force_);
  }
  if (floating_) {
    for (int r = 0; r < 3; ++r) {
      tau[r] = base_force_.f[r];
      tau[3 + r] = base_force_.n[r];
    }
  }
}

void NumericTree::inverse_dynamics(const double* q, const double* qd, const double* qdd, double* tau) noexcept {
  rnea<true>(q, qd, qdd, tau);
}

void NumericTree::bias(const double* q, const double* qd, double* b) noexcept { rnea<false>(q, qd, nullptr, b); }

template <bool kInertia>
void NumericTree::root_kinematics() noexcept {
  for (int i = 0; i < n_; ++i) {
    const Joint& j = joints_[static_cast<std::size_t>(i)];
    Work& w = work_[static_cast<std::size_t>(i)];
    if (j.parent < 0) {
      w.R_root = w.R;
      w.p_root = w.p;
    } else {
      const Work& wp = work_[static_cast<std::size_t>(j.parent)];
      w.R_root = mul(wp.R_root, w.R);
      w.p_root = wp.p_root + mul(wp.R_root, w.p);
    }
    const Vector3d z = w.R_root.col(2);
    if (j.prismatic)
      w.S = {Vector3d::Zero(), z};
    else
      w.S = {z, cross(w.p_root, z)};
    if constexpr (kInertia) {
      const Vector3d c = mul(w.R_root, j.com) + w.p_root;
      w.I.m = j.body.m;
      w.I.h = j.body.m * c;
      w.I.I = congruence(w.R_root, j.I_com);
      sub_outer(w.I.I, w.I.h, c);
      w.I.I.diagonal().array() += w.I.h.dot(c);
    }
  }
}

void NumericTree::mass_matrix(const double* q, double* M) noexcept {
  kinematics(q);
  root_kinematics<true>();
  const int nv = nv_;
  std::fill(M, M + nv * nv, 0.0);
  if (floating_) base_Ic_ = base_;
  // Leaves first: when body i is reached its composite inertia is complete (every child has a
  // later index). M(i, j) = S_j · Ic_i S_i for i itself and each ancestor j, all in the root frame.
  for (int i = n_ - 1; i >= 0; --i) {
    const Joint& ji = joints_[static_cast<std::size_t>(i)];
    const Work& wi = work_[static_cast<std::size_t>(i)];
    const Force F = times(wi.I, wi.S);
    const int ci = joint_v_ + i;
    M[ci * nv + ci] = dot(wi.S, F) + ji.drive.rotor;
    for (int j = ji.parent; j >= 0; j = joints_[static_cast<std::size_t>(j)].parent) {
      const int cj = joint_v_ + j;
      M[ci * nv + cj] = M[cj * nv + ci] = dot(work_[static_cast<std::size_t>(j)].S, F);
    }
    if (floating_) {
      // The base's columns are its twist's (v; ω) in its own frame, the root.
      for (int r = 0; r < 3; ++r) {
        M[r * nv + ci] = M[ci * nv + r] = F.f[r];
        M[(3 + r) * nv + ci] = M[ci * nv + 3 + r] = F.n[r];
      }
    }
    if (ji.parent >= 0)
      add(wi.I, work_[static_cast<std::size_t>(ji.parent)].I);
    else if (floating_)
      add(wi.I, base_Ic_);
  }
  if (floating_) {
    // The whole robot's composite inertia in (linear; angular) order: [[m 1, -[h]], [[h], I]].
    const Inertia& I = base_Ic_;
    const Matrix3d H = skew(I.h);
    for (int r = 0; r < 3; ++r) {
      M[r * nv + r] = I.m;
      for (int c = 0; c < 3; ++c) {
        M[r * nv + 3 + c] = -H(r, c);
        M[(3 + r) * nv + c] = H(r, c);
        M[(3 + r) * nv + 3 + c] = I.I(r, c);
      }
    }
  }
}

void NumericTree::forward_dynamics(const double* q, const double* qd, const double* tau, double* qdd) noexcept {
  kinematics(q);
  root_kinematics<true>();
  // Outward: velocities, velocity-product accelerations c = v × S qd, bias forces p = v ×* I v.
  if (floating_) {
    base_vel_ = {Vector3d(qd[3], qd[4], qd[5]), Vector3d(qd[0], qd[1], qd[2])};
    base_IA_ = articulated(base_);
    base_force_ = cross_force(base_vel_, times(base_, base_vel_));
  } else {
    base_vel_ = {Vector3d::Zero(), Vector3d::Zero()};
  }
  for (int i = 0; i < n_; ++i) {
    const Joint& j = joints_[static_cast<std::size_t>(i)];
    Work& w = work_[static_cast<std::size_t>(i)];
    const Motion& vp = j.parent < 0 ? base_vel_ : work_[static_cast<std::size_t>(j.parent)].v;
    const double x = qd[joint_v_ + i];
    const Motion vj{x * w.S.w, x * w.S.v};
    w.c = cross_motion(vp, vj);
    w.v = {vp.w + vj.w, vp.v + vj.v};
    w.IA = articulated(w.I);
    w.f = cross_force(w.v, times(w.I, w.v));
  }
  // Inward: articulated inertias and bias forces, summed into the parent's (one frame for all).
  for (int i = n_ - 1; i >= 0; --i) {
    const Joint& j = joints_[static_cast<std::size_t>(i)];
    Work& w = work_[static_cast<std::size_t>(i)];
    const int k = joint_v_ + i;
    w.U = times(w.IA, w.S);
    w.D = dot(w.S, w.U) + j.drive.rotor;
    w.u = tau[k] - dot(w.S, w.f);
    w.u -= j.drive.friction_at(qd[k]);
    if (j.parent < 0 && !floating_) continue;  // the fixed base takes it
    // Ia = IA - U Uᵀ / D, pa = p + Ia c + U u / D.
    const double inv_d = 1.0 / w.D;
    const Vector3d Un = inv_d * w.U.n, Uf = inv_d * w.U.f;
    sub_outer(w.IA.A, Un, w.U.n);
    sub_outer(w.IA.B, Un, w.U.f);
    sub_outer(w.IA.C, Uf, w.U.f);
    Force pa = times(w.IA, w.c);
    pa.n += w.f.n + w.u * Un;
    pa.f += w.f.f + w.u * Uf;
    ArticulatedInertia& IA = j.parent >= 0 ? work_[static_cast<std::size_t>(j.parent)].IA : base_IA_;
    IA.A += w.IA.A;
    IA.B += w.IA.B;
    IA.C += w.IA.C;
    add(pa, j.parent >= 0 ? work_[static_cast<std::size_t>(j.parent)].f : base_force_);
  }
  // The base: a fixed one accelerates at -g (gravity); a floating one solves IA a = tau_base - p
  // for its acceleration including -g (base axes, its own frame, the root).
  if (floating_) {
    Eigen::Matrix<double, 6, 6> IA;
    IA << base_IA_.A, base_IA_.B, base_IA_.B.transpose(), base_IA_.C;
    Eigen::Matrix<double, 6, 1> rhs;
    rhs << Vector3d(tau[3], tau[4], tau[5]) - base_force_.n, Vector3d(tau[0], tau[1], tau[2]) - base_force_.f;
    const Eigen::Matrix<double, 6, 1> a = Eigen::LLT<Eigen::Matrix<double, 6, 6>>(IA).solve(rhs);
    base_acc_ = {a.head<3>(), a.tail<3>()};
    const Vector3d g = mul_t(base_R_, gravity_);
    for (int r = 0; r < 3; ++r) {
      qdd[r] = base_acc_.v[r] + g[r];
      qdd[3 + r] = base_acc_.w[r];
    }
  } else {
    base_acc_ = {Vector3d::Zero(), -gravity_};
  }
  // Outward: the joint accelerations.
  for (int i = 0; i < n_; ++i) {
    const Joint& j = joints_[static_cast<std::size_t>(i)];
    Work& w = work_[static_cast<std::size_t>(i)];
    const Motion& ap = j.parent < 0 ? base_acc_ : work_[static_cast<std::size_t>(j.parent)].a;
    w.a = {ap.w + w.c.w, ap.v + w.c.v};
    const double x = (w.u - dot(w.a, w.U)) / w.D;
    qdd[joint_v_ + i] = x;
    w.a.w += x * w.S.w;
    w.a.v += x * w.S.v;
  }
}

}  // namespace gendyn_bench
