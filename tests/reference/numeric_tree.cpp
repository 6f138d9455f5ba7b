#include "reference/numeric_tree.hpp"

#include <cmath>
#include <stdexcept>

namespace gendyn_test::ref {

namespace {

using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using gendyn::model::Convention;
using gendyn::model::JointGeometry;
using gendyn::model::JointType;

constexpr double kPi = 3.14159265358979323846;

Vector3d value3(const std::array<gendyn::model::Quantity, 3>& v) { return {v[0].value, v[1].value, v[2].value}; }

Matrix3d skew(const Vector3d& v) {
  Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

Matrix4d homogeneous(const Matrix3d& r, const Vector3d& p) {
  Matrix4d t = Matrix4d::Identity();
  t.topLeftCorner<3, 3>() = r;
  t.topRightCorner<3, 1>() = p;
  return t;
}

Matrix3d rot(const Matrix4d& t) { return t.topLeftCorner<3, 3>(); }
Vector3d pos(const Matrix4d& t) { return t.topRightCorner<3, 1>(); }

Matrix3d rotation_of(const gendyn::model::Rotation& r) {
  Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  return m;
}

// R = Rz(yaw) Ry(pitch) Rx(roll), by angle-axis products (numeric_rnea builds it from 4x4 factors).
Matrix3d rpy_rotation(const Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vector3d::UnitX()))
      .toRotationMatrix();
}

Matrix4d about_axis(const Vector3d& axis, double angle) {
  return homogeneous(Eigen::AngleAxisd(angle, axis).toRotationMatrix(), Vector3d::Zero());
}
Matrix4d along_axis(const Vector3d& axis, double dist) { return homogeneous(Matrix3d::Identity(), dist * axis); }

// ^c X_p for a child frame whose pose in the parent frame is t: Featherstone's Plücker transform,
// motion vectors (angular; linear).
Matrix6d motion_transform(const Matrix4d& t) {
  const Matrix3d rt = rot(t).transpose();
  Matrix6d x = Matrix6d::Zero();
  x.topLeftCorner<3, 3>() = rt;
  x.bottomRightCorner<3, 3>() = rt;
  x.bottomLeftCorner<3, 3>() = -rt * skew(pos(t));
  return x;
}

Matrix6d cross_motion(const Vector6d& v) {
  Matrix6d x = Matrix6d::Zero();
  x.topLeftCorner<3, 3>() = skew(v.head<3>());
  x.bottomRightCorner<3, 3>() = skew(v.head<3>());
  x.bottomLeftCorner<3, 3>() = skew(v.tail<3>());
  return x;
}
Matrix6d cross_force(const Vector6d& v) { return -cross_motion(v).transpose(); }

// (angular; linear) <-> gendyn's (linear; angular) order of the base's twist and wrench.
Vector6d swap_halves(const Vector6d& v) {
  Vector6d r;
  r << v.tail<3>(), v.head<3>();
  return r;
}

TreeBody body_of(const gendyn::model::Link& l) {
  const double m = l.mass.value;
  const Vector3d c = value3(l.com);
  const auto& in = l.inertia;
  Matrix3d written;
  written << in.xx.value, in.xy.value, in.xz.value, in.xy.value, in.yy.value, in.yz.value, in.xz.value, in.yz.value, in.zz.value;
  const Matrix3d cc = skew(c);
  // About the origin: I_o = I_c + m [c]×[c]×ᵀ.
  return body_from_parameters(m, m * c, l.inertia_about_com ? Matrix3d(written + m * cc * cc.transpose()) : written);
}

double friction_of(const RefFriction& f, double v) {
  if (!f.present) return 0.0;
  const double band = f.has_band ? f.band_velocity : 0.0;
  if (v > band) return f.viscous_pos * v + f.coulomb_pos;
  if (v < -band) return f.viscous_neg * v + f.coulomb_neg;
  return f.has_band ? f.band_slope * v : 0.0;
}

void check_size(const VectorXd& v, int n, const char* what) {
  if (v.size() != n) throw std::invalid_argument(std::string("numeric_tree: wrong size of ") + what);
}

// Everything that depends on q alone.
struct Kinematics {
  Matrix4d base = Matrix4d::Identity();  // world pose of the base
  std::vector<Matrix4d> pose;           // world pose of each link
  std::vector<Matrix6d> X;              // ^i X_parent(i)
};

Kinematics kinematics(const RefTree& t, const VectorXd& q) {
  check_size(q, t.nq, "q");
  Kinematics k;
  if (t.floating) {
    const Eigen::Quaterniond quat(q(6), q(3), q(4), q(5));  // (w, x, y, z)
    k.base = homogeneous(quat.toRotationMatrix(), q.head<3>());
  }
  const VectorXd qf = t.coupling * q.tail(t.n) + t.coupling_offset;
  for (int i = 0; i < t.nj; ++i) {
    const TreeJoint& j = t.joints[static_cast<std::size_t>(i)];
    const double x = qf(i) + j.offset;
    const Matrix4d local = j.before * (j.prismatic ? along_axis(j.axis, x) : about_axis(j.axis, x)) * j.after;
    const Matrix4d& parent = j.parent < 0 ? k.base : k.pose[static_cast<std::size_t>(j.parent)];
    k.pose.push_back(parent * local);
    k.X.push_back(motion_transform(local));
  }
  return k;
}

// Spatial Jacobian of every body in its own coordinates (6 x nv): the base's, then X_i J_parent
// plus S_i times joint i's row of G.
struct BodyJacobians {
  Matrix6Xd base;
  std::vector<Matrix6Xd> link;
};

BodyJacobians body_jacobians(const RefTree& t, const Kinematics& k) {
  BodyJacobians b;
  b.base = Matrix6Xd::Zero(6, t.nv);
  if (t.floating) {
    b.base.block<3, 3>(3, 0).setIdentity();  // v
    b.base.block<3, 3>(0, 3).setIdentity();  // ω
  }
  for (int i = 0; i < t.nj; ++i) {
    const TreeJoint& j = t.joints[static_cast<std::size_t>(i)];
    const Matrix6Xd& parent = j.parent < 0 ? b.base : b.link[static_cast<std::size_t>(j.parent)];
    Matrix6Xd J = k.X[static_cast<std::size_t>(i)] * parent;
    J.rightCols(t.n) += j.S * t.coupling.row(i);
    b.link.push_back(J);
  }
  return b;
}

// The forward and backward passes of RNEA over the whole tree, in full coordinates.
struct Rnea {
  Vector6d v0 = Vector6d::Zero(), a0 = Vector6d::Zero(), net0 = Vector6d::Zero();
  std::vector<Vector6d> v, a, net;  // per link, its coordinates; net = I a + v ×* I v
  VectorXd tau_f;                   // base rows (gendyn order) then every chain joint, rotors excluded
};

// `base_lin`: a linear acceleration given to the base frame (base axes), -g for gravity.
Rnea rnea_pass(const RefTree& t, const Kinematics& k, const VectorXd& qd, const VectorXd& qdd, const Vector3d& base_lin,
               const Vector6d& tool_force = Vector6d::Zero()) {
  check_size(qd, t.nv, "qd");
  check_size(qdd, t.nv, "qdd");
  Rnea r;
  const VectorXd qdf = t.coupling * qd.tail(t.n), qddf = t.coupling * qdd.tail(t.n);
  if (t.floating) {
    r.v0 = swap_halves(qd.head<6>());
    r.a0 = swap_halves(qdd.head<6>());  // body coordinates: the twist's rate
  }
  r.a0.tail<3>() += base_lin;
  for (int i = 0; i < t.nj; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const TreeJoint& j = t.joints[ui];
    const Vector6d& vp = j.parent < 0 ? r.v0 : r.v[static_cast<std::size_t>(j.parent)];
    const Vector6d& ap = j.parent < 0 ? r.a0 : r.a[static_cast<std::size_t>(j.parent)];
    const Vector6d vj = j.S * qdf(i);
    const Vector6d v = k.X[ui] * vp + vj;
    r.v.push_back(v);
    r.a.push_back(k.X[ui] * ap + j.S * qddf(i) + cross_motion(v) * vj);
    const Matrix6d& I = t.links[ui].spatial;
    r.net.push_back(I * r.a[ui] + cross_force(v) * (I * v));
  }
  std::vector<Vector6d> f = r.net;
  Vector6d f0 = Vector6d::Zero();
  if (t.floating) {
    r.net0 = t.base.spatial * r.a0 + cross_force(r.v0) * (t.base.spatial * r.v0);
    f0 = r.net0;
  }
  // The environment pushes back on the tool with -(m; f) (tool axes, about its origin), an external
  // force: the joint force of its body is I a + v ×* I v minus it.
  if (!tool_force.isZero()) {
    const TreeFrame& tf = t.frames[static_cast<std::size_t>(t.tool_frame)];
    const Vector6d w = motion_transform(tf.offset).transpose() * tool_force;
    (tf.body < 0 ? f0 : f[static_cast<std::size_t>(tf.body)]) += w;
  }
  r.tau_f = VectorXd::Zero(t.base_dof + t.nj);
  for (int i = t.nj - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    const TreeJoint& j = t.joints[ui];
    r.tau_f(t.base_dof + i) = j.S.dot(f[ui]);
    (j.parent < 0 ? f0 : f[static_cast<std::size_t>(j.parent)]) += k.X[ui].transpose() * f[ui];
  }
  if (t.floating) r.tau_f.head<6>() = swap_halves(f0);
  return r;
}

// τ = Gᵀ τ_f with the base's rows kept.
VectorXd project(const RefTree& t, const VectorXd& tau_f) {
  VectorXd tau(t.nv);
  tau.head(t.base_dof) = tau_f.head(t.base_dof);
  tau.tail(t.n) = t.coupling.transpose() * tau_f.tail(t.nj);
  return tau;
}

Vector3d base_gravity(const RefTree& t, const Kinematics& k) { return rot(k.base).transpose() * t.gravity; }

// World rotation of a body (-1: the base).
const Matrix4d& body_pose(const Kinematics& k, int body) {
  return body < 0 ? k.base : k.pose[static_cast<std::size_t>(body)];
}

}  // namespace

