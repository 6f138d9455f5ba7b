#include "gendyn/sym/jacobians.hpp"

namespace gendyn::sym {

using GiNaC::ex;

GiNaC::matrix point_jacobian(const std::vector<Frame>& axes, const std::vector<bool>& revolute, const Frame& f,
                             const std::vector<bool>& moving) {
  const auto n = static_cast<unsigned>(axes.size());
  GiNaC::matrix J(6, n);
  for (unsigned i = 0; i < n; ++i) {
    if (!moving[i]) continue;
    const Frame& a = axes[i];
    V3 z{a.R[0][2], a.R[1][2], a.R[2][2]};
    V3 v = revolute[i] ? cross(z, V3{f.p[0] - a.p[0], f.p[1] - a.p[1], f.p[2] - a.p[2]}) : z;
    for (unsigned r = 0; r < 3; ++r) {
      J(r, i) = v[r];
      J(r + 3, i) = revolute[i] ? z[r] : ex(0);
    }
  }
  return J;
}

// The tool-axes columns are the base-axes ones rotated by the tool's Rᵀ.
ToolJacobians tool_jacobians(const std::vector<Frame>& axes, const std::vector<bool>& revolute, const Frame& tool,
                             const std::vector<bool>& moving) {
  const auto n = static_cast<unsigned>(axes.size());
  ToolJacobians r{GiNaC::matrix(6, n), GiNaC::matrix(6, n)};
  for (unsigned i = 0; i < n; ++i) {
    if (!moving[i]) continue;
    const Frame& a = axes[i];
    V3 z{a.R[0][2], a.R[1][2], a.R[2][2]};
    V3 v = z, w{0, 0, 0};
    if (revolute[i]) {
      v = cross(z, V3{tool.p[0] - a.p[0], tool.p[1] - a.p[1], tool.p[2] - a.p[2]});
      w = z;
    }
    V3 vt = mul_t(tool.R, v), wt = mul_t(tool.R, w);
    for (unsigned row = 0; row < 3; ++row) {
      r.base(row, i) = v[row];
      r.base(row + 3, i) = w[row];
      r.tool(row, i) = vt[row];
      r.tool(row + 3, i) = wt[row];
    }
  }
  return r;
}

}  // namespace gendyn::sym
