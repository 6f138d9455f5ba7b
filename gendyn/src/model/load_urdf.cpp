// URDF -> RobotModel. urdfdom parses the file; a small XML scan of our own (urdfdom reports no
// positions) finds where each element is, checks well-formedness and the things gendyn cannot
// model, so every diagnostic is "file:line:col: error: ...". See docs/model_format.md.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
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

std::string where(SourcePos p) { return std::to_string(p.line) + ":" + std::to_string(p.column); }

// Rotations from urdfdom's quaternions (inertial frames only) carry 1e-17 noise; snap it so zero
// structure survives.
Matrix3d snapped(Matrix3d r, double tol = 1e-14) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      double& v = r(a, b);
      if (std::abs(v) < tol) v = 0.0;
      else if (std::abs(v - 1.0) < tol) v = 1.0;
      else if (std::abs(v + 1.0) < tol) v = -1.0;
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

// R = Rz(yaw) Ry(pitch) Rx(roll) -> (roll, pitch, yaw); a description only (export, docs): the
// loader keeps the rotation itself.
Vector3d rpy_of(const Matrix3d& r) {
  const double cp = std::sqrt(r(0, 0) * r(0, 0) + r(1, 0) * r(1, 0));
  const double pitch = std::atan2(-r(2, 0), cp);
  if (cp < 1e-12) return {std::atan2(-r(1, 2), r(1, 1)), pitch, 0.0};
  return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
}

double clean(double v) { return std::abs(v) < 1e-15 ? 0.0 : v; }

