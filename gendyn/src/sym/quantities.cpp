#include "gendyn/sym/quantities.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gendyn::sym {

using GiNaC::ex;
using model::Expr;
using model::Quantity;

namespace {

ex exact_number(const Expr& e) {
  if (e.exact) return GiNaC::numeric(static_cast<long>(e.num), static_cast<long>(e.den));
  return GiNaC::numeric(e.value);
}

// A number or a negated number as the user wrote it ("0.3", "-2").
bool is_literal(const Expr& e) {
  return e.kind == Expr::Kind::kNumber || (e.kind == Expr::Kind::kNeg && e.args[0]->kind == Expr::Kind::kNumber);
}

}  // namespace

GiNaC::symbol SymbolTable::input_symbol(ir::InputKind kind, int index, const std::string& name, const std::string& access, int mirror) {
  GiNaC::symbol s(name);
  SymbolInfo info;
  info.kind = SymbolInfo::Kind::kInput;
  info.input = ir::Input{kind, index, name, access, mirror};
  symbols_.push_back({s, info});
  return s;
}

GiNaC::symbol SymbolTable::param_symbol(const std::string& name) {
  auto it = param_symbols_.find(name);
  if (it != param_symbols_.end()) return it->second;
  GiNaC::symbol s = input_symbol(ir::InputKind::kParam, 0, name, "p." + name);
  param_symbols_.emplace(name, s);
  return s;
}

ex SymbolTable::runtime_param(const std::string& name, double value) {
  params_.push_back({name, value});
  return param_symbol(name);
}

GiNaC::symbol SymbolTable::constant_symbol(const std::string& label, double value) {
  auto it = constants_.find(label);
  if (it != constants_.end()) return it->second;
  GiNaC::symbol s("k_" + std::to_string(constants_.size()));
  SymbolInfo info;
  info.kind = SymbolInfo::Kind::kConstant;
  info.value = value;
  info.label = label;
  symbols_.push_back({s, info});
  constants_.emplace(label, s);
  return s;
}

ex SymbolTable::convert(const Expr& e) {
  using K = Expr::Kind;
  auto a = [&](int i) { return convert(*e.args[static_cast<std::size_t>(i)]); };
  switch (e.kind) {
    case K::kNumber: return exact_number(e);
    case K::kPi: return GiNaC::Pi;
    case K::kParam: {
      const model::Parameter* p = m_.find_parameter(e.name);
      if (!p) throw std::logic_error("derive: unknown parameter " + e.name);
      if (p->symbolic) return param_symbol(p->name);
      // A folded parameter that itself depends on symbolic ones is expanded in place.
      std::vector<std::string> refs;
      model::collect_params(*p->expr, refs);
      bool dep = false;
      for (const auto& r : refs) dep = dep || depends_on_symbolic(r);
      if (dep) return convert(*p->expr);
      return constant_of(p->value, p->name, *p->expr);
    }
    case K::kNeg: return -a(0);
    case K::kAdd: return a(0) + a(1);
    case K::kSub: return a(0) - a(1);
    case K::kMul: return a(0) * a(1);
    case K::kDiv: return a(0) / a(1);
    case K::kPow: return GiNaC::pow(a(0), a(1));
    case K::kCall:
      if (e.name == "sqrt") return GiNaC::sqrt(a(0));
      if (e.name == "sin") return GiNaC::sin(a(0));
      if (e.name == "cos") return GiNaC::cos(a(0));
      if (e.name == "tan") return GiNaC::tan(a(0));
      break;
  }
  throw std::logic_error("derive: bad expression");
}

bool SymbolTable::depends_on_symbolic(const std::string& name) const {
  const model::Parameter* p = m_.find_parameter(name);
  if (!p) return false;
  if (p->symbolic) return true;
  std::vector<std::string> refs;
  model::collect_params(*p->expr, refs);
  for (const auto& r : refs)
    if (depends_on_symbolic(r)) return true;
  return false;
}

