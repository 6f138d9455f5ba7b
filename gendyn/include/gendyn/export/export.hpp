#pragma once
// Export of a gendyn model to other robot-description formats, for cross-checking the generated
// kernels against third-party dynamics libraries (MuJoCo reads MJCF; KDL and most ROS tools read
// URDF). Only nominal values (`Quantity::value`) are exported: symbolic parameters take their
// defaults.
//
// What the formats can hold:
//   * MJCF (MuJoCo): bodies nested per link with their frames at the DH link frames, hinge/slide
//     joints (axis = z of the joint frame, placed in the body frame), inertial (pos = COM,
//     quat + diaginertia of the principal axes about the COM), armature = N^2 J_m for joints with
//     a motor, gravity, joint ranges, and a site "tool" at the tool frame.
//   * URDF: links at the *joint* frames (URDF puts a joint's axis through its child link's frame
//     origin, so standard-DH link frames cannot be the URDF link frames; the fixed offset between
//     them goes into each link's inertial origin and the next joint's origin), revolute /
//     continuous / prismatic joints along z, inertial origin + full tensor, limits, and a fixed
//     child link "<model>_tool" at the tool frame.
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

// Link i's inertia tensor about its COM (row-major, frame-i axes), converting from "about the
// origin" by the parallel-axis theorem when needed.
std::array<double, 9> inertia_about_com(const model::RobotModel& m, int i);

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
