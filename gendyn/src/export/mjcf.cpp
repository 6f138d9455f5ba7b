// gendyn model -> MuJoCo MJCF. See gendyn/export/export.hpp for what is and is not exported.
//
// One body per link, nested following each joint's parent; on a floating base every root joint's
// body hangs from the base body, which carries the free joint. A planar base's three joints share
// the root link's body: MuJoCo applies a body's joints in order, each about its axis in the body
// frame as moved by the ones before, so with C_k = A_{k+1}(0) ... A_2(0) joint k's frame in the
// body is C_k^-1 after_k^-1 and the body's pose A_0 A_1 A_2 at every q.
#include <fmt/format.h>

#include <string>
#include <vector>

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

class Writer {
 public:
  explicit Writer(const model::RobotModel& m) : m_(m), kids_(m.joints.size() + 1), planar_(planar_base(m)) {
    for (std::size_t i = 0; i < m.joints.size(); ++i) kids_[static_cast<std::size_t>(m.parent(i) + 1)].push_back(static_cast<int>(i));
  }

  std::string& out() { return out_; }

  // The bodies below `parent` (-1: the base), at `indent`.
  void children(int parent, const std::string& indent) {
    for (int i : kids_[static_cast<std::size_t>(parent + 1)]) body(i, indent);
  }

  // The sites of the frames fixed to 1-based link frame `link` (0: the base): the tool, then the
  // named frames in their order.
  void sites(int link, const std::string& indent) {
    if (link > 0 && m_.tool_link() == link) site(m_.tool.name, tool_pose(m_), indent);
    for (const auto& f : m_.frames)
      if (f.link == link) site(f.name, frame_pose(f), indent);
  }

  void inertial(const model::Link& l, const std::array<double, 9>& inertia, const std::string& in) {
    Principal pr = principal(inertia);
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
      out_ += fmt::format(
          "{}<!-- MuJoCo needs mass and principal moments > 1e-15 for a moving body: values below {}"
          " (point mass, thin rod) are raised to {} here -->\n",
          in, num(kMinValue), num(kMinValue));
    out_ += fmt::format("{}<inertial pos=\"{}\"", in, vec({l.com[0].value, l.com[1].value, l.com[2].value}));
    if (!is_identity_quat(pr.quat)) out_ += fmt::format(" quat=\"{}\"", quat(pr.quat));
    out_ += fmt::format(" mass=\"{}\" diaginertia=\"{}\"/>\n", num(mass), vec(pr.diag));
  }

 private:
  void site(const std::string& name, const Pose& t, const std::string& indent) {
    const auto qt = quat_wxyz(t.r);
    out_ += fmt::format("{}<site name=\"{}\" pos=\"{}\"", indent, xml_escape(name), vec(t.p));
    if (!is_identity_quat(qt)) out_ += fmt::format(" quat=\"{}\"", quat(qt));
    out_ += "/>\n";
  }

  // Joint i with its frame `jf` in the body frame.
  void joint(int i, const Pose& jf, const std::string& in) {
    const auto& j = m_.joints[static_cast<std::size_t>(i)];
    const std::array<double, 3> axis{jf.r[2], jf.r[5], jf.r[8]};
    const bool prismatic = j.type == model::JointType::kPrismatic;
    out_ += fmt::format("{}<joint name=\"{}\" type=\"{}\" pos=\"{}\" axis=\"{}\"", in, xml_escape(j.name),
                        prismatic ? "slide" : "hinge", vec(jf.p), vec(axis));
    if (j.limits.has_position)
      out_ += fmt::format(" limited=\"true\" range=\"{} {}\"", num(j.limits.lower.value), num(j.limits.upper.value));
    else
      out_ += " limited=\"false\"";
    const double arm = armature(m_, i);
    if (arm != 0.0) out_ += fmt::format(" armature=\"{}\"", num(arm));
    out_ += "/>\n";
  }

