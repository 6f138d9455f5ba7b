// The batched kernels (gendyn --batch, NAME::batch::KERNEL(n, ...)) of every shipped model against
// its single-state kernels: every kernel, every n from 1 to 67 (each tail of a group of kWidth
// states, for any kLanes), each state its own random state (unit quaternions on a floating base),
// every output of every state; the layout's row length padded(n); and n = 0 touching nothing. The
// build's own target decides kLanes (tests/simd/ builds the batch for each x86-64 vector width).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "support/batch_layout.hpp"
#include "support/kernel_table.hpp"
#include "support/random_inputs.hpp"
#include "ur3.hpp"

namespace {

using gendyn_test::KernelFn;
using gendyn_test::KernelTable;
using gendyn_test::random_inputs;

}  // namespace

TEST_CASE("batch: padded(n) is the layout's row length", "[batch]") {
  for (const KernelTable& t : gendyn_test::every_model()) {
    INFO(t.name);
    REQUIRE(t.batch_padded != nullptr);
    CHECK(t.batch_padded(0) == 0);
    CHECK(t.batch_padded(1) == 8);
    CHECK(t.batch_padded(8) == 8);
    CHECK(t.batch_padded(9) == 16);
    CHECK(t.batch_padded(67) == 72);
    CHECK(t.batch_padded(128) == 136);  // rows 1 KiB apart would share cache sets
    CHECK(t.batch_padded(1024) == 1032);
    CHECK(t.batch_padded(1000) == 1000);
    CHECK(8 % t.batch_lanes == 0);
  }
}

TEST_CASE("batch: every kernel of every model over n = 1 ... 67 states equals its single-state kernel", "[batch]") {
  std::mt19937 rng(20261224);
  for (const KernelTable& t : gendyn_test::every_model()) {
    for (const auto& [name, f] : t.kernels) {
      INFO(t.name << "::batch::" << name);
      REQUIRE(f.batch);
      double worst = 0;
      for (std::size_t n = 1; n <= 67; ++n) {
        const std::size_t rows = t.batch_padded(n);
        std::vector<std::vector<std::vector<double>>> states;  // [state][input]
        for (std::size_t i = 0; i < rows; ++i) states.push_back(random_inputs(t, f, rng));
        // The batch layout: entry e of state i at [e * rows + i]; outputs start as NaN.
        auto batch = gendyn_test::call_arrays<double>(states, f.output, f.entries, rows);
        f.batch(n, batch.ip.data(), batch.op.data());
        const std::vector<std::vector<double>>& out = batch.out;
        for (std::size_t i = 0; i < n; ++i) {
          auto single = gendyn_test::call_arrays<double>({states[i]}, f.output, f.entries, 0);
          f.call(single.ip.data(), single.op.data());
          const std::vector<std::vector<double>>& one = single.out;
          const gendyn_test::BatchDifference d = gendyn_test::batch_difference(one, out, rows, i);
          worst = std::max(worst, d.error);
          if (!(d.error <= 1e-12)) {
            INFO("n " << n << ", state " << i << ", output " << d.output << ", entry " << d.entry << ": "
                      << out[d.output][d.entry * rows + i] << " vs " << one[d.output][d.entry]);
            REQUIRE(d.error <= 1e-12);
          }
        }
      }
      CHECK(worst <= 1e-12);
    }
  }
}

TEST_CASE("batch: n = 0 reads and writes nothing", "[batch]") {
  const double* in[16] = {};
  double* out[16] = {};
  for (const KernelTable& t : gendyn_test::every_model())
    for (const auto& [name, f] : t.kernels) f.batch(0, in, out);  // null arrays: any access would crash
  SUCCEED();
}

TEST_CASE("batch: the Eigen overloads take States whose data() is the layout", "[batch]") {
  const std::size_t n = 13;
  ur3::batch::States q = ur3::batch::states(n, ur3::kNq), qd = ur3::batch::states(n, ur3::kDof),
                     qdd = ur3::batch::states(n, ur3::kDof), tau, M;
  REQUIRE(q.rows() == static_cast<Eigen::Index>(ur3::batch::padded(n)));
  q.setRandom();
  qd.setRandom();
  qdd.setRandom();
  ur3::batch::inverse_dynamics(n, q, qd, qdd, tau);  // outputs sized by the call
  ur3::batch::mass_matrix(n, q, M);
  REQUIRE(tau.rows() == q.rows());
  REQUIRE(tau.cols() == ur3::kDof);
  REQUIRE(M.cols() == ur3::kDof * ur3::kDof);
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(n); ++i) {
    const ur3::Configuration qi = q.row(i).transpose();
    const ur3::Vector want = ur3::inverse_dynamics(qi, qd.row(i).transpose(), qdd.row(i).transpose());
    const ur3::Matrix Mi = ur3::mass_matrix(qi);
    for (int r = 0; r < ur3::kDof; ++r) {
      CHECK(tau(i, r) == Approx(want(r)).margin(1e-12));
      for (int c = 0; c < ur3::kDof; ++c) CHECK(M(i, r * ur3::kDof + c) == Approx(Mi(r, c)).margin(1e-12));
    }
  }
}

TEST_CASE("batch: the README's example", "[batch]") {
  const std::size_t n = 100, rows = ur3::batch::padded(n);  // 104
  std::vector<double> q(ur3::kNq * rows), qd(ur3::kDof * rows), tau(ur3::kDof * rows), qdd(ur3::kDof * rows);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < ur3::kDof; ++k) q[k * rows + i] = 0.01 * static_cast<double>(i + k);  // state i
  ur3::batch::forward_dynamics(n, q.data(), qd.data(), tau.data(), qdd.data());  // qdd[k * rows + i]
  CHECK(rows == 104);
  for (std::size_t i : {std::size_t{0}, std::size_t{57}, n - 1}) {
    double qi[ur3::kDof], zero[ur3::kDof] = {}, want[ur3::kDof];
    for (int k = 0; k < ur3::kDof; ++k) qi[k] = q[k * rows + i];
    ur3::forward_dynamics(qi, zero, zero, want);  // at rest, no torque: it falls
    for (int k = 0; k < ur3::kDof; ++k) CHECK(qdd[k * rows + i] == Approx(want[k]).margin(1e-12));
  }
}
