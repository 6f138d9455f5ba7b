#pragma once
// The validated, immutable description of a serial arm, as loaded from YAML or URDF. Every numeric field
// is a Quantity: the expression the user wrote (over named parameters) and its nominal value.
// Consumers that only need numbers (the numeric reference, the runtime) read `.value`; the
// symbolic layer reads `.expr` so that symbolic parameters stay symbolic.

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "gendyn/model/expr.hpp"

namespace gendyn::model {

struct SourcePos {
  int line = 0;    // 1-based; 0 = not from a file
  int column = 0;  // 1-based
};

struct Quantity {
  ExprPtr expr;        // never null after loading
  double value = 0.0;  // nominal value
  SourcePos pos;
  bool is_zero() const { return value == 0.0 && depends_on_symbolic == false; }
  bool depends_on_symbolic = false;  // true if expr refers (transitively) to a symbolic parameter
};

struct Parameter {
  std::string name;
  ExprPtr expr;
  double value = 0.0;
  bool symbolic = false;
  SourcePos pos;
};

enum class Convention { kDh, kMdh };
enum class JointType { kRevolute, kPrismatic };

struct Dh {
  Quantity a, alpha, d, theta, offset;  // the joint variable replaces theta (revolute) or d
};

// How a joint's geometry is given: by its DH row (in the model's convention), or (models read
// from URDF) by an explicit origin and axis.
enum class JointGeometry { kDh, kOrigin };

// The explicit form: the fixed transform from the parent link's frame to the joint frame
// (translation xyz, then R = Rz(yaw) Ry(pitch) Rx(roll)) and the joint's unit axis in the joint
// frame. Link i's frame is the joint frame after the motion (rotation about / translation along
// the axis by q + dh.offset), i.e. URDF's child link frame.
using Rotation = std::array<std::array<double, 3>, 3>;

// The multiple of π/2 nearest to angle v: how far v is from it, and its exact cos and sin (the
// loaders and the derivation take an angle within a model's snap tolerance as that right angle).
struct RightAngle {
  double distance;
  int cos, sin;
};
inline RightAngle nearest_right_angle(double v) {
  constexpr double kHalfPi = std::numbers::pi / 2;
  const double k = std::round(v / kHalfPi);
  static constexpr int kCos[4] = {1, 0, -1, 0}, kSin[4] = {0, 1, 0, -1};
  if (!std::isfinite(k)) return {std::numeric_limits<double>::infinity(), 1, 0};  // never a right angle
  // The quadrant by fmod, exact for every double (a cast of k to an integer overflows past 2^63).
  const double m = std::fmod(k, 4.0);
  const auto idx = static_cast<std::size_t>(m < 0 ? m + 4 : m);
  return {std::abs(v - k * kHalfPi), kCos[idx], kSin[idx]};
}

// A URDF joint's origin composed through fixed joints is kept as the rotation matrix itself
// (`rotation`, when `has_rotation`): rebuilding it from roll-pitch-yaw loses accuracy near ±90°
// pitch. `rpy` then only describes it (export, documentation).
struct JointOrigin {
  std::array<Quantity, 3> xyz;
  std::array<Quantity, 3> rpy;
  std::array<double, 3> axis{0.0, 0.0, 1.0};
  bool has_rotation = false;
  Rotation rotation{};
};

// How a chain joint moves with the others. A mimic joint (master >= 0) has no coordinate of its
// own: q_j = multiplier · q[master] + offset, `master` being an independent chain joint. Any joint
// may also be driven through a transmission (`plus`): its angle or displacement adds
// Σ coefficient · q[joint] over independent chain joints, e.g. the CRS arm's motor 3 turns its
// DH angle by θ3m − θ2m (plus = {{2, -1}} on joint 3 with the motor angles as coordinates).
struct Coupling {
  int master = -1;
  double multiplier = 1.0, offset = 0.0;
  std::vector<std::pair<int, double>> plus;
};

struct Limits {
  bool has_position = false, has_velocity = false, has_effort = false;
  Quantity lower, upper, velocity, effort;
};

// CRS-lab friction: q̇ > v_b: vp*q̇ + cp; q̇ < -v_b: vn*q̇ + cn; otherwise slope*q̇.
// Without a band (has_band == false): vp*q̇ + cp for q̇ > 0, vn*q̇ + cn for q̇ < 0, 0 at rest.
struct Friction {
  bool present = false;
  bool has_band = false;
  Quantity viscous_pos, viscous_neg, coulomb_pos, coulomb_neg, band_velocity, band_slope;
};

struct Motor {
  bool present = false;
  Quantity gear_ratio, rotor_inertia, torque_constant, back_emf, resistance, inductance;
};

struct Joint {
  std::string name;
  // The joint whose link this joint's parent link is (its index; -1: the base; kPreviousJoint, the
  // default: the joint before it, as in a serial chain). Joints are listed parents first; a
  // kinematic tree (URDF --kinematic-tree) has joints whose parent is an earlier one. Read it through
  // RobotModel::parent().
  static constexpr int kPreviousJoint = -2;
  int parent = kPreviousJoint;
  JointType type = JointType::kRevolute;
  Dh dh;  // with JointGeometry::kOrigin only dh.offset is used
  JointGeometry geometry = JointGeometry::kDh;
  JointOrigin origin;  // JointGeometry::kOrigin only
  Limits limits;
  Friction friction;
  Motor motor;
  Coupling coupling;
  SourcePos pos;
};

struct Inertia {
  Quantity xx, yy, zz, xy, xz, yz;  // tensor entries (xy = -∫xy dm), frame-i axes
};

struct Link {
  std::string name;
  Quantity mass;
  std::array<Quantity, 3> com;  // in frame i
  Inertia inertia;              // as written
  bool inertia_about_com = true;  // false: about the origin of frame i
  SourcePos pos;
};

struct Tool {
  std::array<Quantity, 3> xyz;
  std::array<Quantity, 3> rpy;  // R = Rz(yaw) Ry(pitch) Rx(roll)
  bool has_rotation = false;    // URDF: the composed rotation itself (as JointOrigin)
  Rotation rotation{};
  std::string name = "tool";    // the frame's name in kFrameNames (URDF: the tool link)
  int link = 0;  // the link frame it is fixed to (1-based, as NamedFrame::link); 0: the last one
};

// A frame rigidly attached to the chain (a URDF link merged into a moving link or the base, e.g.
// `flange`, `camera_link`): pose `xyz`, `rotation` relative to link frame `link` (0: the base).
struct NamedFrame {
  std::string name;
  int link = 0;
  std::array<double, 3> xyz{0.0, 0.0, 0.0};
  Rotation rotation{{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}}};
};

