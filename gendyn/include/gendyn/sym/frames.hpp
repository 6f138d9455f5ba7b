#pragma once
// The chain's geometry: for every joint the fixed transform before its motion, the motion itself
// (Rz(q + offset) or Tz(q + offset)) and the fixed transform after it, from standard DH, modified
// DH or explicit (URDF) origins; the tool transform and gravity; and from these the frame list
// (link frames, tool, named frames) with each joint's axis frame. Splitting each joint into
// pre · motion · post puts the joint axis on z of the frame in between (F_i), where the recursive
// algorithms and the Jacobians want it, and lets inverse kinematics factor the chain the same way.

#include <vector>

#include "gendyn/sym/derive.hpp"
#include "gendyn/sym/quantities.hpp"
#include "gendyn/sym/spatial.hpp"

namespace gendyn::sym {

struct ChainGeometry {
  // Per chain joint: link frame i = link frame parent[i] · pre[i] · motion[i] · post[i] (a serial
  // chain: parent[i] = i - 1; -1: the base).
  std::vector<Frame> pre, motion, post;
  std::vector<int> parent;
  std::vector<bool> revolute;
  std::vector<GiNaC::ex> offset;  // the joint offset inside the motion
  Frame tool;                     // link frame tool_link -> tool frame
  std::size_t tool_link = 0;      // the joint whose link frame the tool is fixed to (0-based)
  V3 gravity;                     // base frame
};

// The geometry of every chain joint of t.model(), whose positions are q (one per chain joint, in
// terms of the independent coordinates for coupled joints); then the tool and gravity.
ChainGeometry chain_geometry(SymbolTable& t, const std::vector<GiNaC::ex>& q);

// The parent's frame -> F_i (rotation and origin of F_i in it; F_{i-1} on a serial chain); F_i is
// the frame right after joint i's motion, whose z is joint i's axis.
Frame joint_step(const ChainGeometry& g, std::size_t i);

struct FrameList {
  // Base -> link frame 1..n (every chain joint), then the tool, then the model's named frames.
  std::vector<Frame> frames;
  std::vector<int> link_of;  // per frame: the joint whose link it is fixed to (0-based; -1: the base)
  // Per joint: base -> the joint's frame before its motion (z = the joint axis).
  std::vector<Frame> axes;
};

// The frame list; the named frames' constants are made here (after the geometry's).
FrameList frame_list(SymbolTable& t, const ChainGeometry& g);

// The joints that move link frame `link` (0-based; -1: the base): it and its ancestors.
std::vector<bool> moving_joints(const ChainGeometry& g, int link);

}  // namespace gendyn::sym
