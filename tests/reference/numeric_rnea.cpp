#include "reference/numeric_rnea.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gendyn_test::ref {

namespace {

using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::Vector3d;
using Eigen::VectorXd;
using gendyn::model::Convention;
using gendyn::model::JointType;

constexpr double kPi = 3.14159265358979323846;

Matrix3d rot(const Matrix4d& t) { return t.topLeftCorner<3, 3>(); }
Vector3d pos(const Matrix4d& t) { return t.topRightCorner<3, 1>(); }

Vector3d vec3_of(const std::array<gendyn::model::Quantity, 3>& v) {
  return {v[0].value, v[1].value, v[2].value};
}

// The joint factor Rz(theta) Tz(d) of A_i, with the joint variable substituted.
Matrix4d joint_motion(const RefJoint& j, double q_i) {
  const double theta = j.prismatic ? j.theta : q_i + j.offset;
  const double d = j.prismatic ? q_i + j.offset : j.d;
  return rot_z(theta) * trans_z(d);
}

// Motion of a body observed at one of its frames, in that frame's axes.
struct Motion {
  Vector3d w = Vector3d::Zero();   // angular velocity
  Vector3d wd = Vector3d::Zero();  // angular acceleration
  Vector3d vd = Vector3d::Zero();  // linear acceleration of the frame origin
};

// Same body, another frame Y with ^X T_Y = t (Craig ch. 6 outward iteration, no joint terms).
Motion shift_rigid(const Motion& x, const Matrix4d& t) {
  const Matrix3d r = rot(t);
  const Vector3d p = pos(t);
  Motion y;
  y.w = r.transpose() * x.w;
  y.wd = r.transpose() * x.wd;
  y.vd = r.transpose() * (x.vd + x.wd.cross(p) + x.w.cross(x.w.cross(p)));
  return y;
}

// Across a joint from frame a (parent side) to frame b = a * Rz(theta) Tz(d) (child side). The
// relative motion is rotation theta_dot and translation d_dot about/along the shared z axis,
// observed at b's origin, which lies on that axis.
Motion across_joint(const Motion& a, const Matrix4d& t, bool prismatic, double qd_i, double qdd_i) {
  const Vector3d z = Vector3d::UnitZ();
  const Vector3d p = pos(t);
  // Acceleration of the parent-body point that coincides with b's origin.
  const Vector3d vd_point = a.vd + a.wd.cross(p) + a.w.cross(a.w.cross(p));
  Motion b;
  if (prismatic) {
    b.w = a.w;
    b.wd = a.wd;
    // Relative acceleration plus the Coriolis term 2 w x v_rel.
    b.vd = vd_point + 2.0 * a.w.cross(qd_i * z) + qdd_i * z;
  } else {
    b.w = a.w + qd_i * z;
    b.wd = a.wd + a.w.cross(qd_i * z) + qdd_i * z;
    b.vd = vd_point;  // b's origin is on the rotation axis
  }
  const Matrix3d r_t = rot(t).transpose();
  b.w = r_t * b.w;
  b.wd = r_t * b.wd;
  b.vd = r_t * b.vd;
  return b;
}

double joint_friction(const RefFriction& f, double v) {
  if (!f.present) return 0.0;
  if (f.has_band) {
    if (v > f.band_velocity) return f.viscous_pos * v + f.coulomb_pos;
    if (v < -f.band_velocity) return f.viscous_neg * v + f.coulomb_neg;
    return f.band_slope * v;
  }
  if (v > 0.0) return f.viscous_pos * v + f.coulomb_pos;
  if (v < 0.0) return f.viscous_neg * v + f.coulomb_neg;
  return 0.0;
}

void check_size(const RefArm& arm, const VectorXd& v, const char* what) {
  if (v.size() != arm.dof)
    throw std::invalid_argument(std::string("numeric_rnea: wrong size of ") + what);
}

}  // namespace

// ---- RefArm -----------------------------------------------------------------------------------

