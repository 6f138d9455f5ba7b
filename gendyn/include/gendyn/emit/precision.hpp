#pragma once
// The scalar type of the generated kernels (gendyn --precision double|float) and the few places
// where it shows in their text: the type's name, its bits' integer type, and literals (17
// significant digits either way, with the suffix f for float so that float code stays float).
// The fixed texts (sin_cos, the batch support) are written once with @NAME@ placeholders that
// fill() replaces with this precision's words.

#include <string>
#include <utility>
#include <vector>

namespace gendyn::emit {

struct Precision {
  bool single = false;  // float kernels (--precision float)

  const char* real() const { return single ? "float" : "double"; }
  // A constant as C++ source: 17 significant digits, ".0" where it would read as an integer.
  std::string literal(double v) const;
  // `text` with each placeholder of `words` replaced: {"@real@", "float"}, ... . The words every
  // text shares (@real@, @bits@, @zero@, @one@, @half@, @limit@: sin_cos()'s range) need not be listed.
  std::string fill(std::string text, const std::vector<std::pair<std::string, std::string>>& words = {}) const;
};

}  // namespace gendyn::emit