TreeBody body_from_parameters(double m, const Vector3d& h, const Matrix3d& io) {
  TreeBody b;
  b.mass = m;
  b.com = m != 0 ? Vector3d(h / m) : Vector3d::Zero();  // a massless body has no first moment
  b.inertia_com = io - m * (b.com.squaredNorm() * Matrix3d::Identity() - b.com * b.com.transpose());
  b.spatial.topLeftCorner<3, 3>() = io;
  b.spatial.topRightCorner<3, 3>() = skew(h);
  b.spatial.bottomLeftCorner<3, 3>() = skew(h).transpose();
  b.spatial.bottomRightCorner<3, 3>() = m * Matrix3d::Identity();
  return b;
}

// ---- RefTree -------------------------------------------------------------------------------------

RefTree::RefTree(const gendyn::model::RobotModel& model)
    : floating(model.floating()), nj(model.dof()), gravity(value3(model.gravity)) {
  if (model.links.size() != model.joints.size()) throw std::invalid_argument("numeric_tree: links and joints differ in number");
  independent = model.independent_joints();
  n = static_cast<int>(independent.size());
  base_dof = floating ? 6 : 0;
  nv = n + base_dof;
  nq = nv + (floating ? 1 : 0);
  std::vector<int> slot(static_cast<std::size_t>(nj), -1);
  for (int c = 0; c < n; ++c) slot[static_cast<std::size_t>(independent[static_cast<std::size_t>(c)])] = c;
  coupling = MatrixXd::Zero(nj, n);
  coupling_offset = VectorXd::Zero(nj);
  rotor_rate = MatrixXd::Zero(nj, n);
  for (int i = 0; i < nj; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const gendyn::model::Joint& mj = model.joints[ui];
    TreeJoint j;
    j.name = mj.name;
    j.parent = model.parent(ui);
    if (j.parent >= i) throw std::invalid_argument("numeric_tree: joints not listed parents first");
    j.prismatic = mj.type == JointType::kPrismatic;
    j.offset = mj.dh.offset.value;
    if (mj.geometry == JointGeometry::kOrigin) {
      const Vector3d axis(mj.origin.axis[0], mj.origin.axis[1], mj.origin.axis[2]);
      if (!(axis.norm() > 0.0)) throw std::invalid_argument("numeric_tree: zero joint axis");
      j.axis = axis.normalized();
      const Matrix3d r = mj.origin.has_rotation ? rotation_of(mj.origin.rotation) : rpy_rotation(value3(mj.origin.rpy));
      j.before = homogeneous(r, value3(mj.origin.xyz));
    } else {
      // DH rows: A = Rz(θ) Tz(d) Tx(a) Rx(α) (standard) or Rx(α) Tx(a) Rz(θ) Tz(d) (modified),
      // the joint variable replacing θ or d; the other factor about/along z moves to `before`.
      const double a = mj.dh.a.value, alpha = mj.dh.alpha.value;
      const Matrix4d rx = about_axis(Vector3d::UnitX(), alpha), tx = along_axis(Vector3d::UnitX(), a);
      const Matrix4d fixed_z =
          j.prismatic ? about_axis(Vector3d::UnitZ(), mj.dh.theta.value) : along_axis(Vector3d::UnitZ(), mj.dh.d.value);
      if (model.convention == Convention::kDh) {
        j.before = fixed_z;
        j.after = tx * rx;
      } else {
        j.before = rx * tx * fixed_z;
      }
    }
    // The axis through the origin of the joint frame (parent · before · motion), in link coordinates.
    const Matrix3d ra = rot(j.after).transpose();
    const Vector3d axis_link = ra * j.axis, point_link = -ra * pos(j.after);
    if (j.prismatic)
      j.S << Vector3d::Zero(), axis_link;
    else
      j.S << axis_link, point_link.cross(axis_link);
    if (mj.motor.present) j.rotor = mj.motor.gear_ratio.value * mj.motor.gear_ratio.value * mj.motor.rotor_inertia.value;
    j.independent = mj.coupling.master < 0;
    j.has_position_limits = mj.limits.has_position;
    j.lower = mj.limits.lower.value;
    j.upper = mj.limits.upper.value;
    const auto& mf = mj.friction;
    j.friction.present = mf.present && j.independent;
    j.friction.has_band = mf.has_band;
    j.friction.viscous_pos = mf.viscous_pos.value;
    j.friction.viscous_neg = mf.viscous_neg.value;
    j.friction.coulomb_pos = mf.coulomb_pos.value;
    j.friction.coulomb_neg = mf.coulomb_neg.value;
    if (mf.present && mf.has_band) {
      j.friction.band_velocity = mf.band_velocity.value;
      // An unwritten slope defaults to continuity at +v_b (docs/model_format.md).
      j.friction.band_slope = mf.band_slope.expr ? mf.band_slope.value
                                                 : (mf.viscous_pos.value * mf.band_velocity.value + mf.coulomb_pos.value) /
                                                       mf.band_velocity.value;
    }
    // q_f = a q_master + b (mimic) or q_f = q_i, plus Σ c q_k (transmission).
    const gendyn::model::Coupling& cp = mj.coupling;
    if (cp.master >= 0) {
      coupling(i, slot[static_cast<std::size_t>(cp.master)]) += cp.multiplier;
      coupling_offset(i) = cp.offset;
      rotor_rate(i, slot[static_cast<std::size_t>(cp.master)]) = cp.multiplier;
    } else {
      coupling(i, slot[ui]) += 1.0;
      rotor_rate(i, slot[ui]) = 1.0;
    }
    for (const auto& [k, c] : cp.plus) coupling(i, slot[static_cast<std::size_t>(k)]) += c;
    joints.push_back(j);
    links.push_back(body_of(model.links[ui]));
  }
  for (int c = 0; c < n; ++c)
    if (slot[static_cast<std::size_t>(independent[static_cast<std::size_t>(c)])] != c)
      throw std::invalid_argument("numeric_tree: bad coordinate map");
  if (floating) base = body_of(model.base_link);

  for (int i = 0; i < nj; ++i) frames.push_back({model.joints[static_cast<std::size_t>(i)].name, i, Matrix4d::Identity()});
  const Matrix3d tool_r = model.tool.has_rotation ? rotation_of(model.tool.rotation) : rpy_rotation(value3(model.tool.rpy));
  tool_frame = static_cast<int>(frames.size());
  frames.push_back({model.tool.name, model.tool_link() - 1, homogeneous(tool_r, value3(model.tool.xyz))});
  for (const gendyn::model::NamedFrame& f : model.frames) {
    Matrix3d r = rotation_of(f.rotation);
    frames.push_back({f.name, f.link - 1, homogeneous(r, Vector3d(f.xyz[0], f.xyz[1], f.xyz[2]))});
  }
  for (const TreeBody& b : links) mass += b.mass;
  if (floating) mass += base.mass;
}

