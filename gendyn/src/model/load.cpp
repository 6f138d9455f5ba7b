#include "gendyn/model/load.hpp"
#include "source_hash.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "gendyn/kernels/registry.hpp"

namespace gendyn::model {

namespace {
std::string diagnostic(const std::string& file, SourcePos pos, const std::string& message) {
  if (pos.line <= 0) return file + ": error: " + message;  // not about a place in the file
  return file + ":" + std::to_string(pos.line) + ":" + std::to_string(pos.column) + ": error: " + message;
}
}  // namespace

ModelError::ModelError(std::string file, SourcePos pos, std::string message)
    : std::runtime_error(diagnostic(file, pos, message)),
      file_(std::move(file)),
      pos_(pos),
      message_(std::move(message)) {}

namespace {


bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  static const std::set<std::string> kKeywords = {
      "alignas", "alignof", "and", "asm", "auto", "bool", "break", "case", "catch", "char",
      "class", "const", "constexpr", "continue", "default", "delete", "do", "double", "else",
      "enum", "explicit", "export", "extern", "false", "float", "for", "friend", "goto", "if",
      "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "not", "nullptr",
      "operator", "or", "private", "protected", "public", "register", "return", "short",
      "signed", "sizeof", "static", "struct", "switch", "template", "this", "throw", "true",
      "try", "typedef", "typename", "union", "unsigned", "using", "virtual", "void", "volatile",
      "while", "std", "p", "q", "qd", "qdd", "T", "M", "V", "G", "F", "tau"};
  return kKeywords.count(s) == 0;
}

// After a YAML syntax error: the first flow bracket that is closed by the wrong one, or never
// closed (end of file, or a block entry or key at the opening line's indentation or less, where
// the flow collection must have ended). Quotes and comments are skipped.
std::optional<std::pair<SourcePos, std::string>> unbalanced_bracket(const std::string& t) {
  struct Open {
    char c;
    SourcePos pos;
    int indent;
  };
  std::vector<Open> stack;
  int line = 1, col = 1, indent = 0;
  bool line_start = true;  // only spaces so far on this line
  char prev = '\n';        // previous non-space character on this line ('\n' at its start)
  auto closer = [](char c) { return c == '[' ? ']' : '}'; };
  auto unclosed = [&](const Open& o) {
    return std::make_pair(o.pos, std::string("'") + o.c + "' is never closed (expected '" + closer(o.c) + "')");
  };
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (c == '\n') {
      ++line;
      col = 1;
      indent = 0;
      line_start = true;
      prev = '\n';
      continue;
    }
    if (line_start && c == ' ') {
      ++indent;
      ++col;
      continue;
    }
    if (line_start) {
      line_start = false;
      // A block entry or a key at or left of the opening line's indentation ends the document
      // level the flow collection was on: it was never closed.
      if (!stack.empty() && c != '#' && c != ']' && c != '}' && indent <= stack.front().indent) {
        std::size_t e = t.find('\n', i);
        const std::string rest = t.substr(i, e == std::string::npos ? std::string::npos : e - i);
        if ((c == '-' && (rest.size() == 1 || rest[1] == ' ')) || rest.find(": ") != std::string::npos ||
            (!rest.empty() && rest.back() == ':'))
          return unclosed(stack.back());
      }
    }
    const bool starts_value = prev == '\n' || prev == ':' || prev == '[' || prev == '{' || prev == ',' || prev == '-';
    if (c == '#' && (col == 1 || t[i - 1] == ' ' || t[i - 1] == '\t')) {  // a comment, to the end of the line
      while (i + 1 < t.size() && t[i + 1] != '\n') ++i;
      continue;
    }
    if ((c == '"' || c == '\'') && starts_value) {  // a quoted scalar (may span lines)
      for (++i, ++col; i < t.size(); ++i, ++col) {
        if (t[i] == '\n') {
          ++line;
          col = 0;
        } else if (c == '"' && t[i] == '\\') {
          ++i;
          ++col;
        } else if (t[i] == c) {
          if (c == '\'' && i + 1 < t.size() && t[i + 1] == '\'') {
            ++i;
            ++col;
          } else {
            break;
          }
        }
      }
      prev = c;
      ++col;
      continue;
    }
    if ((c == '[' || c == '{') && (starts_value || !stack.empty())) {
      stack.push_back({c, {line, col}, stack.empty() ? indent : stack.front().indent});
    } else if ((c == ']' || c == '}') && !stack.empty()) {
      const Open o = stack.back();
      if (closer(o.c) != c)
        return std::make_pair(SourcePos{line, col}, std::string("'") + c + "' closes the '" + o.c + "' at " + std::to_string(o.pos.line) +
                                                         ":" + std::to_string(o.pos.column) + " (expected '" + closer(o.c) + "')");
      stack.pop_back();
    }
    if (c != ' ' && c != '\t') prev = c;
    ++col;
  }
  if (!stack.empty()) return unclosed(stack.back());
  return std::nullopt;
}

class Loader {
 public:
  Loader(std::string file, LoadOptions opt) : file_(std::move(file)), opt_(std::move(opt)) {}

  RobotModel load(const std::string& text) {
    text_ = &text;
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      SourcePos at{e.mark.line + 1, e.mark.column + 1};
      std::string msg = e.msg;
      if (auto b = unbalanced_bracket(text); b && (b->first.line < at.line || (b->first.line == at.line && b->first.column <= at.column) || at.line <= 0)) {
        at = b->first;  // yaml-cpp tells where it gave up; the bracket is where the mistake is
        msg = b->second;
      }
      throw ModelError(file_, at, "YAML syntax: " + msg);
    }
    RobotModel m;
    m.source_file = file_;
    m.source_files = {file_};
    m.hash = detail::source_hash(text);
    if (!root.IsMap()) fail(root, "expected a mapping with keys name, joints, links (the top level of a model)");
    if (root["urdf"]) return load_on_urdf(root, text);
    check_keys(root, {"name", "convention", "gravity", "parameters", "symbolic", "joints", "links", "tool", "frames", "kernels"});
    load_kernels(root, m);