Rotation to_rotation(const Matrix3d& r) {
  Rotation o{};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) o[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] = r(a, b);
  return o;
}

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
  UrdfLoader(std::string file, LoadOptions opt) : file_(std::move(file)), opt_(std::move(opt)) {
    tol_ = opt_.snap_tolerance < 0 ? kDefaultSnapTolerance : opt_.snap_tolerance;
  }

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
    u_ = u;

    RobotModel m;
    m.source_file = file_;
    m.hash = detail::source_hash(text);
    m.snap_tolerance = tol_;
    m.name = robot_name(u->getName());
    m.convention = Convention::kMdh;
    for (int k = 0; k < 3; ++k) m.gravity[static_cast<std::size_t>(k)] = number(k == 2 ? -9.81 : 0.0);

    urdf::LinkConstSharedPtr root = u->getRoot();
    if (!opt_.root.empty()) {
      root = u->getLink(opt_.root);
      if (!root) fail(robot_pos_, "URDF: root link '" + opt_.root + "' is not a link of robot '" + u->getName() + "' (expected one of " + link_list() + ")");
    }
    if (!root) fail(robot_pos_, "URDF: no root link");
    root_ = root;

    if (opt_.tree) {
      choose_tree();
      resolve_locks();
      build_tree(m);
    } else {
      const std::vector<urdf::JointConstSharedPtr> path = chain_path(root);
      choose_chain(path);
      resolve_locks();
      build(m);
    }
    if (opt_.base == "floating") {
      m.base = Base::kFloating;
      m.base_link = merged_link(base_body_, "");
    } else if (opt_.base == "planar") {
      add_planar_base(m);
    } else if (!opt_.base.empty() && opt_.base != "fixed") {
      fail(robot_pos_, "URDF: base '" + opt_.base + "' (expected fixed, floating or planar)");
    }
    report_snaps();
    m.notes.insert(m.notes.begin(), notes_.begin(), notes_.end());
    return m;
  }

 private:
  std::string file_;
  LoadOptions opt_;
  double tol_ = kDefaultSnapTolerance;
  std::vector<XmlElem> elems_;
  urdf::ModelInterfaceSharedPtr u_;
  urdf::LinkConstSharedPtr root_;
  SourcePos robot_pos_{1, 1};
  std::map<std::string, SourcePos> link_pos_, joint_pos_, joint_name_pos_, type_pos_;
  struct OriginText {
    std::array<double, 3> xyz{0, 0, 0}, rpy{0, 0, 0};
    std::array<SourcePos, 3> rpy_pos{};
  };
  std::map<std::string, OriginText> origins_;  // joint name -> its <origin> as written
  std::map<std::string, SourcePos> no_inertia_;  // links whose <inertial> has a mass but no <inertia>
  std::map<std::string, std::pair<std::array<double, 3>, std::array<SourcePos, 3>>> inertial_rpy_;  // link -> rpy as written
  std::vector<std::string> notes_;
  // The chain: moving joints from the root to the tip, and the joints of the path that are not
  // on it (fixed, or locked mimics).
  std::vector<urdf::JointConstSharedPtr> chain_;
  std::set<std::string> chain_names_;
  std::string tip_;  // the tool link ("" without --tip: chosen by the rule in choose_tool)
  std::map<std::string, double> lock_;  // every locked joint -> its position
  struct Snapped {
    SourcePos pos;
    std::string joint;
    double value, distance;
  };
  std::vector<Snapped> snapped_, near_;
  std::set<std::pair<int, int>> seen_;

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

  std::string link_list() const {
    std::string s;
    int k = 0;
    for (const auto& [n, p] : link_pos_) {
      if (++k > 12) return s + ", ...";
      s += (s.empty() ? "" : ", ") + n;
    }
    return s;
  }

  std::string robot_name(const std::string& written) {
    if (!opt_.name.empty()) return opt_.name;  // replaces the file's before any check
    if (is_usable_identifier(written)) return written;
    const std::string id = identifier_of(written, "robot_");
    notes_.push_back("robot name '" + written + "' is not a C++ identifier; the kernels are named '" + id + "' (--name NAME chooses)");
    return id;
  }

  // Where each of an attribute's three numbers starts (the value follows `name="` on its line).
  static std::array<SourcePos, 3> token_positions(const XmlAttr& a) {
    std::array<SourcePos, 3> p{a.pos, a.pos, a.pos};
    int col = a.pos.column + static_cast<int>(a.name.size()) + 2;
    std::size_t k = 0;
    for (std::size_t i = 0; i < a.value.size() && k < 3; ++i, ++col) {
      const bool space = std::isspace(static_cast<unsigned char>(a.value[i]));
      if (!space && (i == 0 || std::isspace(static_cast<unsigned char>(a.value[i - 1])))) p[k++] = {a.pos.line, col};
      if (a.value[i] == '\n') return p;  // a multi-line value: the attribute's position will do
    }
    return p;
  }

  // Three numbers of an attribute as written.
  std::array<double, 3> triple(const XmlAttr& a, const std::string& what) const {
    std::istringstream is(a.value);
    std::array<double, 3> v{0, 0, 0};
    if (!(is >> v[0] >> v[1] >> v[2])) fail(a.pos, "URDF: " + what + " is not three numbers: '" + a.value + "'");
    return v;
  }

  // What urdfdom accepts but gendyn cannot model, or reports without a position.
  void check_elements() {
    const XmlElem& root = elems_.front();
    robot_pos_ = root.pos;
    if (root.name != "robot") fail(root.pos, "URDF: the root element is <" + root.name + "> (expected <robot>)");
    const XmlAttr* rn = root.attr("name");
    if (!rn) fail(root.pos, "URDF: <robot> has no name attribute");
    std::map<std::string, std::pair<std::string, SourcePos>> parent_of;  // child link -> joint
    struct LinkRef {
      std::string joint, role, link;  // role: parent or child
      SourcePos pos;
    };
    std::vector<LinkRef> refs;
    for (int c : root.children) {
      const XmlElem& e = elems_[static_cast<std::size_t>(c)];
      if (e.name != "link" && e.name != "joint") continue;
      const XmlAttr* n = e.attr("name");
      if (!n) fail(e.pos, "URDF: <" + e.name + "> without a name attribute");
      auto& table = e.name == "link" ? link_pos_ : joint_pos_;
      if (table.count(n->value)) {
        const SourcePos first = table.at(n->value);
        fail(e.pos, "URDF: duplicate " + e.name + " name '" + n->value + "' (first defined at " + where(first) + ")");
      }
      table[n->value] = e.pos;
      if (e.name == "link") {
        // The inertial frame's rpy as written: snapped like the joints', so a right angle written
        // with 11 digits leaves no 1e-12 products of inertia behind.
        for (int k : e.children) {
          const XmlElem& in = elems_[static_cast<std::size_t>(k)];
          if (in.name != "inertial") continue;
          bool mass = false, inertia = false;
          for (int o : in.children) {
            const XmlElem& x = elems_[static_cast<std::size_t>(o)];
            const XmlAttr* v = x.name == "mass" ? x.attr("value") : nullptr;
            mass = mass || (v && v->value.find_first_not_of("0.+-eE ") != std::string::npos);  // a mass that is not zero
            inertia = inertia || x.name == "inertia";
          }
          if (mass && !inertia) no_inertia_[n->value] = in.pos;
          for (int o : in.children) {
            const XmlElem& org = elems_[static_cast<std::size_t>(o)];
            const XmlAttr* r = org.name == "origin" ? org.attr("rpy") : nullptr;
            if (r) inertial_rpy_[n->value] = {triple(*r, "inertial origin rpy of link '" + n->value + "'"), token_positions(*r)};
          }
        }
        continue;
      }
      joint_name_pos_[n->value] = n->pos;
      const XmlAttr* t = e.attr("type");
      if (!t) fail(e.pos, "URDF: joint '" + n->value + "' has no type attribute (expected revolute, continuous, prismatic or fixed)");
      type_pos_[n->value] = t->pos;
      const std::string& ty = t->value;
      if (ty != "revolute" && ty != "continuous" && ty != "prismatic" && ty != "fixed" && ty != "floating" && ty != "planar")
        fail(t->pos, "URDF: unknown joint type '" + ty + "' of joint '" + n->value + "' (expected revolute, continuous, prismatic or fixed)");
      OriginText o;
      for (int k : e.children) {
        const XmlElem& a = elems_[static_cast<std::size_t>(k)];
        if (a.name == "parent" || a.name == "child")
          if (const XmlAttr* l = a.attr("link")) refs.push_back({n->value, a.name, l->value, a.pos});
        if (a.name == "child") {
          if (const XmlAttr* cl = a.attr("link")) {
            auto [it, fresh] = parent_of.emplace(cl->value, std::pair{n->value, e.pos});
            if (!fresh)
              fail(e.pos, "URDF: link '" + cl->value + "' is the child of joint '" + it->second.first + "' (" + where(it->second.second) +
                              ") and of joint '" + n->value + "': a closed loop (expected one parent joint per link, a tree)");
          }
        }
        if (a.name == "origin") {
          if (const XmlAttr* x = a.attr("xyz")) o.xyz = triple(*x, "origin xyz of joint '" + n->value + "'");
          if (const XmlAttr* r = a.attr("rpy")) {
            o.rpy = triple(*r, "origin rpy of joint '" + n->value + "'");
            o.rpy_pos = token_positions(*r);
          }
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
      origins_[n->value] = o;
    }
    // The tree's shape, said at the element that breaks it (urdfdom would say it without a place).
    std::string links;
    for (const auto& [name, pos] : link_pos_) links += (links.empty() ? "" : ", ") + name;
    for (const LinkRef& r : refs)
      if (!link_pos_.count(r.link))
        fail(r.pos, "URDF: joint '" + r.joint + "' names " + r.role + " link '" + r.link + "', which is not a link of the robot (expected one of " +
                        links + ")");
    std::vector<std::pair<SourcePos, std::string>> roots;
    for (const auto& [name, pos] : link_pos_)
      if (!parent_of.count(name)) roots.push_back({pos, name});
    std::sort(roots.begin(), roots.end(), [](const auto& a, const auto& b) {
      return a.first.line != b.first.line ? a.first.line < b.first.line : a.first.column < b.first.column;
    });
    if (roots.empty() && !link_pos_.empty())
      fail(robot_pos_, "URDF: every link is the child of a joint: the joints close a cycle (expected a tree, one root link that is no "
                       "joint's child)");
    if (roots.size() > 1)
      fail(roots[1].first, "URDF: two root links, '" + roots[0].second + "' (" + where(roots[0].first) + ") and '" + roots[1].second +
                               "' (expected one link that is no joint's child: join '" + roots[1].second + "' to the tree with a joint, or remove it)");
  }

  // cos and sin of an angle as written; within the tolerance of a right angle, exactly 0 and ±1.
  std::pair<double, double> cos_sin(double v, SourcePos pos, const std::string& joint) {
    const RightAngle r = nearest_right_angle(v);
    const double dist = r.distance;
    const bool first = seen_.insert({pos.line, pos.column}).second;  // an origin is composed more than once
    if (dist <= tol_) {
      if (first && dist > 4e-16 * std::max(1.0, std::abs(v))) snapped_.push_back({pos, joint, v, dist});
      return {r.cos, r.sin};
    }
    if (first && dist < 1e-4) near_.push_back({pos, joint, v, dist});
    return {std::cos(v), std::sin(v)};
  }

  // A joint's <origin> as written: translation and R = Rz(yaw) Ry(pitch) Rx(roll), built from
  // the angles in the file (not urdfdom's quaternion), right angles exact.
  Isometry3d origin_of(const urdf::Joint& j) {
    // The scan's names are as written; urdfdom decodes entities (&amp;): a name it changed has no
    // entry, so take urdfdom's own pose then.
    const auto it = origins_.find(j.name);
    if (it == origins_.end()) return to_iso(j.parent_to_joint_origin_transform);
    const OriginText& o = it->second;
    Isometry3d t = Isometry3d::Identity();
    t.linear() = rotation_of(o.rpy, o.rpy_pos, "joint '" + j.name + "'");
    t.translation() = Vector3d(o.xyz[0], o.xyz[1], o.xyz[2]);
    return t;
  }

  // R = Rz(yaw) Ry(pitch) Rx(roll) of angles as written, right angles exact.
  Matrix3d rotation_of(const std::array<double, 3>& rpy, const std::array<SourcePos, 3>& pos, const std::string& what) {
    const auto [cr, sr] = cos_sin(rpy[0], pos[0], what);
    const auto [cp, sp] = cos_sin(rpy[1], pos[1], what);
    const auto [cy, sy] = cos_sin(rpy[2], pos[2], what);
    Matrix3d rz, ry, rx;
    rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
    ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
    rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
    return rz * ry * rx;
  }

  static bool moving(const urdf::Joint& j) { return j.type != urdf::Joint::FIXED; }
  static bool is_chain_type(const urdf::Joint& j) {
    return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS || j.type == urdf::Joint::PRISMATIC;
  }

  // The joints from `root` down to the tip link (--tip), or along the trunk without one.
  std::vector<urdf::JointConstSharedPtr> chain_path(const urdf::LinkConstSharedPtr& root) {
    std::vector<urdf::JointConstSharedPtr> path;
    if (!opt_.tip.empty()) {
      urdf::LinkConstSharedPtr tip = u_->getLink(opt_.tip);
      if (!tip) fail(robot_pos_, "URDF: tip link '" + opt_.tip + "' is not a link of robot '" + u_->getName() + "' (expected one of " + leaf_list() + ")");
      tip_ = opt_.tip;
      for (urdf::LinkConstSharedPtr l = tip; l != root;) {
        if (!l->parent_joint)
          fail(robot_pos_, "URDF: tip link '" + opt_.tip + "' is not below root link '" + root->name + "' (expected a link of the subtree of '" + root->name + "')");
        path.push_back(l->parent_joint);
        l = u_->getLink(l->parent_joint->parent_link_name);
      }
      std::reverse(path.begin(), path.end());
      return path;
    }
    // The trunk: from the root, through each rigid body; where several moving joints leave one,
    // the chain follows the one beyond which the longest chain of moving joints lies, and ends
    // there when two are equally long (or, at the root, asks for the tip).
    urdf::LinkConstSharedPtr body = root;
    for (;;) {
      std::vector<std::pair<urdf::JointConstSharedPtr, std::vector<urdf::JointConstSharedPtr>>> out;  // moving joint, fixed path to it
      std::vector<std::pair<urdf::LinkConstSharedPtr, std::vector<urdf::JointConstSharedPtr>>> todo{{body, {}}};
      while (!todo.empty()) {
        auto [l, via] = todo.back();
        todo.pop_back();
        for (const auto& j : l->child_joints) {
          auto next = via;
          next.push_back(j);
          if (moving(*j) && !opt_.locks.count(j->name)) out.push_back({j, next});
          else todo.push_back({u_->getLink(j->child_link_name), next});
        }
      }
      if (out.empty()) return path;
      std::size_t best = 0;
      bool tie = false;
      std::vector<int> depth;
      for (std::size_t i = 0; i < out.size(); ++i) {
        depth.push_back(moving_depth(out[i].first));
        if (depth[i] > depth[best]) {
          best = i;
          tie = false;
        } else if (i != best && depth[i] == depth[best]) {
          tie = true;
        }
      }
      if (out.size() > 1) {
        std::string names;
        for (std::size_t i = 0; i < out.size(); ++i)
          if (tie || i != best) names += (names.empty() ? "'" : ", '") + out[i].first->name + "'";
        if (tie && path.empty())
          fail(link_pos(body->name), "URDF: the tree branches at link '" + body->name + "' into equally long chains (moving joints " + names +
                                         "); name the chain's end with --tip LINK (one of " + leaf_list() + "), the rest is locked");
        if (tie) {
          notes_.push_back("the tree branches beyond link '" + body->name + "' into equally long chains (moving joints " + names +
                           "): the chain ends there and they are locked; --tip LINK chooses another end");
          return path;
        }
        notes_.push_back("the tree branches beyond link '" + body->name + "': the chain follows joint '" + out[best].first->name +
                         "' (the longest branch); " + names + " locked; --tip LINK chooses another end");
      }
      for (const auto& j : out[best].second) path.push_back(j);
      body = u_->getLink(out[best].first->child_link_name);
    }
  }

  // The most moving joints on one path down from joint j (j included when it moves).
  int moving_depth(const urdf::JointConstSharedPtr& j) const {
    int below = 0;
    if (urdf::LinkConstSharedPtr c = u_->getLink(j->child_link_name))
      for (const auto& k : c->child_joints) below = std::max(below, moving_depth(k));
    return below + (moving(*j) && !opt_.locks.count(j->name) ? 1 : 0);
  }

  std::string leaf_list() const {
    std::string s;
    int k = 0;
    for (const auto& [n, l] : u_ ? u_->links_ : std::map<std::string, urdf::LinkSharedPtr>{})
      if (l->child_joints.empty()) {
        if (++k > 12) return s + ", ...";
        s += (s.empty() ? "" : ", ") + n;
      }
    return s;
  }

  // The chain's joints: the path's moving joints, but a mimic of a joint off the chain, which is
  // locked with it.
  void choose_chain(const std::vector<urdf::JointConstSharedPtr>& path) {
    std::set<std::string> on_path;
    for (const auto& j : path)
      if (moving(*j)) on_path.insert(j->name);
    for (const auto& j : path) {
      if (!moving(*j)) continue;
      if (opt_.locks.count(j->name))
        fail(robot_pos_, "URDF: --lock " + j->name + ": '" + j->name + "' is a joint of the chain (expected a joint off the chain from '" +
                             root_->name + "' to the tip)");
      if (!is_chain_type(*j)) fail_root_mover(*j, "on the chain");
      if (j->mimic && !on_path.count(j->mimic->joint_name)) {
        lock_[j->name] = 0;  // resolved with the others
        continue;
      }
      chain_.push_back(j);
      chain_names_.insert(j->name);
    }
    check_locks();
  }

  // A planar base (mobile manipulators): three joints before the model's, x and y along the world's
  // axes and the yaw about its z, whose link is the root body; the first two links are massless.
  // Everything indexed by joint or link frame moves up by three.
  void add_planar_base(RobotModel& m) {
    const Link root = merged_link(base_body_, "");
    std::set<std::string> names;
    for (const Joint& j : m.joints) names.insert(j.name);
    auto fresh = [&](std::string n) {
      while (names.count(n)) n += '_';
      names.insert(n);
      return n;
    };
    std::vector<Joint> joints;
    std::vector<Link> links;
    const char* axes[] = {"x", "y", "yaw"};
    for (int k = 0; k < 3; ++k) {
      Joint j;
      j.name = fresh(std::string("base_") + axes[k]);
      j.pos = robot_pos_;
      j.parent = k - 1;
      j.type = k < 2 ? JointType::kPrismatic : JointType::kRevolute;
      j.geometry = JointGeometry::kOrigin;
      j.dh = {number(0), number(0), number(0), number(0), number(0)};
      for (auto& x : j.origin.xyz) x = number(0);
      for (auto& x : j.origin.rpy) x = number(0);
      j.origin.axis = k == 0 ? std::array<double, 3>{1, 0, 0} : k == 1 ? std::array<double, 3>{0, 1, 0} : std::array<double, 3>{0, 0, 1};
      j.motor.gear_ratio = number(1);
      j.motor.rotor_inertia = j.motor.torque_constant = j.motor.back_emf = j.motor.resistance = j.motor.inductance = number(0);
      joints.push_back(j);
      Link l;
      if (k == 2) {
        l = root;
      } else {
        l.name = j.name;  // a massless carriage
        l.pos = robot_pos_;
        l.mass = number(0);
        for (auto& c : l.com) c = number(0);
        l.inertia = {number(0), number(0), number(0), number(0), number(0), number(0)};
      }
      links.push_back(l);
    }
    for (std::size_t i = 0; i < m.joints.size(); ++i) {
      Joint j = m.joints[i];
      j.parent = m.parent(i) + 3;
      if (j.coupling.master >= 0) j.coupling.master += 3;
      for (auto& [k, a] : j.coupling.plus) k += 3;
      joints.push_back(j);
      links.push_back(m.links[i]);
    }
    m.joints = std::move(joints);
    m.links = std::move(links);
    if (m.tool.link > 0) m.tool.link += 3;
    std::vector<NamedFrame> frames;
    for (NamedFrame f : m.frames) {
      if (f.link == 0 && f.name == root.name) continue;  // the root body's frame is now the yaw joint's link frame
      f.link = f.link == 0 ? 3 : f.link + 3;
      frames.push_back(f);
    }
    m.frames = std::move(frames);
    notes_.push_back("planar base: joints " + m.joints[0].name + ", " + m.joints[1].name + " (prismatic along the world's x and y) and " +
                     m.joints[2].name + " (yaw about its z, moving the root link '" + root.name + "') lead the coordinates");
  }

  // A floating or planar joint among the model's joints: gendyn's joints have one coordinate; a
  // free-flying root is the base (--base floating) from the link that joint carries.
  [[noreturn]] void fail_root_mover(const urdf::Joint& j, const std::string& where) const {
    const std::string kind = j.type == urdf::Joint::FLOATING ? "floating" : "planar";
    const SourcePos pos = type_pos_.count(j.name) ? type_pos_.at(j.name) : joint_pos(j.name);
    if (opt_.base == "floating")
      fail(pos, "URDF: --base floating: joint '" + j.name + "' " + where + " is " + kind + " already (expected --root " +
                    j.child_link_name + " with --base floating, so that link is the floating base)");
    fail(pos, "URDF: joint '" + j.name + "' " + where + " is " + kind +
                  "; gendyn's joints are revolute, continuous, prismatic and fixed (expected one of them, a --root beyond it" +
                  (kind == "floating" ? " (--root " + j.child_link_name + " --base floating: that link a free-flying base)" : std::string()) +
                  ", or --lock " + j.name + "=0 to keep it at its origin)");
  }

  void check_locks() const {
    for (const auto& [name, v] : opt_.locks) {
      urdf::JointConstSharedPtr j = u_->getJoint(name);
      if (!j) fail(robot_pos_, "URDF: --lock " + name + ": no joint '" + name + "' in robot '" + u_->getName() + "'");
      if (!moving(*j))
        fail(joint_pos(name), "URDF: --lock " + name + ": joint '" + name + "' is fixed (expected a moving joint" +
                                  (opt_.tree ? "" : " off the chain") + ")");
    }
  }

  // A link's child joints in file order (urdfdom lists them by name), so that the tree's
  // depth-first order is the order the file writes its branches in.
  std::vector<urdf::JointConstSharedPtr> children_in_file_order(const urdf::LinkConstSharedPtr& link) const {
    std::vector<urdf::JointConstSharedPtr> c(link->child_joints.begin(), link->child_joints.end());
    std::stable_sort(c.begin(), c.end(), [&](const urdf::JointConstSharedPtr& a, const urdf::JointConstSharedPtr& b) {
      const SourcePos pa = joint_pos(a->name), pb = joint_pos(b->name);
      return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
    });
    return c;
  }

  // Tree mode: every moving joint below the root is a joint of the model, in depth-first order,
  // but the --locked ones and the mimics of a joint that is not in the model (locked with it).
  void choose_tree() {
    check_locks();
    if (!opt_.tip.empty()) {
      if (!u_->getLink(opt_.tip))
        fail(robot_pos_, "URDF: tip link '" + opt_.tip + "' is not a link of robot '" + u_->getName() + "' (expected one of " + link_list() + ")");
      tip_ = opt_.tip;
    }
    std::vector<urdf::JointConstSharedPtr> order;  // every joint below the root, depth-first
    std::function<void(const urdf::LinkConstSharedPtr&)> visit = [&](const urdf::LinkConstSharedPtr& l) {
      for (const auto& j : children_in_file_order(l)) {
        order.push_back(j);
        if (urdf::LinkConstSharedPtr c = u_->getLink(j->child_link_name)) visit(c);
      }
    };
    visit(root_);
    std::set<std::string> in;
    for (const auto& j : order)
      if (moving(*j) && !opt_.locks.count(j->name)) in.insert(j->name);
    // A mimic follows its joint; when that one is locked (or not in the tree), so is the mimic.
    for (bool changed = true; changed;) {
      changed = false;
      for (const auto& j : order)
        if (in.count(j->name) && j->mimic && !in.count(j->mimic->joint_name)) {
          in.erase(j->name);
          changed = true;
        }
    }
    for (const auto& j : order) {
      if (!in.count(j->name)) continue;
      if (!is_chain_type(*j)) fail_root_mover(*j, "in the tree below link '" + root_->name + "'");
      chain_.push_back(j);
      chain_names_.insert(j->name);
    }
  }

  // Every moving joint off the chain gets its position: --lock, else a mimic's relation, else 0.
  void resolve_locks() {
    for (const auto& [name, j] : u_->joints_)
      if (moving(*j) && !chain_names_.count(name)) lock_[name] = 0;
    std::map<std::string, int> state;  // 1 resolving, 2 done
    std::function<double(const std::string&, std::vector<std::string>&)> value = [&](const std::string& n, std::vector<std::string>& stack) -> double {
      if (state[n] == 2) return lock_.at(n);
      stack.push_back(n);
      if (state[n] == 1) {
        std::string cyc;
        for (const auto& s : stack) cyc += (cyc.empty() ? "" : " -> ") + s;
        fail(joint_pos(n), "URDF: mimic cycle " + cyc + " (expected each mimic chain to end at an independent joint)");
      }
      state[n] = 1;
      urdf::JointConstSharedPtr j = u_->getJoint(n);
      double v = 0;
      if (opt_.locks.count(n)) {
        v = opt_.locks.at(n);
      } else if (j->mimic) {
        const std::string& of = j->mimic->joint_name;
        urdf::JointConstSharedPtr mj = u_->getJoint(of);
        if (!mj) fail(joint_pos(n), "URDF: joint '" + n + "' mimics '" + of + "', which is not a joint of the robot");
        if (chain_names_.count(of) && opt_.tree)
          fail(joint_pos(n), "URDF: joint '" + n + "' mimics joint '" + of + "' of the tree but is not below root link '" + root_->name +
                                 "' (expected a --root above both, or --lock " + n + "=VALUE)");
        if (chain_names_.count(of))
          fail(joint_pos(n), "URDF: joint '" + n + "' mimics joint '" + of + "' of the chain but is not on it: a branch the chain moves "
                                 "(expected a --tip beyond it, or before '" + of + "')");
        if (!moving(*mj)) fail(joint_pos(n), "URDF: joint '" + n + "' mimics the fixed joint '" + of + "'");
        v = j->mimic->multiplier * value(of, stack) + j->mimic->offset;
      }
      state[n] = 2;
      stack.pop_back();
      lock_[n] = v;
      return v;
    };
    for (auto& [n, v] : lock_) {
      std::vector<std::string> stack;
      value(n, stack);
    }
    // Mimic joints on the chain must end at an independent chain joint; detect cycles there too.
    for (const auto& j : chain_) {
      std::set<std::string> seen{j->name};
      for (urdf::JointConstSharedPtr k = j; k->mimic;) {
        k = u_->getJoint(k->mimic->joint_name);
        if (!k) fail(joint_pos(j->name), "URDF: joint '" + j->name + "' mimics a joint that is not in the robot");
        if (!seen.insert(k->name).second) fail(joint_pos(j->name), "URDF: mimic cycle through joint '" + j->name + "' (expected each mimic chain to end at an independent joint)");
      }
    }
  }

  // The motion of a locked joint at its position.
  Isometry3d locked_motion(const urdf::Joint& j) const {
    Isometry3d t = Isometry3d::Identity();
    if (!is_chain_type(j)) return t;  // floating / planar off the chain: at their origin
    Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    if (!(axis.norm() > 1e-12)) return t;
    axis.normalize();
    const double v = lock_.at(j.name);
    if (v == 0.0) return t;
    if (j.type == urdf::Joint::PRISMATIC) t.translation() = v * axis;
    else t.linear() = Eigen::AngleAxisd(v, axis).toRotationMatrix();
    return t;
  }

  struct Body {  // links rigidly attached to each other (fixed and locked joints)
    urdf::LinkConstSharedPtr root;
    std::vector<std::pair<urdf::LinkConstSharedPtr, Isometry3d>> links;  // frame in the body frame
    urdf::JointConstSharedPtr next;  // the chain joint leaving the body (null for the last)
    Isometry3d next_parent = Isometry3d::Identity();  // its parent link's frame in the body frame
  };
  Body base_body_;  // the root link and what is fixed to it (the floating base's inertia)

  Body collect(const urdf::LinkConstSharedPtr& root) {
    Body b;
    b.root = root;
    std::vector<std::pair<urdf::LinkConstSharedPtr, Isometry3d>> todo{{root, Isometry3d::Identity()}};
    while (!todo.empty()) {
      auto [link, t] = todo.back();
      todo.pop_back();
      b.links.push_back({link, t});
      // Reverse order keeps the file's order in the depth-first listing.
      for (auto it = link->child_joints.rbegin(); it != link->child_joints.rend(); ++it) {
        const urdf::JointConstSharedPtr& j = *it;
        if (chain_names_.count(j->name)) {
          b.next = j;
          b.next_parent = t;
          continue;
        }
        urdf::LinkConstSharedPtr c = u_->getLink(j->child_link_name);
        if (!c) continue;
        Isometry3d o = t * origin_of(*j);
        if (moving(*j)) o = o * locked_motion(*j);
        todo.push_back({c, o});
      }
    }
    return b;
  }

  void build(RobotModel& m) {
    std::vector<Body> bodies{collect(root_)};
    base_body_ = bodies[0];
    while (bodies.back().next) {
      const urdf::JointConstSharedPtr j = bodies.back().next;
      bodies.push_back(collect(u_->getLink(j->child_link_name)));
    }
    if (chain_.empty())
      fail(robot_pos_, "URDF: no moving joint between root link '" + root_->name + "' and the tip" +
                           (tip_.empty() ? std::string() : " '" + tip_ + "'") + " (expected a chain of revolute, continuous or prismatic joints)");
    std::map<std::string, int> index;
    for (std::size_t i = 0; i < chain_.size(); ++i) index[chain_[i]->name] = static_cast<int>(i);
    std::set<std::string> names;
    for (std::size_t i = 0; i < chain_.size(); ++i) {
      add_joint(m, *chain_[i], bodies[i].next_parent, names);
      m.links.push_back(merged_link(bodies[i + 1], chain_[i]->name));
    }
    set_couplings(m, index);
    set_tool(m, bodies.back(), false);
    set_frames(m, bodies);
    note_locks("off the chain", "into the chain");
  }

  // Couplings: q_j = a q_k + b down to an independent joint of the model.
  void set_couplings(RobotModel& m, const std::map<std::string, int>& index) const {
    for (std::size_t i = 0; i < chain_.size(); ++i) {
      double a = 1, b = 0;
      urdf::JointConstSharedPtr k = chain_[i];
      while (k->mimic) {
        b = a * k->mimic->offset + b;
        a = a * k->mimic->multiplier;
        k = u_->getJoint(k->mimic->joint_name);
      }
      if (k != chain_[i]) {
        Coupling& c = m.joints[i].coupling;
        c.master = index.at(k->name);
        c.multiplier = a;
        c.offset = b;
      }
    }
  }

  // What was locked.
  void note_locks(const std::string& where_from, const std::string& into) {
    if (!lock_.empty()) {
      std::string s;
      int k = 0;
      for (const auto& [n, v] : lock_) {
        if (++k > 16) {
          s += fmt::format(" and {} more", lock_.size() - 16);
          break;
        }
        s += fmt::format("{}{} = {:.17g}", s.empty() ? "" : ", ", n, v);
      }
      notes_.push_back(fmt::format("{} joint{} {} locked (their links lumped {}): {}; --lock JOINT=VALUE sets a position",
                                   lock_.size(), lock_.size() == 1 ? "" : "s", where_from, into, s));
    }
  }

  // Tree mode: one body per joint of the model (body 0: the base), collected depth-first in file
  // order through fixed and locked joints, each joint's origin relative to its parent's link frame.
  void build_tree(RobotModel& m) {
    if (chain_.empty())
      fail(robot_pos_, "URDF: no moving joint below root link '" + root_->name + "' (expected revolute, continuous or prismatic joints)");
    std::vector<Body> bodies(1);
    bodies[0].root = root_;
    struct Placed {
      int parent;              // the parent joint's index (-1: the base)
      Isometry3d in_parent;    // the joint's parent link frame in its parent body's frame
    };
    std::vector<Placed> placed;
    std::function<void(const urdf::LinkConstSharedPtr&, int, const Isometry3d&)> visit =
        [&](const urdf::LinkConstSharedPtr& link, int body, const Isometry3d& t) {
          bodies[static_cast<std::size_t>(body)].links.push_back({link, t});
          for (const auto& j : children_in_file_order(link)) {
            urdf::LinkConstSharedPtr c = u_->getLink(j->child_link_name);
            if (!c) continue;
            if (chain_names_.count(j->name)) {
              placed.push_back({body - 1, t});
              const int k = static_cast<int>(bodies.size());
              bodies.push_back({});
              bodies.back().root = c;
              visit(c, k, Isometry3d::Identity());
              continue;
            }
            Isometry3d o = t * origin_of(*j);
            if (moving(*j)) o = o * locked_motion(*j);
            visit(c, body, o);
          }
        };
    visit(root_, 0, Isometry3d::Identity());
    base_body_ = bodies[0];
    std::map<std::string, int> index;
    for (std::size_t i = 0; i < chain_.size(); ++i) index[chain_[i]->name] = static_cast<int>(i);
    std::set<std::string> names;
    for (std::size_t i = 0; i < chain_.size(); ++i) {
      add_joint(m, *chain_[i], placed[i].in_parent, names);
      m.joints.back().parent = placed[i].parent;
      m.links.push_back(merged_link(bodies[i + 1], chain_[i]->name));
    }
    set_couplings(m, index);
    if (!tip_.empty()) {
      std::size_t k = 0;
      bool found = false;
      for (std::size_t b = 0; b < bodies.size() && !found; ++b)
        for (const auto& [link, t] : bodies[b].links)
          if (link->name == tip_) {
            k = b;
            found = true;
          }
      if (!found)
        fail(robot_pos_, "URDF: tip link '" + tip_ + "' is not below root link '" + root_->name + "' (expected a link of the subtree of '" +
                             root_->name + "')");
      if (k == 0)
        fail(robot_pos_, "URDF: tip link '" + tip_ + "' is fixed to the base '" + root_->name +
                             "' (expected a link moved by a joint of the tree; every link is a frame anyway)");
      set_tool(m, bodies[k], true);
      m.tool.link = static_cast<int>(k);
    } else {
      set_tool(m, bodies.back(), true);
      m.tool.link = static_cast<int>(bodies.size() - 1);
    }
    set_frames(m, bodies);
    note_locks("not in the tree", "into the link they hang from");
  }

  void add_joint(RobotModel& m, const urdf::Joint& uj, const Isometry3d& parent_in_body, std::set<std::string>& names) {
    const SourcePos jp = joint_pos(uj.name);
    Joint j;
    j.name = uj.name;
    j.pos = jp;
    if (!is_usable_identifier(j.name)) {
      std::string id = identifier_of(j.name, "joint_");
      while (names.count(id)) id += '_';
      notes_.push_back("joint name '" + j.name + "' is not a C++ identifier; the kernels call it '" + id + "'");
      j.name = id;
    }
    names.insert(j.name);
    j.type = uj.type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
    j.geometry = JointGeometry::kOrigin;
    j.dh = {number(0), number(0), number(0), number(0), number(0)};
    const Isometry3d o = parent_in_body * origin_of(uj);
    const Matrix3d R = entries_snapped(o.linear());
    const Vector3d rpy = rpy_of(R);
    for (int k = 0; k < 3; ++k) {
      j.origin.xyz[static_cast<std::size_t>(k)] = number(clean(o.translation()[k]), jp);
      j.origin.rpy[static_cast<std::size_t>(k)] = number(clean(rpy[k]), jp);
    }
    j.origin.has_rotation = true;
    j.origin.rotation = to_rotation(R);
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
  }

  // A composed rotation's entries within 1e-12 of 0 or ±1 are taken as exact (unless the file's
  // values are kept exactly), so the structure of right-angle frames survives composition.
  Matrix3d entries_snapped(const Matrix3d& r) const { return tol_ > 0 ? snapped(r, 1e-12) : r; }

  // The body's inertial data in its root link's frame, about the combined centre of mass.
  Link merged_link(const Body& body, const std::string& joint) {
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
      // urdfdom reads a missing <inertia> as zeros: a point mass, which a CAD export never means.
      if (auto it = no_inertia_.find(link->name); it != no_inertia_.end() && !opt_.inertia_given.count(l.name))
        fail(it->second, "URDF: link '" + link->name + "' has a mass but no <inertia> (expected <inertia ixx=\"...\" ixy=\"...\" ixz=\"...\" "
                         "iyy=\"...\" iyz=\"...\" izz=\"...\"/>, zeros for a point mass; a YAML model on the URDF can give it)");
      const urdf::Inertial& in = *link->inertial;
      if (in.mass < 0) fail(link_pos(link->name), "URDF: negative mass of link '" + link->name + "'");
      Isometry3d origin = to_iso(in.origin);
      if (auto it = inertial_rpy_.find(link->name); it != inertial_rpy_.end())
        origin.linear() = rotation_of(it->second.first, it->second.second, "the inertial frame of link '" + link->name + "'");
      const Isometry3d io = t * origin;
      Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Matrix3d r = io.linear();
      parts.push_back({in.mass, io.translation(), r * I * r.transpose()});
      mass += in.mass;
      h += in.mass * io.translation();
    }
    if (!any && !opt_.inertia_given.count(l.name))
      fail(l.pos, "URDF: link '" + l.name + "' (" + (joint.empty() ? std::string("the floating base") : "moved by joint '" + joint + "'") +
                      ") has no <inertial> (expected its mass, origin and inertia)");
    const Vector3d c = mass > 0 ? Vector3d(h / mass) : Vector3d::Zero();
    Matrix3d I = Matrix3d::Zero();
    for (const auto& p : parts) {
      const Vector3d d = p.c - c;
      I += p.I + p.m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
    }
    // Physically realisable: positive semi-definite (else an error). A violated triangle
    // inequality, which real URDFs carry (CAD exports rounded per entry), is kept with a note, as
    // KDL, MuJoCo and Pinocchio keep it; a YAML model on the URDF can replace the inertia. Not
    // checked here when the caller replaces the link's inertial data.
    if (!opt_.inertia_given.count(l.name)) {
      const Eigen::SelfAdjointEigenSolver<Matrix3d> es(I);
      const Vector3d ev = es.eigenvalues();
      const double tol = 1e-9 * std::max(1e-12, ev.cwiseAbs().maxCoeff());
      std::ostringstream os;
      os << ev[0] << ", " << ev[1] << ", " << ev[2];
      const std::string fix = "a YAML model on the URDF can replace it: links: [{name: " + l.name + ", inertia: ...}]";
      if (ev.minCoeff() < -tol)
        fail(l.pos, "URDF: inertia of link '" + l.name + "' is not that of a rigid body: principal moments " + os.str() +
                        " (expected all >= 0; " + fix + ")");
      if (ev[0] + ev[1] < ev[2] - tol)
        notes_.push_back(fmt::format("{}:{}: the inertia of link '{}' violates the triangle inequality by {:.2g} % (principal moments {}): "
                                     "no rigid body has it; kept as written ({})",
                                     file_, where(l.pos), l.name, 100.0 * (ev[2] - ev[0] - ev[1]) / ev[2], os.str(), fix));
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

  // Rigid attachment only (fixed joints): the links a tool can be.
  static bool fixed_to(const Body& body, const urdf::LinkConstSharedPtr& link, const urdf::ModelInterface& u) {
    for (urdf::LinkConstSharedPtr l = link; l != body.root;) {
      if (!l->parent_joint || l->parent_joint->type != urdf::Joint::FIXED) return false;
      l = u.getLink(l->parent_joint->parent_link_name);
    }
    return true;
  }

  // The tool frame: --tip, else among the leaves fixed to the last moving link: tool0, then a
  // name with tcp, tool, ee / end_effector / eef, flange; else the farthest from the link's origin;
  // ties in file order. A note names the choice and the alternatives.
  // Tree mode (`tree`): the body is the tool's (--tip) or the last joint's in depth-first order,
  // and the note always says what was chosen, every link being a frame.
  void set_tool(RobotModel& m, const Body& body, bool tree) {
    Isometry3d t = Isometry3d::Identity();
    std::string name;
    if (!tip_.empty()) {
      bool found = false;
      for (const auto& [link, lt] : body.links)
        if (link->name == tip_) {
          t = lt;
          found = true;
        }
      if (!found) fail(robot_pos_, "URDF: tip link '" + tip_ + "' is not attached to the last moving link '" + body.root->name + "'");
      name = tip_ == body.root->name ? "tool" : tip_;
    } else {
      struct Leaf {
        std::string name;
        Isometry3d t;
        SourcePos pos;
      };
      std::vector<Leaf> leaves;
      for (const auto& [link, lt] : body.links)
        if (link != body.root && link->child_joints.empty() && fixed_to(body, link, *u_)) leaves.push_back({link->name, lt, link_pos(link->name)});
      std::sort(leaves.begin(), leaves.end(), [](const Leaf& a, const Leaf& b) {
        return a.pos.line != b.pos.line ? a.pos.line < b.pos.line : a.pos.column < b.pos.column;
      });
      auto rank = [](const std::string& n) {
        std::string s;
        for (char c : n) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (s == "tool0") return 0;
        if (s.find("tcp") != std::string::npos) return 1;
        if (s.find("tool") != std::string::npos) return 2;
        if (s.find("end_effector") != std::string::npos || s.find("eef") != std::string::npos || s.find("ee_") != std::string::npos ||
            (s.size() >= 3 && s.compare(s.size() - 3, 3, "_ee") == 0))
          return 3;
        if (s.find("flange") != std::string::npos) return 4;
        return 5;
      };
      if (leaves.empty()) {
        name = "tool";
        if (tree)
          notes_.push_back("tool frame: the link frame of '" + body.root->name + "' (joint '" + chain_.back()->name +
                           "', the last joint in depth-first order; no link is fixed to it); every link of the tree is a frame "
                           "(a link frame or frame::NAME); --tip LINK chooses the tool");
      } else {
        std::size_t best = 0;
        for (std::size_t i = 1; i < leaves.size(); ++i) {
          const int ri = rank(leaves[i].name), rb = rank(leaves[best].name);
          if (ri < rb || (ri == rb && ri == 5 && leaves[i].t.translation().norm() > leaves[best].t.translation().norm() + 1e-12)) best = i;
        }
        t = leaves[best].t;
        name = leaves[best].name;
        if (tree) {
          std::string others;
          for (std::size_t i = 0; i < leaves.size(); ++i)
            if (i != best) others += (others.empty() ? "; also fixed to it: '" : ", '") + leaves[i].name + "'";
          notes_.push_back("tool frame: link '" + name + "', fixed to link '" + body.root->name + "' of joint '" + chain_.back()->name +
                           "', the last joint in depth-first order" + others +
                           "; every link of the tree is a frame (a link frame or frame::NAME); --tip LINK chooses the tool");
        } else if (leaves.size() > 1) {
          std::string others;
          for (std::size_t i = 0; i < leaves.size(); ++i)
            if (i != best) others += (others.empty() ? "'" : ", '") + leaves[i].name + "'";
          notes_.push_back("tool frame: link '" + name + "' (of the links fixed to '" + body.root->name + "': also " + others +
                           ", each a named frame); --tip LINK chooses");
        }
      }
    }
    const Matrix3d R = entries_snapped(t.linear());
    const Vector3d rpy = rpy_of(R);
    for (int k = 0; k < 3; ++k) {
      m.tool.xyz[static_cast<std::size_t>(k)] = number(clean(t.translation()[k]));
      m.tool.rpy[static_cast<std::size_t>(k)] = number(clean(rpy[k]));
    }
    m.tool.has_rotation = true;
    m.tool.rotation = to_rotation(R);
    m.tool.name = name;
  }

  // Every other link rigidly attached to the chain (base links included) is a named frame.
  void set_frames(RobotModel& m, const std::vector<Body>& bodies) {
    std::set<std::string> taken{m.tool.name};
    for (const Link& l : m.links) taken.insert(l.name);
    for (std::size_t k = 0; k < bodies.size(); ++k)
      for (const auto& [link, t] : bodies[k].links) {
        if (taken.count(link->name)) continue;
        taken.insert(link->name);
        NamedFrame f;
        f.name = link->name;
        f.link = static_cast<int>(k);
        for (int a = 0; a < 3; ++a) f.xyz[static_cast<std::size_t>(a)] = clean(t.translation()[a]);
        f.rotation = to_rotation(entries_snapped(t.linear()));
        m.frames.push_back(f);
      }
  }

  void report_snaps() {
    auto by_pos = [](const Snapped& a, const Snapped& b) {
      return a.pos.line != b.pos.line ? a.pos.line < b.pos.line : a.pos.column < b.pos.column;
    };
    std::sort(snapped_.begin(), snapped_.end(), by_pos);
    std::sort(near_.begin(), near_.end(), by_pos);
    auto list = [&](const std::vector<Snapped>& v) {
      std::string s;
      for (std::size_t i = 0; i < v.size() && i < 6; ++i)
        s += fmt::format("{}{}:{} ({} of {}, {:.3g} rad away)", s.empty() ? "" : ", ", file_, where(v[i].pos),
                         fmt::format("{:.12g}", v[i].value), v[i].joint, v[i].distance);
      if (v.size() > 6) s += fmt::format(" and {} more", v.size() - 6);
      return s;
    };
    if (!snapped_.empty()) {
      double worst = 0;
      for (const auto& s : snapped_) worst = std::max(worst, s.distance);
      notes_.push_back(fmt::format("{} angle{} within {:.3g} rad of a right angle taken as exact (largest distance {:.3g}): {}; "
                                   "--snap-angles=0 keeps the file's values",
                                   snapped_.size(), snapped_.size() == 1 ? "" : "s", tol_, worst, list(snapped_)));
    }
    if (!near_.empty()) {
      double worst = 0;
      for (const auto& s : near_) worst = std::max(worst, s.distance);
      const double suggest = std::pow(10.0, std::ceil(std::log10(worst * 1.0001)));
      notes_.push_back(fmt::format("{} angle{} near a right angle kept as written (general geometry): {}; if the file means right angles, "
                                   "--snap-angles={:g} takes them as exact",
                                   near_.size(), near_.size() == 1 ? "" : "s", list(near_), suggest));
    }
  }
};

}  // namespace

RobotModel load_urdf_from_string(const std::string& text, const std::string& file_name, const LoadOptions& opt) {
  RobotModel m = UrdfLoader(file_name, opt).load(text);
  m.source_files = {file_name};
  return m;
}

RobotModel load_urdf(const std::string& path, const LoadOptions& opt) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path, {0, 0}, "cannot open model file (expected a readable URDF file)");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_urdf_from_string(ss.str(), path, opt);
}

}  // namespace gendyn::model