  void body(int i, const std::string& indent) {
    // A planar base: joints 0, 1 and 2 in link 2's body.
    const int link = planar_ && i == 0 ? 2 : i;
    const auto& l = m_.links[static_cast<std::size_t>(link)];
    Pose pose = link_transform_at_zero(m_, i);
    if (link != i)
      for (int k = 1; k <= link; ++k) pose = compose(pose, link_transform_at_zero(m_, k));
    const auto q0 = quat_wxyz(pose.r);
    out_ += fmt::format("{}<body name=\"{}\" pos=\"{}\"", indent, xml_escape(l.name), vec(pose.p));
    if (!is_identity_quat(q0)) out_ += fmt::format(" quat=\"{}\"", quat(q0));
    out_ += ">\n";
    const std::string in = indent + "  ";
    for (int k = i; k <= link; ++k) {
      // The joint frame seen from the body (link) frame: after^-1, moved back through the
      // carriages' fixed transforms after it.
      Pose c;
      for (int r = k + 1; r <= link; ++r) c = compose(c, link_transform_at_zero(m_, r));
      joint(k, compose(inverse(c), inverse(after(m_, k))), in);
    }
    inertial(l, inertia_about_com(m_, link), in);
    sites(link + 1, in);
    children(link, in);
    out_ += indent + "</body>\n";
  }

  const model::RobotModel& m_;
  std::string out_;
  std::vector<std::vector<int>> kids_;  // by parent + 1
  bool planar_;
};

}  // namespace

std::string to_mjcf(const model::RobotModel& m) {
  Writer w(m);
  std::string& out = w.out();
  out = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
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
  if (m.floating())
    out += fmt::format(
        "  <!-- Floating base: body {} carries a free joint, qpos (x y z w qx qy qz) and qvel (the origin's\n"
        "       velocity in world axes, the angular velocity in body axes); gendyn's q is (x y z qx qy qz qw)\n"
        "       and its qd (v, w) both in base axes. -->\n",
        xml_escape(m.base_link.name));
  if (planar_base(m))
    out += fmt::format(
        "  <!-- Planar base: joints {}, {} and {} move body {}, in that order; the massless carriages\n"
        "       between them are not bodies. -->\n",
        xml_escape(m.joints[0].name), xml_escape(m.joints[1].name), xml_escape(m.joints[2].name),
        xml_escape(m.links[2].name));
  out += "  <worldbody>\n";
  if (m.floating()) {
    std::string free = "floating_base";
    for (bool taken = true; taken;) {
      taken = false;
      for (const auto& j : m.joints) taken = taken || j.name == free;
      if (taken) free += '_';
    }
    const std::string name = m.base_link.name.empty() ? m.name + "_base" : m.base_link.name;
    out += fmt::format("    <body name=\"{}\">\n      <freejoint name=\"{}\"/>\n", xml_escape(name), free);
    w.inertial(m.base_link, inertia_about_com(m.base_link), "      ");
    w.sites(0, "      ");
    w.children(-1, "      ");
    out += "    </body>\n";
  } else {
    w.sites(0, "    ");
    w.children(-1, "    ");
  }
  out += "  </worldbody>\n";

  // Mimic couplings as joint equalities (q_j = offset + multiplier q_master at qpos0 = 0).
  std::string eq, plus;
  for (const auto& j : m.joints) {
    const auto& c = j.coupling;
    if (c.master >= 0)
      eq += fmt::format("    <joint joint1=\"{}\" joint2=\"{}\" polycoef=\"{} {} 0 0 0\"/>\n", xml_escape(j.name),
                        xml_escape(m.joints[static_cast<std::size_t>(c.master)].name), num(c.offset), num(c.multiplier));
    if (!c.plus.empty()) plus += (plus.empty() ? "" : ", ") + xml_escape(j.name);
  }
  if (!plus.empty())
    out += "  <!-- Not exported: the transmissions (coupling plus:) of joint(s) " + plus +
           "; every joint is a joint of its own here. -->\n";
  if (!eq.empty())
    out += "  <!-- Mimic joints are joints of their own, held to their masters by these equalities. -->\n"
           "  <equality>\n" + eq + "  </equality>\n";
  out += "</mujoco>\n";
  return out;
}

}  // namespace gendyn::exporter
