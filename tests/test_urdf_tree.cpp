// URDF tree mode (LoadOptions::tree, --kinematic-tree; issue 16): the whole kinematic tree below the root.
// The expectations are computed here from the file itself, read by a small parser of our own
// (regular expressions over tests/urdf/tree_solo_arm.urdf, not urdfdom) and composed with Eigen:
// link poses at the joints' zero (or locked) positions, the bodies the fixed and locked joints make,
// their lumped mass, centre of mass and inertia (parallel-axis theorem in the world frame).
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "gendyn/model/load.hpp"

using namespace gendyn;
using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

const std::string kDir = GENDYN_TEST_URDF_DIR;
const std::string kSolo = kDir + "/tree_solo_arm.urdf";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---- An independent reading of the test URDFs -------------------------------------------------

struct UJoint {
  std::string name, type, parent, child, mimic;
  Vector3d xyz = Vector3d::Zero(), rpy = Vector3d::Zero(), axis = Vector3d(1, 0, 0);
  double multiplier = 1, offset = 0;
};
struct ULink {
  std::string name;
  double mass = 0;
  Vector3d c = Vector3d::Zero(), rpy = Vector3d::Zero();
  Matrix3d I = Matrix3d::Zero();
};

Vector3d vec3(const std::string& s) {
  std::istringstream is(s);
  Vector3d v;
  is >> v[0] >> v[1] >> v[2];
  return v;
}
std::string attr(const std::string& elem, const std::string& name) {
  std::smatch mt;
  if (std::regex_search(elem, mt, std::regex("\\b" + name + "=\"([^\"]*)\""))) return mt[1];
  return "";
}
std::string tag(const std::string& body, const std::string& name) {
  std::smatch mt;
  if (std::regex_search(body, mt, std::regex("<" + name + "\\b[^>]*>"))) return mt[0];
  return "";
}
// R = Rz(yaw) Ry(pitch) Rx(roll); an angle within 1e-9 of a right angle is that right angle (the
// loader's documented default, for the file's 11-digit 1.57079632679).
Matrix3d rot(Vector3d rpy) {
  for (int k = 0; k < 3; ++k) {
    const double r = std::round(rpy[k] / (M_PI / 2)) * (M_PI / 2);
    if (std::abs(rpy[k] - r) < 1e-9) rpy[k] = r;
  }
  return (Eigen::AngleAxisd(rpy[2], Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Vector3d::UnitX()))
      .toRotationMatrix();
}

struct Urdf {
  std::vector<UJoint> joints;  // file order
  std::map<std::string, ULink> links;
  std::vector<std::string> link_order;

