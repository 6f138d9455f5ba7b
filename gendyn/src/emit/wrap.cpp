#include "gendyn/emit/wrap.hpp"

#include <algorithm>
#include <cctype>
#include <vector>

namespace gendyn::emit {
namespace {

bool operand_end(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ')' || c == ']' || c == '.';
}
bool operand_start(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '(' || c == '.' || c == '-';
}

std::size_t leading_spaces(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size() && s[i] == ' ') ++i;
  return i;
}

std::string rtrim(std::string s) {
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// Where a line's comment starts ("//" outside string literals), or npos.
std::size_t comment_start(const std::string& s) {
  bool str = false;
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    if (str) {
      if (s[i] == '\\') ++i;
      else if (s[i] == '"') str = false;
    } else if (s[i] == '"') {
      str = true;
    } else if (s[i] == '/' && s[i + 1] == '/') {
      return i;
    }
  }
  return std::string::npos;
}

// The words of `text` filled into lines of at most `width` characters (a longer word stays whole).
std::vector<std::string> fill(const std::string& text, std::size_t width) {
  std::vector<std::string> lines;
  std::string cur;
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t j = text.find(' ', i);
    if (j == std::string::npos) j = text.size();
    const std::string word = text.substr(i, j - i);
    i = j + 1;
    if (word.empty()) continue;
    if (!cur.empty() && cur.size() + 1 + word.size() > width) {
      lines.push_back(cur);
      cur.clear();
    }
    cur += (cur.empty() ? "" : " ") + word;
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

// A comment ("// ...", without the indent) as lines starting at column `col`: the text keeps its
// own indent after "//"; a list item's continuation (two spaces or more after "//") two more.
std::vector<std::string> wrap_comment(const std::string& comment, std::size_t col, std::size_t limit) {
  const std::string body = comment.substr(2);
  const std::size_t lead = leading_spaces(body);
  const std::string first = "//" + std::string(lead, ' ');
  const std::string next = "//" + std::string(lead + (lead >= 2 ? 2 : 0), ' ');
  const std::size_t width = limit > col + next.size() + 20 ? limit - col - next.size() : 20;
  std::vector<std::string> words = fill(body.substr(lead), width);
  if (words.empty()) return {comment};
  // The first line may hold a little less when its own indent is longer (never, as made here).
  std::vector<std::string> out;
  for (std::size_t k = 0; k < words.size(); ++k) out.push_back((k == 0 ? first : next) + words[k]);
  return out;
}

struct Candidate {
  std::size_t end;   // the line ends before this position (trailing spaces dropped)
  std::size_t next;  // the next line starts here
  int rank;          // lower breaks better: twice the bracket depth, +1 inside a product or after '='
  bool in_string;    // a split string literal: the line gets a closing quote, the next an opening one
  long align;        // column to continue at: after the innermost open bracket, or the literal's quote; -1: none
};

// Brackets and string literals up to a position of one statement; each open bracket with the
// output column it was written at.
struct Scanner {
  explicit Scanner(const std::string& text) : s(text) {}
  const std::string& s;
  std::size_t pos = 0;
  std::vector<std::size_t> open;  // output columns of the open brackets, innermost last
  bool str = false, escape = false;
  std::size_t quote_col = 0;  // output column of the open literal's quote

  void step(std::size_t col) {
    const char c = s[pos++];
    if (str) {
      if (escape) escape = false;
      else if (c == '\\') escape = true;
      else if (c == '"') str = false;
    } else if (c == '"') {
      str = true;
      quote_col = col;
    } else if (c == '(' || c == '[' || c == '{') {
      open.push_back(col);
    } else if ((c == ')' || c == ']' || c == '}') && !open.empty()) {
      open.pop_back();
    }
  }
};

// A break before s[i] (or after it), given the scanner's state before s[i].
bool candidate_at(const std::string& s, std::size_t i, const Scanner& sc, Candidate& out) {
  const std::size_t n = s.size();
  const char c = s[i];
  const long align = sc.open.empty() ? -1 : static_cast<long>(sc.open.back()) + 1;
  if (sc.str) {
    if (c == ' ' && !sc.escape && i + 2 < n && s[i + 1] != '"') {
      out = {i + 1, i + 1, 0, true, static_cast<long>(sc.quote_col)};
      return true;
    }
    return false;
  }
  const int d = 2 * static_cast<int>(sc.open.size());
  if (c == ' ' && i > 0 && i + 2 < n && s[i + 2] == ' ' && operand_end(s[i - 1]) &&
      (s[i + 1] == '+' || s[i + 1] == '-' || s[i + 1] == '?' || s[i + 1] == ':') && i + 3 < n && operand_start(s[i + 3])) {
    out = {i, i + 1, d, false, align};  // before a binary operator
    return true;
  }
  if (c == ' ' && i > 0 && i + 2 < n && s[i + 1] == '=' && s[i + 2] == ' ') {
    out = {i + 2, i + 3, d + 1, false, align};  // after an assignment's '='
    return true;
  }
  if (c == ',' && i + 1 < n && s[i + 1] == ' ') {
    out = {i + 1, i + 2, d, false, align};
    return true;
  }
  if ((c == '*' || c == '/') && i > 0 && i + 1 < n && operand_end(s[i - 1]) && s[i + 1] != ' ' && s[i + 1] != '/' &&
      s[i + 1] != '*') {
    out = {i + 1, i + 1, d + 1, false, align};  // inside a product, after the operator
    return true;
  }
  return false;
}

// `code` (one statement, with its indent) as lines of at most `limit` characters, where it can be.
// One pass: each line looks ahead only as far as it can reach (long statements of --tree output
// are megabytes).
std::vector<std::string> wrap_code(const std::string& code, std::size_t limit) {
  const std::size_t n = code.size(), indent = leading_spaces(code);
  std::vector<std::string> out;
  Scanner real(code);
  std::size_t p = 0, col = 0;  // the line being built starts at code[p], written at column col
  std::string prefix;          // its indent (and an opening quote)
  std::vector<Candidate> window;
  while (col + (n - p) > limit) {
    const std::size_t room = limit - std::min(limit, col);  // code characters that fit on this line
    window.clear();
    Scanner look = real;
    for (std::size_t i = p; i < n && i <= p + room; ++i) {
      Candidate c;
      if (candidate_at(code, i, look, c) && c.end > p + 1 && c.end - p <= room) window.push_back(c);
      look.step(col + (i - p));
    }
    const Candidate* best = nullptr;
    const Candidate* best_str = nullptr;
    for (const Candidate& c : window) {
      if (c.in_string) {
        if (c.end - p + 1 <= room) best_str = &c;  // the rightmost one that fits with its quote
        continue;
      }
      const bool right_half = 2 * (c.end - p) >= room;
      const bool best_right = best && 2 * (best->end - p) >= room;
      if (!best || (right_half && (!best_right || c.rank <= best->rank)) || (!right_half && !best_right)) best = &c;
    }
    const Candidate* c = best ? best : best_str;
    if (!c) break;  // nothing to break at: the line stays long
    const std::string piece = code.substr(p, c->end - p);  // a split literal keeps its space
    out.push_back(prefix + (c->in_string ? piece + "\"" : rtrim(piece)));
    std::size_t q = c->next;
    if (!c->in_string)
      while (q < n && code[q] == ' ') ++q;
    // The continuation's column: after the bracket whose list it continues (or under the split
    // literal's opening quote) when that is not far right, else four more than the statement.
    std::size_t cont = indent + 4;
    if (c->in_string) cont = static_cast<std::size_t>(c->align);
    else if (c->align >= 0 && static_cast<std::size_t>(c->align) <= limit / 2) cont = std::max(cont, static_cast<std::size_t>(c->align));
    for (std::size_t i = p; i < q; ++i) real.step(col + (i - p));
    prefix = std::string(cont, ' ') + (c->in_string ? "\"" : "");
    col = prefix.size();
    p = q;
  }
  out.push_back(prefix + code.substr(p));
  return out;
}

void wrap_line(const std::string& line, std::size_t limit, std::string& out) {
  const std::size_t indent = leading_spaces(line);
  if (line.size() <= limit || (indent < line.size() && line[indent] == '#')) {
    out += line;
    return;
  }
  const std::size_t cs = comment_start(line);
  const std::string code = cs == std::string::npos ? line : rtrim(line.substr(0, cs));
  const std::string comment = cs == std::string::npos ? "" : line.substr(cs);
  std::vector<std::string> lines;
  if (code.size() <= indent) {  // a comment line
    for (const std::string& l : wrap_comment(comment, indent, limit)) lines.push_back(std::string(indent, ' ') + l);
  } else {
    lines = wrap_code(code, limit);
    // A short comment stays beside its code: the code is wrapped narrower to leave it room.
    if (!comment.empty() && comment.size() <= 40 && lines.back().size() + 2 + comment.size() > limit) {
      std::vector<std::string> narrow = wrap_code(code, limit - 2 - comment.size());
      bool fits = true;
      for (const std::string& l : narrow) fits = fits && l.size() + 2 + comment.size() <= limit;
      if (fits) lines = std::move(narrow);
    }
    if (!comment.empty()) {
      const std::size_t col = lines.back().size() + 2;
      if (col + comment.size() <= limit) {
        lines.back() += "  " + comment;
      } else if (col + 40 <= limit) {  // wrapped beside the code, aligned under itself
        std::vector<std::string> c = wrap_comment(comment, col, limit);
        lines.back() += "  " + c[0];
        for (std::size_t k = 1; k < c.size(); ++k) lines.push_back(std::string(col, ' ') + c[k]);
      } else {  // no room beside the code: above it
        std::vector<std::string> c = wrap_comment(comment, indent, limit);
        for (std::string& l : c) l = std::string(indent, ' ') + l;
        lines.insert(lines.begin(), c.begin(), c.end());
      }
    }
  }
  for (std::size_t k = 0; k < lines.size(); ++k) out += (k ? "\n" : "") + lines[k];
}

}  // namespace

std::string wrap_lines(const std::string& text, std::size_t limit) {
  std::string out;
  out.reserve(text.size() + text.size() / 16);
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t j = text.find('\n', i);
    const bool nl = j != std::string::npos;
    if (!nl) j = text.size();
    wrap_line(text.substr(i, j - i), limit, out);
    if (nl) out += '\n';
    i = j + 1;
  }
  return out;
}

}  // namespace gendyn::emit
