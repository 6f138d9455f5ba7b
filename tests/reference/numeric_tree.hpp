#pragma once
// Independent numeric reference for the kernels of kinematic trees, floating and planar bases
// (issue 16): Featherstone's spatial-vector algorithms ("Rigid Body Dynamics Algorithms", 2008:
// RNEA ch. 5, CRBA ch. 6) over the model's tree, in plain Eigen. Like reference/numeric_rnea.hpp
// it reads only the nominal `.value` of every Quantity and the model's structure, and shares no
// code with gendyn's sym/ or ir/ layers.
//
// Conventions (the contract of the generated kernels, see generated/solo12/solo12_model.hpp):
//   * coordinates: the independent joints (a mimic joint has none: q_j = a q_master + b, and a
//     transmission adds Σ c q_k), after the base's on a floating base: q = (x, y, z, qx, qy, qz,
//     qw, joints), qd = (v, ω) of the base origin in base axes, then the joints; qdd their rates.
//     Results are projected by virtual work: τ = Gᵀ τ_f, M = Gᵀ M_f G, J = J_f G, G = ∂q_f/∂q;
//   * τ's first six rows on a floating base: the force and moment on the base (base axes, about
//     its origin); gravity (world axes) acts through the base orientation;
//   * rotor inertia N² J_m: a motor turns with its joint's own coordinate (a transmission moves
//     the joint, not the motor), so it adds N² J_m to that coordinate's diagonal of M; a mimic
//     joint's rotor turns with the joint (reaching M as a² N² J_m); friction acts on the
//     independent coordinates' velocities only (a mimic joint's friction is not modelled);
//   * frames, in transforms() order: the link frame of every chain joint, the tool, the named
//     frames; poses and Jacobians in world axes (a fixed base's frame is the world), Jacobian
//     rows (frame-origin velocity; angular velocity), columns the velocity coordinates;
//   * centre of mass and centroidal momentum: the links' bodies (and a floating base's own),
//     world axes, angular momentum about the centre of mass; the motors' rotors are not in them.
// A planar base is three leading joints of the model and needs nothing special here.

#include <Eigen/Dense>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "gendyn/model/robot_model.hpp"
#include "reference/numeric_rnea.hpp"

namespace gendyn_test::ref {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

struct TreeJoint {
  std::string name;
  int parent = -1;  // parent joint (-1: the base)
  bool prismatic = false;
  // Link frame = parent's link frame · before · motion(x) · after, the motion a rotation about /
  // translation along `axis` (unit, in the frame parent · before) by x = q_f + offset.
  Eigen::Matrix4d before = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d after = Eigen::Matrix4d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  Vector6d S = Vector6d::Zero();  // motion subspace in the link's own coordinates, (angular; linear)
  double rotor = 0.0;             // N² J_m
  bool independent = false;
  bool has_position_limits = false;
  double lower = 0.0, upper = 0.0;
  RefFriction friction;  // used on independent joints only
};

struct TreeBody {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();          // in the body's frame
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();  // about the COM, body axes
  Matrix6d spatial = Matrix6d::Zero();                    // about the body frame's origin
};
// A body from its ten inertial parameters in its own frame: m, h = m c and I about the origin.
TreeBody body_from_parameters(double m, const Eigen::Vector3d& h, const Eigen::Matrix3d& io);

// A frame of transforms(): fixed to body `body` (a joint's link; -1 the base) by `offset`.
struct TreeFrame {
  std::string name;
  int body = -1;
  Eigen::Matrix4d offset = Eigen::Matrix4d::Identity();
};

struct RefTree {
  explicit RefTree(const gendyn::model::RobotModel& model);

