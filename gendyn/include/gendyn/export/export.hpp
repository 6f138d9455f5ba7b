#pragma once
// Export of a gendyn model to other robot-description formats, for cross-checking the generated
// kernels against third-party dynamics libraries (MuJoCo reads MJCF; KDL and most ROS tools read
// URDF). Only nominal values (`Quantity::value`) are exported: symbolic parameters take their
// defaults.
//
// What the formats can hold:
//   * MJCF (MuJoCo): bodies nested per link following each joint's parent (a serial chain, or a
//     kinematic tree: RobotModel::is_tree()), their frames at the model's link frames; hinge/slide
//     joints (axis = z of the joint frame, placed in the body frame), inertial (pos = COM,
//     quat + diaginertia of the principal axes about the COM; never fullinertia, which MuJoCo 2.2
//     diagonalises only to ~1e-8), armature = N^2 J_m for joints with a motor, gravity, joint
//     ranges; a site named like the tool frame (`tool` for a YAML model) and one per named frame
//     (feet, flanges, the URDF's fixed links) in the body of the link it is fixed to, those fixed
//     to the base in the worldbody.
//   * URDF: links at the *joint* frames for DH joints (URDF puts a joint's axis through its child
//     link's frame origin, so standard-DH link frames cannot be the URDF link frames; the fixed
//     offset between them goes into each link's inertial origin and the next joint's origin), axis
//     z; a joint with an explicit origin (a model read from URDF) keeps its link frame and axis, so
//     its frames survive a round trip exactly. Revolute / continuous / prismatic joints following
//     each joint's parent, inertial origin + full tensor, limits, a fixed child link at the tool
//     frame (named like the tool frame, or "<model>_tool" for the default name `tool`) and one per
//     named frame. The root link is "<model>_base" on a fixed base.
//
// Bases (issue 16):
//   * Floating (RobotModel::floating()): MJCF: the root body, named like the base link and with
//     its inertia, carries a <freejoint/> (MuJoCo's qpos (p, w, x, y, z) and qvel (ṗ in world
//     axes, ω in body axes) differ from gendyn's q and qd; see tests/oracles/test_export_tree.cpp).
//     URDF cannot say that its root floats: the root link is written as the base link with its
//     inertia, and a comment says that `--base floating` (with `--kinematic-tree` for a tree)
//     restores the model on reading.
//   * Planar (the loader's `base: planar`: joints base_x, base_y prismatic and base_yaw revolute
//     leading the chain, the first two links massless carriages; detected by that structure, see
//     detail::planar_base): MJCF puts the three joints in ONE body, the root link's, as slide,
//     slide, hinge (MuJoCo applies a body's joints in order), so no massless body is needed and the
//     dynamics are exact; the carriages' frames are not bodies (MuJoCo's anchors of base_y and
//     base_yaw sit at those joints' origins in them). URDF writes the carriages as links of mass
//     0 (as gendyn's own; KDL and gendyn's loader take them, MuJoCo's URDF reader does not: use
//     the MJCF) on the three joints, so the exported URDF reads back with the default fixed base
//     to the same model, joint for joint (an exact round trip, where writing the root alone
//     would need `--base planar` again); `--base planar` must NOT be given again on reading.
//   Elsewhere a massless moving link is raised to a 1e-14 mass in the MJCF (MuJoCo rejects
//   massless moving bodies), with a comment.
//
// Couplings: every joint is written as a joint of its own (a mimic joint is a degree of freedom
// to MuJoCo and KDL). A mimic coupling (q_j = multiplier q_master + offset) is also written as an
// MJCF joint equality (polycoef = offset multiplier; a soft constraint MuJoCo enforces when
// constraints are enabled, none when they are disabled as in the oracle tests, which map MuJoCo's
// joints onto the kernels' coordinates themselves) and as URDF <mimic>, which gendyn's loader
// reads back as the coupling. A transmission (Coupling::plus) has no counterpart in either
// format: left out, with a comment.
//
// Neither format can express the CRS-lab friction model (asymmetric viscous/Coulomb with a
// stiction band): it is left out, with a comment in the output. URDF also has no gravity and no
// rotor inertia (armature); those are left out of the URDF with a comment too. Velocity and effort
// limits have no MuJoCo 2.2 counterpart on a joint and are left out of the MJCF.
//
// Output is deterministic: 17 significant digits, no timestamps; a comment header names the
// model, its source hash and the gendyn version.

