#pragma once
// bench_peers: the common face of the two third-party peers (KDL in peers_kdl.cpp, MuJoCo in
// peers_mujoco.cpp). Each peer is built once from a gendyn RobotModel and from the benchmark's
// pre-generated states (row k of each array is state k), and stores those states in its own
// types (KDL::JntArray; plain arrays for MuJoCo's copy into mjData). A timed call takes only the
// state's index, so the work of one call is exactly what a user of that library does per
// evaluation. The library types stay behind a pointer: this header includes neither KDL, Eigen
// nor MuJoCo, so bench_peers.cpp may be compiled with other flags than the glue (KDL's glue is
// always compiled for baseline x86-64; see CMakeLists.txt).
//
// Every operation returns the library's status (0 = success) and leaves its result inside the
// peer; result() copies the result of the last call of that operation out, for the agreement check.

#include <cstddef>
#include <memory>
#include <string>

#include "gendyn/model/robot_model.hpp"

namespace gendyn_bench {

struct PeerStates {
  std::size_t count = 0;  // number of states
  const double* q = nullptr;    // count x dof
  const double* qd = nullptr;   // count x dof
  const double* qdd = nullptr;  // count x dof (inverse dynamics)
  const double* tau = nullptr;  // count x dof (forward dynamics)
};

enum class PeerOp { kInverseDynamics, kMassMatrix, kGravity, kForwardDynamics };

class KdlPeer {
 public:
  // Throws std::runtime_error if the chain cannot be built.
  KdlPeer(const gendyn::model::RobotModel& model, const PeerStates& states);
  ~KdlPeer();
  KdlPeer(const KdlPeer&) = delete;
  KdlPeer& operator=(const KdlPeer&) = delete;

  int inverse_dynamics(std::size_t i);   // ChainIdSolver_RNE::CartToJnt(q, qd, qdd, zero wrenches)
  int mass_matrix(std::size_t i);        // ChainDynParam::JntToMass(q)
  int gravity(std::size_t i);            // ChainDynParam::JntToGravity(q)
  int forward_dynamics(std::size_t i);   // ChainFdSolver_RNE::CartToJnt(q, qd, tau, zero wrenches)
  // tau, M (row-major dof x dof), G or qdd of the last call of `op`.
  void result(PeerOp op, double* out) const;
  static std::string version();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class MujocoPeer {
 public:
  // Loads to_mjcf(model) through a temporary file. Throws std::runtime_error if MuJoCo rejects it.
  MujocoPeer(const gendyn::model::RobotModel& model, const PeerStates& states);
  ~MujocoPeer();
  MujocoPeer(const MujocoPeer&) = delete;
  MujocoPeer& operator=(const MujocoPeer&) = delete;

  int inverse_dynamics(std::size_t i);   // qpos, qvel, qacc <- state; mj_inverse -> qfrc_inverse
  int mass_matrix(std::size_t i);        // qpos <- q; mj_kinematics, mj_comPos, mj_crb, mj_fullM
  int gravity(std::size_t i);            // qpos <- q, qvel = 0; mj_kinematics, mj_comPos, mj_comVel, mj_rne(flg_acc=0)
  int forward_dynamics(std::size_t i);   // qpos, qvel, qfrc_applied <- state; mj_forward -> qacc
  void result(PeerOp op, double* out) const;
  // Active constraint rows after the last call (must stay 0: free-space dynamics only).
  int constraint_rows() const;
  static std::string version();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gendyn_bench
