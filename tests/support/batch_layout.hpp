#pragma once
// The batch layout of the generated batched kernels (NAME::batch, gendyn --batch): entry e of state
// i of an argument at [e * rows + i], rows = padded(n). What tests/test_batch.cpp and
// tests/simd/batch_simd_check.cpp need to compare a batch with the single-state kernel: the
// largest difference of one state's outputs.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace gendyn_test {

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