RefArm::RefArm(const gendyn::model::RobotModel& model)
    : dof(model.dof()), convention(model.convention), gravity(vec3_of(model.gravity)) {
  if (model.links.size() != model.joints.size())
    throw std::invalid_argument("numeric_rnea: links and joints differ in number");
  for (int i = 0; i < dof; ++i) {
    const auto& mj = model.joints[static_cast<std::size_t>(i)];
    const auto& ml = model.links[static_cast<std::size_t>(i)];

    RefJoint j;
    j.prismatic = mj.type == JointType::kPrismatic;
    j.a = mj.dh.a.value;
    j.alpha = mj.dh.alpha.value;
    j.d = mj.dh.d.value;
    j.theta = mj.dh.theta.value;
    j.offset = mj.dh.offset.value;
    if (mj.geometry == gendyn::model::JointGeometry::kOrigin) {
      j.explicit_origin = true;
      j.a = j.alpha = j.d = j.theta = 0.0;
      const Vector3d axis(mj.origin.axis[0], mj.origin.axis[1], mj.origin.axis[2]);
      if (!(axis.norm() > 0.0)) throw std::invalid_argument("numeric_rnea: zero joint axis");
      Matrix4d q = Matrix4d::Identity();
      q.topLeftCorner<3, 3>() =
          Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), axis.normalized()).toRotationMatrix();
      Matrix4d o = xyz_rpy(vec3_of(mj.origin.xyz), vec3_of(mj.origin.rpy));
      if (mj.origin.has_rotation)  // the URDF loader's composed rotation, not its angles
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) o(r, c) = mj.origin.rotation[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
      j.before = o * q;
      j.after = q.transpose();
    } else if (convention == Convention::kDh) {
      j.after = trans_x(j.a) * rot_x(j.alpha);
    } else {
      j.before = rot_x(j.alpha) * trans_x(j.a);
    }
    j.has_position_limits = mj.limits.has_position;
    j.lower = mj.limits.lower.value;
    j.upper = mj.limits.upper.value;

    const auto& mf = mj.friction;
    j.friction.present = mf.present;
    j.friction.has_band = mf.has_band;
    j.friction.viscous_pos = mf.viscous_pos.value;
    j.friction.viscous_neg = mf.viscous_neg.value;
    j.friction.coulomb_pos = mf.coulomb_pos.value;
    j.friction.coulomb_neg = mf.coulomb_neg.value;
    if (mf.present && mf.has_band) {
      const double vb = mf.band_velocity.value;
      if (!(vb > 0.0)) throw std::invalid_argument("numeric_rnea: friction band must be > 0");
      j.friction.band_velocity = vb;
      // An unwritten slope (no expression) defaults to continuity at +v_b.
      j.friction.band_slope = mf.band_slope.expr
                                  ? mf.band_slope.value
                                  : (mf.viscous_pos.value * vb + mf.coulomb_pos.value) / vb;
    }
    if (mj.motor.present) {
      const double n = mj.motor.gear_ratio.value;
      j.rotor_inertia_reflected = n * n * mj.motor.rotor_inertia.value;
    }
    joints.push_back(j);

    RefLink l;
    l.mass = ml.mass.value;
    l.com = vec3_of(ml.com);
    const auto& in = ml.inertia;
    Matrix3d i_written;
    i_written << in.xx.value, in.xy.value, in.xz.value,  //
        in.xy.value, in.yy.value, in.yz.value,           //
        in.xz.value, in.yz.value, in.zz.value;
    if (ml.inertia_about_com) {
      l.inertia_com = i_written;
    } else {
      // Parallel-axis theorem: I_origin = I_com + m (|c|^2 E - c c^T).
      const Vector3d& c = l.com;
      l.inertia_com =
          i_written - l.mass * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
    }
    links.push_back(l);
  }
  tool = xyz_rpy(vec3_of(model.tool.xyz), vec3_of(model.tool.rpy));
  if (model.tool.has_rotation)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) tool(r, c) = model.tool.rotation[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
}

// ---- Elementary transforms --------------------------------------------------------------------

Matrix4d rot_x(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Matrix4d t = Matrix4d::Identity();
  t(1, 1) = c;
  t(1, 2) = -s;
  t(2, 1) = s;
  t(2, 2) = c;
  return t;
}

Matrix4d rot_y(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Matrix4d t = Matrix4d::Identity();
  t(0, 0) = c;
  t(0, 2) = s;
  t(2, 0) = -s;
  t(2, 2) = c;
  return t;
}