  explicit Urdf(std::string t) {
    t = std::regex_replace(t, std::regex("<!--[\\s\\S]*?-->"), "");
    const std::regex lre("<link\\s+name=\"([^\"]+)\"\\s*(/>|>([\\s\\S]*?)</link>)");
    for (std::sregex_iterator it(t.begin(), t.end(), lre), end; it != end; ++it) {
      ULink l;
      l.name = (*it)[1];
      const std::string body = (*it)[3];
      if (!tag(body, "mass").empty()) {
        l.mass = std::stod(attr(tag(body, "mass"), "value"));
        const std::string o = tag(body, "origin");
        if (!attr(o, "xyz").empty()) l.c = vec3(attr(o, "xyz"));
        if (!attr(o, "rpy").empty()) l.rpy = vec3(attr(o, "rpy"));
        const std::string in = tag(body, "inertia");
        auto v = [&](const char* n) { return std::stod(attr(in, n)); };
        l.I << v("ixx"), v("ixy"), v("ixz"), v("ixy"), v("iyy"), v("iyz"), v("ixz"), v("iyz"), v("izz");
      }
      links[l.name] = l;
      link_order.push_back(l.name);
    }
    const std::regex jre("<joint\\s+name=\"([^\"]+)\"\\s+type=\"([^\"]+)\">([\\s\\S]*?)</joint>");
    for (std::sregex_iterator it(t.begin(), t.end(), jre), end; it != end; ++it) {
      UJoint j;
      j.name = (*it)[1];
      j.type = (*it)[2];
      const std::string body = (*it)[3];
      j.parent = attr(tag(body, "parent"), "link");
      j.child = attr(tag(body, "child"), "link");
      const std::string o = tag(body, "origin");
      if (!attr(o, "xyz").empty()) j.xyz = vec3(attr(o, "xyz"));
      if (!attr(o, "rpy").empty()) j.rpy = vec3(attr(o, "rpy"));
      if (!tag(body, "axis").empty()) j.axis = vec3(attr(tag(body, "axis"), "xyz")).normalized();
      const std::string mi = tag(body, "mimic");
      if (!mi.empty()) {
        j.mimic = attr(mi, "joint");
        if (!attr(mi, "multiplier").empty()) j.multiplier = std::stod(attr(mi, "multiplier"));
        if (!attr(mi, "offset").empty()) j.offset = std::stod(attr(mi, "offset"));
      }
      joints.push_back(j);
    }
  }
  const UJoint* parent_joint(const std::string& link) const {
    for (const auto& j : joints)
      if (j.child == link) return &j;
    return nullptr;
  }
  // The link's pose in the URDF root's frame, joints at `q` (absent: 0).
  Isometry3d pose(const std::string& link, const std::map<std::string, double>& q) const {
    const UJoint* j = parent_joint(link);
    if (!j) return Isometry3d::Identity();
    Isometry3d o = Isometry3d::Identity();
    o.linear() = rot(j->rpy);
    o.translation() = j->xyz;
    Isometry3d motion = Isometry3d::Identity();
    const double v = q.count(j->name) ? q.at(j->name) : 0.0;
    if (j->type == "prismatic") motion.translation() = v * j->axis;
    else if (j->type != "fixed") motion.linear() = Eigen::AngleAxisd(v, j->axis).toRotationMatrix();
    return pose(j->parent, q) * o * motion;
  }
  bool below(const std::string& link, const std::string& root) const {
    for (std::string l = link;;) {
      if (l == root) return true;
      const UJoint* j = parent_joint(l);
      if (!j) return false;
      l = j->parent;
    }
  }
};

// What the loader should make of `u` given the joints of the model (`model`, in the order the test
// expects), its root and the locked positions.
struct Expect {
  const Urdf& u;
  std::vector<std::string> model;
  std::string root;
  std::map<std::string, double> q;  // locked joints' positions; the model's are 0

  int index(const std::string& joint) const {
    auto it = std::find(model.begin(), model.end(), joint);
    return it == model.end() ? -1 : static_cast<int>(it - model.begin());
  }
  // The link a URDF link is rigidly part of: the child of the nearest model joint above it, or the root.
  std::string body_of(const std::string& link) const {
    for (std::string l = link;;) {
      if (l == root) return root;
      const UJoint* j = u.parent_joint(l);
      REQUIRE(j);
      if (index(j->name) >= 0) return l;
      l = j->parent;
    }
  }
  // 1-based link frame of a body's link (0: the base).
  int frame_of(const std::string& body) const {
    if (body == root) return 0;
    return index(u.parent_joint(body)->name) + 1;
  }
  Isometry3d rel(const std::string& link) const {
    return u.pose(body_of(link), q).inverse() * u.pose(link, q);
  }
};

void check_close(const Matrix3d& a, const Matrix3d& b, double tol) {
  INFO("got\n" << a << "\nexpected\n" << b);
  CHECK((a - b).cwiseAbs().maxCoeff() <= tol);
}
void check_close(const Vector3d& a, const Vector3d& b, double tol) {
  INFO("got " << a.transpose() << " expected " << b.transpose());
  CHECK((a - b).cwiseAbs().maxCoeff() <= tol);
}
Matrix3d mat(const model::Rotation& r) {
  Matrix3d m;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) m(a, b) = r[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)];
  return m;
}
Vector3d vec(const std::array<model::Quantity, 3>& v) { return {v[0].value, v[1].value, v[2].value}; }

