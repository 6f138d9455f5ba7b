// gendyn model -> URDF. See gendyn/export/export.hpp for what is and is not exported.
//
// URDF places a joint's axis through the origin of its child link's frame, so the URDF link
// frames are U_i = F_i X_i^-1 with X_i = after_i for a DH joint (its joint frame after the motion;
// for the modified convention it coincides with the link frame) and X_i = identity for a joint
// with an explicit origin (its link frame is URDF's child frame, the axis its own). Each link's
// inertial origin absorbs X_i, and joint i's origin is X_p before_i (joint motion at 0), times
// after_i for an explicit origin, p its parent; the links follow each joint's parent.
#include <fmt/format.h>

#include <set>
#include <string>

#include "gendyn/export/export.hpp"

namespace gendyn::exporter {

namespace {

using namespace detail;

std::string vec(const std::array<double, 3>& v) {
  return fmt::format("{} {} {}", num(v[0]), num(v[1]), num(v[2]));
}

std::string origin(const Pose& p) {
  return fmt::format("<origin xyz=\"{}\" rpy=\"{}\"/>", vec(p.p), vec(rpy(p.r)));
}

std::string empty_link(const std::string& name) {
  return fmt::format("  <link name=\"{}\"/>\n", xml_escape(name));
}

std::string inertial(const model::Link& l, const Pose& offset, const std::array<double, 9>& in) {
  // The inertial origin: offset * (COM, link axes).
  Pose com_pose;
  com_pose.p = {l.com[0].value, l.com[1].value, l.com[2].value};
  std::string out = fmt::format("    <inertial>\n      {}\n      <mass value=\"{}\"/>\n", origin(compose(offset, com_pose)),
                                num(l.mass.value));
  out += fmt::format("      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n", num(in[0]), num(in[1]),
                     num(in[2]), num(in[4]), num(in[5]), num(in[8]));
  return out + "    </inertial>\n";
}

std::string fixed_joint(const std::string& name, const std::string& parent, const std::string& child, const Pose& o) {
  std::string out = fmt::format("  <joint name=\"{}\" type=\"fixed\">\n", xml_escape(name));
  out += fmt::format("    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n", xml_escape(parent), xml_escape(child));
  return out + fmt::format("    {}\n  </joint>\n", origin(o));
}

}  // namespace

std::string to_urdf(const model::RobotModel& m) {
  std::string out = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
  out += header_comment(m, "URDF");
  out += fmt::format("<robot name=\"{}\">\n", xml_escape(m.name));
  out += fmt::format(
      "  <!-- Not expressible in URDF, hence not exported: gravity (model: [{}, {}, {}])",
      num(m.gravity[0].value), num(m.gravity[1].value), num(m.gravity[2].value));
  bool any_friction = false, any_motor = false;
  std::string plus;
  for (const auto& j : m.joints) {
    any_friction = any_friction || j.friction.present;
    any_motor = any_motor || (j.motor.present && j.motor.rotor_inertia.value != 0.0);
    if (!j.coupling.plus.empty()) plus += (plus.empty() ? "" : ", ") + xml_escape(j.name);
  }
  if (any_friction)
    out += ";\n       joint friction (the CRS-lab model: asymmetric viscous/Coulomb with a stiction band)";
  if (any_motor) out += ";\n       motor rotor inertia (N^2 J_m on the mass-matrix diagonal)";
  if (!plus.empty()) out += ";\n       the transmissions (coupling plus:) of joint(s) " + plus + ", written as joints of their own";
  out += ".\n       Link frames are the joint frames (axis through the link origin). -->\n";

  const std::string root = urdf_root_link(m);
  if (m.floating()) {
    out += fmt::format(
        "  <!-- Floating base: URDF cannot say that its root link moves. {} is the free-flying base with\n"
        "       its inertia; read this file with --kinematic-tree --base floating (YAML: tree: true,\n"
        "       base: floating) to get the model back. -->\n",
        xml_escape(root));
    out += fmt::format("  <link name=\"{}\">\n", xml_escape(root));
    out += inertial(m.base_link, Pose{}, inertia_about_com(m.base_link));
    out += "  </link>\n";
  } else {
    out += empty_link(root);
  }
  if (planar_base(m))
    out += fmt::format(
        "  <!-- Planar base: joints {}, {} and {} with massless carriages {} and {} (as gendyn's; KDL and\n"
        "       gendyn take them, MuJoCo wants mass on every moving body: use the MJCF export). Read this file\n"
        "       with a fixed base (no --base planar: the three joints are in it). -->\n",
        xml_escape(m.joints[0].name), xml_escape(m.joints[1].name), xml_escape(m.joints[2].name), xml_escape(m.links[0].name),
        xml_escape(m.links[1].name));

  auto link_name = [&](int i) { return i < 0 ? root : m.links[static_cast<std::size_t>(i)].name; };
  // X_i: link i's URDF frame to its model frame (the base: identity).
  auto offset = [&](int i) { return i < 0 ? Pose{} : urdf_link_offset(m, i); };

  const int n = m.dof();
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const auto& j = m.joints[ui];
    const auto& l = m.links[ui];
    const int p = m.parent(ui);

    out += fmt::format("  <link name=\"{}\">\n", xml_escape(l.name));
    out += inertial(l, offset(i), inertia_about_com(m, i));
    out += "  </link>\n";

    const bool prismatic = j.type == model::JointType::kPrismatic;
    const auto& lim = j.limits;
    const char* type = prismatic ? "prismatic" : (lim.has_position ? "revolute" : "continuous");
    Pose jo = compose(compose(offset(p), before(m, i)), joint_motion_at_zero(m, i));
    if (j.geometry == model::JointGeometry::kOrigin) jo = compose(jo, after(m, i));
    out += fmt::format("  <joint name=\"{}\" type=\"{}\">\n", xml_escape(j.name), type);
    out += fmt::format("    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n", xml_escape(link_name(p)), xml_escape(l.name));
    out += fmt::format("    {}\n    <axis xyz=\"{}\"/>\n", origin(jo), vec(urdf_axis(m, i)));
    if (lim.has_position || prismatic || lim.has_effort || lim.has_velocity) {
      if (prismatic && !lim.has_position)
        out += "    <!-- the model gives no position limits: lower = upper = 0 here -->\n";
      if (!lim.has_effort && !lim.has_velocity)
        out += "    <!-- effort and velocity 0: not given by the model -->\n";
      else if (!lim.has_effort)
        out += "    <!-- effort 0: not given by the model -->\n";
      else if (!lim.has_velocity)
        out += "    <!-- velocity 0: not given by the model -->\n";
      out += "    <limit";
      if (lim.has_position)
        out += fmt::format(" lower=\"{}\" upper=\"{}\"", num(lim.lower.value), num(lim.upper.value));
      out += fmt::format(" effort=\"{}\" velocity=\"{}\"/>\n",
                         num(lim.has_effort ? lim.effort.value : 0.0),
                         num(lim.has_velocity ? lim.velocity.value : 0.0));
    }
    if (j.coupling.master >= 0)
      out += fmt::format("    <mimic joint=\"{}\" multiplier=\"{}\" offset=\"{}\"/>\n",
                         xml_escape(m.joints[static_cast<std::size_t>(j.coupling.master)].name), num(j.coupling.multiplier),
                         num(j.coupling.offset));
    out += "  </joint>\n";
  }

  // The tool, then the named frames: fixed child links of the link they are fixed to.
  std::set<std::string> joints;  // URDF joint names are unique
  for (const auto& j : m.joints) joints.insert(j.name);
  auto fresh = [&](std::string name) {
    while (joints.count(name)) name += '_';
    joints.insert(name);
    return name;
  };
  const int tl = m.tool_link() - 1;
  const std::string tool = urdf_tool_link(m);
  out += empty_link(tool);
  out += fixed_joint(fresh(tool == m.name + "_tool" ? m.name + "_tool_joint" : tool + "_joint"), link_name(tl), tool,
                     compose(offset(tl), tool_pose(m)));
  for (const auto& f : m.frames) {
    if (is_root_frame(m, f)) continue;
    out += empty_link(f.name);
    out += fixed_joint(fresh(f.name + "_joint"), link_name(f.link - 1), f.name, compose(offset(f.link - 1), frame_pose(f)));
  }
  out += "</robot>\n";
  return out;
}

}  // namespace gendyn::exporter