// A known constant: exact when it is a literal number, else a labelled symbol.
ex SymbolTable::constant_of(double value, const std::string& label, const Expr& e) {
  if (value == 0.0) return 0;
  if (e.kind == Expr::Kind::kNumber && e.exact) return exact_number(e);
  if (e.kind == Expr::Kind::kNeg && e.args[0]->kind == Expr::Kind::kNumber && e.args[0]->exact) return -exact_number(*e.args[0]);
  return constant_symbol(label, value);
}

ex SymbolTable::field(const Quantity& q, const std::string& what) {
  if (q.depends_on_symbolic) return convert(*q.expr);
  const Expr& e = *q.expr;
  if (is_literal(e) && !what.empty() && q.value != 0.0 && q.value != 1.0 && q.value != -1.0)
    return constant_symbol(what, q.value);  // the value itself is printed beside the name
  return constant_of(q.value, model::to_string(e), e);
}

// A parameter or expression keeps its text as the label (one symbol however many fields it
// fills); the note then says which fields those are: "T1.viscous+ = T1.viscous- = f1".
ex SymbolTable::named_field(const Quantity& q, const std::string& what) {
  if (q.depends_on_symbolic) return convert(*q.expr);
  if (q.value == 0.0) return 0;
  const Expr& e = *q.expr;
  if (is_literal(e)) return constant_symbol(what, q.value);
  const std::string text = model::to_string(e);
  GiNaC::symbol s = constant_symbol(text, q.value);
  std::vector<std::string>& roles = roles_[text];
  if (std::find(roles.begin(), roles.end(), what) == roles.end()) roles.push_back(what);
  std::string note;
  for (const std::string& r : roles) note += r + " = ";
  for (auto& [sym, info] : symbols_)
    if (sym.is_equal(s)) info.note = note + text;
  return s;
}

std::pair<ex, ex> SymbolTable::cos_sin(const Quantity& angle) {
  if (angle.depends_on_symbolic) {
    ex a = convert(*angle.expr);
    return {GiNaC::cos(a), GiNaC::sin(a)};
  }
  const double v = angle.value;
  const auto [c, s] = cos_sin_value(v);
  if (right_angle(v)) return {ex(static_cast<int>(c)), ex(static_cast<int>(s))};
  std::string t = model::to_string(*angle.expr);
  return {constant_symbol("cos(" + t + ")", c), constant_symbol("sin(" + t + ")", s)};
}

// Right-angle offsets stay exact multiples of pi, so the trig pass can turn sin(q + pi/2) into
// cos(q).
ex SymbolTable::angle_offset(const Quantity& off) {
  if (off.depends_on_symbolic) return convert(*off.expr);
  double v = off.value;
  if (v == 0.0) return 0;
  if (right_angle(v)) return GiNaC::numeric(std::lround(v / (std::numbers::pi / 2)), 2) * GiNaC::Pi;
  return constant_symbol(model::to_string(*off.expr), v);
}

// Exact 0 and ±1 keep a rotation's zero structure.
ex SymbolTable::rotation_entry(double v, const std::string& label) {
  if (v == 0.0 || v == 1.0 || v == -1.0) return static_cast<int>(v);
  return constant_symbol(label, v);
}

ex SymbolTable::offset_entry(double v, const std::string& label) {
  if (v == 0.0) return 0;
  return constant_symbol(label, v);
}

// The snap tolerance is the model's (1e-9 rad by default).
bool SymbolTable::right_angle(double v) const { return model::nearest_right_angle(v).distance <= m_.snap_tolerance; }

std::pair<double, double> SymbolTable::cos_sin_value(double v) const {
  if (const model::RightAngle r = model::nearest_right_angle(v); r.distance <= m_.snap_tolerance) return {r.cos, r.sin};
  return {std::cos(v), std::sin(v)};
}

}  // namespace gendyn::sym