// ---- Kinematics ----------------------------------------------------------------------------------

Matrix4d base_pose(const RefTree& tree, const VectorXd& q) { return kinematics(tree, q).base; }

std::vector<Matrix4d> link_poses(const RefTree& tree, const VectorXd& q) { return kinematics(tree, q).pose; }

std::vector<Matrix4d> transforms(const RefTree& tree, const VectorXd& q) {
  const Kinematics k = kinematics(tree, q);
  std::vector<Matrix4d> out;
  for (const TreeFrame& f : tree.frames) out.push_back(body_pose(k, f.body) * f.offset);
  return out;
}

std::vector<MatrixXd> frame_jacobians(const RefTree& tree, const VectorXd& q) {
  const Kinematics k = kinematics(tree, q);
  const BodyJacobians b = body_jacobians(tree, k);
  std::vector<MatrixXd> out;
  for (const TreeFrame& f : tree.frames) {
    const Matrix6Xd& Jb = f.body < 0 ? b.base : b.link[static_cast<std::size_t>(f.body)];
    const Matrix3d R = rot(body_pose(k, f.body));
    MatrixXd J(6, tree.nv);
    // The frame origin p moves with v_o + ω × p (body coordinates).
    J.topRows<3>() = R * (Jb.bottomRows<3>() - skew(pos(f.offset)) * Jb.topRows<3>());
    J.bottomRows<3>() = R * Jb.topRows<3>();
    out.push_back(J);
  }
  return out;
}

