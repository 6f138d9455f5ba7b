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
#include <string>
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

inline std::size_t size_of(const auto& arg) {
  std::size_t n = 1;
  for (int d = 0; d < arg.rank; ++d) n *= static_cast<std::size_t>(arg.shape[d]);
  return n;
}

// Returns the number of finite-input calls that produced a non-finite output. Every kernel of the
// model's table (K::kKernelTable, written from gendyn's kernel registry), so a new kernel family
// is exercised without a line here: q gets the case, the other joint-space inputs the case but
// huge angles, the base acceleration and tool wrench finite values, and a pose target (inverse
// kinematics) both the tool pose of q (reachable) and an arbitrary 4x4 (not even a rotation).
template <class K>
int exercise(const char* name) {
  const typename K::Params p{};
  Lcg r{0x5eed};
  int bad = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const int kind = trial % 5;
    std::vector<double> q(static_cast<std::size_t>(K::kNq)), T(16 * static_cast<std::size_t>(K::kFrames));
    fill(q, kind, r);
    K::transforms(q.data(), T.data(), p);
    const std::vector<double> pose(T.end() - 16, T.end());
    for (int k = 0; k < K::kNumKernels; ++k) {
      const auto& info = K::kKernelTable[k];
      for (int target = 0; target < 2; ++target) {
        std::vector<std::vector<double>> in, out;
        bool has_target = false;
        for (int a = 0; a < info.num_args; ++a) {
          const auto& arg = info.args[a];
          std::vector<double> v(size_of(arg), 0.0);
          const std::string arg_name = arg.name;
          if (arg.output) {
            out.push_back(v);
          } else if (arg_name == "q") {
            in.push_back(q);
          } else if (arg_name == "target") {
            has_target = true;
            if (target == 0) {
              v = pose;
            } else {
              fill(v, kind == 4 ? 0 : kind, r);
            }
            in.push_back(v);
          } else {
            fill(v, arg.rank == 1 && arg.shape[0] == 3 ? 0 : kind == 4 ? 0 : kind, r);
            in.push_back(v);
          }
        }
        if (target == 1 && !has_target) continue;
        std::vector<const double*> ip;
        std::vector<double*> op;
        for (auto& v : in) ip.push_back(v.data());
        for (auto& v : out) op.push_back(v.data());
        info.call(ip.data(), op.data(), p);
        if (kind == 0 || kind == 4)
          for (const auto& res : out)
            if (!all_finite(res)) {
              std::printf("%s: %s: non-finite output from finite inputs (case %d)\n", name, info.name, kind);
              ++bad;
            }
      }
    }
  }
  std::printf("%s: %d kernels, 50 cases each\n", name, K::kNumKernels);
  return bad;
}

}  // namespace sanitize
