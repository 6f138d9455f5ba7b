// Numeric recursive Newton-Euler (see rne.hpp). Outward recursion of angular velocity and
// acceleration and of the joint frames' linear acceleration (gravity entered as an upward base
// acceleration), then an inward recursion of the forces and moments each link exerts on its
// predecessor; everything in the moving joint frames, as in Craig's formulation.

#include "rne.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gendyn_bench {

namespace {

Eigen::Matrix3d rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}

}  // namespace

template <int N>
NumericRne<N>::NumericRne(const gendyn::model::RobotModel& model) {
  using gendyn::model::Convention;
  using gendyn::model::JointType;
  if (model.dof() != N)
    throw std::invalid_argument("NumericRne<" + std::to_string(N) + ">: model " + model.name + " has " +
                                std::to_string(model.dof()) + " joints");
  const bool mdh = model.convention == Convention::kMdh;
  for (int i = 0; i < N; ++i) {
    const auto& mj = model.joints[static_cast<std::size_t>(i)];
    const auto& ml = model.links[static_cast<std::size_t>(i)];
    Joint& j = joints_[static_cast<std::size_t>(i)];
    j.prismatic = mj.type == JointType::kPrismatic;
    if (j.prismatic) {
      j.theta0 = mj.dh.theta.value;
      j.d0 = mj.dh.offset.value;
    } else {
      j.theta0 = mj.dh.offset.value;
      j.d0 = mj.dh.d.value;
    }

    // Fixed part of the joint-frame chain, and where link i sits relative to J_i.
    Eigen::Matrix3d link_R = Eigen::Matrix3d::Identity();  // J_i <- frame i
    Eigen::Vector3d link_p = Eigen::Vector3d::Zero();
    if (mdh) {
      // A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i); the row of joint i holds alpha_{i-1}, a_{i-1}.
      j.fixed_R = rot_x(mj.dh.alpha.value);
      j.fixed_p = Eigen::Vector3d(mj.dh.a.value, 0, 0);
    } else {
      // A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i): J_i = J_{i-1} Tx(a_{i-1}) Rx(alpha_{i-1}) Rz Tz.
      if (i == 0) {
        j.fixed_R.setIdentity();
        j.fixed_p.setZero();
      } else {
        const auto& prev = model.joints[static_cast<std::size_t>(i - 1)];
        j.fixed_R = rot_x(prev.dh.alpha.value);
        j.fixed_p = Eigen::Vector3d(prev.dh.a.value, 0, 0);
      }
      link_R = rot_x(mj.dh.alpha.value);
      link_p = Eigen::Vector3d(mj.dh.a.value, 0, 0);
    }

    j.mass = ml.mass.value;
    const Eigen::Vector3d c(ml.com[0].value, ml.com[1].value, ml.com[2].value);
    Eigen::Matrix3d I;
    const auto& t = ml.inertia;
    I << t.xx.value, t.xy.value, t.xz.value,  //
        t.xy.value, t.yy.value, t.yz.value,   //
        t.xz.value, t.yz.value, t.zz.value;
    if (!ml.inertia_about_com)  // parallel-axis theorem: move it from frame i's origin to the COM
      I -= j.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    j.com = link_p + link_R * c;
    j.inertia = link_R * I * link_R.transpose();

    j.drive = JointDrive::of(mj);
  }
  base_acc_ = -Eigen::Vector3d(model.gravity[0].value, model.gravity[1].value, model.gravity[2].value);
}

template <int N>
void NumericRne<N>::inverse_dynamics(const double* q, const double* qd, const double* qdd,
                                     double* tau) const noexcept {
  std::array<Mat3, N> R;  // J_{i-1} <- J_i
  std::array<Vec3, N> P;  // origin of J_i in J_{i-1}
  std::array<Vec3, N> Fc, Nc;
  const Vec3 z = Vec3::UnitZ();

  Vec3 w = Vec3::Zero(), wd = Vec3::Zero(), vd = base_acc_;
  for (int i = 0; i < N; ++i) {
    const Joint& j = joints_[static_cast<std::size_t>(i)];
    const double theta = j.prismatic ? j.theta0 : q[i] + j.theta0;
    const double d = j.prismatic ? q[i] + j.d0 : j.d0;
    const double c = std::cos(theta), s = std::sin(theta);
    // R = fixed_R * Rz(theta), column by column.
    R[i].col(0) = c * j.fixed_R.col(0) + s * j.fixed_R.col(1);
    R[i].col(1) = c * j.fixed_R.col(1) - s * j.fixed_R.col(0);
    R[i].col(2) = j.fixed_R.col(2);
    P[i] = j.fixed_p + d * j.fixed_R.col(2);

    const Mat3 Rt = R[i].transpose();
    vd = Rt * (vd + wd.cross(P[i]) + w.cross(w.cross(P[i])));
    w = Rt * w;
    wd = Rt * wd;
    if (j.prismatic) {
      vd += 2.0 * w.cross(qd[i] * z) + qdd[i] * z;
    } else {
      wd += w.cross(qd[i] * z) + qdd[i] * z;
      w += qd[i] * z;
    }
    const Vec3 vdc = wd.cross(j.com) + w.cross(w.cross(j.com)) + vd;
    Fc[i] = j.mass * vdc;
    Nc[i] = j.inertia * wd + w.cross(j.inertia * w);
  }

  Vec3 f = Vec3::Zero(), n = Vec3::Zero();  // exerted on link i by link i-1, in J_i
  for (int i = N - 1; i >= 0; --i) {
    const Joint& j = joints_[static_cast<std::size_t>(i)];
    Vec3 f_next = Vec3::Zero(), n_next = Vec3::Zero(), p_next = Vec3::Zero();
    if (i + 1 < N) {
      f_next = R[i + 1] * f;
      n_next = R[i + 1] * n;
      p_next = P[i + 1];
    }
    f = Fc[i] + f_next;
    n = Nc[i] + n_next + j.com.cross(Fc[i]) + p_next.cross(f_next);
    tau[i] = (j.prismatic ? f.z() : n.z()) + j.drive.rotor * qdd[i] + j.drive.friction_at(qd[i]);
  }
}

template class NumericRne<3>;
template class NumericRne<6>;

}  // namespace gendyn_bench
