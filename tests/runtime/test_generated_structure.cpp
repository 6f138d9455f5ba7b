// The structure a tree's generated model header documents (issue 16): kMassMatrixStructure says
// which entries of M mass_matrix() computes. Every pair of coordinates on different branches (neither
// joint on the other's path to the base; a floating base's six coordinates are on every path) must
// be a 0 there, and M must be exactly zero wherever it says 0, at random states.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "dual_ur3.hpp"
#include "gendyn/model/load.hpp"
#include "solo12.hpp"

namespace {

template <class K>
void check_structure(const std::string& yaml, const unsigned char* structure, int nonzeros) {
  constexpr int n = K::kDof;
  const gendyn::model::RobotModel m = gendyn::model::load_model(yaml);
  const std::vector<int> ind = m.independent_joints();
  const int base = m.floating() ? 6 : 0;
  REQUIRE(static_cast<int>(ind.size()) + base == n);
  // The joint of each coordinate (-1 for the floating base's).
  auto joint = [&](int c) { return c < base ? -1 : ind[static_cast<std::size_t>(c - base)]; };
  auto on_path = [&](int a, int b) {  // joint a on joint b's path to the base (a = -1: the base itself)
    if (a < 0) return true;
    for (int j = b; j >= 0; j = m.parent(static_cast<std::size_t>(j)))
      if (j == a) return true;
    return false;
  };
  int count = 0, unrelated = 0;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const bool related = on_path(joint(r), joint(c)) || on_path(joint(c), joint(r));
      INFO("M(" << r << ", " << c << ")");
      if (!related) CHECK(structure[r * n + c] == 0);
      if (r == c) CHECK(structure[r * n + c] == 1);
      CHECK(structure[r * n + c] == structure[c * n + r]);
      count += structure[r * n + c];
      unrelated += !related;
    }
  CHECK(count == nonzeros);
  CHECK(unrelated > 0);  // a tree has branches
  CHECK(count <= n * n - unrelated);
  std::mt19937_64 rng(0x5a7);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int s = 0; s < 50; ++s) {
    std::array<double, K::kNq> q{};
    for (double& x : q) x = u(rng);
    if constexpr (K::kFloatingBase) {
      double nrm = 0;
      for (std::size_t i = 3; i < 7; ++i) nrm += q[i] * q[i];
      for (std::size_t i = 3; i < 7; ++i) q[i] /= std::sqrt(nrm);
    }
    std::array<double, n * n> M{};
    M.fill(1.0);
    K::mass_matrix(q.data(), M.data(), {});
    for (int i = 0; i < n * n; ++i)
      if (!structure[i]) {
        CHECK(M[static_cast<std::size_t>(i)] == 0.0);
      } else if (i / n == i % n) {
        CHECK(M[static_cast<std::size_t>(i)] > 0.0);
      }
  }
}

}  // namespace

TEST_CASE("generated structure: a tree's kMassMatrixStructure is its branch structure, and M is zero there", "[runtime][tree][structure]") {
  check_structure<dual_ur3::Kernels>(std::string(GENDYN_MODELS_DIR) + "/dual_ur3.yaml", dual_ur3::kMassMatrixStructure,
                                          dual_ur3::kMassMatrixNonzeros);
  check_structure<solo12::Kernels>(std::string(GENDYN_MODELS_DIR) + "/solo12.yaml", solo12::kMassMatrixStructure,
                                        solo12::kMassMatrixNonzeros);
}