  bool floating = false;
  int nj = 0;         // chain joints (= links)
  int n = 0;          // independent joints
  int base_dof = 0;   // 6 on a floating base, else 0
  int nv = 0, nq = 0;
  std::vector<TreeJoint> joints;
  std::vector<TreeBody> links;
  TreeBody base;                  // floating base only
  std::vector<int> independent;   // the joint of each joint coordinate
  Eigen::MatrixXd coupling;       // nj x n: q_f = coupling q_joints + coupling_offset
  Eigen::VectorXd coupling_offset;
  Eigen::MatrixXd rotor_rate;     // nj x n: each joint's rotor turns at N (rotor_rate q̇) (its own coordinate)
  std::vector<TreeFrame> frames;  // transforms() order
  int tool_frame = 0;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  // world axes
  double mass = 0.0;  // of the bodies in center_of_mass()
};

// ---- Kinematics -----------------------------------------------------------------------------
// World pose of the base and of every link, and of every frame of transforms().
Eigen::Matrix4d base_pose(const RefTree& tree, const Eigen::VectorXd& q);
std::vector<Eigen::Matrix4d> link_poses(const RefTree& tree, const Eigen::VectorXd& q);
std::vector<Eigen::Matrix4d> transforms(const RefTree& tree, const Eigen::VectorXd& q);
// Every frame's 6 x nv Jacobian, world axes, by the spatial motion-subspace columns of each body.
std::vector<Eigen::MatrixXd> frame_jacobians(const RefTree& tree, const Eigen::VectorXd& q);
// J̇ q̇ of frame f (world axes): its origin's acceleration and angular acceleration at qdd = 0.
Vector6d frame_bias_acceleration(const RefTree& tree, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int f);
// q advanced by dt at constant velocity coordinates qd (the base by its twist, the quaternion
// kept unit): the motion that finite differences along qd follow.
Eigen::VectorXd integrate(const RefTree& tree, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double dt);

// ---- Dynamics (generated-kernel semantics, see the conventions above) -----------------------
// τ = M qdd + V + G + friction, by RNEA over the whole tree (rotor terms added, then projected).
Eigen::VectorXd inverse_dynamics(const RefTree& tree, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                 const Eigen::VectorXd& qdd);
// M by the composite-rigid-body algorithm, plus the rotors.
Eigen::MatrixXd mass_matrix(const RefTree& tree, const Eigen::VectorXd& q);
// The rotors' share of M over the joint coordinates (n x n): Σ N² J_m rᵢᵀ rᵢ, rᵢ = rotor_rate's row i.
Eigen::MatrixXd rotor_inertia(const RefTree& tree);
Eigen::VectorXd coriolis(const RefTree& tree, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
Eigen::VectorXd gravity(const RefTree& tree, const Eigen::VectorXd& q);
Eigen::VectorXd friction(const RefTree& tree, const Eigen::VectorXd& qd);
// Inverse dynamics at qdd = 0: V + G + friction.
Eigen::VectorXd bias(const RefTree& tree, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
// dynamics()' F: friction + J_toolᵀ [f; m] (tool axes) + the base acceleration's share (a fixed
// base's linear acceleration, base axes; a floating base's acceleration is qdd's, so none).
Eigen::VectorXd force_term(const RefTree& tree, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                           const Eigen::Vector3d& base_acc, const Eigen::Vector3d& f_ext, const Eigen::Vector3d& m_ext);
// qdd solving M qdd = τ − bias.
Eigen::VectorXd forward_dynamics(const RefTree& tree, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                 const Eigen::VectorXd& tau);

// ---- Centre of mass and centroidal momentum -------------------------------------------------
struct CenterOfMass {
  Eigen::Vector3d c;
  Eigen::MatrixXd J;  // 3 x nv
};
CenterOfMass center_of_mass(const RefTree& tree, const Eigen::VectorXd& q);
struct CentroidalMomentum {
  Eigen::MatrixXd A;  // 6 x nv: (linear; angular about the COM) = A qd
  Vector6d Adqd;      // Ȧ qd: the momentum's rate at qdd = 0, from the bodies' net spatial forces
};
CentroidalMomentum centroidal_momentum(const RefTree& tree, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

// ½ Σ vᵢᵀ Iᵢ vᵢ over the moving bodies (spatial velocities) plus ½ N² J_m q̇_f² per rotor.
double kinetic_energy(const RefTree& tree, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

// Random states, reproducible for a fixed seed: joints within their limits (else revolute in
// [-π, π], prismatic in [-0.5, 0.5]), a floating base within [-1, 1]³ with a uniformly random unit
// quaternion; velocities in [-2, 2] away from friction edges, accelerations in [-5, 5].
class TreeSampler {
 public:
  TreeSampler(const RefTree& tree, std::uint64_t seed) : tree_(tree), rng_(seed) {}
  Eigen::VectorXd q();
  Eigen::VectorXd qd();
  Eigen::VectorXd qdd();
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }

 private:
  const RefTree& tree_;
  std::mt19937_64 rng_;
};

}  // namespace gendyn_test::ref
