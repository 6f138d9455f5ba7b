// gendyn model -> URDF. See gendyn/export/export.hpp for what is and is not exported.
//
// URDF places a joint's axis through the origin of its child link's frame, so the URDF link
// frames are the model's *joint* frames after the joint motion (frame i * after_i^-1; for the
// modified convention they coincide with the link frames). Each link's inertial origin absorbs
// the fixed `after` offset, and each joint origin is after_{i-1} * before_i * (joint motion at 0).
#include <fmt/format.h>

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

}  // namespace

std::string to_urdf(const model::RobotModel& m) {
  std::string out = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
  out += header_comment(m, "URDF");
  out += fmt::format("<robot name=\"{}\">\n", xml_escape(m.name));
  out += fmt::format(
      "  <!-- Not expressible in URDF, hence not exported: gravity (model: [{}, {}, {}])",
      num(m.gravity[0].value), num(m.gravity[1].value), num(m.gravity[2].value));
  bool any_friction = false, any_motor = false;
  for (const auto& j : m.joints) {
    any_friction = any_friction || j.friction.present;
    any_motor = any_motor || (j.motor.present && j.motor.rotor_inertia.value != 0.0);
  }
  if (any_friction)
    out += ";\n       joint friction (the CRS-lab model: asymmetric viscous/Coulomb with a stiction band)";
  if (any_motor) out += ";\n       motor rotor inertia (N^2 J_m on the mass-matrix diagonal)";
  out += ".\n       Link frames are the joint frames (axis z through the link origin). -->\n";

  const std::string base = m.name + "_base";
  out += empty_link(base);
  std::string parent = base;
  Pose parent_after;  // after_{i-1}: from the parent link's URDF frame to its model frame
  const int n = m.dof();
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const auto& j = m.joints[ui];
    const auto& l = m.links[ui];
    const Pose aft = after(m, i);

    // The link, in its joint frame: inertial origin = after * (COM, frame-i axes).
    Pose com_pose;
    com_pose.p = {l.com[0].value, l.com[1].value, l.com[2].value};
    const Pose inertial = compose(aft, com_pose);
    const auto in = inertia_about_com(m, i);
    out += fmt::format("  <link name=\"{}\">\n", xml_escape(l.name));
    out += fmt::format("    <inertial>\n      {}\n      <mass value=\"{}\"/>\n", origin(inertial),
                       num(l.mass.value));
    out += fmt::format(
        "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n",
        num(in[0]), num(in[1]), num(in[2]), num(in[4]), num(in[5]), num(in[8]));
    out += "    </inertial>\n  </link>\n";

    const bool prismatic = j.type == model::JointType::kPrismatic;
    const auto& lim = j.limits;
    const char* type = prismatic ? "prismatic" : (lim.has_position ? "revolute" : "continuous");
    const Pose jo = compose(compose(parent_after, before(m, i)), joint_motion_at_zero(m, i));
    out += fmt::format("  <joint name=\"{}\" type=\"{}\">\n", xml_escape(j.name), type);
    out += fmt::format("    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n", xml_escape(parent),
                       xml_escape(l.name));
    out += fmt::format("    {}\n    <axis xyz=\"0 0 1\"/>\n", origin(jo));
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
    out += "  </joint>\n";
    parent = l.name;
    parent_after = aft;
  }

  const std::string tool = m.name + "_tool";
  out += empty_link(tool);
  out += fmt::format("  <joint name=\"{}_tool_joint\" type=\"fixed\">\n", xml_escape(m.name));
  out += fmt::format("    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n", xml_escape(parent),
                     xml_escape(tool));
  out += fmt::format("    {}\n  </joint>\n", origin(compose(parent_after, tool_pose(m))));
  out += "</robot>\n";
  return out;
}

}  // namespace gendyn::exporter