    const YAML::Node name = require(root, "name", "the model's name, a C++ identifier");
    m.name = scalar(name, "a C++ identifier");
    if (!opt_.name.empty()) m.name = opt_.name;  // replaces the file's before it is checked
    else if (!is_identifier(m.name)) fail(name, "model name '" + m.name + "' is not usable as a C++ identifier (expected letters, digits and _ , not a keyword; or --name)");
    if (opt_.snap_tolerance >= 0) m.snap_tolerance = opt_.snap_tolerance;

    if (root["convention"]) {
      std::string c = scalar(root["convention"], "dh or mdh");
      if (c == "dh") m.convention = Convention::kDh;
      else if (c == "mdh") m.convention = Convention::kMdh;
      else fail(root["convention"], "unknown convention '" + c + "' (expected dh or mdh)");
    }

    load_parameters(root, m);

    if (root["gravity"]) m.gravity = vec3(root["gravity"], "gravity");
    else for (int i = 0; i < 3; ++i) m.gravity[i] = constant(i == 2 ? -9.81 : 0.0);

    const YAML::Node joints = require(root, "joints", "a list of joints, base to tip");
    if (!joints.IsSequence() || joints.size() == 0) fail(joints, "expected a non-empty list of joints");
    for (const auto& j : joints) m.joints.push_back(load_joint(j, m.joints.size()));
    load_couplings(joints, m);
    std::set<std::string> names;
    for (std::size_t i = 0; i < m.joints.size(); ++i) {
      if (!names.insert(m.joints[i].name).second)
        fail(joints[i], "duplicate joint name '" + m.joints[i].name + "'");
    }

    const YAML::Node links = require(root, "links", "a list of links, one per joint");
    if (!links.IsSequence()) fail(links, "expected a list of links, one per joint");
    if (links.size() != joints.size())
      fail(links, "expected " + std::to_string(joints.size()) + " links (one per joint), got " + std::to_string(links.size()));
    for (const auto& l : links) m.links.push_back(load_link(l, m.links.size()));
    resolve_parents(joints, m);

