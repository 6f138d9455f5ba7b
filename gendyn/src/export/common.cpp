// Numeric helpers shared by the MJCF and URDF exporters.
#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

#include "gendyn/driver.hpp"
#include "gendyn/export/export.hpp"

namespace gendyn::exporter {

std::string to_format(const model::RobotModel& m, Format f) {
  return f == Format::kMjcf ? to_mjcf(m) : to_urdf(m);
}

bool parse_format(std::string_view name, Format& out) {
  if (name == "mjcf" || name == "xml") {
    out = Format::kMjcf;
    return true;
  }
  if (name == "urdf") {
    out = Format::kUrdf;
    return true;
  }
  return false;
}

const char* file_extension(Format f) { return f == Format::kMjcf ? ".xml" : ".urdf"; }
const char* format_name(Format f) { return f == Format::kMjcf ? "mjcf" : "urdf"; }

namespace detail {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using model::Convention;
using model::JointType;

Matrix3d mat(const std::array<double, 9>& r) {
  Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r[static_cast<std::size_t>(3 * i + j)];
  return m;
}

std::array<double, 9> arr(const Matrix3d& m) {
  std::array<double, 9> r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[static_cast<std::size_t>(3 * i + j)] = m(i, j);
  return r;
}

Pose rot_x(double a) {
  Pose t;
  const double c = std::cos(a), s = std::sin(a);
  t.r = {1, 0, 0, 0, c, -s, 0, s, c};
  return t;
}
Pose rot_y(double a) {
  Pose t;
  const double c = std::cos(a), s = std::sin(a);
  t.r = {c, 0, s, 0, 1, 0, -s, 0, c};
  return t;
}
Pose rot_z(double a) {
  Pose t;
  const double c = std::cos(a), s = std::sin(a);
  t.r = {c, -s, 0, s, c, 0, 0, 0, 1};
  return t;
}
Pose trans(double x, double y, double z) {
  Pose t;
  t.p = {x, y, z};
  return t;
}

const model::Joint& joint(const model::RobotModel& m, int i) {
  return m.joints.at(static_cast<std::size_t>(i));
}

}  // namespace

Pose compose(const Pose& a, const Pose& b) {
  const Matrix3d ra = mat(a.r), rb = mat(b.r);
  const Vector3d p = ra * Vector3d(b.p[0], b.p[1], b.p[2]) + Vector3d(a.p[0], a.p[1], a.p[2]);
  Pose out;
  out.r = arr(ra * rb);
  out.p = {p.x(), p.y(), p.z()};
  return out;
}

Pose inverse(const Pose& a) {
  const Matrix3d rt = mat(a.r).transpose();
  const Vector3d p = -(rt * Vector3d(a.p[0], a.p[1], a.p[2]));
  Pose out;
  out.r = arr(rt);
  out.p = {p.x(), p.y(), p.z()};
  return out;
}

std::array<double, 4> quat_wxyz(const std::array<double, 9>& r) {
  Eigen::Quaterniond q(mat(r));
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return {q.w(), q.x(), q.y(), q.z()};
}

std::array<double, 3> rpy(const std::array<double, 9>& r) {
  // R = Rz(y) Ry(p) Rx(r): R20 = -sin p, R21 = cos p sin r, R22 = cos p cos r,
  // R10 = sin y cos p, R00 = cos y cos p.
  const double pitch = std::atan2(-r[6], std::hypot(r[0], r[3]));
  double roll, yaw;
  if (std::hypot(r[0], r[3]) > 1e-12) {
    roll = std::atan2(r[7], r[8]);
    yaw = std::atan2(r[3], r[0]);
  } else {  // gimbal lock: put everything in roll
    roll = std::atan2(-r[5], r[4]);
    yaw = 0.0;
  }
  return {roll, pitch, yaw};
}

// A rotation taking z to the unit vector a (any such rotation will do: the link frame is
// origin · R Rz(q) Rᵀ = origin · Rot(a, q) whatever R turns about a).
Pose align_z_to(const std::array<double, 3>& a) {
  const double c = a[2];
  if (c > 1.0 - 1e-12) return Pose{};
  if (c < -1.0 + 1e-12) return rot_x(std::acos(-1.0));
  const double vx = -a[1], vy = a[0], k = 1.0 / (1.0 + c);  // v = z × a, |v|² = 1 − c²
  Pose t;
  t.r = {1.0 - k * vy * vy, k * vx * vy, vy, k * vx * vy, 1.0 - k * vx * vx, -vx, -vy, vx, c};
  return t;
}

// The fixed transform of an explicit-origin (URDF) joint: translation, then Rz(yaw) Ry(pitch) Rx(roll).
Pose origin_pose(const model::Joint& j) {
  const auto& o = j.origin;
  Pose p = compose(compose(rot_z(o.rpy[2].value), rot_y(o.rpy[1].value)), rot_x(o.rpy[0].value));
  if (o.has_rotation)  // the rotation itself: its angles lose accuracy near ±90° pitch
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) p.r[static_cast<std::size_t>(3 * r + c)] = o.rotation[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
  p.p = {o.xyz[0].value, o.xyz[1].value, o.xyz[2].value};
  return p;
}

Pose before(const model::RobotModel& m, int i) {
  const auto& j = joint(m, i);
  if (j.geometry == model::JointGeometry::kOrigin) return compose(origin_pose(j), align_z_to(j.origin.axis));
  if (m.convention == Convention::kMdh) return compose(rot_x(j.dh.alpha.value), trans(j.dh.a.value, 0, 0));
  return Pose{};
}

Pose after(const model::RobotModel& m, int i) {
  const auto& j = joint(m, i);
  if (j.geometry == model::JointGeometry::kOrigin) return inverse(align_z_to(j.origin.axis));
  if (m.convention == Convention::kDh) return compose(trans(j.dh.a.value, 0, 0), rot_x(j.dh.alpha.value));
  return Pose{};
}

Pose joint_motion_at_zero(const model::RobotModel& m, int i) {
  const auto& j = joint(m, i);
  const bool prismatic = j.type == JointType::kPrismatic;
  if (j.geometry == model::JointGeometry::kOrigin)
    return prismatic ? trans(0, 0, j.dh.offset.value) : rot_z(j.dh.offset.value);
  const double theta = prismatic ? j.dh.theta.value : j.dh.offset.value;
  const double d = prismatic ? j.dh.offset.value : j.dh.d.value;
  return compose(rot_z(theta), trans(0, 0, d));
}

Pose link_transform_at_zero(const model::RobotModel& m, int i) {
  return compose(compose(before(m, i), joint_motion_at_zero(m, i)), after(m, i));
}

Pose tool_pose(const model::RobotModel& m) {
  const auto& t = m.tool;
  Pose p = compose(compose(rot_z(t.rpy[2].value), rot_y(t.rpy[1].value)), rot_x(t.rpy[0].value));
  if (t.has_rotation)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) p.r[static_cast<std::size_t>(3 * r + c)] = t.rotation[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
  p.p = {t.xyz[0].value, t.xyz[1].value, t.xyz[2].value};
  return p;
}

Pose frame_pose(const model::NamedFrame& f) {
  Pose p;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.r[static_cast<std::size_t>(3 * r + c)] = f.rotation[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
  p.p = f.xyz;
  return p;
}

bool planar_base(const model::RobotModel& m) {
  if (m.floating() || m.dof() < 3) return false;
  for (int i = 0; i < 3; ++i)
    if (m.parent(static_cast<std::size_t>(i)) != i - 1) return false;
  for (std::size_t i = 3; i < m.joints.size(); ++i)
    if (m.parent(i) == 0 || m.parent(i) == 1) return false;
  if (joint(m, 0).type != JointType::kPrismatic || joint(m, 1).type != JointType::kPrismatic ||
      joint(m, 2).type != JointType::kRevolute)
    return false;
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& l = m.links[i];
    const auto& in = l.inertia;
    if (l.mass.value != 0.0 || in.xx.value != 0.0 || in.yy.value != 0.0 || in.zz.value != 0.0 || in.xy.value != 0.0 ||
        in.xz.value != 0.0 || in.yz.value != 0.0)
      return false;
  }
  // Frames fixed to a carriage (1-based link frames 1, 2) would have no body to sit in.
  if (m.tool_link() <= 2) return false;
  for (const auto& f : m.frames)
    if (f.link == 1 || f.link == 2) return false;
  return true;
}

Pose urdf_link_offset(const model::RobotModel& m, int i) {
  return joint(m, i).geometry == model::JointGeometry::kOrigin ? Pose{} : after(m, i);
}

std::array<double, 3> urdf_axis(const model::RobotModel& m, int i) {
  const auto& j = joint(m, i);
  return j.geometry == model::JointGeometry::kOrigin ? j.origin.axis : std::array<double, 3>{0, 0, 1};
}

namespace {

bool name_taken(const model::RobotModel& m, const std::string& n, bool frames) {
  for (const auto& l : m.links)
    if (l.name == n) return true;
  if (frames)
    for (const auto& f : m.frames)
      if (f.name == n) return true;
  return false;
}

}  // namespace

bool is_root_frame(const model::RobotModel& m, const model::NamedFrame& f) {
  if (f.link != 0 || f.xyz != std::array<double, 3>{0, 0, 0} || frame_pose(f).r != Pose{}.r) return false;
  return f.name == urdf_root_link(m);
}

std::string urdf_tool_link(const model::RobotModel& m) {
  if (m.tool.name != "tool" && !m.tool.name.empty() && !name_taken(m, m.tool.name, false)) return m.tool.name;
  std::string n = m.name + "_tool";
  while (name_taken(m, n, true)) n += '_';
  return n;
}

std::string urdf_root_link(const model::RobotModel& m) {
  if (m.floating() && !m.base_link.name.empty()) return m.base_link.name;  // the loader keeps it apart from the links
  const std::string tool = urdf_tool_link(m);
  std::string n = m.name + "_base";
  // A frame of that name at the base origin is the root itself (a URDF export read back).
  auto clash = [&](const std::string& c) {
    if (c == tool || name_taken(m, c, false)) return true;
    for (const auto& f : m.frames)
      if (f.name == c && (f.link != 0 || f.xyz != std::array<double, 3>{0, 0, 0} || frame_pose(f).r != Pose{}.r)) return true;
    return false;
  };
  while (clash(n)) n += '_';
  return n;
}

std::array<double, 9> inertia_about_com(const model::RobotModel& m, int i) {
  return inertia_about_com(m.links.at(static_cast<std::size_t>(i)));
}

std::array<double, 9> inertia_about_com(const model::Link& l) {
  const auto& in = l.inertia;
  Matrix3d w;
  w << in.xx.value, in.xy.value, in.xz.value, in.xy.value, in.yy.value, in.yz.value, in.xz.value,
      in.yz.value, in.zz.value;
  if (!l.inertia_about_com) {
    const Vector3d c(l.com[0].value, l.com[1].value, l.com[2].value);
    w -= l.mass.value * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
  }
  return arr(w);
}

Principal principal(const std::array<double, 9>& inertia) {
  const Matrix3d a = mat(inertia);
  Principal out;
  // Already diagonal: keep the axes (exact, and avoids arbitrary eigenvectors for repeated moments).
  if (a(0, 1) == 0.0 && a(0, 2) == 0.0 && a(1, 2) == 0.0 && a(1, 0) == 0.0 && a(2, 0) == 0.0 &&
      a(2, 1) == 0.0) {
    out.diag = {a(0, 0), a(1, 1), a(2, 2)};
    return out;
  }
  Eigen::SelfAdjointEigenSolver<Matrix3d> es(a);
  Matrix3d v = es.eigenvectors();
  Vector3d d = es.eigenvalues();
  // Orthonormalise (the solver's vectors are orthonormal to rounding) and make right-handed.
  v.col(0).normalize();
  v.col(1) = (v.col(1) - v.col(0).dot(v.col(1)) * v.col(0)).normalized();
  v.col(2) = v.col(0).cross(v.col(1));
  // Recompute the moments on the final axes, so I = V diag V^T holds as well as possible.
  for (int k = 0; k < 3; ++k) d(k) = v.col(k).dot(a * v.col(k));
  for (int k = 0; k < 3; ++k) d(k) = std::max(d(k), 0.0);
  out.diag = {d(0), d(1), d(2)};
  out.quat = quat_wxyz(arr(v));
  return out;
}

double armature(const model::RobotModel& m, int i) {
  const auto& mo = joint(m, i).motor;
  if (!mo.present) return 0.0;
  const double n = mo.gear_ratio.value;
  return n * n * mo.rotor_inertia.value;
}

std::string num(double x) {
  if (x == 0.0) return "0";
  return fmt::format("{:.17g}", x);
}

std::string xml_escape(std::string_view s) {
  std::string out;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const char c = s[k];
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '-':
        out += (k + 1 < s.size() && s[k + 1] == '-') ? "- " : "-";
        break;
      default: out += c;
    }
  }
  return out;
}

std::string header_comment(const model::RobotModel& m, const char* format) {
  const std::string src = std::filesystem::path(m.source_file).filename().string();
  return fmt::format(
      "<!-- {} - exported by gendyn {} from {}; do not edit.\n"
      "     model: {}  hash: {}\n"
      "     Nominal values only (symbolic parameters at their defaults). -->\n",
      format, kVersion, xml_escape(src), xml_escape(m.name), xml_escape(m.hash));
}

}  // namespace detail
}  // namespace gendyn::exporter
