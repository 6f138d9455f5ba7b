#include "gendyn/model/expr.hpp"

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace gendyn::model {
namespace {

std::shared_ptr<Expr> node(Expr::Kind k, int offset) {
  auto e = std::make_shared<Expr>();
  e->kind = k;
  e->offset = offset;
  return e;
}

struct Unit {
  const char* name;
  std::int64_t num, den;  // scale factor
  bool times_pi;          // deg = pi/180
};
constexpr Unit kUnits[] = {
    {"deg", 1, 180, true}, {"rad", 1, 1, false}, {"mm", 1, 1000, false}, {"cm", 1, 100, false},
    {"m", 1, 1, false},    {"kg", 1, 1, false},  {"g", 1, 1000, false},
};

const char* const kFunctions[] = {"sqrt", "sin", "cos", "tan"};

class Parser {
 public:
  Parser(std::string_view t, ParseError& err) : text_(t), err_(err) {}

  ExprPtr parse() {
    skip_ws();
    if (pos_ >= text_.size()) return fail(pos_, "empty expression (expected a number, parameter or '(')");
    ExprPtr e = parse_sum();
    if (!e) return nullptr;
    skip_ws();
    if (pos_ < text_.size())
      return fail(pos_, std::string("unexpected '") + text_[pos_] + "' (expected an operator or end of expression)");
    return e;
  }

 private:
  std::string_view text_;
  ParseError& err_;
  std::size_t pos_ = 0;
  bool failed_ = false;
  // Nesting limits: '((((…' overflows the stack of this recursive-descent parser, and a tall tree
  // ('1+1+…' too) the stack of every recursive walk over it (eval_expr, to_string, the symbolic
  // layer, the destructor); found by fuzz_expr. Far above any real model's expressions.
  static constexpr int kMaxDepth = 500;
  int depth_ = 0;
  std::unordered_map<const Expr*, int> height_;  // of the nodes built so far; leaves are 1

  int height(const ExprPtr& e) const {
    auto it = height_.find(e.get());
    return it == height_.end() ? 1 : it->second;
  }
  // `e` with its operands set, or nullptr when it makes the tree too tall.
  ExprPtr checked(std::shared_ptr<Expr> e) {
    int h = 1;
    for (const auto& a : e->args) h = std::max(h, height(a) + 1);
    if (h > kMaxDepth) return fail(static_cast<std::size_t>(e->offset), "expression nested too deeply (more than " + std::to_string(kMaxDepth) + " levels)");
    height_[e.get()] = h;
    return e;
  }

  ExprPtr fail(std::size_t at, std::string msg) {
    if (!failed_) {
      failed_ = true;
      err_.offset = static_cast<int>(at);
      err_.message = std::move(msg);
    }
    return nullptr;
  }
  void skip_ws() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool eat(char c) {
    skip_ws();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }

  ExprPtr binary(Expr::Kind k, ExprPtr a, ExprPtr b, int off) {
    auto e = node(k, off);
    e->args = {std::move(a), std::move(b)};
    return checked(std::move(e));
  }

  ExprPtr parse_sum() {
    ExprPtr lhs = parse_product();
    while (lhs) {
      skip_ws();
      int off = static_cast<int>(pos_);
      if (eat('+')) {
        ExprPtr r = parse_product();
        if (!r) return nullptr;
        lhs = binary(Expr::Kind::kAdd, lhs, r, off);
      } else if (eat('-')) {
        ExprPtr r = parse_product();
        if (!r) return nullptr;
        lhs = binary(Expr::Kind::kSub, lhs, r, off);
      } else {
        break;
      }
    }
    return lhs;
  }

  ExprPtr parse_product() {
    ExprPtr lhs = parse_unary();
    while (lhs) {
      skip_ws();
      int off = static_cast<int>(pos_);
      if (eat('*')) {
        ExprPtr r = parse_unary();
        if (!r) return nullptr;
        lhs = binary(Expr::Kind::kMul, lhs, r, off);
      } else if (eat('/')) {
        ExprPtr r = parse_unary();
        if (!r) return nullptr;
        lhs = binary(Expr::Kind::kDiv, lhs, r, off);
      } else {
        break;
      }
    }
    return lhs;
  }

  // Every recursion of the parser passes through here.
  ExprPtr parse_unary() {
    if (depth_ >= kMaxDepth) return fail(pos_, "expression nested too deeply (more than " + std::to_string(kMaxDepth) + " levels)");
    ++depth_;
    ExprPtr e = parse_unary_nested();
    --depth_;
    return e;
  }

  ExprPtr parse_unary_nested() {
    skip_ws();
    int off = static_cast<int>(pos_);
    if (eat('-')) {
      ExprPtr a = parse_unary();
      if (!a) return nullptr;
      auto e = node(Expr::Kind::kNeg, off);
      e->args = {a};
      return checked(std::move(e));
    }
    if (eat('+')) return parse_unary();
    return parse_power();
  }

  ExprPtr parse_power() {
    ExprPtr base = parse_primary();
    if (!base) return nullptr;
    skip_ws();
    int off = static_cast<int>(pos_);
    if (eat('^')) {
      ExprPtr ex = parse_unary();  // right associative
      if (!ex) return nullptr;
      return binary(Expr::Kind::kPow, base, ex, off);
    }
    return base;
  }

  ExprPtr parse_number() {
    std::size_t start = pos_;
    std::int64_t num = 0, den = 1;
    bool exact = true;
    bool digits = false;
    auto mul10 = [&](std::int64_t& v, int d) {
      if (v > (std::numeric_limits<std::int64_t>::max() - d) / 10) {
        exact = false;
        return;
      }
      v = v * 10 + d;
    };
    while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) {
      mul10(num, text_[pos_] - '0');
      ++pos_;
      digits = true;
    }
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) {
        mul10(num, text_[pos_] - '0');
        if (exact) mul10(den, 0);
        ++pos_;
        digits = true;
      }
    }
    if (!digits) return fail(start, "malformed number");
    int exp10 = 0;
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      std::size_t save = pos_;
      ++pos_;
      int sign = 1;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) {
        sign = text_[pos_] == '-' ? -1 : 1;
        ++pos_;
      }
      if (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) {
        int v = 0;
        while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) {
          v = std::min(v * 10 + (text_[pos_] - '0'), 400);
          ++pos_;
        }
        exp10 = sign * v;
      } else {
        pos_ = save;  // an 'e' that is not an exponent: let the unit parser complain
      }
    }
    // strtod, not stod: a literal beyond double's range is a diagnostic, not an exception
    // (found by fuzz/fuzz_expr). Underflow keeps strtod's tiny or zero value.
    const std::string literal(text_.substr(start, pos_ - start));
    errno = 0;
    const double value = std::strtod(literal.c_str(), nullptr);
    if (errno == ERANGE && std::isinf(value)) return fail(start, "number too large (beyond the range of a double)");
    for (int i = 0; exact && i < std::abs(exp10); ++i) {
      std::int64_t& t = exp10 > 0 ? num : den;
      if (t > std::numeric_limits<std::int64_t>::max() / 10) exact = false; else t *= 10;
    }
    auto e = node(Expr::Kind::kNumber, static_cast<int>(start));
    e->value = value;
    e->exact = exact;
    if (exact) {
      std::int64_t g = std::gcd(num, den);
      e->num = num / g;
      e->den = den / g;
    }
    // A unit directly after the number.
    std::size_t ustart = pos_;
    while (pos_ < text_.size() && std::isalpha(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    if (pos_ == ustart) return e;
    std::string_view u = text_.substr(ustart, pos_ - ustart);
    for (const Unit& unit : kUnits) {
      if (u == unit.name) {
        if (unit.num == 1 && unit.den == 1 && !unit.times_pi) return e;
        auto scale = node(Expr::Kind::kNumber, static_cast<int>(ustart));
        scale->num = unit.num;
        scale->den = unit.den;
        scale->value = static_cast<double>(unit.num) / static_cast<double>(unit.den);
        ExprPtr factor = scale;
        if (unit.times_pi) factor = binary(Expr::Kind::kMul, factor, node(Expr::Kind::kPi, static_cast<int>(ustart)), static_cast<int>(ustart));
        return binary(Expr::Kind::kMul, e, factor, static_cast<int>(ustart));
      }
    }
    return fail(ustart, "unknown unit '" + std::string(u) + "' (expected one of deg, rad, mm, cm, m, kg, g)");
  }

  ExprPtr parse_primary() {
    skip_ws();
    if (pos_ >= text_.size()) return fail(pos_, "unexpected end of expression (expected a number, parameter or '(')");
    char c = text_[pos_];
    int off = static_cast<int>(pos_);
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return parse_number();
    if (c == '(') {
      ++pos_;
      ExprPtr e = parse_sum();
      if (!e) return nullptr;
      if (!eat(')')) return fail(pos_, "missing ')'");
      return e;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t start = pos_;
      while (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) ++pos_;
      std::string id(text_.substr(start, pos_ - start));
      skip_ws();
      if (pos_ < text_.size() && text_[pos_] == '(') {
        bool known = false;
        for (const char* f : kFunctions) known = known || id == f;
        if (!known) return fail(start, "unknown function '" + id + "' (expected sqrt, sin, cos or tan)");
        ++pos_;
        ExprPtr a = parse_sum();
        if (!a) return nullptr;
        if (!eat(')')) return fail(pos_, "missing ')' after function argument");
        auto e = node(Expr::Kind::kCall, off);
        e->name = id;
        e->args = {a};
        return checked(std::move(e));
      }
      if (id == "pi") return node(Expr::Kind::kPi, off);
      auto e = node(Expr::Kind::kParam, off);
      e->name = id;
      return e;
    }
    return fail(pos_, std::string("unexpected '") + c + "' (expected a number, parameter or '(')");
  }
};

}  // namespace

