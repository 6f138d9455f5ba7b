// The inline sin_cos() that every generated model header carries, against the C library.
#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <iterator>
#include <limits>
#include <random>

#include "ur3_f_model.hpp"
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
    double x4[4], x6[6], x9[9], x13[13];  // x13: the loop over whole vectors with SSE2, and a rest
    for (double& v : x4) v = u(rng);
    for (double& v : x6) v = u(rng);
    for (double& v : x9) v = u(rng);
    for (double& v : x13) v = u(rng);
    compare(x4);
    compare(x6);
    compare(x9);
    compare(x13);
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
  // The same in the loop: a library angle in its first and last vector.
  double odd13[13];
  for (std::size_t i = 0; i < 13; ++i) odd13[i] = 0.25 * static_cast<double>(i) - 1.0;
  odd13[1] = 3e7;
  odd13[10] = nan;
  const auto r13 = ur3::sin_cos(odd13);
  CHECK(r13.s[1] == std::sin(3e7));
  CHECK(r13.c[1] == std::cos(3e7));
  CHECK(std::isnan(r13.c[10]));
  CHECK(r13.s[12] == ur3::sin_cos(2.0).s);
  CHECK(r13.c[0] == ur3::sin_cos(-1.0).c);
}

// The float kernels' sin_cos(float) (gendyn --precision float; float arithmetic only) against the
// double library's sine and cosine of the same float, i.e. the exact values to far below a float's
// ulp: every 37th float in [-512, 512] (about 6e7 angles), each quadrant boundary's neighbours.
// Every non-negative float below 512 was checked once (1.61 ulp at most, none above 2).
TEST_CASE("float sin_cos is within 2 ulp of the exact sine and cosine below 512", "[emit][trig][float]") {
  auto ulps_f = [](float got, double want) {
    if (want == 0) return got == 0 ? 0.0 : INFINITY;
    const double step = std::ldexp(1.0, std::ilogb(static_cast<float>(want)) - 23);  // a float's ulp at |want|
    return std::fabs(static_cast<double>(got) - want) / step;
  };
  double worst = 0;
  float where = 0;
  auto check = [&](float x) {
    const ur3_f::SinCos r = ur3_f::sin_cos(x);
    const double e = std::max(ulps_f(r.s, std::sin(static_cast<double>(x))), ulps_f(r.c, std::cos(static_cast<double>(x))));
    if (e > worst) {
      worst = e;
      where = x;
    }
  };
  const std::uint32_t top = std::bit_cast<std::uint32_t>(512.0f);
  for (std::uint32_t b = 0; b < top; b += 37) {
    check(std::bit_cast<float>(b));
    check(-std::bit_cast<float>(b));
  }
  for (int k = -325; k <= 325; ++k) {  // next to multiples of pi/4, up to 511
    float x = static_cast<float>(k * (M_PI / 4));
    for (int i = 0; i < 64; ++i) x = std::nextafter(x, -1e9f);
    for (int i = 0; i < 128; ++i, x = std::nextafter(x, 1e9f))
      if (std::fabs(x) < 512.0f) check(x);
  }
  INFO("worst " << worst << " ulp at " << where);
  CHECK(worst <= 2.0);
  CHECK(worst > 0.5);  // the polynomials are not exact: the check reads what it should
}

TEST_CASE("float sin_cos hands large and non-finite angles to the library, and its vector form agrees", "[emit][trig][float]") {
  for (float x : {512.0f, -512.0f, 1e4f, -3e7f, 1e38f}) {
    const ur3_f::SinCos r = ur3_f::sin_cos(x);
    CHECK(r.s == std::sin(x));
    CHECK(r.c == std::cos(x));
  }
  CHECK(std::isnan(ur3_f::sin_cos(NAN).s));
  CHECK(std::isnan(ur3_f::sin_cos(INFINITY).c));
  CHECK(ur3_f::sin_cos(0.0f).s == 0.0f);
  CHECK(ur3_f::sin_cos(0.0f).c == 1.0f);
  // All angles at once (kTrigLanes floats per vector) equal one at a time, bit for bit, at SSE2's
  // and the vector's widths and their tails, with library angles among them.
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<float> u(-600.0f, 600.0f);
  for (int round = 0; round < 2000; ++round) {
    float x[19];
    for (float& v : x) v = u(rng);
    if (round % 7 == 0) x[round % 19] = NAN;
    const auto all = ur3_f::sin_cos(x);
    for (int i = 0; i < 19; ++i) {
      const ur3_f::SinCos one = ur3_f::sin_cos(x[i]);
      INFO("angle " << x[i]);
      CHECK(std::bit_cast<std::uint32_t>(all.s[i]) == std::bit_cast<std::uint32_t>(one.s));
      CHECK(std::bit_cast<std::uint32_t>(all.c[i]) == std::bit_cast<std::uint32_t>(one.c));
    }
  }
}
