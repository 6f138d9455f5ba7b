#pragma once
// The benchmarks' numeric baseline: a plain recursive Newton-Euler inverse dynamics on fixed-size
// Eigen types, evaluated with numbers at run time (no code generation). It is written here, for
// the benchmarks only, and shares no code with gendyn's derivation or with the tests' reference;
// the model's numbers come from gendyn's YAML loader (each Quantity's `.value`).
//
// It computes what a generated `inverse_dynamics` computes: tau = M(q) qdd + V(q, qd) + G(q) +
// friction(qd), with the reflected rotor inertia N^2 J_m on the diagonal of M, no external wrench
// and a still base. Symbolic parameters take their nominal values.

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "gendyn/model/robot_model.hpp"
#include "joint_drive.hpp"

namespace gendyn_bench {

template <int N>
class NumericRne {
 public:
  // Throws std::invalid_argument if the model does not have N joints.
  explicit NumericRne(const gendyn::model::RobotModel& model);

  // Out of line (rne.cpp), like the generated kernels, so the benchmark loop calls it.
  void inverse_dynamics(const double* q, const double* qd, const double* qdd, double* tau) const noexcept;

 private:
  using Mat3 = Eigen::Matrix3d;
  using Vec3 = Eigen::Vector3d;

  // Joint i moves about/along z of its "joint frame" J_i; J_i = J_{i-1} * fixed_i * Rz(theta) Tz(d).
  // For mdh J_i is frame i; for dh J_i = frame_{i-1} * Rz(theta) Tz(d) and link i (attached to
  // frame i = J_i * Tx(a_i) Rx(alpha_i)) is re-expressed in J_i at load time.
  struct Joint {
    Mat3 fixed_R;  // rotation of the fixed part J_{i-1} -> J_i (before the joint motion)
    Vec3 fixed_p;  // its translation, in J_{i-1}
    bool prismatic = false;
    double theta0 = 0;  // revolute: theta = q + theta0; prismatic: theta = theta0
    double d0 = 0;      // prismatic: d = q + d0;        revolute: d = d0
    double mass = 0;
    Vec3 com;     // in J_i
    Mat3 inertia; // about the centre of mass, J_i axes
    JointDrive drive;  // rotor inertia and friction
  };

  std::array<Joint, N> joints_;
  Vec3 base_acc_;  // -gravity: the base's fictitious upward acceleration
};

extern template class NumericRne<3>;
extern template class NumericRne<6>;

}  // namespace gendyn_bench
