#pragma once
// Independent numeric reference for gendyn's generated kernels: forward kinematics and the
// recursive Newton–Euler algorithm (Craig, "Introduction to Robotics", ch. 6), in plain Eigen.
// It reads only the nominal `.value` of every Quantity and shares no code or derivation with the
// symbolic generator, so agreement between the two is evidence that both are right.
//
// Conventions (the contract of the generated kernels):
//   * frames: base = frame 0, frame i is rigidly attached to link i, the tool frame follows
//     frame n through the model's fixed tool transform;
//   * gravity `g` is the model's gravity vector in the base frame (e.g. [0, 0, -9.81]);
//   * a tool wrench (f, m) is the force/moment the tool exerts on its environment, expressed in
//     the tool frame, moment about the tool-frame origin (Craig's f_{n+1}, n_{n+1});
//   * the dynamics split is  tau = M(q) qdd + V(q, qd) + G(q) + F(q, qd, base_acc, f, m).

#include <Eigen/Dense>
#include <cstdint>
#include <random>
#include <vector>

#include "gendyn/model/robot_model.hpp"

namespace gendyn_test::ref {

// Per-joint friction, CRS-lab model (see docs/model_format.md).
struct RefFriction {
  bool present = false;
  bool has_band = false;
  double viscous_pos = 0.0, viscous_neg = 0.0;
  double coulomb_pos = 0.0, coulomb_neg = 0.0;
  double band_velocity = 0.0, band_slope = 0.0;  // slope already defaulted when not written
};

struct RefJoint {
  bool prismatic = false;
  // Constant DH numbers; the joint variable replaces theta (revolute) or d (prismatic), so the
  // corresponding field here is unused.
  double a = 0.0, alpha = 0.0, d = 0.0, theta = 0.0, offset = 0.0;
  bool has_position_limits = false;
  double lower = 0.0, upper = 0.0;
  RefFriction friction;
  double rotor_inertia_reflected = 0.0;  // N^2 * J_m (0 without a motor)
  // A_i = before * Rz(theta) Tz(d) * after. The middle factor is the joint itself (its axis is z
  // through the origin of the intermediate frame); `before` is fixed to link i-1, `after` to
  // link i. Standard DH: before = I, after = Tx(a) Rx(alpha); modified: before = Rx(alpha) Tx(a),
  // after = I.
  // Explicit origin (URDF): before = origin * Q, after = Q^T for any rotation Q taking z to the
  // joint axis (here Eigen's FromTwoVectors), so link frame i = origin * motion about the axis.
  Eigen::Matrix4d before = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d after = Eigen::Matrix4d::Identity();
  bool explicit_origin = false;  // geometry from before/after instead of the DH numbers
};

struct RefLink {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();          // in frame i
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();  // about the COM, frame-i axes
};

struct RefArm {
  explicit RefArm(const gendyn::model::RobotModel& model);

