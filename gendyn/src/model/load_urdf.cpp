// URDF -> RobotModel. urdfdom parses the file; a small XML scan of our own (urdfdom reports no
// positions) finds where each element is, checks well-formedness and the things gendyn cannot
// model, so every diagnostic is "file:line:col: error: ...". See docs/model_format.md.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "gendyn/model/load.hpp"
#include "source_hash.hpp"

namespace gendyn::model {

namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// ---- A minimal XML scan with positions -------------------------------------------------------

struct XmlAttr {
  std::string name, value;
  SourcePos pos;
};

struct XmlElem {
  std::string name;
  SourcePos pos;
  std::vector<XmlAttr> attrs;
  int parent = -1;
  std::vector<int> children;
  const XmlAttr* attr(const std::string& n) const {
    for (const auto& a : attrs)
      if (a.name == n) return &a;
    return nullptr;
  }
};

class XmlScan {
 public:
  XmlScan(const std::string& text, const std::string& file) : t_(text), file_(file) {}

  std::vector<XmlElem> run() {
    std::vector<int> stack;
    int root = -1;
    while (i_ < t_.size()) {
      if (t_[i_] != '<') {
        SourcePos p = here();
        char c = t_[i_];
        if (stack.empty() && !std::isspace(static_cast<unsigned char>(c)))
          fail(p, std::string("XML syntax: text outside the root element (found '") + c + "')");
        advance();
        continue;
      }
      SourcePos start = here();
      if (starts("<?")) {
        skip_past("?>", start, "processing instruction");
      } else if (starts("<!--")) {
        skip_past("-->", start, "comment");
      } else if (starts("<![CDATA[")) {
        skip_past("]]>", start, "CDATA section");
      } else if (starts("<!")) {
        skip_past(">", start, "declaration");
      } else if (starts("</")) {
        advance(2);
        std::string n = name();
        if (n.empty()) fail(here(), "XML syntax: expected an element name after '</'");
        skip_space();
        if (i_ >= t_.size() || t_[i_] != '>') fail(here(), "XML syntax: expected '>' to end </" + n);
        advance();
        if (stack.empty()) fail(start, "XML syntax: closing tag </" + n + "> without a matching opening tag");
        const XmlElem& open = elems_[static_cast<std::size_t>(stack.back())];
        if (open.name != n)
          fail(start, "XML syntax: closing tag </" + n + "> does not match <" + open.name + "> opened at " +
                          std::to_string(open.pos.line) + ":" + std::to_string(open.pos.column));
        stack.pop_back();
      } else {
        advance();
        XmlElem e;
        e.pos = start;
        e.name = name();
        if (e.name.empty()) fail(here(), "XML syntax: expected an element name after '<'");
        bool self_closing = false;
        for (;;) {
          bool space = skip_space();
          if (i_ >= t_.size()) fail(start, "XML syntax: the tag <" + e.name + " is never closed (end of file)");
          if (t_[i_] == '>') {
            advance();
            break;
          }
          if (starts("/>")) {
            advance(2);
            self_closing = true;
            break;
          }
          if (!space) fail(here(), "XML syntax: expected whitespace, '>' or '/>' in <" + e.name + ">");
          XmlAttr a;
          a.pos = here();
          a.name = name();
          if (a.name.empty()) fail(here(), "XML syntax: unexpected character in <" + e.name + "> (expected an attribute name)");
          skip_space();
          if (i_ >= t_.size() || t_[i_] != '=') fail(here(), "XML syntax: expected '=' after attribute " + a.name);
          advance();
          skip_space();
          if (i_ >= t_.size() || (t_[i_] != '"' && t_[i_] != '\'')) fail(here(), "XML syntax: expected a quoted value for attribute " + a.name);
          char q = t_[i_];
          advance();
          while (i_ < t_.size() && t_[i_] != q) {
            if (t_[i_] == '<') fail(here(), "XML syntax: '<' inside the value of attribute " + a.name);
            a.value += t_[i_];
            advance();
          }
          if (i_ >= t_.size()) fail(a.pos, "XML syntax: the value of attribute " + a.name + " is never closed");
          advance();
          if (e.attr(a.name)) fail(a.pos, "XML syntax: duplicate attribute " + a.name);
          e.attrs.push_back(a);
        }
        const int idx = static_cast<int>(elems_.size());
        if (stack.empty()) {
          if (root >= 0) fail(start, "XML syntax: a second root element <" + e.name + "> (expected one <robot>)");
          root = idx;
        } else {
          e.parent = stack.back();
          elems_[static_cast<std::size_t>(stack.back())].children.push_back(idx);
        }
        elems_.push_back(e);
        if (!self_closing) stack.push_back(idx);
      }
    }
    if (!stack.empty()) {
      const XmlElem& open = elems_[static_cast<std::size_t>(stack.back())];
      fail(open.pos, "XML syntax: element <" + open.name + "> is never closed (end of file)");
    }
    if (root < 0) fail({1, 1}, "XML syntax: no root element (expected <robot>)");
    return elems_;
  }

