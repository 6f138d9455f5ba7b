#pragma once
// Symbolic expansion of a model with GiNaC: the transform list and a recursive Newton–Euler
// formulation of τ = M q̈ + V + G + F, kept unexpanded so that GiNaC's shared subtrees become a
// DAG when lowered (fully expanded sums of products blow up at 6 DOF).
//
// Symbols: joint inputs (q, qd, qdd, base_acc, f_ext, m_ext), symbolic parameters (runtime
// `Params`), and named constants: every non-zero model quantity that does not depend on a
// symbolic parameter becomes a symbol carrying its value and the text the user wrote ("L2/2"),
// so generated constants can name their origin. Zeros and right-angle trig are exact, so zero
// offsets, zero inertia products and 0/±90° twists vanish during the derivation itself.

#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "gendyn/ir/graph.hpp"
#include "gendyn/model/robot_model.hpp"

namespace gendyn::sym {

struct SymbolInfo {
  enum class Kind { kInput, kConstant } kind = Kind::kConstant;
  ir::Input input;    // kInput (joint inputs and symbolic parameters)
  double value = 0;   // kConstant
  std::string label;  // kConstant: symbolic origin
  std::string note;   // kConstant: what the generated code says beside it, if not the label
};

struct FrictionEx {
  bool present = false;
  bool has_band = false;
  GiNaC::ex viscous_pos, viscous_neg, coulomb_pos, coulomb_neg, band_velocity, band_slope;
};

using Vec = std::vector<GiNaC::ex>;

// One joint of the chain as the recursive algorithms see it: joint frame F_i (z = the joint axis,
// motion about or along z) relative to its parent's frame, and link i's inertial data in F_i about
// its origin (after regrouping when it was asked for). The recursions (crba, rnea) take the links
// of a tree in topological order (every parent before its children); a serial chain is the tree
// whose link i hangs from link i-1.
struct ChainLink {
  int parent = -1;                 // the link this one hangs from (its index; -1: the base)
  GiNaC::matrix R{3, 3}, p{3, 1};  // F_i's rotation and origin in the parent's frame (F_{i-1})
  GiNaC::ex mass;
  GiNaC::matrix h{3, 1}, I{3, 3};  // first moment m·c, inertia about the F_i origin
  bool revolute = true;
  GiNaC::ex rotor;  // reflected rotor inertia N² J_m (0 without a motor)
};

struct Derivation {
  int dof = 0;         // velocity coordinates nv (the kernels' qd): the floating base's six, then the independent joints
  int nq = 0;          // position coordinates (the kernels' q): nv, or nv + 1 with a floating base (its quaternion)
  // A floating base (model::Base::kFloating): q = (x, y, z, qx, qy, qz, qw, joints), qd = (v, ω in
  // base axes, joints); transforms and Jacobians are in world axes, the dynamics in base axes
  // (M and the bias do not depend on the base pose but through gravity), τ's first six rows the
  // wrench on the base.
  bool floating = false;
  bool coupled = false;  // some chain joints are coupled (mimic): chain, pre, post, offset have more
                         // joints than dof; the articulated-body algorithm and IK do not apply
  bool tree = false;     // the joints form a tree (ChainLink::parent): no closed-form IK (serial
                         // chains only, for now)
  // base->link frame 1..n (every chain joint), then the tool, then the model's named frames; 4x4
  std::vector<GiNaC::matrix> transforms;
  GiNaC::matrix M;                         // n x n, reflected rotor inertia included
  Vec V, G, F_wrench, F_base, tau;         // tau = M qdd + V + G (no friction)
  // Geometric Jacobian of the tool frame's origin, 6 x n, rows (v; ω): in base axes, and in the
  // tool frame's own axes.
  GiNaC::matrix J, J_tool;
  // The same (base axes) for the origin of every frame of `transforms`: columns of joints that do
  // not move the frame are zero.
  std::vector<GiNaC::matrix> J_frames;
  // Floating base: every frame's rotation in the base frame, and its Jacobian in base axes (the
  // local-axes Jacobians need no quaternion); empty on a fixed base (the ones above are those).
  std::vector<GiNaC::matrix> transforms_body, J_frames_body;
  // The centre of mass (world; base frame on a fixed base), its Jacobian (3 x n) and the centroidal
  // momentum matrix A_G (6 x n: linear momentum; angular momentum about the centre of mass), same axes.
  Vec com;
  GiNaC::matrix J_com, A_G;
  // dq/dt at (q, q̇), nq entries: q̇ itself on a fixed base; on a floating base the base origin's
  // world velocity R(quat) v and the quaternion's rate ½ quat ⊗ (ω, 0), then the joints' q̇. The
  // tangent along which J̇ and Ȧ_G are taken.
  Vec q_rate;
  std::vector<ChainLink> chain;
  std::vector<GiNaC::ex> gravity;  // base frame (floating base: world frame)
  // Floating base: the base body (mass, first moment and inertia about its origin, base axes; R
  // and p unused) and gravity in its axes, Rᵀg.
  ChainLink base;
  std::vector<GiNaC::ex> gravity_base;
  // The chain as inverse kinematics factors it: link frame i = link frame i-1 · pre[i] · motion_i ·
  // post[i], where motion_i = Rz(q_i + offset[i]) (revolute) or Tz(q_i + offset[i]) (prismatic);
  // the tool frame = link frame n · tool. pre, post and tool are constant 4x4 transforms.
  std::vector<GiNaC::matrix> pre, post;
  std::vector<GiNaC::ex> offset;
  GiNaC::matrix tool{4, 4};
  std::vector<FrictionEx> friction;
  std::vector<GiNaC::symbol> q, qd, qdd, base_acc, f_ext, m_ext;
  std::vector<std::pair<GiNaC::symbol, SymbolInfo>> symbols;  // every symbol that may appear
  std::vector<std::pair<std::string, double>> params;         // symbolic parameters: name, default
};

struct DeriveOptions {
  // Every link's mass m_i, first moment (mx_i, my_i, mz_i) = m·c and inertia about the link-frame
  // origin (Ixx_i … Izz_i, link-frame axes) become runtime parameters (identification, adaptive
  // control); their defaults are the model's values.
  bool symbolic_inertial = false;
  bool friction = true;  // false: drop every friction term
  // Regroup inertial parameters into base parameters before the dynamics (same M, V, G, F and τ,
  // fewer operations); see sym/regroup.hpp.
  bool regroup = true;
};

Derivation derive(const model::RobotModel& m, const DeriveOptions& opt = {});

}  // namespace gendyn::sym
