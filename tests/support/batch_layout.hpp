#pragma once
// The batch layout of the generated batched kernels (NAME::batch, gendyn --batch): entry e of state
// i of an argument at [e * rows + i], rows = padded(n). What tests/test_batch.cpp and
// tests/simd/batch_simd_check.cpp need to compare a batch with the single-state kernel: one call's
// arrays in either layout, and the largest difference of one state's outputs.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace gendyn_test {

// One call's arrays, inputs and outputs apart (each in signature order), and their pointers.
template <class Real>
struct CallArrays {
  std::vector<std::vector<Real>> in, out;
  std::vector<const Real*> ip;
  std::vector<Real*> op;
  void point() {
    ip.clear();
    op.clear();
    for (auto& v : in) ip.push_back(v.data());
    for (auto& v : out) op.push_back(v.data());
  }
  std::vector<std::vector<double>> outputs() const {  // in double, for batch_difference
    std::vector<std::vector<double>> r;
    for (const auto& v : out) r.emplace_back(v.begin(), v.end());
    return r;
  }
};

// The arrays of a kernel with arguments `output`/`entries` for `rows` states in the batch layout
// (states[i][k]: state i's k-th input array), outputs NaN; or (rows = 0) for the one state states[0].
template <class Real>
CallArrays<Real> call_arrays(const std::vector<std::vector<std::vector<double>>>& states, const std::vector<bool>& output,
                             const std::vector<int>& entries, std::size_t rows) {
  CallArrays<Real> c;
  const std::size_t n = rows == 0 ? 1 : rows;
  for (std::size_t a = 0, k = 0; a < output.size(); ++a) {
    const auto e = static_cast<std::size_t>(entries[a]);
    if (output[a]) {
      c.out.emplace_back(e * n, rows == 0 ? Real{0} : static_cast<Real>(NAN));
      continue;
    }
    std::vector<Real> v(e * n);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < e; ++j) v[j * n + i] = static_cast<Real>(states[i][k][j]);
    c.in.push_back(std::move(v));
    ++k;
  }
  c.point();
  return c;
}

struct BatchDifference {
  double error = 0;  // |batch - single| over the larger of 1 and the output's largest finite |entry|
  std::size_t output = 0, entry = 0;
};

// The largest difference between the single-state outputs `one` and state i of the batch's
// outputs `batch` (in the same order); NaN where both are NaN counts as equal.
inline BatchDifference batch_difference(const std::vector<std::vector<double>>& one, const std::vector<std::vector<double>>& batch,
                                        std::size_t rows, std::size_t i) {
  BatchDifference worst;
  for (std::size_t o = 0; o < one.size(); ++o) {
    double scale = 1;
    for (double x : one[o]) scale = std::max(scale, std::isfinite(x) ? std::fabs(x) : 0.0);
    for (std::size_t e = 0; e < one[o].size(); ++e) {
      const double want = one[o][e], got = batch[o][e * rows + i];
      if (std::isnan(want) && std::isnan(got)) continue;
      const double error = std::isnan(got - want) ? INFINITY : std::fabs(got - want) / scale;
      if (error > worst.error) worst = {error, o, e};
    }
  }
  return worst;
}

}  // namespace gendyn_test
