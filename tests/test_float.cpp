// The float kernels (gendyn --precision float: namespace NAME_f, the core kernels and forward
// dynamics) of every shipped model against its double kernels, and the float batch against the
// float single-state kernels.
//
// Accuracy: at 200 random states per model the inputs are drawn, rounded to float, and given to
// both (so the difference is the float arithmetic's alone). An output array's error is max
// |float - double| over the largest |double| of that output at any of the states (its scale): a
// state whose τ nearly cancels (one_link_motor's f·q̇ + J·q̈) has a large error relative to
// itself but not to the terms that cancel. The bounds are a float's rounding error (6e-8) times
// what kernels of these sizes accumulate: 1e-5 for τ, M, G and the poses, 1e-4 for forward
// dynamics, which also carries M's conditioning. The worst error relative to each state's own
// output is printed too (docs/batch.md has both).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "support/batch_layout.hpp"
#include "support/kernel_table.hpp"
#include "support/random_inputs.hpp"
#include "ur3.hpp"
#include "ur3_f.hpp"

namespace {

using gendyn_test::KernelTable;

struct FloatError {
  double of_scale = 0;  // max |float - double| / the output's largest |double| over the states
  double own = 0;       // the same, each state over its own largest |double|
};

// The worst errors of the float kernel over `states` random states.
FloatError float_error(const KernelTable& t, const std::string& name, int states, std::mt19937& rng) {
  const gendyn_test::KernelFn& d = t[name];
  const KernelTable::FloatFn& f = t.float_kernels.at(name);
  REQUIRE(f.output == d.output);
  std::vector<double> err, scale;  // per output array
  FloatError worst;
  for (int s = 0; s < states; ++s) {
    std::vector<std::vector<double>> in = gendyn_test::random_inputs(t, d, rng);
    std::vector<std::vector<float>> in_f;
    for (auto& v : in) {
      in_f.emplace_back(v.begin(), v.end());
      for (std::size_t e = 0; e < v.size(); ++e) v[e] = static_cast<double>(in_f.back()[e]);  // the same inputs
    }
    std::vector<std::vector<double>> out;
    std::vector<std::vector<float>> out_f;
    for (std::size_t a = 0; a < d.output.size(); ++a)
      if (d.output[a]) {
        out.emplace_back(static_cast<std::size_t>(d.entries[a]), 0.0);
        out_f.emplace_back(static_cast<std::size_t>(d.entries[a]), 0.0f);
      }
    std::vector<const double*> ip;
    std::vector<double*> op;
    std::vector<const float*> ipf;
    std::vector<float*> opf;
    for (auto& v : in) ip.push_back(v.data());
    for (auto& v : out) op.push_back(v.data());
    for (auto& v : in_f) ipf.push_back(v.data());
    for (auto& v : out_f) opf.push_back(v.data());
    d.call(ip.data(), op.data());
    f.call(ipf.data(), opf.data());
    err.resize(out.size(), 0.0);
    scale.resize(out.size(), 0.0);
    for (std::size_t o = 0; o < out.size(); ++o) {
      double e = 0, own = 0;
      for (std::size_t k = 0; k < out[o].size(); ++k) {
        e = std::max(e, std::isnan(out_f[o][k]) ? INFINITY : std::fabs(static_cast<double>(out_f[o][k]) - out[o][k]));
        own = std::max(own, std::fabs(out[o][k]));
      }
      err[o] = std::max(err[o], e);
      scale[o] = std::max(scale[o], own);
      worst.own = std::max(worst.own, own > 0 ? e / own : e);
    }
  }
  for (std::size_t o = 0; o < err.size(); ++o) worst.of_scale = std::max(worst.of_scale, scale[o] > 0 ? err[o] / scale[o] : err[o]);
  return worst;
}

}  // namespace

