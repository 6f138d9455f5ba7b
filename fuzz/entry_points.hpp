#pragma once
// The fuzzed entry points, shared by the libFuzzer targets (fuzz/*.cpp) and the g++ regression
// test (tests/test_fuzz_regressions.cpp), so both judge an input the same way: ModelError (or a
// parse error, for expressions) is a normal answer to bad input; anything thrown out of these
// functions, a crash or a sanitizer report is a finding.

#include <stdexcept>
#include <string>
#include <vector>

#include "gendyn/model/expr.hpp"
#include "gendyn/model/load.hpp"

namespace gendyn::fuzz {

// `dir` is where the model claims to live: a `urdf:` key is resolved relative to it, so the
// shipped ur3.urdf is reachable from the seeds.
inline void run_model_yaml(const std::string& text, const std::string& dir) {
  try {
    (void)model::load_model_from_string(text, dir + "/fuzz.yaml");
  } catch (const model::ModelError&) {
  }
}

inline void run_urdf(const std::string& text) {
  try {
    (void)model::load_urdf_from_string(text, "fuzz.urdf");
  } catch (const model::ModelError&) {
  }
}

// Parses; a parsed expression must also evaluate, and its rendering must parse again to an
// expression naming the same parameters (the loader's diagnostics and comments rely on it).
inline void run_expr(const std::string& text) {
  model::ParseError err;
  model::ExprPtr e = model::parse_expr(text, err);
  if (!e) {
    if (err.offset < 0 || static_cast<std::size_t>(err.offset) > text.size())
      throw std::logic_error("parse error offset outside the text");
    return;
  }
  (void)model::eval_expr(*e, [](const std::string&) { return 1.5; });
  std::vector<std::string> params;
  model::collect_params(*e, params);
  const std::string shown = model::to_string(*e);
  model::ParseError err2;
  model::ExprPtr again = model::parse_expr(shown, err2);
  if (!again) throw std::logic_error("to_string gave '" + shown + "', which does not parse: " + err2.message);
  std::vector<std::string> params2;
  model::collect_params(*again, params2);
  if (params2 != params) throw std::logic_error("to_string gave '" + shown + "', which names other parameters");
}

}  // namespace gendyn::fuzz