// Joint order and parents, joint origins, lumped inertial data, and every URDF link below the root
// a link frame, the tool, or a named frame with the right link and pose.
void check_model(const model::RobotModel& m, const Expect& e) {
  REQUIRE(m.dof() == static_cast<int>(e.model.size()));
  for (int i = 0; i < m.dof(); ++i) {
    const UJoint& j = *std::find_if(e.u.joints.begin(), e.u.joints.end(), [&](const UJoint& k) { return k.name == e.model[static_cast<std::size_t>(i)]; });
    INFO("joint " << j.name);
    CHECK(m.joints[static_cast<std::size_t>(i)].name == j.name);
    // parents first, and the parent is the model joint whose link the parent link is part of
    CHECK(m.parent(static_cast<std::size_t>(i)) < i);
    CHECK(m.parent(static_cast<std::size_t>(i)) == e.frame_of(e.body_of(j.parent)) - 1);
    // origin: the joint frame (the child link's frame at q = 0) in the parent link frame
    const auto& o = m.joints[static_cast<std::size_t>(i)].origin;
    Isometry3d origin = Isometry3d::Identity();
    origin.linear() = rot(j.rpy);
    origin.translation() = j.xyz;
    const Isometry3d want = e.rel(j.parent) * origin;
    REQUIRE(o.has_rotation);
    check_close(mat(o.rotation), want.linear(), 1e-12);
    check_close(vec(o.xyz), want.translation(), 1e-12);
    check_close(Vector3d(o.axis[0], o.axis[1], o.axis[2]), j.axis, 1e-15);
    CHECK(m.joints[static_cast<std::size_t>(i)].type ==
          (j.type == "prismatic" ? model::JointType::kPrismatic : model::JointType::kRevolute));

    // the link: every URDF link rigidly part of it, lumped
    const model::Link& l = m.links[static_cast<std::size_t>(i)];
    CHECK(l.name == j.child);
    double mass = 0;
    Vector3d h = Vector3d::Zero();
    std::vector<std::tuple<double, Vector3d, Matrix3d>> parts;  // in the link frame
    for (const auto& name : e.u.link_order) {
      if (!e.u.below(name, e.root) || e.body_of(name) != j.child) continue;
      const ULink& p = e.u.links.at(name);
      if (p.mass == 0) continue;
      const Isometry3d t = e.rel(name);
      const Matrix3d r = t.linear() * rot(p.rpy);
      parts.emplace_back(p.mass, t * p.c, r * p.I * r.transpose());
      mass += p.mass;
      h += p.mass * (t * p.c);
    }
    const Vector3d c = h / mass;
    Matrix3d I = Matrix3d::Zero();
    for (const auto& [pm, pc, pI] : parts) {
      const Vector3d d = pc - c;
      I += pI + pm * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
    }
    CHECK(l.mass.value == Approx(mass).epsilon(1e-14));
    check_close(vec(l.com), c, 1e-14);
    Matrix3d got;
    got << l.inertia.xx.value, l.inertia.xy.value, l.inertia.xz.value, l.inertia.xy.value, l.inertia.yy.value, l.inertia.yz.value,
        l.inertia.xz.value, l.inertia.yz.value, l.inertia.zz.value;
    CHECK(l.inertia_about_com);
    check_close(got, I, 1e-15);
  }
  // every link below the root: a link frame, the tool, or a named frame
  std::set<std::string> seen;
  for (const auto& name : e.u.link_order) {
    INFO("link " << name);
    const bool below = e.u.below(name, e.root);
    const auto f = std::find_if(m.frames.begin(), m.frames.end(), [&](const model::NamedFrame& nf) { return nf.name == name; });
    const bool is_link = std::any_of(m.links.begin(), m.links.end(), [&](const model::Link& l) { return l.name == name; });
    if (!below) {
      CHECK(f == m.frames.end());
      CHECK(!is_link);
      continue;
    }
    if (is_link) {
      CHECK(f == m.frames.end());
      continue;
    }
    const Isometry3d want = e.rel(name);
    if (m.tool.name == name) {
      CHECK(f == m.frames.end());
      CHECK(m.tool_link() == e.frame_of(e.body_of(name)));
      check_close(mat(m.tool.rotation), want.linear(), 1e-12);
      check_close(vec(m.tool.xyz), want.translation(), 1e-12);
      continue;
    }
    REQUIRE(f != m.frames.end());
    CHECK(f->link == e.frame_of(e.body_of(name)));
    check_close(mat(f->rotation), want.linear(), 1e-12);
    check_close(Vector3d(f->xyz[0], f->xyz[1], f->xyz[2]), want.translation(), 1e-12);
    CHECK(seen.insert(name).second);
  }
}

