// Uses the generated kernels through the documented API only; exits non-zero if anything is off.
#include <cmath>
#include <cstdio>

#define GENDYN_NO_EIGEN
#include "report_rrr.hpp"

int main() {
  namespace arm = my::arm;
  double q[arm::kDof] = {0.1, -0.4, 0.7}, qd[arm::kDof] = {0, 0, 0}, qdd[arm::kDof] = {0, 0, 0};
  double M[arm::kDof * arm::kDof], G[arm::kDof], tau[arm::kDof], T[16 * arm::kFrames];
  arm::Params p;
  arm::mass_matrix(q, M, p);
  arm::gravity(q, G, p);
  arm::inverse_dynamics(q, qd, qdd, tau, p);
  arm::transforms(q, T, p);
  for (int i = 0; i < arm::kDof; ++i) {
    if (!(M[i * arm::kDof + i] > 0)) return 1;
    if (std::abs(tau[i] - G[i]) > 1e-12 * (1 + std::abs(G[i]))) return 2;  // at rest, tau = G
    for (int j = 0; j < arm::kDof; ++j)
      if (M[i * arm::kDof + j] != M[j * arm::kDof + i]) return 3;
  }
  if (T[15] != 1.0) return 4;
  std::printf("consumer ok: M[0] = %.6f\n", M[0]);
  return 0;
}