Matrix4d rot_z(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Matrix4d t = Matrix4d::Identity();
  t(0, 0) = c;
  t(0, 1) = -s;
  t(1, 0) = s;
  t(1, 1) = c;
  return t;
}

Matrix4d trans_x(double dist) {
  Matrix4d t = Matrix4d::Identity();
  t(0, 3) = dist;
  return t;
}

Matrix4d trans_z(double dist) {
  Matrix4d t = Matrix4d::Identity();
  t(2, 3) = dist;
  return t;
}

Matrix4d xyz_rpy(const Vector3d& xyz, const Vector3d& rpy) {
  Matrix4d t = rot_z(rpy.z()) * rot_y(rpy.y()) * rot_x(rpy.x());
  t.topRightCorner<3, 1>() = xyz;
  return t;
}

// ---- Kinematics -------------------------------------------------------------------------------

Matrix4d joint_transform(const RefArm& arm, int i, double q_i) {
  const RefJoint& j = arm.joints.at(static_cast<std::size_t>(i));
  const double theta = j.prismatic ? j.theta : q_i + j.offset;
  const double d = j.prismatic ? q_i + j.offset : j.d;
  if (j.explicit_origin) return j.before * rot_z(theta) * trans_z(d) * j.after;
  if (arm.convention == Convention::kDh)
    return rot_z(theta) * trans_z(d) * trans_x(j.a) * rot_x(j.alpha);
  return rot_x(j.alpha) * trans_x(j.a) * rot_z(theta) * trans_z(d);
}

std::vector<Matrix4d> transforms(const RefArm& arm, const VectorXd& q) {
  check_size(arm, q, "q");
  std::vector<Matrix4d> out;
  Matrix4d t = Matrix4d::Identity();
  for (int i = 0; i < arm.dof; ++i) {
    t = t * joint_transform(arm, i, q(i));
    out.push_back(t);
  }
  out.push_back(t * arm.tool);
  return out;
}

// ---- Newton–Euler -----------------------------------------------------------------------------

VectorXd rnea(const RefArm& arm, const VectorXd& q, const VectorXd& qd, const VectorXd& qdd,
              const Vector3d& base_acc_v0, const Vector3d& f_tool, const Vector3d& m_tool) {
  check_size(arm, q, "q");
  check_size(arm, qd, "qd");
  check_size(arm, qdd, "qdd");
  const int n = arm.dof;
  const auto un = static_cast<std::size_t>(n);

  // Outward: motion of each link at its frame origin.
  std::vector<Motion> motion(un);
  std::vector<Matrix4d> link_to_next(un);  // ^{i}T_{i+1}, the last one being the tool
  Motion prev;                             // the base: at rest except for v̇_0
  prev.vd = base_acc_v0;
  for (int i = 0; i < n; ++i) {
    const RefJoint& j = arm.joints[static_cast<std::size_t>(i)];
    const Matrix4d jm = joint_motion(j, q(i));
    Motion m = shift_rigid(prev, j.before);
    m = across_joint(m, jm, j.prismatic, qd(i), qdd(i));
    m = shift_rigid(m, j.after);
    motion[static_cast<std::size_t>(i)] = m;
    if (i > 0) link_to_next[static_cast<std::size_t>(i - 1)] = j.before * jm * j.after;
    prev = m;
  }
  if (n > 0) link_to_next[un - 1] = arm.tool;

  // Inward: f_i, n_i are the force and moment (about origin i, frame-i axes) exerted on link i
  // by link i-1 (Craig ch. 6 inward iteration); the outer end starts from the tool wrench.
  VectorXd tau(n);
  Vector3d f_next = f_tool, n_next = m_tool;
  for (int i = n - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    const RefLink& l = arm.links[ui];
    const RefJoint& j = arm.joints[ui];
    const Motion& m = motion[ui];
    const Vector3d vd_com = m.vd + m.wd.cross(l.com) + m.w.cross(m.w.cross(l.com));
    const Vector3d force = l.mass * vd_com;
    const Vector3d moment = l.inertia_com * m.wd + m.w.cross(l.inertia_com * m.w);
    const Matrix3d r = rot(link_to_next[ui]);
    const Vector3d p = pos(link_to_next[ui]);
    const Vector3d f_i = force + r * f_next;
    const Vector3d n_i = moment + l.com.cross(force) + r * n_next + p.cross(r * f_next);

    // Project on the joint axis: z of the joint frame, ^{joint}T_i = after, so in frame i the
    // axis is after_R^T z through the point -after_R^T after_p.
    const Matrix3d ra_t = rot(j.after).transpose();
    const Vector3d axis = ra_t * Vector3d::UnitZ();
    const Vector3d axis_point = -(ra_t * pos(j.after));
    tau(i) = j.prismatic ? axis.dot(f_i) : axis.dot(n_i - axis_point.cross(f_i));
    f_next = f_i;
    n_next = n_i;
  }
  return tau;
}

