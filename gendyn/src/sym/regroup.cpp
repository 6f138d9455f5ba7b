#include "gendyn/sym/regroup.hpp"

namespace gendyn::sym {

void regroup(LinkInertia& in, const ChainGeometry& g) {
  std::vector<Body>& b = in.body;
  for (std::size_t j = b.size(); j-- > 1;) {
    Frame fixed = compose(g.post[j - 1], g.pre[j]);  // F_{j-1} -> F_j without the joint motion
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
    accumulate(b[j - 1], moved(part, fixed));
  }
}

}  // namespace gendyn::sym