model::LoadOptions tree_opts() {
  model::LoadOptions o;
  o.tree = true;
  return o;
}

bool has_note(const model::RobotModel& m, const std::string& fragment) {
  for (const auto& n : m.notes)
    if (n.find(fragment) != std::string::npos) return true;
  return false;
}

model::ModelError error_of(const std::string& text, const model::LoadOptions& o) {
  try {
    model::load_urdf_from_string(text, "t.urdf", o);
  } catch (const model::ModelError& e) {
    return e;
  }
  FAIL("expected a ModelError");
  return model::ModelError("", {}, "");
}

std::pair<int, int> pos_of(const std::string& t, const std::string& token) {
  const auto p = t.find(token);
  REQUIRE(p != std::string::npos);
  const int line = 1 + static_cast<int>(std::count(t.begin(), t.begin() + static_cast<long>(p), '\n'));
  const int col = static_cast<int>(p - t.rfind('\n', p));
  return {line, col};
}

const std::vector<std::string> kSoloOrder = {"arm_yaw", "arm_pitch", "finger_left_joint", "finger_right_joint", "FL_HAA",
                                             "FL_HFE",  "FL_KFE",    "FR_HAA",            "FR_HFE",             "FR_KFE"};

}  // namespace

TEST_CASE("URDF tree: every moving joint, depth-first in file order, parents first", "[urdf][tree]") {
  const model::RobotModel m = model::load_urdf(kSolo, tree_opts());
  std::vector<std::string> names;
  for (const auto& j : m.joints) names.push_back(j.name);
  CHECK(names == kSoloOrder);  // urdfdom's by-name order would start FL_HAA, FR_HAA, arm_yaw
  const std::vector<int> parents = {-1, 0, 1, 1, -1, 4, 5, -1, 7, 8};
  for (std::size_t i = 0; i < parents.size(); ++i) {
    INFO("joint " << names[i]);
    CHECK(m.parent(i) == parents[i]);
    CHECK(m.joints[i].parent == parents[i]);  // set explicitly, not kPreviousJoint
  }
  CHECK(m.is_tree());
  CHECK(m.links.size() == m.joints.size());
  // the mimic finger: a coupled coordinate of the left one, on its sibling branch
  const auto& c = m.joints[3].coupling;
  CHECK(c.master == 2);
  CHECK(c.multiplier == 1.0);
  CHECK(c.offset == 0.002);
  CHECK(m.independent_joints().size() == 9);
  CHECK(m.joints[2].type == model::JointType::kPrismatic);
  CHECK(m.joints[4].limits.has_position);
  CHECK(m.joints[4].limits.upper.value == 1.2);
  // nothing locked: no lock note; the 11-digit right angles snapped
  CHECK(!has_note(m, "locked"));
  CHECK(has_note(m, "taken as exact"));
}

TEST_CASE("URDF tree: origins, lumped links and frames against the file composed independently", "[urdf][tree]") {
  const Urdf u(slurp(kSolo));
  const model::RobotModel m = model::load_urdf(kSolo, tree_opts());
  check_model(m, Expect{u, kSoloOrder, "base_link", {}});
  // the hip: shoulder + motor housing + HFE mount, three URDF links
  CHECK(m.links[4].name == "FL_SHOULDER");
  CHECK(m.links[4].mass.value == Approx(0.14199 + 0.05 + 0.01).epsilon(1e-14));
  // frames on the base, and one per named leaf
  auto frame = [&](const std::string& n) {
    for (const auto& f : m.frames)
      if (f.name == n) return f.link;
    return -99;
  };
  CHECK(frame("imu_link") == 0);
  CHECK(frame("camera_link") == 1);
  CHECK(frame("tool0") == 2);
  CHECK(frame("FL_FOOT") == 7);
  CHECK(frame("finger_right_tip") == 4);
  CHECK(frame("FR_FOOT") == -99);  // the tool
}