  int dof = 0;
  gendyn::model::Convention convention = gendyn::model::Convention::kDh;
  std::vector<RefJoint> joints;
  std::vector<RefLink> links;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();   // base frame
  Eigen::Matrix4d tool = Eigen::Matrix4d::Identity();  // frame n -> tool frame
};

// ---- Elementary homogeneous transforms -------------------------------------------------------
Eigen::Matrix4d rot_x(double angle);
Eigen::Matrix4d rot_y(double angle);
Eigen::Matrix4d rot_z(double angle);
Eigen::Matrix4d trans_x(double dist);
Eigen::Matrix4d trans_z(double dist);
// URDF origin: translation xyz, rotation R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix4d xyz_rpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

// ---- Kinematics ------------------------------------------------------------------------------
// ^{i-1}T_i for joint index i = 0..n-1 (joint i+1 in 1-based textbook numbering) at q_i.
Eigen::Matrix4d joint_transform(const RefArm& arm, int i, double q_i);
// Base -> frame i for i = 1..n, then base -> tool: n+1 matrices.
std::vector<Eigen::Matrix4d> transforms(const RefArm& arm, const Eigen::VectorXd& q);

// ---- Newton–Euler ----------------------------------------------------------------------------
// Rigid-body joint forces (no friction, no rotor inertia). `base_acc_v0` is Craig's v̇_0: the
// linear acceleration given to the base (use -g to include gravity). `f_tool`, `m_tool`: the
// wrench the tool exerts on its environment (tool frame, about the tool origin).
Eigen::VectorXd rnea(const RefArm& arm, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                     const Eigen::VectorXd& qdd, const Eigen::Vector3d& base_acc_v0,
                     const Eigen::Vector3d& f_tool, const Eigen::Vector3d& m_tool);

// ---- The pieces, with the exact semantics of the generated kernels ----------------------------
// M(q): rigid-body mass matrix plus N_i^2 J_m,i on the diagonal.
Eigen::MatrixXd mass_matrix(const RefArm& arm, const Eigen::VectorXd& q);
// V(q, qd): Coriolis and centrifugal forces.
Eigen::VectorXd coriolis(const RefArm& arm, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
// G(q): gravity forces for the model's gravity vector.
Eigen::VectorXd gravity(const RefArm& arm, const Eigen::VectorXd& q);
// Per-joint friction forces at joint velocities qd.
Eigen::VectorXd friction(const RefArm& arm, const Eigen::VectorXd& qd);
// J^T [f; m] for a tool wrench (f, m) in the tool frame.
Eigen::VectorXd wrench_term(const RefArm& arm, const Eigen::VectorXd& q, const Eigen::Vector3d& f,
                            const Eigen::Vector3d& m);
// Forces caused by a base linear acceleration `base_acc` (base frame), gravity excluded.
Eigen::VectorXd base_acc_term(const RefArm& arm, const Eigen::VectorXd& q,
                              const Eigen::Vector3d& base_acc);
// F = friction(qd) + wrench_term(q, f, m) + base_acc_term(q, base_acc).
Eigen::VectorXd force_term(const RefArm& arm, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                           const Eigen::Vector3d& base_acc, const Eigen::Vector3d& f_ext,
                           const Eigen::Vector3d& m_ext);
// tau = M qdd + V + G + friction, computed as a single RNEA pass plus friction plus rotor term.
Eigen::VectorXd inverse_dynamics(const RefArm& arm, const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd);

// ---- Energies (independent of the RNEA recursion) -------------------------------------------
// P = -sum_i m_i g^T p_ci.
double potential_energy(const RefArm& arm, const Eigen::VectorXd& q);
// Sum of 1/2 m v_c^2 + 1/2 w^T I_c w over links (velocities from the geometric Jacobian of the
// forward kinematics) plus 1/2 N^2 J_m qd_i^2 per motor.
double kinetic_energy(const RefArm& arm, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

// ---- Utilities shared by the model-generic test suites ----------------------------------------
// max|a - b| / max(1, max|b|): relative for large quantities, absolute for small ones.
double rel_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

// Generated kernels write matrices row-major into flat buffers; T holds frames consecutive 4x4s.
Eigen::MatrixXd from_row_major(const double* data, int rows, int cols);
std::vector<Eigen::Matrix4d> transforms_from_buffer(const double* data, int frames);

// Random joint states, reproducible for a fixed seed.
class StateSampler {
 public:
  StateSampler(const RefArm& arm, std::uint64_t seed) : arm_(arm), rng_(seed) {}
  // Within position limits when given; else revolute in [-pi, pi], prismatic in [0, 0.5].
  Eigen::VectorXd q();
  // In [-2, 2], keeping at least kEdgeGap away from friction discontinuities and band edges.
  Eigen::VectorXd qd();
  Eigen::VectorXd qdd();                    // in [-5, 5]
  Eigen::Vector3d vec3(double half_range);  // each component in [-half_range, half_range]
  double uniform(double lo, double hi);

  static constexpr double kEdgeGap = 1e-6;

 private:
  const RefArm& arm_;
  std::mt19937_64 rng_;
};

}  // namespace gendyn_test::ref
