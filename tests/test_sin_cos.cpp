// The inline sin_cos() that every generated model header carries, against the C library.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <random>

#include "ur3_model.hpp"

namespace {

double ulps(double got, double want) {
  if (got == want) return 0;
  double step = std::fabs(std::nextafter(want, std::numeric_limits<double>::infinity()) - want);
  return std::fabs(got - want) / step;
}

}  // namespace

TEST_CASE("generated sin_cos is within 2 ulp of std::sin and std::cos", "[emit][trig]") {
  std::mt19937_64 rng(20261214);
  double worst = 0, worst_abs = 0;
  auto check = [&](double x) {
    const ur3::SinCos r = ur3::sin_cos(x);
    worst = std::max({worst, ulps(r.s, std::sin(x)), ulps(r.c, std::cos(x))});
    worst_abs = std::max({worst_abs, std::fabs(r.s - std::sin(x)), std::fabs(r.c - std::cos(x))});
  };
  for (double range : {0.8, 4.0, 40.0, 1e3, 9e4}) {
    std::uniform_real_distribution<double> u(-range, range);
    for (int i = 0; i < 200000; ++i) check(u(rng));
  }
  // Quadrant boundaries, where the reduction and the sign/swap logic change.
  for (int k = -400; k <= 400; ++k) {
    double x = k * (M_PI / 4);
    for (double d = x - 4e-15; d <= x + 4e-15; d = std::nextafter(d, 1e9) + 1e-16) check(d);
  }
  INFO("worst " << worst << " ulp, worst absolute " << worst_abs);
  CHECK(worst <= 2.0);
  CHECK(worst_abs <= 4.5e-16);
}

TEST_CASE("generated sin_cos is exact at zero and passes non-finite values through", "[emit][trig]") {
  CHECK(ur3::sin_cos(0.0).s == 0.0);
  CHECK(ur3::sin_cos(0.0).c == 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  CHECK(std::isnan(ur3::sin_cos(nan).s));
  CHECK(std::isnan(ur3::sin_cos(nan).c));
  CHECK(std::isnan(ur3::sin_cos(inf).s));
  CHECK(std::isnan(ur3::sin_cos(-inf).c));
  // Beyond the reduction's range it is the C library's answer.
  CHECK(ur3::sin_cos(3e7).s == std::sin(3e7));
  CHECK(ur3::sin_cos(-1e300).c == std::cos(-1e300));
}

TEST_CASE("generated sin_cos over several angles equals sin_cos angle by angle", "[emit][trig]") {
  // This build's lanes (tests/simd/ checks each instruction set against the C library).
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  double worst = 0;
  auto compare = [&](const auto& x) {
    const auto r = ur3::sin_cos(x);
    for (std::size_t i = 0; i < std::size(x); ++i) {
      const ur3::SinCos one = ur3::sin_cos(x[i]);
      worst = std::max({worst, ulps(r.s[i], one.s), ulps(r.c[i], one.c)});
    }
  };
  for (int rep = 0; rep < 2000; ++rep) {
    double x4[4], x6[6], x9[9];
    for (double& v : x4) v = u(rng);
    for (double& v : x6) v = u(rng);
    for (double& v : x9) v = u(rng);
    compare(x4);
    compare(x6);
    compare(x9);
  }
  INFO(ur3::kTrigLanes << " lanes, worst " << worst << " ulp from the scalar sin_cos");
  CHECK(ur3::kTrigLanes >= 1);
  CHECK(worst <= 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double odd[5] = {0.0, nan, 3e7, -1e300, 1.0};
  const auto r = ur3::sin_cos(odd);
  CHECK(r.s[0] == 0.0);
  CHECK(r.c[0] == 1.0);
  CHECK(std::isnan(r.s[1]));
  CHECK(r.s[2] == std::sin(3e7));
  CHECK(r.c[3] == std::cos(-1e300));
  CHECK(r.s[4] == ur3::sin_cos(1.0).s);
}
