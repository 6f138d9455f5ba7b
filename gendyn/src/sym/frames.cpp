#include "gendyn/sym/frames.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gendyn::sym {

using GiNaC::ex;

namespace {

// An explicit-origin joint (URDF): A = origin · R_align, J = Rz(q) or Tz(q), B = R_alignᵀ,
// where R_align takes z to the joint axis. Link frame i is then origin · (motion about the
// axis), the URDF child link frame.
void origin_geometry(SymbolTable& t, ChainGeometry& g, const ex& qi, const model::Joint& j, bool rev) {
  using Mat = std::array<std::array<double, 3>, 3>;
  auto mm = [](const Mat& a, const Mat& b) {
    Mat r{};
    for (int x = 0; x < 3; ++x)
      for (int y = 0; y < 3; ++y) r[x][y] = a[x][0] * b[0][y] + a[x][1] * b[1][y] + a[x][2] * b[2][y];
    return r;
  };
  const model::JointOrigin& o = j.origin;
  Mat R;
  if (o.has_rotation) {
    R = o.rotation;  // composed by the URDF loader from the file's angles
  } else {
    auto [cr, sr] = t.cos_sin_value(o.rpy[0].value);
    auto [cp, sp] = t.cos_sin_value(o.rpy[1].value);
    auto [cy, sy] = t.cos_sin_value(o.rpy[2].value);
    const Mat rz{{{cy, -sy, 0}, {sy, cy, 0}, {0, 0, 1}}}, ry{{{cp, 0, sp}, {0, 1, 0}, {-sp, 0, cp}}},
        rx{{{1, 0, 0}, {0, cr, -sr}, {0, sr, cr}}};
    R = mm(mm(rz, ry), rx);
  }
  // R_align: exact for the coordinate axes, else the rotation about z × axis.
  const auto& a = o.axis;
  Mat al{};
  if (a[0] == 0 && a[1] == 0 && a[2] == 1) al = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  else if (a[0] == 0 && a[1] == 0 && a[2] == -1) al = {{{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}};   // Rx(pi)
  else if (a[0] == 1 && a[1] == 0 && a[2] == 0) al = {{{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}}};     // Ry(pi/2)
  else if (a[0] == -1 && a[1] == 0 && a[2] == 0) al = {{{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};    // Ry(-pi/2)
  else if (a[0] == 0 && a[1] == 1 && a[2] == 0) al = {{{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}};     // Rx(-pi/2)
  else if (a[0] == 0 && a[1] == -1 && a[2] == 0) al = {{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}};    // Rx(pi/2)
  else {
    // Rodrigues about k = z × a / |z × a| by angle acos(a_z).
    double kx = -a[1], ky = a[0];
    double s = std::sqrt(kx * kx + ky * ky), c = a[2];
    if (s == 0.0) {
      al = c > 0 ? Mat{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}} : Mat{{{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}};
    } else {
      kx /= s;
      ky /= s;
      const double v = 1 - c;
      al = {{{c + kx * kx * v, kx * ky * v, ky * s}, {kx * ky * v, c + ky * ky * v, -kx * s}, {-ky * s, kx * s, c}}};
    }
  }
  const Mat RA = mm(R, al);
  const std::string jn = j.name;
  M3 ra, alt;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y) {
      const std::string rc = std::to_string(x) + std::to_string(y);
      ra[x][y] = t.rotation_entry(RA[x][y], jn + ".origin.R" + rc);
      alt[x][y] = t.rotation_entry(al[y][x], jn + ".axis.R" + std::to_string(y) + std::to_string(x) + "^T");
    }
  const V3 p{t.field(o.xyz[0], jn + ".origin.x"), t.field(o.xyz[1], jn + ".origin.y"), t.field(o.xyz[2], jn + ".origin.z")};
  g.pre.push_back({ra, p});
  if (rev) {
    g.offset.push_back(t.angle_offset(j.dh.offset));
    ex theta = qi + g.offset.back();
    g.motion.push_back(rot_frame(rot_z(GiNaC::cos(theta), GiNaC::sin(theta))));
  } else {
    g.offset.push_back(t.field(j.dh.offset, jn + ".offset"));
    g.motion.push_back(trans(V3{0, 0, qi + g.offset.back()}));
  }
  g.post.push_back(rot_frame(alt));
}

}  // namespace

ChainGeometry chain_geometry(SymbolTable& t, const std::vector<ex>& q) {
  const model::RobotModel& m = t.model();
  ChainGeometry g;
  const bool dh = m.convention == model::Convention::kDh;
  for (std::size_t i = 0; i < m.joints.size(); ++i) {
    const model::Joint& j = m.joints[i];
    const bool rev = j.type == model::JointType::kRevolute;
    g.revolute.push_back(rev);
    g.parent.push_back(m.parent(i));
    if (g.parent.back() >= static_cast<int>(i) || g.parent.back() < -1) throw std::logic_error("derive: a joint listed before its parent");
    // A standard-DH frame sits at its link's far end, on the next joint's axis: it has one child.
    if (g.parent.back() != static_cast<int>(i) - 1 && j.geometry != model::JointGeometry::kOrigin && dh)
      throw std::logic_error("derive: a branch of standard-DH joints (trees need convention mdh or explicit origins)");
    if (j.geometry == model::JointGeometry::kOrigin) {
      origin_geometry(t, g, q[i], j, rev);
      continue;
    }
    auto [ca, sa] = t.cos_sin(j.dh.alpha);
    const std::string n = std::to_string(i + 1);
    ex a = t.field(j.dh.a, "a" + n);
    Frame motion;
    if (rev) {
      g.offset.push_back(t.angle_offset(j.dh.offset));
      ex theta = q[i] + g.offset.back();
      motion = rot_frame(rot_z(GiNaC::cos(theta), GiNaC::sin(theta)));
    } else {
      g.offset.push_back(t.field(j.dh.offset, "offset" + n));
      motion = trans(V3{0, 0, q[i] + g.offset.back()});
    }
    Frame fixed_z = rev ? trans(V3{0, 0, t.field(j.dh.d, "d" + n)}) : [&] {
      auto [ct, st] = t.cos_sin(j.dh.theta);
      return rot_frame(rot_z(ct, st));
    }();
    Frame twist = compose(rot_frame(rot_x(ca, sa)), identity_frame());
    if (dh) {
      // A = Rz(θ) Tz(d) Tx(a) Rx(α): the motion first, then the fixed part.
      g.pre.push_back(identity_frame());
      g.motion.push_back(motion);
      g.post.push_back(compose(compose(fixed_z, trans(V3{a, 0, 0})), twist));
    } else {
      // A = Rx(α) Tx(a) Rz(θ) Tz(d): the fixed part first, then the motion.
      Frame pre = compose(twist, trans(V3{a, 0, 0}));
      if (rev) {
        g.pre.push_back(pre);
        g.motion.push_back(motion);
        g.post.push_back(fixed_z);
      } else {
        g.pre.push_back(compose(pre, fixed_z));
        g.motion.push_back(motion);
        g.post.push_back(identity_frame());
      }
    }
  }
  g.tool_link = static_cast<std::size_t>(m.tool_link() - 1);
  // Tool: xyz then R = Rz(yaw) Ry(pitch) Rx(roll), or the rotation itself (URDF).
  const V3 tool_p{t.field(m.tool.xyz[0], "tool.x"), t.field(m.tool.xyz[1], "tool.y"), t.field(m.tool.xyz[2], "tool.z")};
  if (m.tool.has_rotation) {
    M3 R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        R[r][c] = t.rotation_entry(m.tool.rotation[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)], "tool.R" + std::to_string(r) + std::to_string(c));
    g.tool = {R, tool_p};
  } else {
    auto [cr, sr] = t.cos_sin(m.tool.rpy[0]);
    auto [cp, sp] = t.cos_sin(m.tool.rpy[1]);
    auto [cy, sy] = t.cos_sin(m.tool.rpy[2]);
    g.tool = {mul(mul(rot_z(cy, sy), rot_y(cp, sp)), rot_x(cr, sr)), tool_p};
  }
  const char* axis[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) g.gravity[static_cast<std::size_t>(k)] = t.field(m.gravity[static_cast<std::size_t>(k)], std::string("gravity.") + axis[k]);
  return g;
}

Frame joint_step(const ChainGeometry& g, std::size_t i) {
  Frame prevB = g.parent[i] < 0 ? identity_frame() : g.post[static_cast<std::size_t>(g.parent[i])];
  return compose(compose(prevB, g.pre[i]), g.motion[i]);
}

std::vector<bool> moving_joints(const ChainGeometry& g, int link) {
  std::vector<bool> r(g.parent.size(), false);
  for (int j = link; j >= 0; j = g.parent[static_cast<std::size_t>(j)]) r[static_cast<std::size_t>(j)] = true;
  return r;
}

FrameList frame_list(SymbolTable& t, const ChainGeometry& g) {
  const model::RobotModel& m = t.model();
  const std::size_t nf = g.pre.size();
  FrameList l;
  for (std::size_t i = 0; i < nf; ++i) {
    const Frame T = g.parent[i] < 0 ? identity_frame() : l.frames[static_cast<std::size_t>(g.parent[i])];
    l.axes.push_back(compose(T, g.pre[i]));
    l.frames.push_back(compose(compose(l.axes.back(), g.motion[i]), g.post[i]));
    l.link_of.push_back(static_cast<int>(i));
  }
  l.frames.push_back(compose(l.frames[g.tool_link], g.tool));
  l.link_of.push_back(static_cast<int>(g.tool_link));
  for (const model::NamedFrame& f : m.frames) {
    M3 R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        R[r][c] = t.rotation_entry(f.rotation[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)], f.name + ".R" + std::to_string(r) + std::to_string(c));
    const V3 p{t.offset_entry(f.xyz[0], f.name + ".x"), t.offset_entry(f.xyz[1], f.name + ".y"), t.offset_entry(f.xyz[2], f.name + ".z")};
    const Frame base = f.link == 0 ? identity_frame() : l.frames[static_cast<std::size_t>(f.link - 1)];
    l.frames.push_back(compose(base, Frame{R, p}));
    l.link_of.push_back(f.link - 1);
  }
  return l;
}

}  // namespace gendyn::sym
