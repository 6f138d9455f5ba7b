#pragma once
// Line wrapping for generated C++: every line of a generated file fits in kMaxLine characters.
// A long statement is broken at an operator or after a comma, preferring breaks outside
// parentheses; continuation lines are indented four spaces more than the statement, or aligned
// after the bracket whose list they continue. A long string literal is split into adjacent
// literals, a long comment is wrapped at spaces (beside code: aligned under itself, or moved
// above the code when there is no room beside it). Only where the line breaks changes: the
// tokens, and so the evaluation order, stay exactly as they were. Preprocessor lines are never
// broken.

#include <cstddef>
#include <string>

namespace gendyn::emit {

inline constexpr std::size_t kMaxLine = 120;

// `text` (any number of lines) with every line longer than `limit` wrapped.
std::string wrap_lines(const std::string& text, std::size_t limit = kMaxLine);

}  // namespace gendyn::emit