TEST_CASE("URDF tree: the tool without --tip is the last joint's leaf, with a note", "[urdf][tree]") {
  const model::RobotModel m = model::load_urdf(kSolo, tree_opts());
  CHECK(m.tool.name == "FR_FOOT");
  CHECK(m.tool.link == 10);
  CHECK(m.tool_link() == 10);
  check_close(vec(m.tool.xyz), Vector3d(0, -0.008, -0.16), 1e-15);
  check_close(mat(m.tool.rotation), Matrix3d::Identity(), 0);
  CHECK(has_note(m, "tool frame: link 'FR_FOOT', fixed to link 'FR_LOWER_LEG' of joint 'FR_KFE', the last joint in depth-first order"));
  CHECK(has_note(m, "every link of the tree is a frame"));
}

TEST_CASE("URDF tree: --tip names the tool link on any branch", "[urdf][tree]") {
  const Urdf u(slurp(kSolo));
  const Expect e{u, kSoloOrder, "base_link", {}};
  model::LoadOptions o = tree_opts();
  o.tip = "tool0";  // fixed (through the hand) to arm_link2, link frame 2
  model::RobotModel m = model::load_urdf(kSolo, o);
  CHECK(m.tool.name == "tool0");
  CHECK(m.tool.link == 2);
  check_model(m, e);  // pose checked there; the leg's foot is a named frame now
  CHECK(std::any_of(m.frames.begin(), m.frames.end(), [](const auto& f) { return f.name == "FR_FOOT" && f.link == 10; }));
  const Isometry3d want = u.pose("arm_link2", {}).inverse() * u.pose("tool0", {});
  check_close(vec(m.tool.xyz), want.translation(), 1e-12);

  o.tip = "FL_UPPER_LEG";  // a moving link itself: its link frame
  m = model::load_urdf(kSolo, o);
  CHECK(m.tool.name == "tool");
  CHECK(m.tool.link == 6);
  check_close(vec(m.tool.xyz), Vector3d::Zero(), 0);
  check_close(mat(m.tool.rotation), Matrix3d::Identity(), 0);

  o.tip = "FL_FOOT";
  m = model::load_urdf(kSolo, o);
  CHECK(m.tool.link == 7);
  check_model(m, e);
}

TEST_CASE("URDF tree: --root starts the tree elsewhere", "[urdf][tree]") {
  const Urdf u(slurp(kSolo));
  model::LoadOptions o = tree_opts();
  o.root = "arm_link1";
  const model::RobotModel m = model::load_urdf(kSolo, o);
  const std::vector<std::string> order = {"arm_pitch", "finger_left_joint", "finger_right_joint"};
  check_model(m, Expect{u, order, "arm_link1", {}});
  CHECK(m.parent(0) == -1);
  CHECK(m.parent(1) == 0);
  CHECK(m.parent(2) == 0);
  CHECK(m.joints[2].coupling.master == 1);
  CHECK(m.tool.name == "finger_right_tip");
  CHECK(m.tool.link == 3);
  // the joints outside the subtree are not the model's (said in a note)
  CHECK(has_note(m, "joints not in the tree locked"));
  CHECK(has_note(m, "FL_HAA = 0"));
}