// ---- Pieces -----------------------------------------------------------------------------------

Eigen::MatrixXd mass_matrix(const RefArm& arm, const VectorXd& q) {
  const int n = arm.dof;
  const VectorXd zero = VectorXd::Zero(n);
  Eigen::MatrixXd m(n, n);
  for (int c = 0; c < n; ++c) {
    m.col(c) = rnea(arm, q, zero, VectorXd::Unit(n, c), Vector3d::Zero(), Vector3d::Zero(),
                    Vector3d::Zero());
    m(c, c) += arm.joints[static_cast<std::size_t>(c)].rotor_inertia_reflected;
  }
  return m;
}

VectorXd coriolis(const RefArm& arm, const VectorXd& q, const VectorXd& qd) {
  const VectorXd zero = VectorXd::Zero(arm.dof);
  return rnea(arm, q, qd, zero, Vector3d::Zero(), Vector3d::Zero(), Vector3d::Zero());
}

VectorXd gravity(const RefArm& arm, const VectorXd& q) {
  const VectorXd zero = VectorXd::Zero(arm.dof);
  // Craig's trick: accelerating the base upwards by -g is equivalent to gravity.
  return rnea(arm, q, zero, zero, -arm.gravity, Vector3d::Zero(), Vector3d::Zero());
}

VectorXd friction(const RefArm& arm, const VectorXd& qd) {
  check_size(arm, qd, "qd");
  VectorXd out(arm.dof);
  for (int i = 0; i < arm.dof; ++i)
    out(i) = joint_friction(arm.joints[static_cast<std::size_t>(i)].friction, qd(i));
  return out;
}

VectorXd wrench_term(const RefArm& arm, const VectorXd& q, const Vector3d& f, const Vector3d& m) {
  const VectorXd zero = VectorXd::Zero(arm.dof);
  return rnea(arm, q, zero, zero, Vector3d::Zero(), f, m);
}

VectorXd base_acc_term(const RefArm& arm, const VectorXd& q, const Vector3d& base_acc) {
  const VectorXd zero = VectorXd::Zero(arm.dof);
  return rnea(arm, q, zero, zero, base_acc, Vector3d::Zero(), Vector3d::Zero());
}

VectorXd force_term(const RefArm& arm, const VectorXd& q, const VectorXd& qd,
                    const Vector3d& base_acc, const Vector3d& f_ext, const Vector3d& m_ext) {
  return friction(arm, qd) + wrench_term(arm, q, f_ext, m_ext) + base_acc_term(arm, q, base_acc);
}

VectorXd inverse_dynamics(const RefArm& arm, const VectorXd& q, const VectorXd& qd,
                          const VectorXd& qdd) {
  VectorXd tau = rnea(arm, q, qd, qdd, -arm.gravity, Vector3d::Zero(), Vector3d::Zero());
  tau += friction(arm, qd);
  for (int i = 0; i < arm.dof; ++i)
    tau(i) += arm.joints[static_cast<std::size_t>(i)].rotor_inertia_reflected * qdd(i);
  return tau;
}

// ---- Energies ---------------------------------------------------------------------------------

double potential_energy(const RefArm& arm, const VectorXd& q) {
  const auto t = transforms(arm, q);
  double p = 0.0;
  for (int i = 0; i < arm.dof; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Vector3d p_com = rot(t[ui]) * arm.links[ui].com + pos(t[ui]);
    p -= arm.links[ui].mass * arm.gravity.dot(p_com);
  }
  return p;
}

