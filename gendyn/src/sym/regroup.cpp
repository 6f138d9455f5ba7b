#include "gendyn/sym/regroup.hpp"

#include <algorithm>

namespace gendyn::sym {

void regroup(LinkInertia& in, const ChainGeometry& g, Body* base) {
  std::vector<Body>& b = in.body;
  for (std::size_t j = b.size(); j-- > 0;) {
    if (g.parent[j] < 0 && !base) continue;  // on a fixed base: nothing to ride on
    const auto up = static_cast<std::size_t>(std::max(g.parent[j], 0));
    // The parent's F (the base frame) -> F_j without the joint motion.
    Frame fixed = g.parent[j] < 0 ? g.pre[j] : compose(g.post[up], g.pre[j]);
    Body part;
    if (g.revolute[j]) {
      part = {b[j].m, V3{0, 0, b[j].h[2]}, M3{V3{b[j].I[1][1], 0, 0}, V3{0, b[j].I[1][1], 0}, V3{0, 0, 0}}};
      b[j].I[0][0] = b[j].I[0][0] - b[j].I[1][1];
      b[j].I[1][1] = 0;
      b[j].h[2] = 0;
      b[j].m = 0;
    } else {
      part = {0, V3{0, 0, 0}, b[j].I};
      b[j].I = M3{V3{0, 0, 0}, V3{0, 0, 0}, V3{0, 0, 0}};
    }
    accumulate(g.parent[j] < 0 ? *base : b[up], moved(part, fixed));
  }
}

}  // namespace gendyn::sym
