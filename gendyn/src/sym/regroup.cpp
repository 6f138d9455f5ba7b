#include "gendyn/sym/regroup.hpp"

namespace gendyn::sym {

void regroup(LinkInertia& in, const ChainGeometry& g) {
  std::vector<Body>& b = in.body;
  for (std::size_t j = b.size(); j-- > 0;) {
    if (g.parent[j] < 0) continue;  // on the base: nothing to ride on
    const auto up = static_cast<std::size_t>(g.parent[j]);
    Frame fixed = compose(g.post[up], g.pre[j]);  // the parent's F -> F_j without the joint motion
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
    accumulate(b[up], moved(part, fixed));
  }
}

}  // namespace gendyn::sym
