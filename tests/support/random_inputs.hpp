#pragma once
// One random state's inputs of a kernel from a model's kernel table (KernelFn, or a float model's
// FloatFn), in signature order: every entry uniform in [-3, 3], the base's quaternion (q's entries
// 3 to 6 on a floating base) of unit norm.

#include <cmath>
#include <random>
#include <vector>

#include "support/kernel_table.hpp"

namespace gendyn_test {

template <class F>
std::vector<std::vector<double>> random_inputs(const KernelTable& t, const F& f, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<std::vector<double>> in;
  for (std::size_t a = 0; a < f.output.size(); ++a) {
    if (f.output[a]) continue;
    std::vector<double> v(static_cast<std::size_t>(f.entries[a]));
    for (double& x : v) x = u(rng);
    if (t.floating && static_cast<int>(v.size()) == t.nq) {
      double norm = 0;
      for (std::size_t k = 3; k < 7; ++k) norm += v[k] * v[k];
      for (std::size_t k = 3; k < 7; ++k) v[k] /= std::sqrt(norm);
    }
    in.push_back(std::move(v));
  }
  return in;
}

}  // namespace gendyn_test