Vector6d frame_bias_acceleration(const RefTree& tree, const VectorXd& q, const VectorXd& qd, int f) {
  const Kinematics k = kinematics(tree, q);
  const Rnea r = rnea_pass(tree, k, qd, VectorXd::Zero(tree.nv), Vector3d::Zero());
  const TreeFrame& fr = tree.frames[static_cast<std::size_t>(f)];
  Vector6d out = Vector6d::Zero();
  if (fr.body < 0 && !tree.floating) return out;
  const Vector6d& v = fr.body < 0 ? r.v0 : r.v[static_cast<std::size_t>(fr.body)];
  const Vector6d& a = fr.body < 0 ? r.a0 : r.a[static_cast<std::size_t>(fr.body)];
  const Vector3d p = pos(fr.offset), w = v.head<3>(), wd = a.head<3>();
  // The classical acceleration of a body point p from the spatial one: a_o + ω̇ × p + ω × (v_o + ω × p).
  const Vector3d acc = a.tail<3>() + wd.cross(p) + w.cross(v.tail<3>() + w.cross(p));
  const Matrix3d R = rot(body_pose(k, fr.body));
  out << R * acc, R * wd;
  return out;
}

VectorXd integrate(const RefTree& tree, const VectorXd& q, const VectorXd& qd, double dt) {
  check_size(q, tree.nq, "q");
  check_size(qd, tree.nv, "qd");
  VectorXd r = q;
  r.tail(tree.n) += dt * qd.tail(tree.n);
  if (tree.floating) {
    const Eigen::Quaterniond quat(q(6), q(3), q(4), q(5));
    r.head<3>() += dt * (quat.toRotationMatrix() * qd.head<3>());
    const Vector3d w = qd.segment<3>(3);
    Eigen::Quaterniond next = quat;
    if (w.norm() > 0) next = quat * Eigen::Quaterniond(Eigen::AngleAxisd(dt * w.norm(), w.normalized()));
    next.normalize();
    r.segment<4>(3) << next.x(), next.y(), next.z(), next.w();
  }
  return r;
}