ExprPtr parse_expr(std::string_view text, ParseError& error) { return Parser(text, error).parse(); }

ExprPtr make_number(double v) {
  auto e = std::make_shared<Expr>();
  e->kind = Expr::Kind::kNumber;
  e->value = v;
  double r = std::round(v);
  e->exact = (r == v && std::abs(v) < 1e15);
  e->num = e->exact ? static_cast<std::int64_t>(r) : 0;
  e->den = 1;
  return e;
}

ExprPtr make_rational(std::int64_t num, std::int64_t den) {
  auto e = std::make_shared<Expr>();
  e->kind = Expr::Kind::kNumber;
  e->num = num;
  e->den = den;
  e->value = static_cast<double>(num) / static_cast<double>(den);
  return e;
}

double eval_expr(const Expr& e, const std::function<double(const std::string&)>& lookup) {
  using K = Expr::Kind;
  auto arg = [&](int i) { return eval_expr(*e.args[static_cast<std::size_t>(i)], lookup); };
  switch (e.kind) {
    case K::kNumber: return e.exact ? static_cast<double>(e.num) / static_cast<double>(e.den) : e.value;
    case K::kPi: return std::numbers::pi;
    case K::kParam: return lookup(e.name);
    case K::kNeg: return -arg(0);
    case K::kAdd: return arg(0) + arg(1);
    case K::kSub: return arg(0) - arg(1);
    case K::kMul: return arg(0) * arg(1);
    case K::kDiv: return arg(0) / arg(1);
    case K::kPow: return std::pow(arg(0), arg(1));
    case K::kCall:
      if (e.name == "sqrt") return std::sqrt(arg(0));
      if (e.name == "sin") return std::sin(arg(0));
      if (e.name == "cos") return std::cos(arg(0));
      if (e.name == "tan") return std::tan(arg(0));
      break;
  }
  throw std::logic_error("eval_expr: bad expression");
}

