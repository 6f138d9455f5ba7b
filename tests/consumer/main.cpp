// Uses the generated kernels through the documented API only; exits non-zero if anything is off.
// Prints each model's M[0], which run.cmake compares across an edit of the URDF.
#include <cmath>
#include <cstdio>

#define GENDYN_NO_EIGEN
#include "consumer_arm.hpp"          // the URDF, through gendyn_add_model
#include "consumer_arm_payload.hpp"  // a YAML model on that URDF
#include "report_rrr.hpp"            // a YAML model

// K is a model's uniform binding (NS::Kernels): the same checks for every model.
template <class K>
int check(const char* name) {
  constexpr int n = K::kDof;
  double q[n], qd[n], qdd[n], M[n * n], G[n], tau[n], T[16 * K::kFrames];
  for (int i = 0; i < n; ++i) {
    q[i] = 0.1 - 0.5 * i;
    qd[i] = qdd[i] = 0;
  }
  typename K::Params p;
  K::mass_matrix(q, M, p);
  K::gravity(q, G, p);
  K::inverse_dynamics(q, qd, qdd, tau, p);
  K::transforms(q, T, p);
  for (int i = 0; i < n; ++i) {
    if (!(M[i * n + i] > 0)) return 1;
    if (std::abs(tau[i] - G[i]) > 1e-12 * (1 + std::abs(G[i]))) return 2;  // at rest, tau = G
    for (int j = 0; j < n; ++j)
      if (M[i * n + j] != M[j * n + i]) return 3;
  }
  if (T[15] != 1.0) return 4;
  std::printf("%s: M[0] = %.9f\n", name, M[0]);
  return 0;
}

int main() {
  static_assert(my::arm::kDof == 3 && consumer_arm::kDof == 3 && consumer_arm_payload::kDof == 3);
  static_assert(!consumer_arm::kHasParams && consumer_arm_payload::kHasParams);
  // Named frames: every link of the URDF by name; frame::NAME indexes transforms()' output.
  static_assert(consumer_arm::frame::tool0 == consumer_arm::kToolFrame && consumer_arm::frame::forearm == 2 &&
                consumer_arm::frame::base_link == consumer_arm::kFrames - 1);
  if (int rc = check<my::arm::Kernels>("report_rrr")) return rc;
  if (int rc = check<consumer_arm::Kernels>("consumer_arm")) return 10 + rc;
  if (int rc = check<consumer_arm_payload::Kernels>("consumer_arm_payload")) return 20 + rc;
  // The payload is a runtime parameter of the YAML model: more of it, more gravity torque.
  consumer_arm_payload::Params p;
  double q[3] = {0.3, 0.4, -0.6}, G0[3], G1[3];
  consumer_arm_payload::gravity(q, G0, p);
  p.payload += 1.0;
  consumer_arm_payload::update_params(p);
  consumer_arm_payload::gravity(q, G1, p);
  if (!(std::abs(G1[1]) > std::abs(G0[1]))) return 30;
  std::printf("consumer ok\n");
  return 0;
}
