// gendyn model -> MuJoCo MJCF. See gendyn/export/export.hpp for what is and is not exported.
#include <fmt/format.h>

#include <string>

#include "gendyn/export/export.hpp"

namespace gendyn::exporter {

namespace {

using namespace detail;

std::string vec(const std::array<double, 3>& v) {
  return fmt::format("{} {} {}", num(v[0]), num(v[1]), num(v[2]));
}
std::string quat(const std::array<double, 4>& q) {
  return fmt::format("{} {} {} {}", num(q[0]), num(q[1]), num(q[2]), num(q[3]));
}
// MuJoCo rejects moving bodies whose mass or principal moments are below mjMINVAL (1e-15), so a
// point mass or a thin rod cannot be written exactly: such values are raised to this bound (with a
// comment in the output). The effect on the dynamics is of the order of 1e-14 kg m^2.
constexpr double kMinValue = 1e-14;

bool is_identity_quat(const std::array<double, 4>& q) {
  return q[0] == 1.0 && q[1] == 0.0 && q[2] == 0.0 && q[3] == 0.0;
}

}  // namespace

std::string to_mjcf(const model::RobotModel& m) {
  std::string out = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
  out += header_comment(m, "MJCF");
  out += fmt::format("<mujoco model=\"{}\">\n", xml_escape(m.name));
  out += "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  out += fmt::format("  <option gravity=\"{}\"/>\n",
                     vec({m.gravity[0].value, m.gravity[1].value, m.gravity[2].value}));

  bool any_friction = false;
  for (const auto& j : m.joints) any_friction = any_friction || j.friction.present;
  if (any_friction)
    out +=
        "  <!-- Joint friction is NOT exported: the model's CRS-lab friction (asymmetric viscous and\n"
        "       Coulomb terms with a stiction band) has no MuJoCo equivalent (MuJoCo's damping is\n"
        "       symmetric viscous, frictionloss a symmetric dry-friction constraint). -->\n";
  out += "  <!-- Body frames are the model's link frames; joint velocity/effort limits are not exported. -->\n";
  out += "  <worldbody>\n";

  std::string indent = "    ";
  const int n = m.dof();
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const auto& j = m.joints[ui];
    const auto& l = m.links[ui];
    const Pose a0 = link_transform_at_zero(m, i);
    const auto q0 = quat_wxyz(a0.r);
    out += fmt::format("{}<body name=\"{}\" pos=\"{}\"", indent, xml_escape(l.name), vec(a0.p));
    if (!is_identity_quat(q0)) out += fmt::format(" quat=\"{}\"", quat(q0));
    out += ">\n";
    const std::string in = indent + "  ";

    // The joint frame seen from the body (link) frame: after^-1.
    const Pose jf = inverse(after(m, i));
    const std::array<double, 3> axis{jf.r[2], jf.r[5], jf.r[8]};
    const bool prismatic = j.type == model::JointType::kPrismatic;
    out += fmt::format("{}<joint name=\"{}\" type=\"{}\" pos=\"{}\" axis=\"{}\"", in,
                       xml_escape(j.name), prismatic ? "slide" : "hinge", vec(jf.p), vec(axis));
    if (j.limits.has_position)
      out += fmt::format(" limited=\"true\" range=\"{} {}\"", num(j.limits.lower.value),
                         num(j.limits.upper.value));
    else
      out += " limited=\"false\"";
    const double arm = armature(m, i);
    if (arm != 0.0) out += fmt::format(" armature=\"{}\"", num(arm));
    out += "/>\n";

    Principal pr = principal(inertia_about_com(m, i));
    double mass = l.mass.value;
    bool raised = false;
    for (double& d : pr.diag)
      if (d < kMinValue) {
        d = kMinValue;
        raised = true;
      }
    if (mass < kMinValue) {
      mass = kMinValue;
      raised = true;
    }
    if (raised)
      out += fmt::format(
          "{}<!-- MuJoCo needs mass and principal moments > 1e-15 for a moving body: values below {}"
          " (point mass, thin rod) are raised to {} here -->\n",
          in, num(kMinValue), num(kMinValue));
    out += fmt::format("{}<inertial pos=\"{}\"", in,
                       vec({l.com[0].value, l.com[1].value, l.com[2].value}));
    if (!is_identity_quat(pr.quat)) out += fmt::format(" quat=\"{}\"", quat(pr.quat));
    out += fmt::format(" mass=\"{}\" diaginertia=\"{}\"/>\n", num(mass), vec(pr.diag));
    indent = in;
  }
  {
    const Pose t = tool_pose(m);
    const auto qt = quat_wxyz(t.r);
    out += fmt::format("{}<site name=\"tool\" pos=\"{}\"", indent, vec(t.p));
    if (!is_identity_quat(qt)) out += fmt::format(" quat=\"{}\"", quat(qt));
    out += "/>\n";
  }
  for (int i = n - 1; i >= 0; --i) {
    indent.resize(indent.size() - 2);
    out += indent + "</body>\n";
  }
  out += "  </worldbody>\n</mujoco>\n";
  return out;
}

}  // namespace gendyn::exporter