// ---- Dynamics ------------------------------------------------------------------------------------

MatrixXd rotor_inertia(const RefTree& tree) {
  MatrixXd R = MatrixXd::Zero(tree.n, tree.n);
  for (int i = 0; i < tree.nj; ++i)
    R += tree.joints[static_cast<std::size_t>(i)].rotor * tree.rotor_rate.row(i).transpose() * tree.rotor_rate.row(i);
  return R;
}

VectorXd inverse_dynamics(const RefTree& tree, const VectorXd& q, const VectorXd& qd, const VectorXd& qdd) {
  const Kinematics k = kinematics(tree, q);
  VectorXd tau_f = rnea_pass(tree, k, qd, qdd, -base_gravity(tree, k)).tau_f;
  VectorXd tau = project(tree, tau_f) + friction(tree, qd);
  tau.tail(tree.n) += rotor_inertia(tree) * qdd.tail(tree.n);
  return tau;
}

MatrixXd mass_matrix(const RefTree& tree, const VectorXd& q) {
  const Kinematics k = kinematics(tree, q);
  const int nb = tree.base_dof, nf = nb + tree.nj;
  // Composite inertias, leaves to root.
  std::vector<Matrix6d> Ic;
  for (const TreeBody& b : tree.links) Ic.push_back(b.spatial);
  Matrix6d Ic0 = tree.floating ? tree.base.spatial : Matrix6d::Zero();
  for (int i = tree.nj - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    const int p = tree.joints[ui].parent;
    const Matrix6d moved = k.X[ui].transpose() * Ic[ui] * k.X[ui];
    if (p < 0)
      Ic0 += moved;
    else
      Ic[static_cast<std::size_t>(p)] += moved;
  }
  MatrixXd Mf = MatrixXd::Zero(nf, nf);
  if (tree.floating) {
    // Rows and columns in gendyn's (linear; angular) order.
    Matrix6d P = Matrix6d::Zero();
    P.topRightCorner<3, 3>().setIdentity();
    P.bottomLeftCorner<3, 3>().setIdentity();
    Mf.topLeftCorner<6, 6>() = P * Ic0 * P;
  }
  for (int i = 0; i < tree.nj; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    Vector6d F = Ic[ui] * tree.joints[ui].S;
    Mf(nb + i, nb + i) = tree.joints[ui].S.dot(F);
    int j = i;
    for (;;) {
      const auto uj = static_cast<std::size_t>(j);
      F = k.X[uj].transpose() * F;
      j = tree.joints[uj].parent;
      if (j < 0) break;
      Mf(nb + i, nb + j) = Mf(nb + j, nb + i) = tree.joints[static_cast<std::size_t>(j)].S.dot(F);
    }
    if (tree.floating) {
      Mf.block<6, 1>(0, nb + i) = swap_halves(F);
      Mf.block<1, 6>(nb + i, 0) = swap_halves(F).transpose();
    }
  }
  MatrixXd G = MatrixXd::Zero(nf, tree.nv);
  G.topLeftCorner(nb, nb).setIdentity();
  G.bottomRightCorner(tree.nj, tree.n) = tree.coupling;
  MatrixXd M = G.transpose() * Mf * G;
  M.bottomRightCorner(tree.n, tree.n) += rotor_inertia(tree);
  return M;
}

