#pragma once
// Geometric Jacobians, 6 x n with rows (v; ω), from the joint axes of the frame list: column i is
// (z_i × (p − o_i); z_i) for a revolute joint and (z_i; 0) for a prismatic one, where z_i and o_i
// are joint i's axis and a point on it (the frame before its motion) and p the point carried.
// Built from the axes rather than by differentiating the transforms: the columns are short
// closed forms that share the transforms' subexpressions.

#include <vector>

#include "gendyn/sym/spatial.hpp"

namespace gendyn::sym {

// Base-axes Jacobian of frame f's origin, moved by the joints `moving` marks only (the frame's
// link and its ancestors, frames.hpp's moving_joints; the other columns are zero).
GiNaC::matrix point_jacobian(const std::vector<Frame>& axes, const std::vector<bool>& revolute, const Frame& f,
                             const std::vector<bool>& moving);

struct ToolJacobians {
  GiNaC::matrix base, tool;  // in base axes, and in the tool frame's own axes
};

// The tool frame's Jacobian (moved by the joints `moving` marks: on a chain, every joint), in base
// and in tool axes.
ToolJacobians tool_jacobians(const std::vector<Frame>& axes, const std::vector<bool>& revolute, const Frame& tool,
                             const std::vector<bool>& moving);

}  // namespace gendyn::sym
