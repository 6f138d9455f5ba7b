#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "gendyn/model/expr.hpp"

using namespace gendyn::model;

namespace {
double ev(const std::string& s) {
  ParseError err;
  ExprPtr e = parse_expr(s, err);
  INFO(s << ": " << err.message);
  REQUIRE(e);
  return eval_expr(*e, [](const std::string& n) { return n == "L" ? 0.5 : 2.0; });
}
int error_at(const std::string& s) {
  ParseError err;
  CHECK_FALSE(parse_expr(s, err));
  return err.offset;
}
}  // namespace

TEST_CASE("expressions: numbers, units, parameters, precedence", "[expr]") {
  CHECK(ev("0.3") == Approx(0.3));
  CHECK(ev("90deg") == Approx(std::numbers::pi / 2));
  CHECK(ev("pi/2") == Approx(std::numbers::pi / 2));
  CHECK(ev("300mm") == Approx(0.3));
  CHECK(ev("30cm") == Approx(0.3));
  CHECK(ev("500g") == Approx(0.5));
  CHECK(ev("1e-3") == Approx(0.001));
  CHECK(ev("2 + 3*L^2") == Approx(2.75));
  CHECK(ev("-L^2") == Approx(-0.25));
  CHECK(ev("2^3^2") == Approx(512));
  CHECK(ev("sqrt(4) + cos(0)") == Approx(3));
  CHECK(ev("(1 + L) / 3") == Approx(0.5));
}

TEST_CASE("decimal literals are exact rationals", "[expr]") {
  ParseError err;
  auto e = parse_expr("0.0004", err);
  REQUIRE(e);
  CHECK(e->exact);
  CHECK(e->num == 1);
  CHECK(e->den == 2500);
}

TEST_CASE("expression errors point at the offending character", "[expr][diagnostics]") {
  CHECK(error_at("2 +") == 3);
  CHECK(error_at("2 ** 3") == 3);
  CHECK(error_at("3inch") == 1);
  CHECK(error_at("foo(1)") == 0);
  CHECK(error_at("(1 + 2") == 6);
  CHECK(error_at("") == 0);
  CHECK(error_at("2 * 1e400") == 4);  // beyond double: a diagnostic (stod used to throw)
  CHECK(ev("1e-400") == 0.0);         // underflow is just tiny
  CHECK(error_at(std::string(600, '(') + "1") == 500);  // nesting is bounded: the stack is not
  CHECK(error_at("1" + std::string(600, '+') + "1") == 502);
  std::string sum = "1";
  for (int i = 0; i < 400; ++i) sum += " + 1";
  CHECK(ev(sum) == 401.0);
}

TEST_CASE("to_string round-trips", "[expr]") {
  for (std::string s : {"rho*0.0004*L", "(a + b)*c", "a - (b - c)", "-x^2", "L/2"}) {
    ParseError err;
    auto e = parse_expr(s, err);
    REQUIRE(e);
    auto again = parse_expr(to_string(*e), err);
    REQUIRE(again);
    auto look = [](const std::string& n) { return static_cast<double>(n.size()) + 0.25; };
    CHECK(eval_expr(*again, look) == Approx(eval_expr(*e, look)));
  }
}