TEST_CASE("URDF tree: --lock makes single joints rigid; a mimic follows its locked joint", "[urdf][tree]") {
  const Urdf u(slurp(kSolo));
  model::LoadOptions o = tree_opts();
  o.locks = {{"FL_KFE", 0.5}, {"finger_left_joint", 0.01}};
  const model::RobotModel m = model::load_urdf(kSolo, o);
  const std::vector<std::string> order = {"arm_yaw", "arm_pitch", "FL_HAA", "FL_HFE", "FR_HAA", "FR_HFE", "FR_KFE"};
  // finger_right at its relation: 1 * 0.01 + 0.002
  check_model(m, Expect{u, order, "base_link", {{"FL_KFE", 0.5}, {"finger_left_joint", 0.01}, {"finger_right_joint", 0.012}}});
  CHECK(!m.coupled());
  CHECK(m.links[3].name == "FL_UPPER_LEG");
  CHECK(m.links[3].mass.value == Approx(0.14853845 + 0.03070001 + 0.00693606).epsilon(1e-14));
  CHECK(has_note(m, "3 joints not in the tree locked (their links lumped into the link they hang from): FL_KFE = 0.5, "
                    "finger_left_joint = 0.01, finger_right_joint = 0.012"));

  // a locked joint whose children move: they stay joints, parented across it
  o.locks = {{"FL_HFE", -0.3}};
  const model::RobotModel m2 = model::load_urdf(kSolo, o);
  const std::vector<std::string> order2 = {"arm_yaw", "arm_pitch", "finger_left_joint", "finger_right_joint", "FL_HAA",
                                           "FL_KFE",  "FR_HAA",    "FR_HFE",            "FR_KFE"};
  check_model(m2, Expect{u, order2, "base_link", {{"FL_HFE", -0.3}}});
  CHECK(m2.parent(5) == 4);

  o.locks = {{"no_such_joint", 0.0}};
  CHECK_THAT(error_of(slurp(kSolo), o).message(), Catch::Contains("--lock no_such_joint: no joint 'no_such_joint'"));
  o.locks = {{"FL_ANKLE", 0.0}};
  CHECK_THAT(error_of(slurp(kSolo), o).message(), Catch::Contains("joint 'FL_ANKLE' is fixed (expected a moving joint)"));
}

TEST_CASE("URDF tree: bad input", "[urdf][tree][diagnostics]") {
  const std::string t = slurp(kSolo);
  const std::pair<int, int> robot = pos_of(t, "<robot");
  auto check = [&](const std::string& text, const model::LoadOptions& o, std::pair<int, int> at, const std::string& msg) {
    const model::ModelError e = error_of(text, o);
    CHECK(e.pos().line == at.first);
    CHECK(e.pos().column == at.second);
    CHECK_THAT(e.message(), Catch::Contains(msg));
  };
  // a floating joint in a branch: at its type attribute
  const std::string floating = std::regex_replace(t, std::regex("name=\"FR_HFE\" type=\"revolute\""), "name=\"FR_HFE\" type=\"floating\"");
  REQUIRE(floating != t);
  check(floating, tree_opts(), pos_of(floating, "type=\"floating\""),
        "URDF: joint 'FR_HFE' in the tree below link 'base_link' is floating; gendyn's joints are revolute, continuous, prismatic "
        "and fixed (expected one of them, a --root beyond it (--root FR_UPPER_LEG --base floating: that link a free-flying base)");
  // ... and with --base floating, that a floating base is already there
  model::LoadOptions fb = tree_opts();
  fb.base = "floating";
  check(floating, fb, pos_of(floating, "type=\"floating\""),
        "URDF: --base floating: joint 'FR_HFE' in the tree below link 'base_link' is floating already (expected --root FR_UPPER_LEG "
        "with --base floating, so that link is the floating base)");
  const std::string planar = std::regex_replace(t, std::regex("name=\"arm_pitch\" type=\"revolute\""), "name=\"arm_pitch\" type=\"planar\"");
  check(planar, tree_opts(), pos_of(planar, "type=\"planar\""), "joint 'arm_pitch' in the tree below link 'base_link' is planar");
  // ... which --lock keeps at its origin, and which is no error below another root
  model::LoadOptions o = tree_opts();
  o.locks = {{"FR_HFE", 0.0}};
  CHECK(model::load_urdf_from_string(floating, "t.urdf", o).dof() == 9);
  o = tree_opts();
  o.root = "FL_SHOULDER";
  CHECK(model::load_urdf_from_string(floating, "t.urdf", o).dof() == 2);

  o = tree_opts();
  o.tip = "nope";
  check(t, o, robot, "URDF: tip link 'nope' is not a link of robot 'solo_arm'");
  o.tip = "imu_link";
  check(t, o, robot, "URDF: tip link 'imu_link' is fixed to the base 'base_link'");
  o.tip = "FR_FOOT";
  o.root = "arm_link1";
  check(t, o, robot, "URDF: tip link 'FR_FOOT' is not below root link 'arm_link1'");
  o = tree_opts();
  o.root = "FL_FOOT";
  check(t, o, robot, "URDF: no moving joint below root link 'FL_FOOT'");
  // a mimic below the root of a joint above it is locked with that joint (at its relation)
  o.root = "hand";
  CHECK(model::load_urdf_from_string(t, "t.urdf", o).dof() == 2);
  const std::string split = std::regex_replace(t, std::regex("<mimic joint=\"finger_left_joint\""), "<mimic joint=\"arm_pitch\"");
  REQUIRE(split != t);
  const model::RobotModel s = model::load_urdf_from_string(split, "t.urdf", o);
  CHECK(s.dof() == 1);
  CHECK(has_note(s, "finger_right_joint = 0.002"));
  // a joint outside the tree cannot follow one in it
  const std::string outside = std::regex_replace(t, std::regex("(<child link=\"arm_link2\"/>)"), "$1<mimic joint=\"finger_left_joint\"/>");
  REQUIRE(outside != t);
  check(outside, o, pos_of(outside, "<joint name=\"arm_pitch\""),
        "joint 'arm_pitch' mimics joint 'finger_left_joint' of the tree but is not below root link 'hand'");
}

