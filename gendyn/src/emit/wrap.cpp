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
};

// `code` (one statement, with its indent) as lines of at most `limit` characters, where it can be.
std::vector<std::string> wrap_code(const std::string& code, std::size_t limit) {
  const std::size_t n = code.size(), indent = leading_spaces(code);
  std::vector<int> depth(n + 1, 0);
  std::vector<long> open(n + 1, -1), str_start(n + 1, -1);  // innermost open bracket; literal's quote
  std::vector<Candidate> cands;
  {
    std::vector<std::size_t> stack;
    bool str = false;
    std::size_t quote = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const char c = code[i];
      depth[i] = static_cast<int>(stack.size());
      open[i] = stack.empty() ? -1 : static_cast<long>(stack.back());
      if (str) {
        str_start[i] = static_cast<long>(quote);
        if (c == '\\') {
          ++i;
          if (i < n) {
            depth[i] = depth[i - 1];
            open[i] = open[i - 1];
            str_start[i] = str_start[i - 1];
          }
        } else if (c == '"') {
          str = false;
        } else if (c == ' ' && i + 2 < n && code[i + 1] != '"') {
          cands.push_back({i + 1, i + 1, 0, true});
        }
        continue;
      }
      const int d = 2 * depth[i];
      if (c == '"') {
        str = true;
        quote = i;
      } else if (c == '(' || c == '[' || c == '{') {
        stack.push_back(i);
      } else if ((c == ')' || c == ']' || c == '}') && !stack.empty()) {
        stack.pop_back();
      } else if (c == ' ' && i > 0 && i + 2 < n && code[i + 2] == ' ' && operand_end(code[i - 1]) &&
                 (code[i + 1] == '+' || code[i + 1] == '-' || code[i + 1] == '?' || code[i + 1] == ':') &&
                 operand_start(code[i + 3 < n ? i + 3 : i + 2])) {
        cands.push_back({i, i + 1, d, false});  // before a binary operator
      } else if (c == ' ' && i > 0 && i + 2 < n && code[i + 1] == '=' && code[i + 2] == ' ') {
        cands.push_back({i + 2, i + 3, d + 1, false});  // after an assignment's '='
      } else if (c == ',' && i + 1 < n && code[i + 1] == ' ') {
        cands.push_back({i + 1, i + 2, d, false});
      } else if ((c == '*' || c == '/') && i > 0 && i + 1 < n && operand_end(code[i - 1]) && code[i + 1] != ' ' &&
                 code[i + 1] != '/' && code[i + 1] != '*') {
        cands.push_back({i + 1, i + 1, d + 1, false});  // inside a product, after the operator
      }
    }
    depth[n] = static_cast<int>(stack.size());
  }
  struct Line {
    std::size_t p;     // first code position on the line
    std::size_t col;   // its output column
    std::string text;  // the line as written (with its indent)
  };
  std::vector<Line> lines;
  std::size_t p = 0, col = 0;
  std::string prefix;  // indent (and an opening quote) of the line being built
  auto column_of = [&](std::size_t pos) {
    for (std::size_t k = lines.size(); k-- > 0;)
      if (lines[k].p <= pos) return lines[k].col + (pos - lines[k].p);
    return col + (pos - p);
  };
  std::size_t next_cand = 0;
  while (col + (n - p) > limit) {
    const std::size_t room = limit - std::min(limit, col);  // code characters that fit on this line
    while (next_cand < cands.size() && cands[next_cand].end <= p) ++next_cand;
    const Candidate* best = nullptr;
    const Candidate* best_str = nullptr;
    for (std::size_t k = next_cand; k < cands.size() && cands[k].end - p <= room; ++k) {
      const Candidate& c = cands[k];
      if (c.end <= p + 1) continue;
      if (c.in_string) {
        if (c.end - p + 1 <= room) best_str = &c;  // the rightmost one that fits with its quote
        continue;
      }
      const bool right_half = 2 * (c.end - p) >= room;
      if (!best) {
        best = &c;
        continue;
      }
      const bool best_right = 2 * (best->end - p) >= room;
      if (right_half && (!best_right || c.rank <= best->rank)) best = &c;
      else if (!right_half && !best_right) best = &c;  // nothing in the right half yet: the rightmost
    }
    const Candidate* c = best ? best : best_str;
    if (!c) break;  // nothing to break at: the line stays long
    std::string piece = code.substr(p, c->end - p);  // a split literal keeps its space
    std::string text = prefix + (c->in_string ? piece + "\"" : rtrim(piece));
    lines.push_back({p, col, text});
    std::size_t q = c->next;
    if (!c->in_string)
      while (q < n && code[q] == ' ') ++q;
    // The continuation's column: after the bracket whose list it continues (or under the split
    // literal's opening quote) when that is not far right, else four more than the statement.
    std::size_t cont = indent + 4;
    if (c->in_string) {
      cont = column_of(static_cast<std::size_t>(str_start[q > 0 ? q - 1 : 0]));
    } else if (open[q] >= 0) {
      const std::size_t after = column_of(static_cast<std::size_t>(open[q])) + 1;
      if (after <= limit / 2) cont = std::max(cont, after);
    }
    prefix = std::string(cont, ' ') + (c->in_string ? "\"" : "");
    col = prefix.size();
    p = q;
  }
  lines.push_back({p, col, prefix + code.substr(p)});
  std::vector<std::string> out;
  for (Line& l : lines) out.push_back(std::move(l.text));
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