 private:
  const std::string& t_;
  const std::string& file_;
  std::size_t i_ = 0;
  int line_ = 1, col_ = 1;
  std::vector<XmlElem> elems_;

  [[noreturn]] void fail(SourcePos p, const std::string& msg) const { throw ModelError(file_, p, msg); }
  SourcePos here() const { return {line_, col_}; }
  bool starts(const char* s) const { return t_.compare(i_, std::char_traits<char>::length(s), s) == 0; }
  void advance(std::size_t n = 1) {
    for (std::size_t k = 0; k < n && i_ < t_.size(); ++k, ++i_) {
      if (t_[i_] == '\n') {
        ++line_;
        col_ = 1;
      } else {
        ++col_;
      }
    }
  }
  bool skip_space() {
    bool any = false;
    while (i_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[i_]))) {
      advance();
      any = true;
    }
    return any;
  }
  void skip_past(const std::string& end, SourcePos start, const char* what) {
    std::size_t e = t_.find(end, i_ + 1);
    if (e == std::string::npos) fail(start, std::string("XML syntax: ") + what + " is never closed (end of file)");
    advance(e + end.size() - i_);
  }
  std::string name() {
    std::string n;
    auto ok = [](char c, bool first) {
      return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == ':' ||
             (!first && (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '.'));
    };
    while (i_ < t_.size() && ok(t_[i_], n.empty())) {
      n += t_[i_];
      advance();
    }
    return n;
  }
};

// ---- Helpers ---------------------------------------------------------------------------------


Quantity number(double v, SourcePos pos = {}) {
  Quantity q;
  q.expr = make_number(v);
  q.value = v;
  q.pos = pos;
  return q;
}

// Rotations from urdfdom's quaternions carry 1e-17 noise; snap it so zero structure survives.
Matrix3d snapped(Matrix3d r) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      double& v = r(a, b);
      if (std::abs(v) < 1e-14) v = 0.0;
      else if (std::abs(v - 1.0) < 1e-14) v = 1.0;
      else if (std::abs(v + 1.0) < 1e-14) v = -1.0;
    }
  return r;
}