VectorXd coriolis(const RefTree& tree, const VectorXd& q, const VectorXd& qd) {
  const Kinematics k = kinematics(tree, q);
  return project(tree, rnea_pass(tree, k, qd, VectorXd::Zero(tree.nv), Vector3d::Zero()).tau_f);
}

VectorXd gravity(const RefTree& tree, const VectorXd& q) {
  const Kinematics k = kinematics(tree, q);
  const VectorXd zero = VectorXd::Zero(tree.nv);
  return project(tree, rnea_pass(tree, k, zero, zero, -base_gravity(tree, k)).tau_f);
}

VectorXd friction(const RefTree& tree, const VectorXd& qd) {
  check_size(qd, tree.nv, "qd");
  VectorXd out = VectorXd::Zero(tree.nv);
  for (int c = 0; c < tree.n; ++c)
    out(tree.base_dof + c) =
        friction_of(tree.joints[static_cast<std::size_t>(tree.independent[static_cast<std::size_t>(c)])].friction, qd(tree.base_dof + c));
  return out;
}

VectorXd bias(const RefTree& tree, const VectorXd& q, const VectorXd& qd) {
  return inverse_dynamics(tree, q, qd, VectorXd::Zero(tree.nv));
}

VectorXd force_term(const RefTree& tree, const VectorXd& q, const VectorXd& qd, const Vector3d& base_acc, const Vector3d& f_ext,
                    const Vector3d& m_ext) {
  const Kinematics k = kinematics(tree, q);
  const VectorXd zero = VectorXd::Zero(tree.nv);
  Vector6d wrench;
  wrench << m_ext, f_ext;
  // The wrench through RNEA as an external force on the tool's body; the base acceleration like
  // gravity's opposite.
  VectorXd tau = project(tree, rnea_pass(tree, k, zero, zero, Vector3d::Zero(), wrench).tau_f);
  if (!tree.floating) tau += project(tree, rnea_pass(tree, k, zero, zero, base_acc).tau_f);
  return tau + friction(tree, qd);
}

