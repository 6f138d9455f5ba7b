#pragma once
// Parameter expressions of the model format: numbers with units, parameter names, + - * / ^,
// parentheses, pi and a few functions. Parsed once by the loader; evaluated numerically for the
// nominal model and converted exactly (decimal literals as rationals) by the symbolic layer.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace gendyn::model {

struct Expr;
using ExprPtr = std::shared_ptr<const Expr>;

struct Expr {
  enum class Kind { kNumber, kPi, kParam, kNeg, kAdd, kSub, kMul, kDiv, kPow, kCall };
  Kind kind = Kind::kNumber;
  // kNumber: exact value num/den when `exact`, else `value` only.
  double value = 0.0;
  bool exact = true;
  std::int64_t num = 0;
  std::int64_t den = 1;
  std::string name;          // kParam: parameter name; kCall: function name
  std::vector<ExprPtr> args;  // operands
  int offset = 0;            // character offset in the source text, for diagnostics
};

struct ParseError {
  int offset = 0;  // character offset in the text
  std::string message;
};

// Parses `text`; on failure returns nullptr and fills `error`.
ExprPtr parse_expr(std::string_view text, ParseError& error);

ExprPtr make_number(double v);
ExprPtr make_rational(std::int64_t num, std::int64_t den);

// Evaluates with `lookup` giving each parameter's value.
double eval_expr(const Expr& e, const std::function<double(const std::string&)>& lookup);

// Names of the parameters `e` refers to, in order of first appearance.
void collect_params(const Expr& e, std::vector<std::string>& out);

// Renders back to the model syntax (for comments and reports).
std::string to_string(const Expr& e);

}  // namespace gendyn::model