Isometry3d to_iso(const urdf::Pose& p) {
  Isometry3d t = Isometry3d::Identity();
  const Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  t.linear() = snapped(q.normalized().toRotationMatrix());
  t.translation() = Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

// R = Rz(yaw) Ry(pitch) Rx(roll) -> (roll, pitch, yaw).
Vector3d rpy_of(const Matrix3d& r) {
  const double cp = std::sqrt(r(0, 0) * r(0, 0) + r(1, 0) * r(1, 0));
  const double pitch = std::atan2(-r(2, 0), cp);
  if (cp < 1e-12) return {std::atan2(-r(1, 2), r(1, 1)), pitch, 0.0};
  return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
}

double clean(double v) { return std::abs(v) < 1e-15 ? 0.0 : v; }

// Collects console_bridge messages while urdfdom parses.
class Capture : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

class UrdfLoader {
 public:
  UrdfLoader(std::string file, std::string tip) : file_(std::move(file)), tip_(std::move(tip)) {}

  RobotModel load(const std::string& text) {
    elems_ = XmlScan(text, file_).run();
    check_elements();

    Capture cap;
    console_bridge::useOutputHandler(&cap);
    urdf::ModelInterfaceSharedPtr u;
    try {
      u = urdf::parseURDF(text);
    } catch (const std::exception& e) {
      if (cap.first_error.empty()) cap.first_error = e.what();
    }
    console_bridge::restorePreviousOutputHandler();
    if (!u) {
      const std::string msg = cap.first_error.empty() ? "urdfdom could not parse the file" : cap.first_error;
      throw ModelError(file_, position_from_message(msg), "URDF: " + msg);
    }

    RobotModel m;
    m.source_file = file_;
    m.hash = detail::source_hash(text);
    m.name = u->getName();
    m.convention = Convention::kMdh;
    for (int k = 0; k < 3; ++k) m.gravity[static_cast<std::size_t>(k)] = number(k == 2 ? -9.81 : 0.0);

    urdf::LinkConstSharedPtr root = u->getRoot();
    if (!root) throw ModelError(file_, robot_pos_, "URDF: no root link");
    Body body = collect(root);  // the base: fixed to the world, its mass does not matter
    while (!body.moving.empty()) {
      if (body.moving.size() > 1) {
        std::string names;
        for (const auto& mv : body.moving) names += (names.empty() ? "'" : ", '") + mv.joint->name + "'";
        const std::string at = body.moving[1].joint->parent_link_name;
        throw ModelError(file_, link_pos(at),
                         "URDF: the tree branches at link '" + at + "' (moving joints " + names +
                             " beyond the same rigid body '" + body.root->name +
                             "'); gendyn models unbranched serial chains only");
      }
      const Moving mv = body.moving.front();
      urdf::LinkConstSharedPtr child = u->getLink(mv.joint->child_link_name);
      Body next = collect(child);
      add_joint(m, mv, next);
      body = next;
    }
    if (m.joints.empty()) throw ModelError(file_, robot_pos_, "URDF: no moving joint (expected a chain of revolute, continuous or prismatic joints)");
    set_tool(m, body);
    return m;
  }

 private:
  std::string file_, tip_;
  std::vector<XmlElem> elems_;
  SourcePos robot_pos_{1, 1};
  std::map<std::string, SourcePos> link_pos_, joint_pos_, joint_name_pos_;

  struct Moving {
    urdf::JointConstSharedPtr joint;
    Isometry3d parent_in_body;  // the joint's parent link frame in the body frame
  };
  struct Body {  // links rigidly connected by fixed joints
    urdf::LinkConstSharedPtr root;
    std::vector<std::pair<urdf::LinkConstSharedPtr, Isometry3d>> links;  // frame in the body frame
    std::vector<Moving> moving;
  };

  SourcePos link_pos(const std::string& n) const {
    auto it = link_pos_.find(n);
    return it == link_pos_.end() ? robot_pos_ : it->second;
  }
  SourcePos joint_pos(const std::string& n) const {
    auto it = joint_pos_.find(n);
    return it == joint_pos_.end() ? robot_pos_ : it->second;
  }

  SourcePos position_from_message(const std::string& msg) const {
    std::size_t b = 0;
    while ((b = msg.find('[', b)) != std::string::npos) {
      std::size_t e = msg.find(']', b);
      if (e == std::string::npos) break;
      const std::string n = msg.substr(b + 1, e - b - 1);
      if (joint_pos_.count(n)) return joint_pos_.at(n);
      if (link_pos_.count(n)) return link_pos_.at(n);
      b = e;
    }
    return robot_pos_;
  }

  [[noreturn]] void fail(SourcePos p, const std::string& msg) const { throw ModelError(file_, p, msg); }

  // What urdfdom accepts but gendyn cannot model, or reports without a position.
  void check_elements() {
    const XmlElem& root = elems_.front();
    robot_pos_ = root.pos;
    if (root.name != "robot") fail(root.pos, "URDF: the root element is <" + root.name + "> (expected <robot>)");
    const XmlAttr* rn = root.attr("name");
    if (!rn) fail(root.pos, "URDF: <robot> has no name attribute");
    if (!is_usable_identifier(rn->value))
      fail(rn->pos, "URDF: robot name '" + rn->value + "' is not usable as a C++ identifier (expected letters, digits and _ , not a keyword)");
    for (int c : root.children) {
      const XmlElem& e = elems_[static_cast<std::size_t>(c)];
      if (e.name != "link" && e.name != "joint") continue;
      const XmlAttr* n = e.attr("name");
      if (!n) fail(e.pos, "URDF: <" + e.name + "> without a name attribute");
      auto& table = e.name == "link" ? link_pos_ : joint_pos_;
      if (table.count(n->value)) {
        const SourcePos first = table.at(n->value);
        fail(e.pos, "URDF: duplicate " + e.name + " name '" + n->value + "' (first defined at " +
                        std::to_string(first.line) + ":" + std::to_string(first.column) + ")");
      }
      table[n->value] = e.pos;
      if (e.name == "link") continue;
      joint_name_pos_[n->value] = n->pos;
      const XmlAttr* t = e.attr("type");
      if (!t) fail(e.pos, "URDF: joint '" + n->value + "' has no type attribute (expected revolute, continuous, prismatic or fixed)");
      const std::string& ty = t->value;
      if (ty == "floating" || ty == "planar")
        fail(t->pos, "URDF: joint '" + n->value + "' is " + ty + "; gendyn models revolute, continuous, prismatic and fixed joints only");
      if (ty != "revolute" && ty != "continuous" && ty != "prismatic" && ty != "fixed")
        fail(t->pos, "URDF: unknown joint type '" + ty + "' of joint '" + n->value + "' (expected revolute, continuous, prismatic or fixed)");
      for (int k : e.children) {
        const XmlElem& a = elems_[static_cast<std::size_t>(k)];
        if (a.name == "mimic" && ty != "fixed") {
          const XmlAttr* of = a.attr("joint");
          fail(a.pos, "URDF: joint '" + n->value + "' mimics joint '" + (of ? of->value : std::string("?")) +
                          "'; gendyn models independent joints only (expected no <mimic>)");
        }
        if (a.name != "axis" || ty == "fixed") continue;
        const XmlAttr* xyz = a.attr("xyz");
        if (!xyz) continue;
        std::istringstream is(xyz->value);
        double v[3] = {0, 0, 0};
        if (!(is >> v[0] >> v[1] >> v[2]))
          fail(xyz->pos, "URDF: axis of joint '" + n->value + "' is not three numbers: '" + xyz->value + "'");
        if (!(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) > 1e-12))
          fail(a.pos, "URDF: zero axis for joint '" + n->value + "' (expected a non-zero direction)");
      }
    }
  }

  Body collect(const urdf::LinkConstSharedPtr& root) const {
    Body b;
    b.root = root;
    std::vector<std::pair<urdf::LinkConstSharedPtr, Isometry3d>> todo{{root, Isometry3d::Identity()}};
    while (!todo.empty()) {
      auto [link, t] = todo.back();
      todo.pop_back();
      b.links.push_back({link, t});
      for (const auto& j : link->child_joints) {
        if (j->type == urdf::Joint::FIXED) {
          for (const auto& c : link->child_links)
            if (c->name == j->child_link_name) todo.push_back({c, t * to_iso(j->parent_to_joint_origin_transform)});
        } else {
          b.moving.push_back({j, t});
        }
      }
    }
    return b;
  }

  void add_joint(RobotModel& m, const Moving& mv, const Body& body) {
    const urdf::Joint& uj = *mv.joint;
    const SourcePos jp = joint_pos(uj.name);
    Joint j;
    j.name = uj.name;
    j.pos = jp;
    if (!is_usable_identifier(j.name))
      fail(joint_name_pos_.count(j.name) ? joint_name_pos_.at(j.name) : jp,
           "URDF: joint name '" + j.name + "' is not usable as a C++ identifier (expected letters, digits and _ , not a keyword)");
    j.type = uj.type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
    j.geometry = JointGeometry::kOrigin;
    j.dh = {number(0), number(0), number(0), number(0), number(0)};
    const Isometry3d o = mv.parent_in_body * to_iso(uj.parent_to_joint_origin_transform);
    const Vector3d rpy = rpy_of(o.linear());
    for (int k = 0; k < 3; ++k) {
      j.origin.xyz[static_cast<std::size_t>(k)] = number(clean(o.translation()[k]), jp);
      j.origin.rpy[static_cast<std::size_t>(k)] = number(clean(rpy[k]), jp);
    }
    Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
    if (!(axis.norm() > 1e-12)) fail(jp, "URDF: zero axis for joint '" + j.name + "'");
    axis.normalize();
    for (int k = 0; k < 3; ++k) {
      double v = axis[k];
      if (std::abs(v) < 1e-15) v = 0.0;
      if (std::abs(std::abs(v) - 1.0) < 1e-15) v = v > 0 ? 1.0 : -1.0;
      j.origin.axis[static_cast<std::size_t>(k)] = v;
    }
    if (uj.limits) {
      const auto& l = *uj.limits;
      if (uj.type != urdf::Joint::CONTINUOUS && l.lower < l.upper) {
        j.limits.has_position = true;
        j.limits.lower = number(l.lower, jp);
        j.limits.upper = number(l.upper, jp);
      }
      if (l.velocity > 0) {
        j.limits.has_velocity = true;
        j.limits.velocity = number(l.velocity, jp);
      }
      if (l.effort > 0) {
        j.limits.has_effort = true;
        j.limits.effort = number(l.effort, jp);
      }
    }
    if (uj.dynamics && (uj.dynamics->damping != 0.0 || uj.dynamics->friction != 0.0)) {
      if (uj.dynamics->damping < 0 || uj.dynamics->friction < 0)
        fail(jp, "URDF: negative damping or friction for joint '" + j.name + "' (expected >= 0)");
      Friction& f = j.friction;
      f.present = true;
      f.viscous_pos = f.viscous_neg = number(uj.dynamics->damping, jp);
      f.coulomb_pos = number(uj.dynamics->friction, jp);
      f.coulomb_neg = number(-uj.dynamics->friction, jp);
      f.band_velocity = f.band_slope = number(0);
    }
    j.motor.gear_ratio = number(1);
    j.motor.rotor_inertia = j.motor.torque_constant = j.motor.back_emf = j.motor.resistance = j.motor.inductance = number(0);
    m.joints.push_back(j);
    m.links.push_back(merged_link(body, j.name));
  }

  // The body's inertial data in its root link's frame, about the combined centre of mass.
  Link merged_link(const Body& body, const std::string& joint) const {
    Link l;
    l.name = body.root->name;
    l.pos = link_pos(l.name);
    double mass = 0.0;
    Vector3d h = Vector3d::Zero();
    bool any = false;
    struct Part {
      double m;
      Vector3d c;
      Matrix3d I;
    };
    std::vector<Part> parts;
    for (const auto& [link, t] : body.links) {
      if (!link->inertial) continue;
      any = true;
      const urdf::Inertial& in = *link->inertial;
      if (in.mass < 0) fail(link_pos(link->name), "URDF: negative mass of link '" + link->name + "'");
      const Isometry3d io = t * to_iso(in.origin);
      Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Matrix3d r = io.linear();
      parts.push_back({in.mass, io.translation(), r * I * r.transpose()});
      mass += in.mass;
      h += in.mass * io.translation();
    }
    if (!any)
      fail(l.pos, "URDF: link '" + l.name + "' (moved by joint '" + joint + "') has no <inertial> (expected its mass, origin and inertia)");
    const Vector3d c = mass > 0 ? Vector3d(h / mass) : Vector3d::Zero();
    Matrix3d I = Matrix3d::Zero();
    for (const auto& p : parts) {
      const Vector3d d = p.c - c;
      I += p.I + p.m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
    }
    // Physically realisable (as the YAML loader checks): positive semi-definite, triangle inequality.
    {
      const Eigen::SelfAdjointEigenSolver<Matrix3d> es(I);
      const Vector3d ev = es.eigenvalues();
      const double tol = 1e-9 * std::max(1e-12, ev.cwiseAbs().maxCoeff());
      std::ostringstream os;
      os << ev[0] << ", " << ev[1] << ", " << ev[2];
      if (ev.minCoeff() < -tol || ev[0] + ev[1] < ev[2] - tol)
        fail(l.pos, "URDF: inertia of link '" + l.name + "' is not that of a rigid body: principal moments " + os.str() +
                        " (expected all >= 0 and each at most the sum of the other two)");
    }
    l.mass = number(mass, l.pos);
    for (int k = 0; k < 3; ++k) l.com[static_cast<std::size_t>(k)] = number(clean(c[k]), l.pos);
    l.inertia.xx = number(I(0, 0), l.pos);
    l.inertia.yy = number(I(1, 1), l.pos);
    l.inertia.zz = number(I(2, 2), l.pos);
    l.inertia.xy = number(I(0, 1), l.pos);
    l.inertia.xz = number(I(0, 2), l.pos);
    l.inertia.yz = number(I(1, 2), l.pos);
    l.inertia_about_com = true;
    return l;
  }

  // The tool frame: the one fixed end link of the last body (or `tip`), else the last link frame.
  void set_tool(RobotModel& m, const Body& body) const {
    Isometry3d t = Isometry3d::Identity();
    if (!tip_.empty()) {
      bool found = false;
      for (const auto& [link, lt] : body.links)
        if (link->name == tip_) {
          t = lt;
          found = true;
        }
      if (!found) fail(robot_pos_, "URDF: tip link '" + tip_ + "' is not fixed to the last moving link '" + body.root->name + "'");
    } else {
      std::vector<std::pair<std::string, Isometry3d>> leaves;
      for (const auto& [link, lt] : body.links)
        if (link != body.root && link->child_joints.empty()) leaves.push_back({link->name, lt});
      if (leaves.size() > 1) {
        std::string names;
        for (const auto& [n, lt] : leaves) names += (names.empty() ? "'" : ", '") + n + "'";
        fail(link_pos(body.root->name), "URDF: the tool frame is ambiguous: links " + names +
                                            " are all fixed to the last moving link '" + body.root->name +
                                            "' (keep one, the tool)");
      }
      if (leaves.size() == 1) t = leaves.front().second;
    }
    const Vector3d rpy = rpy_of(snapped(t.linear()));
    for (int k = 0; k < 3; ++k) {
      m.tool.xyz[static_cast<std::size_t>(k)] = number(clean(t.translation()[k]));
      m.tool.rpy[static_cast<std::size_t>(k)] = number(clean(rpy[k]));
    }
  }
};

}  // namespace

RobotModel load_urdf_from_string(const std::string& text, const std::string& file_name, const std::string& tip) {
  RobotModel m = UrdfLoader(file_name, tip).load(text);
  m.source_files = {file_name};
  return m;
}

RobotModel load_urdf(const std::string& path, const std::string& tip) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path, {0, 0}, "cannot open model file (expected a readable URDF file)");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_urdf_from_string(ss.str(), path, tip);
}

}  // namespace gendyn::model
