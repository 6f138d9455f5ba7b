#include "gendyn/emit/precision.hpp"

#include <fmt/format.h>

namespace gendyn::emit {

std::string Precision::literal(double v) const {
  std::string s = fmt::format("{:.17g}", v);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return single ? s + "f" : s;
}

std::string Precision::fill(std::string text, const std::vector<std::pair<std::string, std::string>>& words) const {
  std::vector<std::pair<std::string, std::string>> all = words;
  all.insert(all.end(), {{"@real@", real()},
                         {"@bits@", single ? "std::uint32_t" : "std::uint64_t"},
                         {"@zero@", single ? "0.0f" : "0.0"},
                         {"@one@", single ? "1.0f" : "1.0"},
                         {"@half@", single ? "0.5f" : "0.5"},
                         // sin_cos()'s polynomials serve |x| below this; the standard library beyond.
                         {"@limit@", single ? "512.0f" : "1e5"}});
  for (const auto& [from, to] : all)
    for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size()) text.replace(at, from.size(), to);
  return text;
}

}  // namespace gendyn::emit