void collect_params(const Expr& e, std::vector<std::string>& out) {
  if (e.kind == Expr::Kind::kParam) {
    for (const auto& n : out)
      if (n == e.name) return;
    out.push_back(e.name);
  }
  for (const auto& a : e.args) collect_params(*a, out);
}

namespace {
int precedence(const Expr& e) {
  using K = Expr::Kind;
  switch (e.kind) {
    case K::kAdd: case K::kSub: return 1;
    case K::kMul: case K::kDiv: return 2;
    case K::kNeg: return 3;
    case K::kPow: return 4;
    default: return 5;
  }
}
std::string render(const Expr& e);

// num/den as the decimal the user most likely wrote (13/50 -> 0.26), else as a fraction.
std::string exact_text(std::int64_t num, std::int64_t den) {
  if (den == 1) return std::to_string(num);
  std::int64_t scale = 1;
  int digits = 0;
  while (digits < 18 && scale % den != 0) {
    scale *= 10;
    ++digits;
  }
  if (scale % den != 0 || std::abs(num) > std::numeric_limits<std::int64_t>::max() / (scale / den))
    return std::to_string(num) + "/" + std::to_string(den);
  std::int64_t v = num * (scale / den);
  std::string sign = v < 0 ? "-" : "";
  std::string d = std::to_string(v < 0 ? -v : v);
  if (static_cast<int>(d.size()) <= digits) d = std::string(static_cast<std::size_t>(digits) - d.size() + 1, '0') + d;
  return sign + d.substr(0, d.size() - static_cast<std::size_t>(digits)) + "." + d.substr(d.size() - static_cast<std::size_t>(digits));
}

std::string wrap(const Expr& child, int min_prec) {
  std::string s = render(child);
  return precedence(child) < min_prec ? "(" + s + ")" : s;
}
std::string render(const Expr& e) {
  using K = Expr::Kind;
  switch (e.kind) {
    case K::kNumber:
      if (e.exact) return exact_text(e.num, e.den);
      { char buf[32]; std::snprintf(buf, sizeof buf, "%.17g", e.value); return buf; }
    case K::kPi: return "pi";
    case K::kParam: return e.name;
    case K::kNeg: return "-" + wrap(*e.args[0], 3);
    case K::kAdd: return wrap(*e.args[0], 1) + " + " + wrap(*e.args[1], 2);
    case K::kSub: return wrap(*e.args[0], 1) + " - " + wrap(*e.args[1], 2);
    case K::kMul: return wrap(*e.args[0], 2) + "*" + wrap(*e.args[1], 3);
    case K::kDiv: return wrap(*e.args[0], 2) + "/" + wrap(*e.args[1], 3);
    case K::kPow: return wrap(*e.args[0], 5) + "^" + wrap(*e.args[1], 4);
    case K::kCall: return e.name + "(" + render(*e.args[0]) + ")";
  }
  return "?";
}
}  // namespace

std::string to_string(const Expr& e) { return render(e); }

}  // namespace gendyn::model
