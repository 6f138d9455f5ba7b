// runtime::plant::FloatingPlant (issue 16) on the shipped Solo-12 (models/solo12.yaml, a floating
// base): it takes only configurations whose quaternion is a rotation, falls as a rigid body when
// nothing moves it (every body accelerates at g, so the base's height follows z0 − g t²/2, which
// RK4 integrates exactly, and its orientation stays), and never allocates in a step.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "runtime/alloc_count.hpp"
#include "runtime/plant/floating_plant.hpp"
#include "solo12.hpp"

namespace {

using Plant = runtime::plant::FloatingPlant<solo12::Kernels>;

Plant::Config standing() {
  Plant::Config q{0.1, -0.2, 0.3, 0, 0, std::sin(0.2), std::cos(0.2)};  // turned 0.4 rad about z
  for (int leg = 0; leg < 4; ++leg) {
    q[static_cast<std::size_t>(8 + 3 * leg)] = leg < 2 ? 0.8 : -0.8;
    q[static_cast<std::size_t>(9 + 3 * leg)] = leg < 2 ? -1.6 : 1.6;
  }
  return q;
}

}  // namespace

TEST_CASE("floating plant: valid configurations only", "[runtime][floating]") {
  Plant plant;
  Plant::Config q = standing();
  CHECK(Plant::valid(q));
  CHECK(plant.reset(q, {}));
  Plant::Config scaled = q;
  for (std::size_t i = 3; i < 7; ++i) scaled[i] *= 1.001;
  CHECK_FALSE(Plant::valid(scaled));
  CHECK_FALSE(plant.reset(scaled, {}));
  CHECK(plant.q() == q);  // unchanged
  Plant::Config bad = q;
  bad[9] = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(Plant::valid(bad));
}

TEST_CASE("floating plant: a still robot falls as one body, without allocating", "[runtime][floating]") {
  Plant plant;
  const Plant::Config q0 = standing();
  REQUIRE(plant.reset(q0, {}));
  const Plant::Vec zero{};
  const double dt = 1e-3;
  std::uint64_t allocations = 0;
  for (int k = 0; k < 500; ++k) {
    test_support::CountAllocations count;
    REQUIRE(plant.step(zero, dt));
    allocations += count.count();
  }
  CHECK(allocations == 0);
  const double t = 500 * dt;
  const Plant::Config& q = plant.q();
  CHECK(std::abs(q[2] - (q0[2] - 0.5 * 9.81 * t * t)) < 1e-12);
  for (std::size_t i : {0, 1, 3, 4, 5, 6}) CHECK(std::abs(q[i] - q0[i]) < 1e-12);
  for (std::size_t i = 7; i < q.size(); ++i) CHECK(std::abs(q[i] - q0[i]) < 1e-12);
  // The base's velocity in its own axes: g t turned into them (a 0.4 rad yaw leaves it vertical).
  CHECK(std::abs(plant.qd()[2] + 9.81 * t) < 1e-11);
}