VectorXd forward_dynamics(const RefTree& tree, const VectorXd& q, const VectorXd& qd, const VectorXd& tau) {
  check_size(tau, tree.nv, "tau");
  const Eigen::LLT<MatrixXd> llt(mass_matrix(tree, q));
  if (llt.info() != Eigen::Success) throw std::runtime_error("numeric_tree: M is not positive definite");
  return llt.solve(tau - bias(tree, q, qd));
}

// ---- Centre of mass and centroidal momentum ------------------------------------------------------

namespace {

// The bodies of the centre of mass: every link, and a floating base's own.
template <class F>
void for_each_body(const RefTree& t, F&& f) {
  if (t.floating) f(-1, t.base);
  for (int i = 0; i < t.nj; ++i) f(i, t.links[static_cast<std::size_t>(i)]);
}

}  // namespace

CenterOfMass center_of_mass(const RefTree& tree, const VectorXd& q) {
  const Kinematics k = kinematics(tree, q);
  const BodyJacobians b = body_jacobians(tree, k);
  CenterOfMass out{Vector3d::Zero(), MatrixXd::Zero(3, tree.nv)};
  for_each_body(tree, [&](int i, const TreeBody& body) {
    const Matrix4d& T = body_pose(k, i);
    const Matrix6Xd& Jb = i < 0 ? b.base : b.link[static_cast<std::size_t>(i)];
    out.c += body.mass * (pos(T) + rot(T) * body.com);
    out.J += body.mass * rot(T) * (Jb.bottomRows<3>() - skew(body.com) * Jb.topRows<3>());
  });
  out.c /= tree.mass;
  out.J /= tree.mass;
  return out;
}