TEST_CASE("float kernels of every shipped model against the double kernels (tau, M, FD, poses)", "[float]") {
  std::mt19937 rng(20261224);
  std::printf("float kernels against double, 200 states: worst error of the output's scale (of each state's own)\n"
              "%-25s %19s %19s %19s %19s %19s\n", "model", "tau", "M", "FD", "G", "poses");
  for (const KernelTable& t : gendyn_test::every_model()) {
    INFO(t.name);
    REQUIRE(t.float_kernels.count("inverse_dynamics"));
    const FloatError tau = float_error(t, "inverse_dynamics", 200, rng), M = float_error(t, "mass_matrix", 200, rng);
    const FloatError G = float_error(t, "gravity", 200, rng), T = float_error(t, "transforms", 200, rng);
    const bool has_fd = t.float_kernels.count("forward_dynamics") > 0;
    const FloatError fd = has_fd ? float_error(t, "forward_dynamics", 200, rng) : FloatError{};
    std::printf("%-25s", t.name.c_str());
    for (const FloatError& e : {tau, M, fd, G, T}) std::printf("  %8.2e (%8.2e)", e.of_scale, e.own);
    std::printf("\n");
    CHECK(has_fd == t.has("forward_dynamics"));
    CHECK(tau.of_scale <= 1e-5);
    CHECK(M.of_scale <= 1e-5);
    CHECK(G.of_scale <= 1e-5);
    CHECK(T.of_scale <= 1e-5);
    CHECK(fd.of_scale <= 1e-4);
    CHECK(tau.of_scale > 0);  // float arithmetic does differ: the comparison reads the float kernels
  }
}

TEST_CASE("float batch: padded(n) has 16 states a group, and every kernel over n = 1 ... 67 equals its single state", "[float][batch]") {
  std::mt19937 rng(20261225);
  for (const KernelTable& t : gendyn_test::every_model()) {
    REQUIRE(t.float_batch_padded != nullptr);
    CHECK(t.float_batch_padded(1) == 16);
    CHECK(t.float_batch_padded(67) == 80);
    CHECK(t.float_batch_padded(256) == 272);  // 1 KiB rows would share cache sets
    CHECK(t.float_batch_padded(1000) == 1008);
    CHECK(16 % t.float_batch_lanes == 0);
    CHECK(t.float_batch_lanes == 2 * t.batch_lanes);  // the same vectors hold twice the states
    for (const auto& [name, f] : t.float_kernels) {
      INFO(t.name << "_f::batch::" << name);
      REQUIRE(f.batch);
      double worst = 0;
      for (std::size_t n = 1; n <= 67; ++n) {
        const std::size_t rows = t.float_batch_padded(n);
        std::vector<std::vector<std::vector<double>>> states;
        for (std::size_t i = 0; i < rows; ++i) states.push_back(gendyn_test::random_inputs(t, f, rng));
        auto many = gendyn_test::call_arrays<float>(states, f.output, f.entries, rows);
        f.batch(n, many.ip.data(), many.op.data());
        const std::vector<std::vector<double>> batch = many.outputs();
        for (std::size_t i = 0; i < n; ++i) {
          auto single = gendyn_test::call_arrays<float>({states[i]}, f.output, f.entries, 0);
          f.call(single.ip.data(), single.op.data());
          const std::vector<std::vector<double>> one = single.outputs();
          worst = std::max(worst, gendyn_test::batch_difference(one, batch, rows, i).error);
        }
      }
      CHECK(worst <= 5e-7);  // four float roundings of the output's scale (fused multiply-adds)
    }
  }
}

TEST_CASE("float batch: n = 0 reads and writes nothing", "[float][batch]") {
  const float* in[16] = {};
  float* out[16] = {};
  for (const KernelTable& t : gendyn_test::every_model())
    for (const auto& [name, f] : t.float_kernels) f.batch(0, in, out);
  SUCCEED();
}

TEST_CASE("float kernels: the README example", "[float]") {
  // gendyn models/ur3.yaml --precision float --name ur3_f
  const float q[ur3_f::kNq] = {0.3f, -1.2f, 1.0f, -0.5f, 1.5f, 0.2f}, qd[ur3_f::kDof] = {}, qdd[ur3_f::kDof] = {};
  float tau[ur3_f::kDof];
  ur3_f::inverse_dynamics(q, qd, qdd, tau);  // at rest: the gravity torques, in float arithmetic
  double qq[ur3::kNq], G[ur3::kDof], scale = 0;
  for (int i = 0; i < ur3::kNq; ++i) qq[i] = static_cast<double>(q[i]);
  ur3::gravity(qq, G);
  for (double g : G) scale = std::max(scale, std::fabs(g));
  for (int i = 0; i < ur3::kDof; ++i) CHECK(std::fabs(static_cast<double>(tau[i]) - G[i]) <= 1e-6 * scale);
  CHECK(scale > 1.0);  // the arm held out against gravity: torques of newton-metres
}