    load_tool(root, m);
    load_frames(root, m);
    return m;
  }

 private:
  // A link named by `n` (a link's name, or `base`): its 1-based frame index, 0 for the base.
  int link_index(const YAML::Node& n, const RobotModel& m, const std::string& what) {
    const std::string name = scalar(n, "a link name or base");
    for (std::size_t i = 0; i < m.links.size(); ++i)
      if (m.links[i].name == name) return static_cast<int>(i) + 1;
    if (name == "base") return 0;
    std::string names = "base";
    for (const Link& l : m.links) names += ", " + l.name;
    fail(n, what + ": unknown link '" + name + "' (expected one of: " + names + ")");
  }

  // A kinematic tree: each joint's `parent:` names the link it hangs from (the link of an earlier
  // joint, or base); without it, the link of the joint before (a serial chain).
  void resolve_parents(const YAML::Node& joints, RobotModel& m) {
    for (std::size_t i = 0; i < m.joints.size(); ++i) {
      const YAML::Node p = joints[i]["parent"];
      if (!p) continue;
      const int link = link_index(p, m, "parent of joint '" + m.joints[i].name + "'");
      if (link > static_cast<int>(i))
        fail(p, "joint '" + m.joints[i].name + "' hangs from link '" + m.links[static_cast<std::size_t>(link - 1)].name +
                    "', whose joint comes after it (expected base or the link of an earlier joint: joints are listed parents first)");
      if (link - 1 != static_cast<int>(i) - 1 && m.convention == Convention::kDh && m.joints[i].geometry == JointGeometry::kDh)
        fail(p, "joint '" + m.joints[i].name + "' branches off link '" + (link ? m.links[static_cast<std::size_t>(link - 1)].name : std::string("base")) +
                    "' with a standard-DH row, whose frame sits on its one child's axis (expected convention: mdh, or origin and axis)");
      m.joints[i].parent = link - 1;
    }
  }

  // Frames rigidly attached to a link (feet, hands, cameras): `frames: [{name, link, xyz, rpy}]`,
  // each a frame of transforms() and the Jacobians (NamedFrame), numbers only.
  void load_frames(const YAML::Node& root, RobotModel& m) {
    const YAML::Node fs = root["frames"];
    if (!fs) return;
    if (!fs.IsSequence()) fail(fs, "expected a list of frames {name, link, xyz, rpy}");
    std::set<std::string> names{m.tool.name};
    for (const Link& l : m.links) names.insert(l.name);
    for (const YAML::Node& f : fs) {
      if (!f.IsMap()) fail(f, "expected a frame mapping {name, link, xyz, rpy}");
      check_keys(f, {"name", "link", "xyz", "rpy"});
      NamedFrame nf;
      const YAML::Node name = require(f, "name", "the frame's name, a C++ identifier");
      nf.name = scalar(name, "a frame name");
      if (!is_identifier(nf.name)) fail(name, "frame name '" + nf.name + "' is not a C++ identifier");
      if (!names.insert(nf.name).second) fail(name, "duplicate frame name '" + nf.name + "' (expected a name no link, the tool or another frame has)");
      nf.link = link_index(require(f, "link", "the link the frame is fixed to (or base)"), m, "frame '" + nf.name + "'");
      const std::array<Quantity, 3> xyz = f["xyz"] ? vec3(f["xyz"], "frame xyz") : zero3(), rpy = f["rpy"] ? vec3(f["rpy"], "frame rpy") : zero3();
      for (std::size_t k = 0; k < 3; ++k) {
        if (xyz[k].depends_on_symbolic || rpy[k].depends_on_symbolic)
          fail(f, "frame '" + nf.name + "': a frame's pose is numbers (expected no symbolic parameter)");
        nf.xyz[k] = xyz[k].value;
      }
      nf.rotation = rpy_rotation(rpy[0].value, rpy[1].value, rpy[2].value, m.snap_tolerance);
      m.frames.push_back(nf);
    }
  }

  // R = Rz(yaw) Ry(pitch) Rx(roll), an angle within the snap tolerance of a right angle taken as it
  // (exact 0 and ±1 entries), as for the tool's rpy and a URDF's origins.
  static Rotation rpy_rotation(double r, double p, double y, double snap) {
    auto cos_sin = [snap](double v) {
      const RightAngle a = nearest_right_angle(v);
      return a.distance <= snap ? std::pair<double, double>(a.cos, a.sin) : std::pair<double, double>(std::cos(v), std::sin(v));
    };
    const auto [cr, sr] = cos_sin(r);
    const auto [cp, sp] = cos_sin(p);
    const auto [cy, sy] = cos_sin(y);
    return {{{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr}, {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr}, {-sp, cp * sr, cp * cr}}};
  }

  void load_tool(const YAML::Node& root, RobotModel& m) {
    if (root["tool"]) {
      const YAML::Node t = root["tool"];
      if (!t.IsMap()) fail(t, "expected a mapping with xyz and rpy");
      check_keys(t, {"xyz", "rpy", "link", "name"});
      m.tool.xyz = t["xyz"] ? vec3(t["xyz"], "tool xyz") : zero3();
      m.tool.rpy = t["rpy"] ? vec3(t["rpy"], "tool rpy") : zero3();
      if (t["link"]) {
        m.tool.link = link_index(t["link"], m, "tool");
        if (m.tool.link == 0) fail(t["link"], "the tool is fixed to the base (expected a moving link; use frames: for a frame on the base)");
      }
      if (t["name"]) {
        m.tool.name = scalar(t["name"], "the tool frame's name");
        if (!is_identifier(m.tool.name)) fail(t["name"], "tool name '" + m.tool.name + "' is not a C++ identifier");
      }
    } else {
      m.tool.xyz = zero3();
      m.tool.rpy = zero3();
    }
  }

  // A model on a URDF (`urdf: file`): the URDF gives the chain, geometry, inertia and whatever
  // limits and friction it has; the YAML adds parameters and overrides joint data, link inertial
  // data, gravity, tool and name, by the URDF's names.
  RobotModel load_on_urdf(const YAML::Node& root, const std::string& text) {
    for (const char* k : {"convention"}) {
      if (root[k]) fail(key_of(root, k), std::string("'") + k + "' does not apply to a model on a URDF (geometry comes from the URDF)");
    }
    check_keys(root, {"name", "urdf", "tip", "root", "tree", "base", "lock", "gravity", "parameters", "symbolic", "joints", "links", "tool", "kernels"});
    const YAML::Node urdf = root["urdf"];
    const std::string rel = scalar(urdf, "the path of a URDF file, relative to this file");
    std::filesystem::path path(rel);
    if (path.is_relative()) path = std::filesystem::path(file_).parent_path() / path;
    std::ifstream in(path, std::ios::binary);
    if (!in || std::filesystem::is_directory(path))
      fail(key_of(root, "urdf"), "cannot open URDF file '" + path.string() + "' (named relative to this file)");
    std::stringstream ss;
    ss << in.rdbuf();
    // The YAML's choices, then the caller's (the CLI) over them; overrides reach the URDF loader
    // before its checks, so they can repair what they replace.
    LoadOptions uo = opt_;
    if (uo.tip.empty() && root["tip"]) uo.tip = scalar(root["tip"], "the name of the tool link");
    if (uo.root.empty() && root["root"]) uo.root = scalar(root["root"], "the name of the chain's root link");
    if (const YAML::Node tree = root["tree"]; tree && !uo.tree) {  // the whole kinematic tree (--kinematic-tree)
      const std::string v = scalar(tree, "true or false");
      if (v != "true" && v != "false") fail(tree, "tree: expected true or false (got '" + v + "')");
      uo.tree = v == "true";
    }
    if (const YAML::Node base = root["base"]; base && uo.base.empty()) {  // how the root link moves (--base)
      const std::string v = scalar(base, "fixed, floating or planar");
      if (v != "fixed" && v != "floating" && v != "planar") fail(base, "base: expected fixed, floating or planar (got '" + v + "')");
      uo.base = v;
    }
    if (const YAML::Node lock = root["lock"]) {
      if (!lock.IsMap()) fail(lock, "expected lock as a map {joint: position, ...} of joints off the chain");
      for (auto it = lock.begin(); it != lock.end(); ++it) {
        const std::string j = scalar(it->first, "a joint name");
        const Quantity v = quantity(it->second, "a position (rad or m)");
        if (!uo.locks.count(j)) uo.locks[j] = v.value;
      }
    }
    if (uo.name.empty() && root["name"]) {
      const YAML::Node name = root["name"];
      uo.name = scalar(name, "a C++ identifier");
      if (!is_identifier(uo.name)) fail(name, "model name '" + uo.name + "' is not usable as a C++ identifier (expected letters, digits and _ , not a keyword)");
    }
    if (const YAML::Node links = root["links"]; links && links.IsSequence())
      for (const auto& n : links)
        if (n.IsMap() && n["name"] && n["name"].IsScalar() && (n["mass"] || n["com"] || n["inertia"])) uo.inertia_given.insert(n["name"].Scalar());
    RobotModel m = load_urdf_from_string(ss.str(), path.string(), uo);  // URDF errors: URDF positions
    m.source_file = file_;
    m.source_files = {file_, path.string()};  // the YAML and the URDF, as opened
    m.hash = detail::source_hash(text + '\0' + ss.str());

    load_parameters(root, m);
    if (root["gravity"]) m.gravity = vec3(root["gravity"], "gravity");

    auto known = [](const auto& items) {
      std::string list;
      for (const auto& it : items) list += (list.empty() ? "" : ", ") + it.name;
      return list;
    };
    if (root["joints"]) {
      const YAML::Node joints = root["joints"];
      if (!joints.IsSequence()) fail(joints, "expected a list of joint entries {name, limits, friction, motor}");
      std::set<std::string> seen;
      for (const auto& n : joints) {
        if (!n.IsMap()) fail(n, "expected a joint entry {name, limits, friction, motor}");
        for (const char* k : {"dh", "type"})
          if (n[k]) fail(key_of(n, k), std::string("'") + k + "' does not apply to a joint of a model on a URDF (geometry comes from the URDF)");
        check_keys(n, {"name", "limits", "friction", "motor"});
        const YAML::Node name = require(n, "name", "the name of a moving joint of the URDF");
        const std::string nm = scalar(name, "a joint name");
        auto it = std::find_if(m.joints.begin(), m.joints.end(), [&](const Joint& j) { return j.name == nm; });
        if (it == m.joints.end()) fail(name, "unknown joint '" + nm + "' (the URDF's moving joints are " + known(m.joints) + ")");
        if (!seen.insert(nm).second) fail(name, "joint '" + nm + "' is given twice");
        load_joint_data(n, *it);
      }
    }
    if (root["links"]) {
      const YAML::Node links = root["links"];
      if (!links.IsSequence()) fail(links, "expected a list of link entries {name, mass, com, inertia}");
      std::set<std::string> seen;
      for (const auto& n : links) {
        if (!n.IsMap()) fail(n, "expected a link entry {name, mass, com, inertia}");
        check_keys(n, {"name", "mass", "com", "inertia"});
        const YAML::Node name = require(n, "name", "the name of a moving link of the URDF");
        const std::string nm = scalar(name, "a link name");
        auto it = std::find_if(m.links.begin(), m.links.end(), [&](const Link& l) { return l.name == nm; });
        Link* target = it == m.links.end() ? (m.floating() && m.base_link.name == nm ? &m.base_link : nullptr) : &*it;
        if (!target)
          fail(name, "unknown link '" + nm + "' (the URDF's moving links are " + known(m.links) + (m.floating() ? ", and the base " + m.base_link.name : std::string()) + ")");
        if (!seen.insert(nm).second) fail(name, "link '" + nm + "' is given twice");
        load_link_data(n, *target, false);
      }
    }
    if (root["tool"]) load_tool(root, m);
    load_kernels(root, m);
    return m;
  }

  // `kernels: all | none | [jacobian, coriolis, ...]`: the optional kernels to generate.
  void load_kernels(const YAML::Node& root, RobotModel& m) const {
    const YAML::Node k = root["kernels"];
    if (!k) return;
    const std::vector<std::string>& known = gendyn::kernels::optional_kernels();
    std::string list;
    for (const auto& name : known) list += (list.empty() ? "" : ", ") + name;
    m.kernels_given = true;
    m.kernels.clear();
    if (k.IsScalar()) {
      const std::string v = k.Scalar();
      if (v == "all") m.kernels = known;
      else if (v != "none") fail(k, "kernels: expected all, none or a list of " + list + " (got '" + v + "')");
      return;
    }
    if (!k.IsSequence()) fail(k, "kernels: expected all, none or a list of " + list);
    for (const auto& n : k) {
      const std::string v = scalar(n, "a kernel name");
      if (std::find(known.begin(), known.end(), v) == known.end())
        fail(n, "unknown kernel '" + v + "' (expected one of " + list + ")");
      m.kernels.push_back(v);
    }
  }

  // The key node of `key` in `map` (for diagnostics about the key itself).
  YAML::Node key_of(const YAML::Node& map, const char* key) const {
    for (auto it = map.begin(); it != map.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == key) return it->first;
    return map[key];
  }

  std::string file_;
  LoadOptions opt_;
  const std::string* text_ = nullptr;  // the YAML source, for positions inside quoted scalars
  // Parameter table: name -> index into params_, built before any quantity is read.
  std::map<std::string, std::size_t> index_;
  std::vector<Parameter>* params_ = nullptr;
  std::map<std::string, bool> dep_symbolic_;

  // `offset` >= 0: the error is at that character of the scalar's value (an expression error).
  [[noreturn]] void fail(const YAML::Node& n, const std::string& msg, int offset = -1) const {
    SourcePos p{1, 1};
    if (n.IsDefined()) p = {n.Mark().line + 1, n.Mark().column + 1 + (offset >= 0 ? raw_offset(n, offset) : 0)};
    if (p.line <= 0) p = {1, 1};
    throw ModelError(file_, p, msg);
  }

  // Where character `offset` of scalar `n`'s value is in the source, counted from the scalar's
  // mark: past the opening quote of a quoted scalar, and past its escapes ("\"", '').
  int raw_offset(const YAML::Node& n, int offset) const {
    if (!text_) return offset;
    const std::string& t = *text_;
    const int at = n.Mark().pos;
    if (at < 0 || static_cast<std::size_t>(at) >= t.size()) return offset;
    const char q = t[static_cast<std::size_t>(at)];
    if (q != '"' && q != '\'') return offset;  // plain scalar: the value is the text
    std::size_t i = static_cast<std::size_t>(at) + 1;
    for (int k = 0; k < offset && i < t.size() && t[i] != '\n'; ++k) {
      if (q == '"' && t[i] == '\\' && i + 1 < t.size()) ++i;
      else if (q == '\'' && t[i] == '\'' && i + 1 < t.size() && t[i + 1] == '\'') ++i;
      ++i;
    }
    return static_cast<int>(i - static_cast<std::size_t>(at));
  }

  // The allowed key closest to `k` (at most a third of its letters differ), or "".
  static std::string closest(const std::string& k, std::initializer_list<const char*> allowed) {
    std::string best;
    std::size_t best_d = k.size() / 3 + 1;
    for (const char* a : allowed) {
      const std::string b = a;
      std::vector<std::size_t> row(b.size() + 1);
      for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
      for (std::size_t i = 1; i <= k.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
          const std::size_t up = row[j];
          row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (k[i - 1] == b[j - 1] ? 0 : 1)});
          diag = up;
        }
      }
      if (row[b.size()] < best_d) {
        best_d = row[b.size()];
        best = b;
      }
    }
    return best;
  }

  void check_keys(const YAML::Node& map, std::initializer_list<const char*> allowed) const {
    std::map<std::string, SourcePos> seen;
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    for (auto it = map.begin(); it != map.end(); ++it) {
      // A mapping or list as a key has no string form (as<std::string> would throw; fuzz_model_yaml).
      if (!it->first.IsScalar() && !it->first.IsNull()) fail(it->first, "expected a key name (one of " + list + ")");
      const std::string k = it->first.as<std::string>();
      bool ok = false;
      for (const char* a : allowed) ok = ok || k == a;
      if (ok) {
        const SourcePos here = pos_of(it->first);
        auto [first, fresh] = seen.emplace(k, here);
        if (!fresh)
          fail(it->first, "duplicate key '" + k + "' (first at " + std::to_string(first->second.line) + ":" +
                              std::to_string(first->second.column) + ")");
      } else {
        const std::string near = closest(k, allowed);
        fail(it->first, "unknown key '" + k + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?") +
                            " (expected one of " + list + ")");
      }
    }
  }

  YAML::Node require(const YAML::Node& map, const char* key, const std::string& what) const {
    YAML::Node n = map[key];
    if (!n) fail(map, std::string("missing key '") + key + "' (expected " + what + ")");
    return n;
  }

  std::string scalar(const YAML::Node& n, const std::string& expected) const {
    if (!n.IsScalar()) fail(n, "expected " + expected);
    return n.Scalar();
  }

  static Quantity constant(double v) {
    Quantity q;
    q.expr = make_number(v);
    q.value = v;
    return q;
  }
  static std::array<Quantity, 3> zero3() { return {constant(0), constant(0), constant(0)}; }

  SourcePos pos_of(const YAML::Node& n) const { return {n.Mark().line + 1, n.Mark().column + 1}; }

  // Checks every parameter reference in `e` exists; reports at the reference.
  void check_refs(const YAML::Node& n, const Expr& e) const {
    if (e.kind == Expr::Kind::kParam && index_.count(e.name) == 0)
      fail(n, "undefined parameter '" + e.name + "'" + suggestion(), e.offset);
    for (const auto& a : e.args) check_refs(n, *a);
  }

  std::string suggestion() const {
    if (index_.empty()) return " (the model defines no parameters)";
    std::string list;
    int k = 0;
    for (const auto& [nm, i] : index_) {
      (void)i;
      if (k++ == 8) { list += ", ..."; break; }
      list += (list.empty() ? "" : ", ") + nm;
    }
    return " (expected one of " + list + ")";
  }

  double param_value(const std::string& name) const { return (*params_)[index_.at(name)].value; }

  Quantity quantity(const YAML::Node& n, const std::string& what) {
    if (!n.IsScalar()) fail(n, "expected " + what + " (a number or expression)");
    ParseError err;
    ExprPtr e = parse_expr(n.Scalar(), err);
    if (!e) fail(n, err.message, err.offset);
    check_refs(n, *e);
    Quantity q;
    q.expr = e;
    q.pos = pos_of(n);
    q.value = eval_expr(*e, [this](const std::string& p) { return param_value(p); });
    if (!std::isfinite(q.value)) fail(n, what + " evaluates to " + std::to_string(q.value) + " (expected a finite number)");
    std::vector<std::string> refs;
    collect_params(*e, refs);
    for (const auto& r : refs) q.depends_on_symbolic = q.depends_on_symbolic || dep_symbolic_.at(r);
    return q;
  }

  std::array<Quantity, 3> vec3(const YAML::Node& n, const std::string& what) {
    if (!n.IsSequence() || n.size() != 3) fail(n, "expected " + what + " as a list of 3 numbers [x, y, z]");
    return {quantity(n[0], what + " x"), quantity(n[1], what + " y"), quantity(n[2], what + " z")};
  }

  void load_parameters(const YAML::Node& root, RobotModel& m) {
    params_ = &m.parameters;
    std::vector<YAML::Node> nodes;
    if (root["parameters"]) {
      const YAML::Node ps = root["parameters"];
      if (!ps.IsMap()) fail(ps, "expected a mapping of parameter names to expressions");
      for (auto it = ps.begin(); it != ps.end(); ++it) {
        Parameter p;
        if (!it->first.IsScalar() && !it->first.IsNull()) fail(it->first, "expected a parameter name (an identifier)");
        p.name = it->first.as<std::string>();
        if (!is_identifier(p.name) || p.name == "pi")
          fail(it->first, "parameter name '" + p.name + "' is not an identifier usable in C++ (expected letters, digits and _)");
        if (index_.count(p.name)) fail(it->first, "duplicate parameter '" + p.name + "'");
        if (!it->second.IsScalar()) fail(it->second, "expected an expression for parameter '" + p.name + "'");
        ParseError err;
        p.expr = parse_expr(it->second.Scalar(), err);
        if (!p.expr) fail(it->second, err.message, err.offset);
        p.pos = pos_of(it->second);
        index_[p.name] = m.parameters.size();
        m.parameters.push_back(p);
        nodes.push_back(it->second);
      }
    }
    for (std::size_t i = 0; i < m.parameters.size(); ++i) check_refs(nodes[i], *m.parameters[i].expr);

    if (root["symbolic"]) {
      const YAML::Node s = root["symbolic"];
      if (!s.IsSequence()) fail(s, "expected a list of parameter names");
      for (const auto& n : s) {
        std::string nm = scalar(n, "a parameter name");
        auto it = index_.find(nm);
        if (it == index_.end()) fail(n, "symbolic names undefined parameter '" + nm + "'" + suggestion());
        m.parameters[it->second].symbolic = true;
      }
    }

    // Evaluate in dependency order, detecting cycles.
    std::vector<int> state(m.parameters.size(), 0);  // 0 new, 1 in progress, 2 done
    std::vector<std::string> stack;
    std::function<void(std::size_t)> visit = [&](std::size_t i) {
      Parameter& p = m.parameters[i];
      if (state[i] == 2) return;
      if (state[i] == 1) {
        std::string cycle;
        bool on = false;
        for (const auto& s : stack) {
          on = on || s == p.name;
          if (on) cycle += s + " -> ";
        }
        fail(nodes[i], "circular parameter reference: " + cycle + p.name);
      }
      state[i] = 1;
      stack.push_back(p.name);
      std::vector<std::string> refs;
      collect_params(*p.expr, refs);
      bool dep = p.symbolic;
      for (const auto& r : refs) {
        visit(index_.at(r));
        dep = dep || dep_symbolic_.at(r);
      }
      p.value = eval_expr(*p.expr, [this](const std::string& n) { return param_value(n); });
      if (!std::isfinite(p.value)) fail(nodes[i], "parameter '" + p.name + "' evaluates to a non-finite value");
      dep_symbolic_[p.name] = dep;
      stack.pop_back();
      state[i] = 2;
    };
    for (std::size_t i = 0; i < m.parameters.size(); ++i) visit(i);
  }

  // `mimic: {joint, multiplier, offset}` (no coordinate of its own) and `coupling: {joint: c, ...}`
  // (a transmission: the joint's angle also moves by c times that joint's coordinate), by names of
  // independent joints of the chain.
  void load_couplings(const YAML::Node& joints, RobotModel& m) {
    auto index_of = [&](const YAML::Node& name_node, const std::string& who) {
      const std::string nm = scalar(name_node, "a joint name");
      for (std::size_t k = 0; k < m.joints.size(); ++k)
        if (m.joints[k].name == nm) return static_cast<int>(k);
      std::string list;
      for (const auto& j : m.joints) list += (list.empty() ? "" : ", ") + j.name;
      fail(name_node, "unknown joint '" + nm + "' in " + who + " (expected one of " + list + ")");
    };
    std::size_t i = 0;
    for (const auto& n : joints) {
      Joint& j = m.joints[i];
      if (const YAML::Node mi = n["mimic"]) {
        if (!mi.IsMap()) fail(mi, "expected mimic as {joint: NAME, multiplier: a, offset: b} (q = a q[NAME] + b)");
        check_keys(mi, {"joint", "multiplier", "offset"});
        j.coupling.master = index_of(require(mi, "joint", "the joint it follows"), "mimic");
        if (j.coupling.master == static_cast<int>(i)) fail(mi["joint"], "joint '" + j.name + "' cannot mimic itself");
        if (mi["multiplier"]) j.coupling.multiplier = quantity(mi["multiplier"], "a multiplier").value;
        if (mi["offset"]) j.coupling.offset = quantity(mi["offset"], "an offset").value;
      }
      if (const YAML::Node c = n["coupling"]) {
        if (!c.IsMap()) fail(c, "expected coupling as {JOINT: coefficient, ...} (the joint also moves by coefficient * q[JOINT])");
        for (auto it = c.begin(); it != c.end(); ++it) {
          const int k = index_of(it->first, "coupling");
          if (k == static_cast<int>(i)) fail(it->first, "joint '" + j.name + "' cannot be coupled to itself");
          j.coupling.plus.push_back({k, quantity(it->second, "a coefficient").value});
        }
      }
      ++i;
    }
    // Every joint named must have a coordinate of its own.
    i = 0;
    for (const auto& n : joints) {
      const Coupling& c = m.joints[i].coupling;
      if (c.master >= 0 && m.joints[static_cast<std::size_t>(c.master)].coupling.master >= 0)
        fail(n["mimic"]["joint"], "joint '" + m.joints[i].name + "' mimics '" + m.joints[static_cast<std::size_t>(c.master)].name +
                                      "', itself a mimic joint (expected an independent joint)");
      std::size_t k = 0;
      for (auto it = n["coupling"].begin(); n["coupling"] && it != n["coupling"].end(); ++it, ++k)
        if (m.joints[static_cast<std::size_t>(c.plus[k].first)].coupling.master >= 0)
          fail(it->first, "joint '" + m.joints[i].name + "' is coupled to the mimic joint '" +
                              m.joints[static_cast<std::size_t>(c.plus[k].first)].name + "' (expected an independent joint)");
      ++i;
    }
  }

  Joint load_joint(const YAML::Node& n, std::size_t idx) {
    if (!n.IsMap()) fail(n, "expected a joint mapping with name, type, dh");
    check_keys(n, {"name", "type", "parent", "dh", "origin", "axis", "limits", "friction", "motor", "mimic", "coupling"});
    Joint j;
    j.pos = pos_of(n);
    j.name = n["name"] ? scalar(n["name"], "a joint name") : "q" + std::to_string(idx + 1);
    if (!is_identifier(j.name)) fail(n["name"], "joint name '" + j.name + "' is not a C++ identifier");
    const YAML::Node type = require(n, "type", "revolute or prismatic");
    std::string t = scalar(type, "revolute or prismatic");
    if (t == "revolute") j.type = JointType::kRevolute;
    else if (t == "prismatic") j.type = JointType::kPrismatic;
    else fail(type, "unknown joint type '" + t + "' (expected revolute or prismatic)");

    j.dh = {constant(0), constant(0), constant(0), constant(0), constant(0)};
    if (n["origin"] || n["axis"]) {
      // Explicit geometry, as URDF writes it: the joint frame in the parent link's frame, and the axis.
      if (n["dh"]) fail(n["dh"], "joint '" + j.name + "' has an origin and axis: a DH row too is ambiguous (expected one of dh or origin/axis)");
      j.geometry = JointGeometry::kOrigin;
      j.origin.xyz = zero3();
      j.origin.rpy = zero3();
      if (const YAML::Node o = n["origin"]) {
        if (!o.IsMap()) fail(o, "expected the joint's origin as {xyz: [x, y, z], rpy: [roll, pitch, yaw]}");
        check_keys(o, {"xyz", "rpy"});
        if (o["xyz"]) j.origin.xyz = vec3(o["xyz"], "origin xyz");
        if (o["rpy"]) j.origin.rpy = vec3(o["rpy"], "origin rpy");
      }
      if (const YAML::Node a = n["axis"]) {
        const std::array<Quantity, 3> axis = vec3(a, "axis");
        double norm = 0;
        for (const Quantity& c : axis) {
          if (c.depends_on_symbolic) fail(a, "joint '" + j.name + "': the axis is numbers (expected no symbolic parameter)");
          norm += c.value * c.value;
        }
        norm = std::sqrt(norm);
        if (!(norm > 0) || !std::isfinite(norm)) fail(a, "joint '" + j.name + "': the axis has no direction (expected a non-zero vector)");
        for (std::size_t k = 0; k < 3; ++k) j.origin.axis[k] = axis[k].value / norm;
      }
    } else if (n["dh"]) {
      const YAML::Node dh = n["dh"];
      if (!dh.IsMap()) fail(dh, "expected a mapping {a, alpha, d|theta, offset}");
      if (j.type == JointType::kRevolute) {
        if (dh["theta"]) fail(dh["theta"], "theta is the joint variable of revolute joint '" + j.name + "' (use offset for a constant shift)");
        check_keys(dh, {"a", "alpha", "d", "offset"});
      } else {
        if (dh["d"]) fail(dh["d"], "d is the joint variable of prismatic joint '" + j.name + "' (use offset for a constant shift)");
        check_keys(dh, {"a", "alpha", "theta", "offset"});
      }
      if (dh["a"]) j.dh.a = quantity(dh["a"], "dh a");
      if (dh["alpha"]) j.dh.alpha = quantity(dh["alpha"], "dh alpha");
      if (dh["d"]) j.dh.d = quantity(dh["d"], "dh d");
      if (dh["theta"]) j.dh.theta = quantity(dh["theta"], "dh theta");
      if (dh["offset"]) j.dh.offset = quantity(dh["offset"], "dh offset");
    }

    j.motor.gear_ratio = constant(1);
    j.motor.rotor_inertia = constant(0);
    j.motor.torque_constant = constant(0);
    j.motor.back_emf = constant(0);
    j.motor.resistance = constant(0);
    j.motor.inductance = constant(0);
    load_joint_data(n, j);
    return j;
  }

  // The non-geometric joint data (limits, friction, motor) of a joint entry `n`: `limits` keys
  // given replace those in `j` (the others stay), `friction` and `motor` replace the whole model.
  void load_joint_data(const YAML::Node& n, Joint& j) {
    if (n["limits"]) load_limits(n["limits"], j.limits);
    if (n["friction"]) load_friction(n["friction"], j.friction);
    if (n["motor"]) load_motor(n["motor"], j.motor);
  }

  void load_limits(const YAML::Node& l, Limits& lim) {
    if (!l.IsMap()) fail(l, "expected a mapping {position: [lo, hi], velocity, effort}");
    check_keys(l, {"position", "velocity", "effort"});
    if (l["position"]) {
      const YAML::Node p = l["position"];
      if (!p.IsSequence() || p.size() != 2) fail(p, "expected position limits as [lower, upper]");
      lim.has_position = true;
      lim.lower = quantity(p[0], "lower position limit");
      lim.upper = quantity(p[1], "upper position limit");
      if (!(lim.lower.value < lim.upper.value))
        fail(p, "lower position limit " + fmt_num(lim.lower.value) + " is not below the upper one " +
                    fmt_num(lim.upper.value) + " (expected [lower, upper] with lower < upper)");
    }
    if (l["velocity"]) {
      lim.has_velocity = true;
      lim.velocity = quantity(l["velocity"], "velocity limit");
      if (lim.velocity.value <= 0) fail(l["velocity"], "velocity limit must be positive");
    }
    if (l["effort"]) {
      lim.has_effort = true;
      lim.effort = quantity(l["effort"], "effort limit");
      if (lim.effort.value <= 0) fail(l["effort"], "effort limit must be positive");
    }
  }

  void load_motor(const YAML::Node& mo, Motor& m) {
    if (!mo.IsMap()) fail(mo, "expected a mapping of motor data");
    check_keys(mo, {"gear_ratio", "rotor_inertia", "torque_constant", "back_emf", "resistance", "inductance"});
    m.present = true;
    m.gear_ratio = constant(1);
    m.rotor_inertia = m.torque_constant = m.back_emf = m.resistance = m.inductance = constant(0);
    if (mo["gear_ratio"]) m.gear_ratio = quantity(mo["gear_ratio"], "gear ratio");
    if (mo["rotor_inertia"]) {
      m.rotor_inertia = quantity(mo["rotor_inertia"], "rotor inertia");
      if (m.rotor_inertia.value < 0) fail(mo["rotor_inertia"], "rotor inertia must not be negative");
    }
    if (mo["torque_constant"]) m.torque_constant = quantity(mo["torque_constant"], "torque constant");
    if (mo["back_emf"]) m.back_emf = quantity(mo["back_emf"], "back-EMF constant");
    if (mo["resistance"]) m.resistance = quantity(mo["resistance"], "resistance");
    if (mo["inductance"]) m.inductance = quantity(mo["inductance"], "inductance");
  }

  void load_friction(const YAML::Node& f, Friction& fr) {
    if (!f.IsMap()) fail(f, "expected a mapping {viscous, coulomb, band}");
    check_keys(f, {"viscous", "coulomb", "band"});
    fr.present = true;
    auto pair = [&](const YAML::Node& n, const std::string& what, Quantity& pos, Quantity& neg, bool mirror) {
      if (n.IsSequence()) {
        if (n.size() != 2) fail(n, "expected " + what + " as a number or [positive, negative]");
        pos = quantity(n[0], what);
        neg = quantity(n[1], what);
      } else {
        pos = quantity(n, what);
        neg = pos;
        if (mirror) {
          auto e = std::make_shared<Expr>();
          e->kind = Expr::Kind::kNeg;
          e->args = {pos.expr};
          neg.expr = e;
          neg.value = -pos.value;
        }
      }
    };
    fr.viscous_pos = fr.viscous_neg = fr.coulomb_pos = fr.coulomb_neg = constant(0);
    fr.band_velocity = fr.band_slope = constant(0);
    if (f["viscous"]) pair(f["viscous"], "viscous friction", fr.viscous_pos, fr.viscous_neg, false);
    if (f["coulomb"]) pair(f["coulomb"], "Coulomb friction", fr.coulomb_pos, fr.coulomb_neg, true);
    if (f["band"]) {
      const YAML::Node b = f["band"];
      fr.has_band = true;
      bool slope_given = false;
      if (b.IsMap()) {
        check_keys(b, {"velocity", "slope"});
        fr.band_velocity = quantity(require(b, "velocity", "the band's velocity threshold"), "band velocity");
        if (b["slope"]) {
          fr.band_slope = quantity(b["slope"], "band slope");
          slope_given = true;
        }
      } else {
        fr.band_velocity = quantity(b, "band velocity");
      }
      if (fr.band_velocity.value <= 0) fail(b, "friction band velocity must be positive");
      if (!slope_given) {
        // Continuous at +v_b: slope = (vp*v_b + cp)/v_b.
        auto mk = [](Expr::Kind k, ExprPtr a, ExprPtr c) {
          auto e = std::make_shared<Expr>();
          e->kind = k;
          e->args = {std::move(a), std::move(c)};
          return ExprPtr(e);
        };
        fr.band_slope.expr = mk(Expr::Kind::kAdd, fr.viscous_pos.expr, mk(Expr::Kind::kDiv, fr.coulomb_pos.expr, fr.band_velocity.expr));
        fr.band_slope.value = fr.viscous_pos.value + fr.coulomb_pos.value / fr.band_velocity.value;
        fr.band_slope.depends_on_symbolic = fr.viscous_pos.depends_on_symbolic || fr.coulomb_pos.depends_on_symbolic || fr.band_velocity.depends_on_symbolic;
      }
    }
  }

  Link load_link(const YAML::Node& n, std::size_t idx) {
    if (!n.IsMap()) fail(n, "expected a link mapping with mass, com, inertia");
    check_keys(n, {"name", "mass", "com", "inertia"});
    Link l;
    l.pos = pos_of(n);
    l.name = n["name"] ? scalar(n["name"], "a link name") : "link" + std::to_string(idx + 1);
    l.com = zero3();
    load_link_data(n, l, true);
    return l;
  }

  // The inertial data of a link entry `n` (mass, com, inertia), each replacing that of `l`; with
  // `required`, mass and inertia must be given. Checks the result is physically realisable.
  void load_link_data(const YAML::Node& n, Link& l, bool required) {
    if (required || n["mass"]) {
      const YAML::Node mass = require(n, "mass", "the link's mass in kg");
      l.mass = quantity(mass, "mass");
      if (l.mass.value < 0) fail(mass, "negative mass " + fmt_num(l.mass.value) + " kg (expected >= 0)");
    }
    if (n["com"]) l.com = vec3(n["com"], "com");
    if (!required && !n["inertia"]) {
      if (!l.inertia_about_com && (n["mass"] || n["com"])) check_realisable(n, l);
      return;
    }
    const YAML::Node in = require(n, "inertia", "{xx, yy, zz, xy, xz, yz, about}");
    if (!in.IsMap()) fail(in, "expected the inertia tensor as {xx, yy, zz, xy, xz, yz, about: com|origin}");
    check_keys(in, {"xx", "yy", "zz", "xy", "xz", "yz", "about"});
    auto entry = [&](const char* k, bool diag) {
      if (!in[k]) {
        if (diag) fail(in, std::string("missing inertia entry '") + k + "'");
        return constant(0);
      }
      return quantity(in[k], std::string("inertia ") + k);
    };
    l.inertia.xx = entry("xx", true);
    l.inertia.yy = entry("yy", true);
    l.inertia.zz = entry("zz", true);
    l.inertia.xy = entry("xy", false);
    l.inertia.xz = entry("xz", false);
    l.inertia.yz = entry("yz", false);
    l.inertia_about_com = true;
    if (in["about"]) {
      std::string a = scalar(in["about"], "com or origin");
      if (a == "com") l.inertia_about_com = true;
      else if (a == "origin") l.inertia_about_com = false;
      else fail(in["about"], "unknown inertia reference '" + a + "' (expected com or origin)");
    }
    check_realisable(in, l);
  }

  static std::string fmt_num(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  }

  void check_realisable(const YAML::Node& in, const Link& l) const {
    Eigen::Matrix3d I;
    I << l.inertia.xx.value, l.inertia.xy.value, l.inertia.xz.value,  //
        l.inertia.xy.value, l.inertia.yy.value, l.inertia.yz.value,   //
        l.inertia.xz.value, l.inertia.yz.value, l.inertia.zz.value;
    if (!l.inertia_about_com) {
      Eigen::Vector3d c(l.com[0].value, l.com[1].value, l.com[2].value);
      I -= l.mass.value * (c.dot(c) * Eigen::Matrix3d::Identity() - c * c.transpose());
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
    Eigen::Vector3d ev = es.eigenvalues();
    double scale = std::max(1e-12, ev.cwiseAbs().maxCoeff());
    double tol = 1e-9 * scale;
    std::string where = l.inertia_about_com ? "" : " (after moving it from the frame origin to the centre of mass)";
    if (ev.minCoeff() < -tol)
      fail(in, "inertia tensor of link '" + l.name + "' is not positive semi-definite" + where + ": principal moments " +
                   fmt_num(ev[0]) + ", " + fmt_num(ev[1]) + ", " + fmt_num(ev[2]) + " (expected all >= 0)");
    if (ev[0] + ev[1] < ev[2] - tol)
      fail(in, "inertia tensor of link '" + l.name + "' violates the triangle inequality" + where + ": principal moments " +
                   fmt_num(ev[0]) + " + " + fmt_num(ev[1]) + " < " + fmt_num(ev[2]) + " (no rigid body has these)");
  }
};

}  // namespace

bool is_usable_identifier(const std::string& name) { return is_identifier(name); }

std::string identifier_of(const std::string& name, const std::string& prefix) {
  std::string s;
  for (char c : name) s += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '_';
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s.front()))) s = prefix + s;
  if (!is_identifier(s)) s += '_';
  return s;
}

RobotModel load_model_from_string(const std::string& text, const std::string& file_name, const LoadOptions& opt) {
  return Loader(file_name, opt).load(text);
}

RobotModel load_model(const std::string& path, const LoadOptions& opt) {
  if (path.size() >= 5 && path.compare(path.size() - 5, 5, ".urdf") == 0) return load_urdf(path, opt);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path, {0, 0}, "cannot open model file (expected a readable YAML file)");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_model_from_string(ss.str(), path, opt);
}

}  // namespace gendyn::model