CentroidalMomentum centroidal_momentum(const RefTree& tree, const VectorXd& q, const VectorXd& qd) {
  const Kinematics k = kinematics(tree, q);
  const BodyJacobians b = body_jacobians(tree, k);
  const Vector3d cg = center_of_mass(tree, q).c;
  const Rnea r = rnea_pass(tree, k, qd, VectorXd::Zero(tree.nv), Vector3d::Zero());
  CentroidalMomentum out{MatrixXd::Zero(6, tree.nv), Vector6d::Zero()};
  for_each_body(tree, [&](int i, const TreeBody& body) {
    const Matrix4d& T = body_pose(k, i);
    const Matrix3d R = rot(T);
    const Matrix6Xd& Jb = i < 0 ? b.base : b.link[static_cast<std::size_t>(i)];
    const Vector3d c = pos(T) + R * body.com;
    const MatrixXd Jw = R * Jb.topRows<3>();                                             // angular velocity
    const MatrixXd Jc = R * (Jb.bottomRows<3>() - skew(body.com) * Jb.topRows<3>());  // COM velocity
    out.A.topRows<3>() += body.mass * Jc;
    out.A.bottomRows<3>() += R * body.inertia_com * R.transpose() * Jw + body.mass * skew(c - cg) * Jc;
    // Rate of the body's momentum: its net spatial force (about its origin, its axes), moved to the
    // centre of mass in world axes.
    const Vector6d& net = i < 0 ? r.net0 : r.net[static_cast<std::size_t>(i)];
    const Vector3d force = R * net.tail<3>();
    out.Adqd.head<3>() += force;
    out.Adqd.tail<3>() += R * net.head<3>() + (pos(T) - cg).cross(force);
  });
  return out;
}

double kinetic_energy(const RefTree& tree, const VectorXd& q, const VectorXd& qd) {
  check_size(qd, tree.nv, "qd");
  const Kinematics k = kinematics(tree, q);
  const BodyJacobians b = body_jacobians(tree, k);
  double e = 0;
  for_each_body(tree, [&](int i, const TreeBody& body) {
    const Vector6d v = (i < 0 ? b.base : b.link[static_cast<std::size_t>(i)]) * qd;
    e += 0.5 * v.dot(body.spatial * v);
  });
  const VectorXd qj = qd.tail(tree.n);
  return e + 0.5 * qj.dot(rotor_inertia(tree) * qj);
}

// ---- Sampler -------------------------------------------------------------------------------------

VectorXd TreeSampler::q() {
  VectorXd q(tree_.nq);
  if (tree_.floating) {
    for (int i = 0; i < 3; ++i) q(i) = uniform(-1.0, 1.0);
    std::normal_distribution<double> normal;
    Eigen::Vector4d v;
    do {
      for (int i = 0; i < 4; ++i) v(i) = normal(rng_);
    } while (v.norm() < 1e-3);
    q.segment<4>(3) = v.normalized();  // (x, y, z, w): a uniform rotation either way
  }
  for (int c = 0; c < tree_.n; ++c) {
    const TreeJoint& j = tree_.joints[static_cast<std::size_t>(tree_.independent[static_cast<std::size_t>(c)])];
    double& x = q(tree_.nq - tree_.n + c);
    if (j.has_position_limits)
      x = uniform(j.lower, j.upper);
    else
      x = j.prismatic ? uniform(-0.5, 0.5) : uniform(-kPi, kPi);
  }
  return q;
}

VectorXd TreeSampler::qd() {
  VectorXd qd(tree_.nv);
  for (int i = 0; i < tree_.nv; ++i) {
    const RefFriction* f =
        i < tree_.base_dof
            ? nullptr
            : &tree_.joints[static_cast<std::size_t>(tree_.independent[static_cast<std::size_t>(i - tree_.base_dof)])].friction;
    // Away from the friction model's non-smooth points, where rounding could pick another branch.
    for (;;) {
      const double v = uniform(-2.0, 2.0);
      bool edge = f && f->present && std::abs(v) < StateSampler::kEdgeGap;
      if (f && f->present && f->has_band) edge = edge || std::abs(std::abs(v) - f->band_velocity) < StateSampler::kEdgeGap;
      if (!edge) {
        qd(i) = v;
        break;
      }
    }
  }
  return qd;
}

VectorXd TreeSampler::qdd() {
  VectorXd qdd(tree_.nv);
  for (int i = 0; i < tree_.nv; ++i) qdd(i) = uniform(-5.0, 5.0);
  return qdd;
}

}  // namespace gendyn_test::ref
