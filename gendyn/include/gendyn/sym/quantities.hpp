#pragma once
// Model quantities as GiNaC expressions, and the symbol table of one derivation. Every non-zero
// model number that does not depend on a symbolic parameter becomes a symbol carrying its value
// and the text the user wrote ("L2/2", "a2"), so generated constants can name their origin;
// zeros, ±1 and right-angle trig stay exact so that zero offsets, zero inertia products and
// 0/±90° twists vanish during the derivation itself. The table is the state every other step of
// the derivation shares: constants are numbered k_0, k_1, … in the order they are first asked
// for, so the steps must ask in a fixed order (derive() fixes it).

#include <ginac/ginac.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gendyn/model/robot_model.hpp"
#include "gendyn/sym/derive.hpp"

namespace gendyn::sym {

class SymbolTable {
 public:
  explicit SymbolTable(const model::RobotModel& m) : m_(m) {}

  const model::RobotModel& model() const { return m_; }
  // Every symbol handed out so far, in order, and the runtime parameters (name, default).
  const std::vector<std::pair<GiNaC::symbol, SymbolInfo>>& symbols() const { return symbols_; }
  const std::vector<std::pair<std::string, double>>& params() const { return params_; }
  std::vector<std::pair<GiNaC::symbol, SymbolInfo>> take_symbols() { return std::move(symbols_); }
  std::vector<std::pair<std::string, double>> take_params() { return std::move(params_); }

  // A kernel input (joint input or symbolic parameter), read through `access` in generated code.
  GiNaC::symbol input_symbol(ir::InputKind kind, int index, const std::string& name, const std::string& access, int mirror = -1);
  // The symbolic parameter `name` (one symbol however often it is asked for).
  GiNaC::symbol param_symbol(const std::string& name);
  // A runtime parameter with a default value (for --symbolic=inertial), listed in params().
  GiNaC::ex runtime_param(const std::string& name, double value);
  // A named constant (one symbol per label).
  GiNaC::symbol constant_symbol(const std::string& label, double value);

  // Converts an expression that depends on symbolic parameters.
  GiNaC::ex convert(const model::Expr& e);
  // A model quantity. A literal number other than 0 and ±1 becomes a constant named after the
  // field it fills ("a2 = -0.2436"), so generated code can say where each number came from; a
  // parameter or expression keeps the text the user wrote ("L2/2").
  GiNaC::ex field(const model::Quantity& q, const std::string& what = "");
  // Like field(), but a non-zero constant is always a labelled symbol: the field's name, or the
  // parameter expression the user wrote there.
  GiNaC::ex named_field(const model::Quantity& q, const std::string& what);
  // cos and sin of a constant or symbolic angle; right angles are exact.
  std::pair<GiNaC::ex, GiNaC::ex> cos_sin(const model::Quantity& angle);
  // The joint angle offset as GiNaC sees it: right-angle offsets stay exact multiples of pi.
  GiNaC::ex angle_offset(const model::Quantity& off);
  // A numeric rotation entry: exact when it is exactly 0 or ±1, else a labelled constant.
  GiNaC::ex rotation_entry(double v, const std::string& label);
  // A frame offset's translation entry: 0 exactly, else a labelled constant.
  GiNaC::ex offset_entry(double v, const std::string& label);

  // A multiple of π/2 to within the model's snap tolerance: its cos and sin are exactly 0 and ±1.
  bool right_angle(double v) const;
  // cos and sin of a constant angle as doubles, right angles exactly.
  std::pair<double, double> cos_sin_value(double v) const;

 private:
  bool depends_on_symbolic(const std::string& name) const;
  GiNaC::ex constant_of(double value, const std::string& label, const model::Expr& e);

  const model::RobotModel& m_;
  std::vector<std::pair<GiNaC::symbol, SymbolInfo>> symbols_;
  std::vector<std::pair<std::string, double>> params_;
  std::map<std::string, GiNaC::symbol> constants_;  // by label
  std::map<std::string, GiNaC::symbol> param_symbols_;
  std::map<std::string, std::vector<std::string>> roles_;  // by label: the fields it fills (named_field)
};

}  // namespace gendyn::sym
