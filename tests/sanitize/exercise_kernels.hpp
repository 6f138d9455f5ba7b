#pragma once
// Calls every kernel of one generated model (through its NAME::Kernels binding) at finite random
// states, at states holding NaN and ±Inf, and at huge angles, so that a build with ASan and
// UBSan (tests/CMakeLists.txt: sanitized_kernels) sees every line of generated code run. Finite
// inputs must give finite outputs; non-finite inputs may give anything but must not trap or
// reach undefined behaviour (the sanitizers abort the program if they do).

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <limits>
#include <vector>

namespace sanitize {

struct Lcg {
  std::uint64_t s;
  double uniform(double lo, double hi) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(s >> 11) * 0x1.0p-53;
  }
};

// Fills `inputs` with one case: 0 finite random, 1 one NaN, 2 one +Inf, 3 one -Inf, 4 huge angles.
inline void fill(std::vector<double>& v, int kind, Lcg& r) {
  for (double& x : v) x = r.uniform(-2, 2);
  const auto at = static_cast<std::size_t>(r.uniform(0, static_cast<double>(v.size()) - 1e-9));
  if (kind == 1) v[at] = std::numeric_limits<double>::quiet_NaN();
  if (kind == 2) v[at] = std::numeric_limits<double>::infinity();
  if (kind == 3) v[at] = -std::numeric_limits<double>::infinity();
  if (kind == 4)
    for (double& x : v) x *= 1e7;
}

inline bool all_finite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

// Returns the number of finite-input calls that produced a non-finite output.
template <class K>
int exercise(const char* name) {
  constexpr int n = K::kDof;
  const typename K::Params p{};
  Lcg r{0x5eed};
  int bad = 0;
  auto out = [](int size) { return std::vector<double>(static_cast<std::size_t>(size), 0.0); };
  for (int trial = 0; trial < 50; ++trial) {
    const int kind = trial % 5;
    std::vector<double> q(n), qd(n), qdd(n), tau(n), v3(3), f(3), m(3);
    fill(q, kind, r);
    fill(qd, kind == 4 ? 0 : kind, r);
    fill(qdd, kind == 4 ? 0 : kind, r);
    fill(tau, kind == 4 ? 0 : kind, r);
    fill(v3, 0, r);
    fill(f, 0, r);
    fill(m, 0, r);
    std::vector<std::vector<double>> results;
    auto T = out(16 * K::kFrames), M = out(n * n), V = out(n), G = out(n), F = out(n), t = out(n);
    K::transforms(q.data(), T.data(), p);
    K::dynamics(q.data(), qd.data(), v3.data(), f.data(), m.data(), M.data(), V.data(), G.data(), F.data(), p);
    K::inverse_dynamics(q.data(), qd.data(), qdd.data(), t.data(), p);
    K::mass_matrix(q.data(), M.data(), p);
    K::gravity(q.data(), G.data(), p);
    results = {T, M, V, G, F, t};
    if constexpr (K::kHasJacobian) {
      auto J = out(6 * n), Jt = out(6 * n), Jf = out(6 * n * K::kFrames), Jl = out(6 * n * K::kFrames), Jd = out(6 * n), Jdqd = out(6);
      K::jacobian(q.data(), J.data(), p);
      K::jacobian_tool(q.data(), Jt.data(), p);
      K::frame_jacobians(q.data(), Jf.data(), p);
      K::frame_jacobians_local(q.data(), Jl.data(), p);
      K::jacobian_dot(q.data(), qd.data(), Jd.data(), Jdqd.data(), p);
      results.insert(results.end(), {J, Jt, Jf, Jl, Jd, Jdqd});
    }
    if constexpr (K::kHasCoriolis) {
      auto C = out(n * n);
      K::coriolis(q.data(), qd.data(), C.data(), p);
      results.push_back(C);
    }
    if constexpr (K::kHasForwardDynamics) {
      auto a = out(n), a2 = out(n), dq = out(n * n), dqd = out(n * n), mi = out(n * n), dt = out(n * n), dtd = out(n * n);
      K::forward_dynamics(q.data(), qd.data(), tau.data(), a.data(), p);
      K::forward_dynamics_derivatives(q.data(), qd.data(), tau.data(), a2.data(), dq.data(), dqd.data(), mi.data(), p);
      K::inverse_dynamics_derivatives(q.data(), qd.data(), qdd.data(), dt.data(), dtd.data(), p);
      results.insert(results.end(), {a, a2, dq, dqd, mi, dt, dtd});
    }
    if constexpr (K::kHasRegressor) {
      auto Y = out(n * K::kNumBaseParams), Yp = out(n * K::kNumBaseParams);
      K::regressor(q.data(), qd.data(), qdd.data(), Y.data(), p);
      K::regressor_passivity(q.data(), qd.data(), qd.data(), qdd.data(), Yp.data(), p);
      results.insert(results.end(), {Y, Yp});
    }
    if constexpr (K::kHasInverseKinematics) {
      // The tool pose of q (reachable), and an arbitrary 4x4 (not even a rotation): candidates
      // must stay finite for finite targets either way.
      std::vector<double> pose(T.end() - 16, T.end()), junk(16);
      fill(junk, kind == 4 ? 0 : kind, r);
      auto s1 = out(K::kIkSolutions * n), s2 = out(K::kIkSolutions * n), r1 = out(K::kIkSolutions), r2 = out(K::kIkSolutions);
      K::inverse_kinematics(pose.data(), s1.data(), r1.data(), p);
      K::inverse_kinematics(junk.data(), s2.data(), r2.data(), p);
      results.insert(results.end(), {s1, s2, r1, r2});
    }
    if (kind == 0 || kind == 4)
      for (const auto& res : results)
        if (!all_finite(res)) {
          std::printf("%s: non-finite output from finite inputs (case %d)\n", name, kind);
          ++bad;
        }
  }
  return bad;
}

}  // namespace sanitize