#include <array>
#include <string>
#include <string_view>

#include "gendyn/model/robot_model.hpp"

namespace gendyn::exporter {

enum class Format { kMjcf, kUrdf };

// MuJoCo MJCF (<mujoco> document), loadable with mj_loadXML.
std::string to_mjcf(const model::RobotModel& m);
// URDF (<robot> document), loadable with urdf::parseURDF.
std::string to_urdf(const model::RobotModel& m);

// Dispatch on `f`.
std::string to_format(const model::RobotModel& m, Format f);
// "mjcf" | "urdf" (also accepts "xml" for MJCF); returns false for anything else.
bool parse_format(std::string_view name, Format& out);
// File-name extension, including the dot: ".xml" (MJCF) or ".urdf".
const char* file_extension(Format f);
// Name of the format: "mjcf" or "urdf".
const char* format_name(Format f);

// ---- Shared numeric helpers (also used by tests) ----------------------------------------------
namespace detail {

// A rigid transform: R row-major, then p.
struct Pose {
  std::array<double, 9> r{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::array<double, 3> p{0, 0, 0};
};

Pose compose(const Pose& a, const Pose& b);
Pose inverse(const Pose& a);
// Unit quaternion (w, x, y, z) of a rotation, w >= 0.
std::array<double, 4> quat_wxyz(const std::array<double, 9>& r);
// URDF roll, pitch, yaw with R = Rz(yaw) Ry(pitch) Rx(roll).
std::array<double, 3> rpy(const std::array<double, 9>& r);

// Joint i's frame decomposition (see numeric reference): A_i(q) = before * Rz(theta) Tz(d) * after.
Pose before(const model::RobotModel& m, int i);
Pose after(const model::RobotModel& m, int i);
// Rz(theta) Tz(d) at q = 0 (revolute: theta = offset; prismatic: d = offset).
Pose joint_motion_at_zero(const model::RobotModel& m, int i);
// A_i(0).
Pose link_transform_at_zero(const model::RobotModel& m, int i);
// Frame n -> tool frame.
Pose tool_pose(const model::RobotModel& m);

// A named frame's pose in its link frame.
Pose frame_pose(const model::NamedFrame& f);

// Link i's inertia tensor about its COM (row-major, frame-i axes), converting from "about the
// origin" by the parallel-axis theorem when needed.
std::array<double, 9> inertia_about_com(const model::RobotModel& m, int i);
std::array<double, 9> inertia_about_com(const model::Link& l);

// The loader's planar base: joints 0, 1 prismatic and 2 revolute, each the parent of the next
// only, links 0 and 1 massless (mass and inertia exactly 0), no tool or named frame on them, on
// a fixed base. The exporters then merge the carriages into the root link's body (MJCF).
bool planar_base(const model::RobotModel& m);

// URDF: the offset X_i from link i's URDF frame to its model frame (DH: after_i; explicit
// origin: identity), and joint i's axis in its URDF child frame (DH: z; explicit: its axis).
Pose urdf_link_offset(const model::RobotModel& m, int i);
std::array<double, 3> urdf_axis(const model::RobotModel& m, int i);
// The URDF link names of the root and of the tool frame.
std::string urdf_root_link(const model::RobotModel& m);
std::string urdf_tool_link(const model::RobotModel& m);
// A named frame that is the URDF root link itself (fixed to the base at its origin, named like it):
// not written again.
bool is_root_frame(const model::RobotModel& m, const model::NamedFrame& f);

// Principal decomposition I = R diag(d) R^T with R a proper rotation (exact symmetric
// eigen-decomposition). quat is R as (w, x, y, z).
struct Principal {
  std::array<double, 3> diag{0, 0, 0};
  std::array<double, 4> quat{1, 0, 0, 0};
};
Principal principal(const std::array<double, 9>& inertia);

// Reflected rotor inertia N^2 J_m (0 without a motor).
double armature(const model::RobotModel& m, int i);

// %.17g, with -0 written as 0.
std::string num(double x);
// XML attribute/comment-safe text (escapes & < > " and "--").
std::string xml_escape(std::string_view s);
// The comment header shared by both formats (without the XML declaration).
std::string header_comment(const model::RobotModel& m, const char* format);

}  // namespace detail
}  // namespace gendyn::exporter
