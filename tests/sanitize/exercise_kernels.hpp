#pragma once
// Calls every kernel of one generated model (through its kernel tables, NAME::kKernelTable and
// NAME::batch::kKernelTable; double or float kernels) at finite random states, at states holding
// NaN and ±Inf, and at huge angles, so that a build with ASan and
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
template <class Real>
void fill(std::vector<Real>& v, int kind, Lcg& r) {
  for (Real& x : v) x = static_cast<Real>(r.uniform(-2, 2));
  const auto at = static_cast<std::size_t>(r.uniform(0, static_cast<double>(v.size()) - 1e-9));
  if (kind == 1) v[at] = std::numeric_limits<Real>::quiet_NaN();
  if (kind == 2) v[at] = std::numeric_limits<Real>::infinity();
  if (kind == 3) v[at] = -std::numeric_limits<Real>::infinity();
  if (kind == 4)
    for (Real& x : v) x *= Real{10000000};
}

template <class Real>
bool all_finite(const std::vector<Real>& v) {
  for (Real x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

inline std::size_t size_of(const auto& arg) {
  std::size_t n = 1;
  for (int d = 0; d < arg.rank; ++d) n *= static_cast<std::size_t>(arg.shape[d]);
  return n;
}

// Returns the number of finite-input calls that produced a non-finite output. Every kernel of the
// model's table (NAME::kKernelTable, written from gendyn's kernel registry; its first entry is
// transforms), so a new kernel family is exercised without a line here: q gets the case, the other
// joint-space inputs the case but huge angles, the base acceleration and tool wrench finite values,
// and a pose target (inverse kinematics) both the tool pose of q (reachable) and an arbitrary 4x4
// (not even a rotation).
template <class Real, class Params, class Info, std::size_t N>
int exercise(const char* name, const Info (&table)[N]) {
  const Params p{};
  Lcg r{0x5eed};
  int bad = 0;
  const Info& transforms = table[0];
  if (std::string(transforms.name) != "transforms") return std::printf("%s: the table does not start with transforms\n", name), 1;
  for (int trial = 0; trial < 50; ++trial) {
    const int kind = trial % 5;
    std::vector<Real> q(size_of(transforms.args[0])), T(size_of(transforms.args[1]));
    fill(q, kind, r);
    const Real* tin[] = {q.data()};
    Real* tout[] = {T.data()};
    transforms.call(tin, tout, p);
    const std::vector<Real> pose(T.end() - 16, T.end());
    for (const Info& info : table) {
      for (int target = 0; target < 2; ++target) {
        std::vector<std::vector<Real>> in, out;
        bool has_target = false;
        for (int a = 0; a < info.num_args; ++a) {
          const auto& arg = info.args[a];
          std::vector<Real> v(size_of(arg), Real{0});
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
        std::vector<const Real*> ip;
        std::vector<Real*> op;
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
  std::printf("%s: %zu kernels, 50 cases each\n", name, N);
  return bad;
}

// The batched kernels (NAME::batch::kKernelTable, the scalar table's kernels in its order, gendyn
// --batch) at n = 1 ... 19 and 67 states, each state its own case of the five above (state i case
// i % 5, q as above, the other inputs the case but huge angles, 3-vectors finite), in arrays of
// exactly their layout's size (padded(n) states), so that ASan sees any access past them. Returns
// the number of outputs of finite states (cases 0 and 4) that are not finite.
template <class Real, class Params, class Info, class BatchInfo, std::size_t N>
int exercise_batch(const char* name, const Info (&single)[N], const BatchInfo (&table)[N], std::size_t (*padded)(std::size_t)) {
  const Params p{};
  Lcg r{0xba7c4};
  int bad = 0;
  std::vector<std::size_t> sizes;
  for (std::size_t n = 1; n <= 20; ++n) sizes.push_back(n == 20 ? 67 : n);
  for (std::size_t n : sizes) {
    const std::size_t rows = padded(n);
    for (std::size_t k = 0; k < N; ++k) {
      const Info& info = single[k];
      std::vector<std::vector<Real>> in, out;
      for (int a = 0; a < info.num_args; ++a) {
        const auto& arg = info.args[a];
        const std::size_t entries = size_of(arg);
        std::vector<Real> v(entries * rows, Real{0});
        if (!arg.output) {
          const std::string arg_name = arg.name;
          std::vector<Real> one(entries);
          for (std::size_t i = 0; i < rows; ++i) {
            const int kind = static_cast<int>(i % 5);
            fill(one, arg_name == "q" ? kind : (arg.rank == 1 && arg.shape[0] == 3) || kind == 4 ? 0 : kind, r);
            for (std::size_t e = 0; e < entries; ++e) v[e * rows + i] = one[e];
          }
        }
        (arg.output ? out : in).push_back(std::move(v));
      }
      std::vector<const Real*> ip;
      std::vector<Real*> op;
      for (auto& v : in) ip.push_back(v.data());
      for (auto& v : out) op.push_back(v.data());
      table[k].call(n, ip.data(), op.data(), p);
      for (const auto& res : out)
        for (std::size_t i = 0; i < n; ++i) {
          if (i % 5 != 0 && i % 5 != 4) continue;
          bool finite = true;
          for (std::size_t e = 0; e < res.size() / rows; ++e) finite = finite && std::isfinite(res[e * rows + i]);
          if (!finite) {
            std::printf("%s: batch::%s: non-finite output of a finite state (n %zu, state %zu)\n", name, info.name, n, i);
            ++bad;
          }
        }
    }
  }
  const Real* no_in[16] = {};
  Real* no_out[16] = {};
  for (std::size_t k = 0; k < N; ++k) table[k].call(0, no_in, no_out, p);  // n = 0: touches no array (all null)
  std::printf("%s: %zu batched kernels, n = 1 ... 19 and 67\n", name, N);
  return bad;
}

}  // namespace sanitize