double kinetic_energy(const RefArm& arm, const VectorXd& q, const VectorXd& qd) {
  check_size(arm, qd, "qd");
  const int n = arm.dof;
  const auto t = transforms(arm, q);
  // Each joint's axis in the base frame: z of the joint frame T_{i-1} * before * Rz Tz, through
  // that frame's origin.
  std::vector<Vector3d> axis(static_cast<std::size_t>(n)), point(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Matrix4d parent = i == 0 ? Matrix4d::Identity() : t[ui - 1];
    const Matrix4d jf = parent * arm.joints[ui].before * joint_motion(arm.joints[ui], q(i));
    axis[ui] = rot(jf).col(2);
    point[ui] = pos(jf);
  }
  double k = 0.0;
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const RefLink& l = arm.links[ui];
    const Vector3d p_com = rot(t[ui]) * l.com + pos(t[ui]);
    Vector3d w = Vector3d::Zero(), v = Vector3d::Zero();
    for (int jn = 0; jn <= i; ++jn) {
      const auto uj = static_cast<std::size_t>(jn);
      if (arm.joints[uj].prismatic) {
        v += axis[uj] * qd(jn);
      } else {
        w += axis[uj] * qd(jn);
        v += axis[uj].cross(p_com - point[uj]) * qd(jn);
      }
    }
    const Vector3d w_local = rot(t[ui]).transpose() * w;
    k += 0.5 * l.mass * v.squaredNorm() + 0.5 * w_local.dot(l.inertia_com * w_local);
    k += 0.5 * arm.joints[ui].rotor_inertia_reflected * qd(i) * qd(i);
  }
  return k;
}

// ---- Test utilities ---------------------------------------------------------------------------

double rel_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    throw std::invalid_argument("rel_error: shapes differ");
  if (a.size() == 0) return 0.0;
  const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
  const double err = (a - b).cwiseAbs().maxCoeff();
  // NaN anywhere must count as a failure, not vanish in a comparison.
  if (!std::isfinite(err)) return std::numeric_limits<double>::infinity();
  return err / scale;
}

Eigen::MatrixXd from_row_major(const double* data, int rows, int cols) {
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = data[r * cols + c];
  return m;
}

std::vector<Matrix4d> transforms_from_buffer(const double* data, int frames) {
  std::vector<Matrix4d> out;
  for (int k = 0; k < frames; ++k) out.push_back(from_row_major(data + 16 * k, 4, 4));
  return out;
}

double StateSampler::uniform(double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng_);
}

VectorXd StateSampler::q() {
  VectorXd q(arm_.dof);
  for (int i = 0; i < arm_.dof; ++i) {
    const RefJoint& j = arm_.joints[static_cast<std::size_t>(i)];
    if (j.has_position_limits)
      q(i) = uniform(j.lower, j.upper);
    else
      q(i) = j.prismatic ? uniform(0.0, 0.5) : uniform(-kPi, kPi);
  }
  return q;
}

VectorXd StateSampler::qd() {
  VectorXd qd(arm_.dof);
  for (int i = 0; i < arm_.dof; ++i) {
    const RefFriction& f = arm_.joints[static_cast<std::size_t>(i)].friction;
    // Redraw near the non-smooth points of the friction model, where a rounding difference
    // between two correct implementations could pick different branches.
    for (;;) {
      const double v = uniform(-2.0, 2.0);
      bool near_edge = std::abs(v) < kEdgeGap;
      if (f.present && f.has_band)
        near_edge = near_edge || std::abs(std::abs(v) - f.band_velocity) < kEdgeGap;
      if (!near_edge) {
        qd(i) = v;
        break;
      }
    }
  }
  return qd;
}

VectorXd StateSampler::qdd() {
  VectorXd qdd(arm_.dof);
  for (int i = 0; i < arm_.dof; ++i) qdd(i) = uniform(-5.0, 5.0);
  return qdd;
}

Vector3d StateSampler::vec3(double half_range) {
  Vector3d v;
  for (int k = 0; k < 3; ++k) v(k) = uniform(-half_range, half_range);
  return v;
}

}  // namespace gendyn_test::ref