// How the root of the model moves (issue 16). kFixed: bolted to the world, the base frame is the
// world frame. kFloating: a free-flying root body (legged robots, humanoids): its pose is the first
// seven coordinates of q, (x, y, z) of the base origin in the world and the unit quaternion
// (qx, qy, qz, qw) of its orientation, and its twist the first six of qd, (v; ω): the base
// origin's velocity and the angular velocity, both in base axes (Pinocchio's free-flyer), so
// nq = nv + 1; gravity acts through the base's orientation.
enum class Base { kFixed, kFloating };
// The floating base's coordinates as the kernels, the generated headers and the reports name them:
// its pose (the first seven of q) and its twist (the first six of qd).
inline constexpr std::array<const char*, 7> kBasePoseNames = {"base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw"};
inline constexpr std::array<const char*, 6> kBaseTwistNames = {"base_vx", "base_vy", "base_vz", "base_wx", "base_wy", "base_wz"};

struct RobotModel {
  std::string name;
  std::string source_file;
  std::vector<std::string> source_files;  // every file the model was read from, for depfiles
  std::string hash;  // hex digest of the source bytes (goes into generated banners)
  Convention convention = Convention::kDh;
  std::array<Quantity, 3> gravity;
  std::vector<Parameter> parameters;  // in definition order
  std::vector<Joint> joints;
  std::vector<Link> links;  // links.size() == joints.size()
  Base base = Base::kFixed;
  // The root body's inertial data in the base frame (Base::kFloating only; a fixed base's never
  // moves): URDF's root link with everything fixed to it.
  Link base_link;
  Tool tool;
  // Frames beyond the link frames and the tool (URDF: every other link rigidly attached to the
  // chain); transforms() gives them after the tool, in this order.
  std::vector<NamedFrame> frames;
  // Angles within this of a multiple of π/2 are taken as exact right angles (0: keep every value).
  double snap_tolerance = 1e-9;
  std::vector<std::string> notes;  // for the user: what loading changed or chose (locked joints, ...)
  bool kernels_given = false;        // the model has a `kernels:` entry
  std::vector<std::string> kernels;  // then: the optional kernels it asks for

  int dof() const { return static_cast<int>(joints.size()); }
  bool floating() const { return base == Base::kFloating; }
  // The kernels' coordinates: nv velocity coordinates (the base twist, then the independent
  // joints) and nq position coordinates (the base pose, then the same joints).
  int nv() const { return static_cast<int>(independent_joints().size()) + (floating() ? 6 : 0); }
  int nq() const { return nv() + (floating() ? 1 : 0); }
  // Joint i's parent joint (-1: the base).
  int parent(std::size_t i) const {
    const int p = joints[i].parent;
    return p == Joint::kPreviousJoint ? static_cast<int>(i) - 1 : p;
  }
  // Some joint's parent is not the joint before it (a kinematic tree).
  bool is_tree() const {
    for (std::size_t i = 0; i < joints.size(); ++i)
      if (parent(i) != static_cast<int>(i) - 1) return true;
    return false;
  }
  // The link frame the tool is fixed to (1-based).
  int tool_link() const { return tool.link > 0 ? tool.link : dof(); }
  bool coupled() const {
    for (const auto& j : joints)
      if (j.coupling.master >= 0 || !j.coupling.plus.empty()) return true;
    return false;
  }
  // The independent joints (the kernels' coordinates q), in chain order: every joint but the
  // coupled ones. Without couplings, 0 .. dof()-1.
  std::vector<int> independent_joints() const {
    std::vector<int> r;
    for (std::size_t i = 0; i < joints.size(); ++i)
      if (joints[i].coupling.master < 0) r.push_back(static_cast<int>(i));
    return r;
  }
  const Parameter* find_parameter(const std::string& n) const {
    for (const auto& p : parameters)
      if (p.name == n) return &p;
    return nullptr;
  }
};

}  // namespace gendyn::model