TEST_CASE("URDF tree: without tree mode the chain loader is unchanged; a chain is a one-branch tree", "[urdf][tree]") {
  // the chain of gripper_arm.urdf, as test_urdf_real.cpp knows it
  const model::RobotModel c = model::load_urdf(kDir + "/gripper_arm.urdf");
  CHECK(c.dof() == 3);
  CHECK(!c.is_tree());
  for (const auto& j : c.joints) CHECK(j.parent == model::Joint::kPreviousJoint);
  CHECK(c.tool.link == 0);
  CHECK(c.tool_link() == 3);
  CHECK(has_note(c, "joints off the chain locked (their links lumped into the chain)"));
  // and in tree mode its off-chain pan joint and fingers are joints
  const model::RobotModel t = model::load_urdf(kDir + "/gripper_arm.urdf", tree_opts());
  CHECK(t.dof() == 6);
  CHECK(t.is_tree());

  // a serial URDF: tree mode gives the chain's joints, links and tool, the tool on the last link
  const model::RobotModel a = model::load_urdf(kDir + "/ur5_ros_style.urdf");
  const model::RobotModel b = model::load_urdf(kDir + "/ur5_ros_style.urdf", tree_opts());
  REQUIRE(a.dof() == b.dof());
  CHECK(!b.is_tree());
  for (std::size_t i = 0; i < a.joints.size(); ++i) {
    INFO("joint " << a.joints[i].name);
    CHECK(a.joints[i].name == b.joints[i].name);
    CHECK(mat(a.joints[i].origin.rotation) == mat(b.joints[i].origin.rotation));
    CHECK(vec(a.joints[i].origin.xyz) == vec(b.joints[i].origin.xyz));
    CHECK(a.links[i].mass.value == b.links[i].mass.value);
    CHECK(vec(a.links[i].com) == vec(b.links[i].com));
    CHECK(a.links[i].inertia.xx.value == b.links[i].inertia.xx.value);
  }
  CHECK(a.tool.name == b.tool.name);
  CHECK(b.tool.link == b.dof());
  CHECK(mat(a.tool.rotation) == mat(b.tool.rotation));
  std::set<std::string> fa, fb;
  for (const auto& f : a.frames) fa.insert(f.name);
  for (const auto& f : b.frames) fb.insert(f.name);
  CHECK(fa == fb);
}
