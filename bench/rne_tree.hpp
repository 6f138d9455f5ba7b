#pragma once
// The benchmarks' numeric baseline for kinematic trees on a fixed or floating base: Featherstone's
// spatial algorithms ("Rigid Body Dynamics Algorithms", 2008) evaluated with numbers at run time,
// organised as a fast numeric library organises them (Pinocchio, RBDL): fixed-size Eigen types,
// 6-vectors as pairs of Vector3d, rotation + translation transforms, every body's frame turned at
// load time so that its joint moves about / along its z axis (so joint transforms and motion
// subspaces are sparse), all storage in the object and nothing allocated by a call. Written for the
// benchmarks only: it shares no code with gendyn's derivation, with bench/rne.cpp or with the tests'
// reference; the model's numbers come from gendyn's loader (each Quantity's `.value`).
//
// It computes what the generated kernels compute, in their conventions (generated/solo12/
// solo12_model.hpp): coordinates the model's joints in order, after the base's on a floating base,
// q = (x, y, z, qx, qy, qz, qw, joints) (base origin in the world, unit quaternion base -> world),
// qd = (v, ω, joint rates) with v and ω of the base origin in base axes, qdd their time
// derivatives; tau's first six rows the force and moment on the base (base axes, about its
// origin); gravity (the model's, world axes) through the base orientation; the base link its own
// body. Reflected rotor inertia N² J_m on the joint's diagonal, friction on its rate, no tool wrench,
// a still fixed base. Symbolic parameters take their nominal values.

#include <vector>

#include <Eigen/Core>

#include "gendyn/model/robot_model.hpp"
#include "joint_drive.hpp"

namespace gendyn_bench {

namespace spatial {

// A spatial motion (angular; linear) or force (moment; force) vector, in a body's frame.
struct Motion {
  Eigen::Vector3d w, v;
};
struct Force {
  Eigen::Vector3d n, f;
};
// A rigid body's inertia about its frame's origin: mass, first moment h = m c, rotational inertia.
struct Inertia {
  double m = 0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
};
// An articulated-body inertia [[A, B], [Bᵀ, C]], acting on (angular; linear).
struct ArticulatedInertia {
  Eigen::Matrix3d A, B, C;
};

}  // namespace spatial

class NumericTree {
 public:
  // Throws std::invalid_argument if the model has coupled joints (mimic joints, transmissions) or
  // lists a joint before its parent.
  explicit NumericTree(const gendyn::model::RobotModel& model);

  int nq() const { return nq_; }
  int nv() const { return nv_; }

  // Out of line (rne_tree.cpp), like the generated kernels. Not const: each call works in the
  // object's preallocated storage (as Pinocchio's Data), so one object serves one thread.
  // tau = M(q) qdd + V + G + friction, by the recursive Newton-Euler algorithm over the tree.
  void inverse_dynamics(const double* q, const double* qd, const double* qdd, double* tau) noexcept;
  // M (nv x nv, row-major, both triangles, zeros between branches), composite-rigid-body algorithm.
  void mass_matrix(const double* q, double* M) noexcept;
  // V + G + friction: inverse dynamics at qdd = 0 (its own pass, without the qdd terms).
  void bias(const double* q, const double* qd, double* b) noexcept;
  // qdd = M⁻¹ (tau - V - G - friction) by the articulated-body algorithm (a 6x6 Cholesky solve at
  // a floating base's root).
  void forward_dynamics(const double* q, const double* qd, const double* tau, double* qdd) noexcept;

 private:
  using Mat3 = Eigen::Matrix3d;
  using Vec3 = Eigen::Vector3d;
  using Motion = spatial::Motion;
  using Force = spatial::Force;
  using Inertia = spatial::Inertia;
  using ArticulatedInertia = spatial::ArticulatedInertia;

  // Constant per body: its frame before the joint's motion in the parent body's frame (R0, p0), the
  // joint about / along the resulting z axis by q + offset.
  struct Joint {
    int parent = -1;  // parent body (-1: the base)
    Mat3 R0;
    Vec3 p0;
    bool prismatic = false;
    double offset = 0;
    Inertia body;  // about the body frame's origin
    Vec3 com;      // the same body by its centre of mass and
    Mat3 I_com;    // its rotational inertia about it, for moving it to the root frame
    JointDrive drive;  // rotor inertia and friction
  };

  // Per body, rewritten by every call. RNEA works in each body's own frame, as Pinocchio's rnea;
  // CRBA and ABA in the root frame (the base's, or the world's on a fixed base), as Pinocchio's
  // crba and aba do since 3.0: composite and articulated inertias are then summed, not
  // transformed, from child to parent, and no 6x6 congruence is needed.
  struct Work {
    Mat3 R;          // body axes -> parent axes
    Vec3 p;          // body origin in the parent frame
    Mat3 R_root;     // body axes -> root axes
    Vec3 p_root;     // body origin in the root frame
    Motion S;        // the joint's motion subspace, root frame
    Inertia I;       // CRBA: the composite inertia; ABA: the body's, root frame
    Motion v, a, c;  // RNEA: own frame; ABA: root frame (c = v × S qd)
    Force f;         // RNEA: the force across the joint; ABA: the bias force p^A
    ArticulatedInertia IA;
    Force U;  // ABA: I^A S
    double D = 0, u = 0;
  };

  void kinematics(const double* q) noexcept;
  // Every body's pose and motion subspace in the root frame, and (kInertia) its inertia there.
  template <bool kInertia>
  void root_kinematics() noexcept;
  template <bool kAcc>
  void rnea(const double* q, const double* qd, const double* qdd, double* tau) noexcept;

  bool floating_ = false;
  int n_ = 0, nq_ = 0, nv_ = 0;
  int joint_q_ = 0, joint_v_ = 0;  // where the joints' coordinates start in q (0 or 7) and qd (0 or 6)
  Vec3 gravity_;                   // world axes
  Inertia base_;                   // a floating base's own body
  std::vector<Joint> joints_;
  std::vector<Work> work_;
  // The base body's state (its frame, the root; a fixed base's only for the recursions' start).
  Mat3 base_R_;  // base axes -> world axes
  Motion base_vel_, base_acc_;
  Force base_force_;
  Inertia base_Ic_;
  ArticulatedInertia base_IA_;
};

}  // namespace gendyn_bench
