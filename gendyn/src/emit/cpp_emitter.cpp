#include "gendyn/emit/cpp_emitter.hpp"
#include "gendyn/emit/batch.hpp"
#include "gendyn/emit/schedule.hpp"
#include "gendyn/emit/trig.hpp"
#include "gendyn/ir/lanes.hpp"
#include "gendyn/emit/wrap.hpp"
#include "gendyn/kernels/registry.hpp"
#include "gendyn/model/load.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace gendyn::emit {
namespace {

using ir::Node;
using ir::NodeId;
using ir::Op;

constexpr std::size_t kMaxInline = 140;

// A constant in a comment (or in double code).
std::string literal(double v) { return Precision{}.literal(v); }

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

enum Prec { kAddP = 1, kMulP = 2, kUnaryP = 3, kAtomP = 4 };

// An operand as C++ text. A text that starts with a unary minus on its first factor ("-k",
// "-x*y") has prec >= kMulP, and `rest` is the precedence of what follows the minus: a sum can
// then subtract it ("a - x*y") and a product move the sign to its front ("-a*x*y" for a*(-x)*y).
// Both are exact in IEEE arithmetic (x - y is x + (-y), and (-a)*b is -(a*b)), so the emitted
// code computes the same bits as the IR.
struct Text {
  std::string s;
  int prec = kAtomP;
  int rest = kAtomP;
};

bool leading_minus(const Text& t) { return !t.s.empty() && t.s[0] == '-' && t.prec >= kMulP; }
Text without_minus(const Text& t) { return {t.s.substr(1), t.rest, kAtomP}; }

// A constant's origin without its sign: "-(-0.3*I2zz + m2)" and "-0.3*I2zz + m2" are the same
// origin, negated; "-0.02*I3zz" and "0.02*I3zz" too, and "-KXZ*-KYZ" is "KXZ*KYZ". Two constants
// of one kernel with equal magnitudes and equal origins are one constant (the other written
// -k), whichever sign each came with.
struct Origin {
  std::string text;
  bool negated = false;
};

bool is_operand_end(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ')' || c == ']' || c == '.';
}
bool is_operand_start(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '(' || c == '.' || c == '-';
}

// Whether `s` has a binary + or - outside parentheses (not an exponent's sign, not the sign
// inside a field name such as "T1.viscous+").
bool has_binary_sum(const std::string& s) {
  int depth = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '(') ++depth;
    else if (c == ')') --depth;
    if (depth != 0 || (c != '+' && c != '-')) continue;
    std::size_t a = i, b = i + 1;
    while (a > 0 && s[a - 1] == ' ') --a;
    while (b < s.size() && s[b] == ' ') ++b;
    if (a == 0 || b == s.size() || !is_operand_end(s[a - 1]) || !is_operand_start(s[b])) continue;
    if ((s[a - 1] == 'e' || s[a - 1] == 'E') && a == i) {  // 1e-05: the sign of an exponent?
      std::size_t t = a - 1;
      while (t > 0 && (std::isalnum(static_cast<unsigned char>(s[t - 1])) || s[t - 1] == '.')) --t;
      if (std::isdigit(static_cast<unsigned char>(s[t]))) continue;
    }
    return true;
  }
  return false;
}

// Whether s is one parenthesised whole: "(a + b)", not "(a)*(b)".
bool wrapped(const std::string& s) {
  if (s.size() < 2 || s.front() != '(' || s.back() != ')') return false;
  int depth = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    depth += s[i] == '(' ? 1 : s[i] == ')' ? -1 : 0;
    if (depth == 0 && i + 1 < s.size()) return false;
  }
  return true;
}

Origin origin_of(std::string s) {
  Origin o;
  for (;;) {
    if (wrapped(s)) {
      s = s.substr(1, s.size() - 2);
    } else if (!s.empty() && s[0] == '-' && !has_binary_sum(s.substr(1))) {
      s = s.substr(1);
      o.negated = !o.negated;
    } else {
      break;
    }
  }
  if (!has_binary_sum(s)) {  // a product: the signs of its factors come out in front
    int depth = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      depth += s[i] == '(' ? 1 : s[i] == ')' ? -1 : 0;
      if (depth == 0 && s[i] == '-' && i > 0 && (s[i - 1] == '*' || s[i - 1] == '/')) {
        s.erase(i, 1);
        o.negated = !o.negated;
        --i;
      }
    }
  }
  o.text = s;
  return o;
}

struct BodyOptions {
  bool tree = false;
  bool std_trig = false;
  std::function<std::string(const ir::Output&)> describe;  // the comment beside an output, if any
  const std::map<int, std::string>* slot_notes = nullptr;   // what p.d[k] holds, by k
  // The batched block (NAME_batch.cpp): the same statements on vectors (Pack) of batch::kLanes states,
  // each array input loaded once from its structure-of-arrays row (`q_1 = load(q + 1 * stride)`),
  // each output stored to its row; terms of constants and parameters only stay scalars.
  bool batch = false;
  Precision precision;  // the scalars' type (--precision)
};

class BodyEmitter {
 public:
  BodyEmitter(const ir::Kernel& k, const BodyOptions& o)
      : k_(k), g_(k.graph), o_(o), tree_(o.tree), std_trig_(o.std_trig || o.tree), batch_(o.batch), real_(o.precision.real()) {}

  std::string run() {
    std::vector<NodeId> order = ir::topo_order(k_);
    std::vector<int> uses = ir::use_counts(k_);
    text_.assign(g_.size(), Text{});
    std::vector<char> force(g_.size(), 0);
    for (NodeId id : order) {
      const Node& n = g_.node(id);
      if (n.op == Op::kPow && !tree_) force[n.args[0]] = 1;  // x*x*... must not re-evaluate x
      if (n.op == Op::kLane) force[n.args[0]] = 1;             // t[1] of a named pair
    }
    pair_ = ir::paired_nodes(g_, order);
    // sin and cos node of each joint angle that has them (either may be missing: then the other id).
    std::map<std::int32_t, std::pair<NodeId, NodeId>> angle_trig;
    for (NodeId id : order) {
      const Node& n = g_.node(id);
      if ((n.op == Op::kSin || n.op == Op::kCos) && g_.node(n.args[0]).op == Op::kInput) {
        auto [it, fresh] = angle_trig.try_emplace(g_.node(n.args[0]).ival, id, id);
        (n.op == Op::kSin ? it->second.first : it->second.second) = id;
        (void)fresh;
      }
    }
    std::string consts, slots, trig, outs;
    // The temporaries, then the outputs stored as soon as they are known, as statements to be
    // ordered by schedule_for_pressure(): their text and the statements they read. Statement k < temp
    // defines temporary t<k> (k its creation index until the order renames it).
    std::vector<std::string> stmts;
    std::vector<std::vector<std::size_t>> stmt_refs;
    std::vector<std::vector<std::size_t>> refs(g_.size());  // the statements a node's text reads
    std::set<std::string> const_names;
    // One declaration per constant of this kernel: magnitude and origin (without its sign).
    struct Declared {
      std::string name;
      double value;
    };
    std::map<std::pair<std::uint64_t, std::string>, Declared> declared;
    std::set<int> slots_read;  // p.d[k] this kernel reads
    std::vector<std::int32_t> angles;  // inputs whose sine or cosine the kernel uses, in order of use
    int temp = 0;
    std::vector<std::pair<std::pair<int, int>, std::string>> loads;  // by array (q, qd, ...) and row
    varying_.assign(g_.size(), 0);
    ready_.assign(g_.size(), 0);
    for (NodeId id : order) {
      const Node& n = g_.node(id);
      if (batch_) {
        if (n.op == Op::kInput) varying_[id] = g_.inputs()[static_cast<std::size_t>(n.ival)].kind != ir::InputKind::kParam;
        for (NodeId a : n.args) varying_[id] |= varying_[a];
      }
      if (n.op == Op::kConst) {
        const std::string& label = g_.label(id);
        if (label.empty()) {
          const std::string lit = o_.precision.literal(std::fabs(n.value));
          text_[id] = n.value < 0 ? Text{"-" + lit, kUnaryP, kAtomP} : Text{lit, kAtomP};
          continue;
        }
        const Origin note = origin_of(g_.note(id));
        const std::pair<std::uint64_t, std::string> key{std::bit_cast<std::uint64_t>(std::fabs(n.value)), note.text};
        auto it = declared.find(key);
        if (it == declared.end()) {
          // Declared as the origin says, without a sign of its own: "l2", not "-l2".
          const double value = note.negated ? -n.value : n.value;
          const std::string core = origin_of(label).text;
          const bool named = is_identifier(core) && core != "folded";
          std::string name = named ? "k_" + core : "k" + std::to_string(const_names.size());
          while (const_names.count(name)) name += "_";
          const_names.insert(name);
          consts += fmt::format("  constexpr {} {} = {};  // {}\n", real_, name, o_.precision.literal(value), note.text);
          it = declared.emplace(key, Declared{name, value}).first;
        }
        text_[id] = it->second.value == n.value ? Text{it->second.name, kAtomP} : Text{"-" + it->second.name, kUnaryP, kAtomP};
        continue;
      }
      if (n.op == Op::kInput) {
        const ir::Input& in = g_.inputs()[static_cast<std::size_t>(n.ival)];
        text_[id] = {in.access, kAtomP};
        if (batch_ && varying_[id]) {  // q[1] is row 1 of q: loaded once, named q_1
          const auto open = in.access.find('[');
          const std::string array = in.access.substr(0, open), index = in.access.substr(open + 1, in.access.size() - open - 2);
          text_[id] = {array + "_" + index, kAtomP};
          loads.push_back({{static_cast<int>(in.kind), in.index}, fmt::format("  const Pack {} = load({} + {} * stride);\n", text_[id].s, array, index)});
        }
        if (in.kind == ir::InputKind::kParam && in.access.rfind("p.d[", 0) == 0) slots_read.insert(in.index);
        continue;
      }
      if ((n.op == Op::kSin || n.op == Op::kCos) && g_.node(n.args[0]).op == Op::kInput && !tree_) {
        const ir::Input& in = g_.inputs()[static_cast<std::size_t>(g_.node(n.args[0]).ival)];
        std::string name = (n.op == Op::kSin ? "s_" : "c_") + in.name;
        text_[id] = {name, kAtomP};
        ready_[id] = kTrigLatency;
        if (!std_trig_ || batch_) {
          // Bound after the loop: every angle's sine and cosine by one sin_cos() call.
          const std::int32_t angle = g_.node(n.args[0]).ival;
          if (std::find(angles.begin(), angles.end(), angle) == angles.end()) angles.push_back(angle);
          continue;
        }
        trig += fmt::format("  const {} {} = std::{}({});\n", real_, name, n.op == Op::kSin ? "sin" : "cos", in.access);
        continue;
      }
      for (NodeId a : n.args) refs[id].insert(refs[id].end(), refs[a].begin(), refs[a].end());
      std::sort(refs[id].begin(), refs[id].end());
      refs[id].erase(std::unique(refs[id].begin(), refs[id].end()), refs[id].end());
      Text t;
      if (associates(n)) {  // its text and ready time from one association
        Associated a = associated(n);
        t = std::move(a.text);
        ready_[id] = a.ready;
      } else {
        t = render(n, varying_[id]);
        ready_[id] = ready_time(n);
      }
      if (!tree_ && (uses[id] > 1 || force[id] || t.s.size() > kMaxInline)) {
        std::string name = "t" + std::to_string(temp++);
        stmts.push_back(fmt::format("  const {} {} = {};\n", varying_[id] ? "Pack" : pair_[id] ? "Pair" : real_, name, t.s));
        stmt_refs.push_back(std::move(refs[id]));
        refs[id] = {stmts.size() - 1};
        t = {name, kAtomP};
      }
      text_[id] = t;
    }
    trig += sin_cos_lines(angles, angle_trig);
    if (o_.slot_notes && !slots_read.empty()) {
      slots = "  // Parameter-only terms, computed by update_params():\n";
      for (int k : slots_read) {
        auto it = o_.slot_notes->find(k);
        slots += fmt::format("  //   p.d[{}] = {}\n", k, it == o_.slot_notes->end() ? "?" : it->second);
      }
    }
    // A run of kZeroRun to kZeroChunk outputs that are constant zeros at consecutive places of one
    // array (M's entries between branches of a tree) is one loop, which compilers write as a few
    // vector stores: one store per entry, each with its own address, made the humanoid's mass
    // matrix 7 KB longer (measured with AVX-512: 985 ns per call as single stores, 839 as loops).
    // Longer runs are split, as GCC writes a loop of 12 or more for baseline x86-64 as `rep stos`,
    // whose start-up costs more than the stores (the humanoid's mass matrix: 1405 ns, 1580 so).
    const auto zero = [&](const ir::Output& o) { return g_.node(o.node).op == Op::kConst && g_.node(o.node).value == 0; };
    // An output that reads temporaries is stored as soon as they exist (not all at the end, which
    // kept every output of the humanoid's mass matrix live to the last line). The batched block
    // keeps the order of creation and its stores at the end.
    std::vector<char> stored(k_.outputs.size(), 0);
    for (std::size_t i = 0; i < k_.outputs.size() && !batch_; ++i) {
      const ir::Output& o = k_.outputs[i];
      if (refs[o.node].empty()) continue;
      const std::string where = o_.describe ? o_.describe(o) : "";
      stmts.push_back(fmt::format("  {}[{}] = {};{}\n", o.array, o.index, text_[o.node].s, where.empty() ? "" : "  // " + where));
      stmt_refs.push_back(refs[o.node]);
      stored[i] = 1;
    }
    std::vector<std::size_t> written(stmts.size());
    for (std::size_t i = 0; i < written.size(); ++i) written[i] = i;
    std::vector<char> defines(stmts.size(), 0);
    std::fill(defines.begin(), defines.begin() + temp, 1);
    if (!batch_) written = schedule_for_pressure(stmt_refs, defines);
    std::vector<std::size_t> renamed(static_cast<std::size_t>(temp));  // temporaries numbered as written
    std::size_t next = 0;
    std::string temps;
    for (std::size_t i : written) {
      if (defines[i]) renamed[i] = next++;
      temps += stmts[i];
    }
    for (std::size_t i = 0; i < k_.outputs.size(); ++i) {
      const ir::Output& o = k_.outputs[i];
      if (stored[i]) continue;
      std::size_t run = i;
      while (!batch_ && run < k_.outputs.size() && zero(k_.outputs[run]) && k_.outputs[run].array == o.array &&
             k_.outputs[run].index == o.index + static_cast<int>(run - i) && run - i < kZeroChunk)
        ++run;
      if (run - i >= kZeroRun) {
        const ir::Output& last = k_.outputs[run - 1];
        const std::string first_at = o_.describe ? o_.describe(o) : "", last_at = o_.describe ? o_.describe(last) : "";
        outs += fmt::format("  for (int i = {}; i <= {}; ++i) {}[i] = {};{}\n", o.index, last.index, o.array, text_[o.node].s,
                            first_at.empty() ? "" : fmt::format("  // {} to {}: zero", first_at, last_at));
        i = run - 1;
        continue;
      }
      const std::string where = o_.describe ? o_.describe(o) : "";
      if (batch_)  // row o.index of the output
        outs += fmt::format("  store({} + {} * stride, {});{}\n", o.array, o.index, text_[o.node].s, where.empty() ? "" : "  // " + where);
      else
        outs += fmt::format("  {}[{}] = {};{}\n", o.array, o.index, text_[o.node].s, where.empty() ? "" : "  // " + where);
    }
    std::sort(loads.begin(), loads.end());
    std::string load_lines;
    for (const auto& l : loads) load_lines += l.second;
    return consts + slots + load_lines + trig + renumbered(temps + outs, renamed);
  }

 private:
  const ir::Kernel& k_;
  const ir::Graph& g_;
  const BodyOptions& o_;
  const bool tree_;
  const bool std_trig_;  // std::sin/std::cos instead of the model header's sin_cos()
  const bool batch_;
  const std::string real_;  // "double" or "float"
  std::vector<Text> text_;
  std::vector<char> varying_;  // batch: the node differs between states (a Pack, not a double)
  std::vector<char> pair_;     // the node is a Pair (ir/lanes.hpp): two mirrored limbs' values
  // Estimated cycle at which each node's value is ready (inputs and constants at 0), from rough
  // latencies of a current x86 core. Only the association of sums and products uses it.
  std::vector<int> ready_;
  static constexpr int kAddLatency = 4, kDivLatency = 14, kSqrtLatency = 16, kCallLatency = 40;
  static constexpr int kTrigLatency = 30;  // the vector sin_cos() of every angle at once
  static constexpr std::size_t kZeroRun = 6, kZeroChunk = 8;  // zero outputs written as one loop

  int latest(const Node& n) const {
    int r = 0;
    for (NodeId a : n.args) r = std::max(r, ready_[a]);
    return r;
  }
  int ready_time(const Node& n) const {
    switch (n.op) {
      case Op::kAdd: case Op::kMul: return latest(n) + kAddLatency * static_cast<int>(n.args.size() - 1);
      case Op::kNeg: return latest(n);
      case Op::kDiv: return latest(n) + kDivLatency;
      case Op::kPow: return latest(n) + kAddLatency * (std::abs(n.ival) - 1) + (n.ival < 0 ? kDivLatency : 0);
      case Op::kSqrt: return latest(n) + kSqrtLatency;
      case Op::kSelect: return latest(n) + kAddLatency;
      case Op::kPack: case Op::kLane: return latest(n) + 1;
      case Op::kSin: case Op::kCos: case Op::kAtan2: return latest(n) + kCallLatency;
      default: return 0;
    }
  }

  // A sum or product of three or more operands, associated by when they are ready: the two
  // that are ready first are combined first (Huffman's rule, which gives the earliest finish
  // under this model), ties in the IR's order, each pair written in the IR's order. The compiler
  // keeps the association as written (it may not reassociate without -ffast-math), and a sum of
  // fifteen terms left to right is a chain of fourteen additions that no out-of-order core hides
  // in a kernel of thousands of statements: measured, Solo-12's forward dynamics with AVX-512
  // went from 507 to 371 ns. Signs stay exact: x + (-y) is x - y, (-x) + (-y) is -(x + y).
  // The form as a computer-algebra system prints it (--tree) stays left to right.
  struct Operand {
    Text body;  // without a leading minus
    bool negative = false;
    int ready = 0;
    std::size_t order = 0;
  };
  struct Associated {
    Text text;
    int ready = 0;
  };
  bool associates(const Node& n) const { return (n.op == Op::kAdd || n.op == Op::kMul) && n.args.size() > 2 && !tree_; }
  Associated associated(const Node& n) const {
    const bool sum = n.op == Op::kAdd;
    std::vector<Operand> pending;
    bool negative = false;  // a product's sign
    for (std::size_t i = 0; i < n.args.size(); ++i) {
      Operand o{text_[n.args[i]], false, ready_[n.args[i]], i};
      if (leading_minus(o.body)) {
        o.body = without_minus(o.body);
        (sum ? o.negative : negative) ^= true;
      }
      pending.push_back(std::move(o));
    }
    auto later = [](const Operand& a, const Operand& b) { return std::tie(a.ready, a.order) > std::tie(b.ready, b.order); };
    std::make_heap(pending.begin(), pending.end(), later);
    auto pop = [&] {
      std::pop_heap(pending.begin(), pending.end(), later);
      Operand o = std::move(pending.back());
      pending.pop_back();
      return o;
    };
    while (pending.size() > 1) {
      Operand a = pop(), b = pop();
      if (b.order < a.order) std::swap(a, b);
      Operand c{{}, false, std::max(a.ready, b.ready) + kAddLatency, a.order};
      if (!sum)
        c.body = {wrap(a.body, kMulP) + "*" + wrap(b.body, kAtomP), kMulP};
      else if (a.negative == b.negative) {
        c.body = {wrap(a.body, kAddP) + " + " + wrap(b.body, kMulP), kAddP};
        c.negative = a.negative;
      } else {
        const Operand& plus = a.negative ? b : a;
        const Operand& minus = a.negative ? a : b;
        c.body = {wrap(plus.body, kAddP) + " - " + wrap(minus.body, kMulP), kAddP};
      }
      pending.push_back(std::move(c));
      std::push_heap(pending.begin(), pending.end(), later);
    }
    const Operand& r = pending.front();
    if (sum && r.negative) return {{"-" + wrap(r.body, kMulP), kUnaryP, kAtomP}, r.ready};
    if (!sum && negative) return {{"-" + r.body.s, kUnaryP, kMulP}, r.ready};
    return {r.body, r.ready};
  }

  // The joint angles' sines and cosines: from kVectorTrigAngles angles on, the vector overload
  // for all of them (the model header's SinCosN), each bound to its name where the kernel uses it;
  // below, one sin_cos() per angle (measured: with 2 or 3 angles the vector's packing and
  // unpacking cost more than it saves on SSE2). A batch block takes all of its angles' vectors in
  // one call (one test for angles the library must take).
  static constexpr std::size_t kVectorTrigAngles = 4;
  std::string sin_cos_lines(const std::vector<std::int32_t>& angles, const std::map<std::int32_t, std::pair<NodeId, NodeId>>& angle_trig) const {
    std::string r;
    auto bound = [&](NodeId id) { return g_.node(id).op == Op::kSin ? "s" : "c"; };
    if (angles.size() < kVectorTrigAngles && !batch_) {
      for (std::int32_t a : angles) {
        const auto [sin_id, cos_id] = angle_trig.at(a);
        const std::string& access = g_.inputs()[static_cast<std::size_t>(a)].access;
        if (sin_id != cos_id)
          r += fmt::format("  const auto [{}, {}] = sin_cos({});\n", text_[sin_id].s, text_[cos_id].s, access);
        else
          r += fmt::format("  const {} {} = sin_cos({}).{};\n", real_, text_[sin_id].s, access, bound(sin_id));
      }
      return r;
    }
    if (angles.empty()) return r;
    // In q's order (also measured faster than the order of first use, which suits single calls).
    std::vector<std::int32_t> sorted = angles;
    std::sort(sorted.begin(), sorted.end());
    std::string list;
    for (std::int32_t a : sorted) {  // batch: the loaded vectors (q_1, ...)
      const NodeId angle = g_.node(angle_trig.at(a).first).args[0];
      list += (list.empty() ? "" : ", ") + (batch_ ? text_[angle].s : g_.inputs()[static_cast<std::size_t>(a)].access);
    }
    r = fmt::format("  const auto sc = sin_cos({{{}}});\n", list);
    for (std::size_t k = 0; k < sorted.size(); ++k) {
      const auto [sin_id, cos_id] = angle_trig.at(sorted[k]);
      std::string line;
      for (NodeId id : {sin_id, cos_id}) {
        if (!line.empty() && id == sin_id) continue;  // only one of the two is used
        line += fmt::format("{}{} = sc.{}[{}]", line.empty() ? "  const " + (batch_ ? std::string("Pack") : real_) + " " : ", ", text_[id].s, bound(id), k);
      }
      r += line + ";\n";
    }
    return r;
  }

  // s with each temporary t<k> (a whole word, outside comments) renamed t<renamed[k]>.
  static std::string renumbered(const std::string& s, const std::vector<std::size_t>& renamed) {
    std::string r;
    r.reserve(s.size());
    const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    for (std::size_t i = 0; i < s.size();) {
      if (s.compare(i, 2, "//") == 0) {  // to the end of the line as it is
        const std::size_t end = std::min(s.find('\n', i), s.size());
        r.append(s, i, end - i);
        i = end;
        continue;
      }
      std::size_t j = i + 1;
      while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) ++j;
      if (s[i] == 't' && j > i + 1 && (i == 0 || !word(s[i - 1])) && (j == s.size() || !word(s[j]))) {
        r += "t" + std::to_string(renamed.at(std::stoul(s.substr(i + 1, j - i - 1))));
        i = j;
      } else {
        r += s[i++];
      }
    }
    return r;
  }

  // t, parenthesised when its precedence is below min_prec.
  static std::string wrap(const Text& t, int min_prec) { return t.prec < min_prec ? "(" + t.s + ")" : t.s; }
  std::string at(NodeId id, int min_prec) const { return wrap(text_[id], min_prec); }

  // `lanes`: a batch node that varies between states, whose functions are the batch's own
  // (sqrt, atan2, select on vectors; sin and cos by sin_cos()).
  Text render(const Node& n, bool lanes = false) const {
    if (lanes) {
      switch (n.op) {
        case Op::kSin: return {"sin_cos({" + text_[n.args[0]].s + "}).s[0]", kAtomP};
        case Op::kCos: return {"sin_cos({" + text_[n.args[0]].s + "}).c[0]", kAtomP};
        case Op::kSqrt: return {"sqrt(" + text_[n.args[0]].s + ")", kAtomP};
        case Op::kAtan2: return {"atan2(" + text_[n.args[0]].s + ", " + text_[n.args[1]].s + ")", kAtomP};
        case Op::kSelect:
          return {"select(" + text_[n.args[0]].s + ", " + text_[n.args[1]].s + ", " + text_[n.args[2]].s + ")", kAtomP};
        default: break;
      }
    }
    switch (n.op) {
      case Op::kAdd: {
        std::string s;
        for (std::size_t i = 0; i < n.args.size(); ++i) {
          const Text& t = text_[n.args[i]];
          if (i == 0) s = wrap(t, kMulP);
          else if (leading_minus(t)) s += " - " + t.s.substr(1);  // a + (-x*y) is a - x*y
          else s += " + " + wrap(t, kMulP);
        }
        return {s, kAddP};
      }
      case Op::kMul: {
        std::string s;
        bool negative = false;
        for (std::size_t i = 0; i < n.args.size(); ++i) {
          Text t = text_[n.args[i]];
          if (leading_minus(t)) {  // the factor's sign goes in front of the product
            negative = !negative;
            t = without_minus(t);
          }
          s += (i ? "*" : "") + wrap(t, i == 0 ? kMulP : kUnaryP + 1);
        }
        return negative ? Text{"-" + s, kUnaryP, kMulP} : Text{s, kMulP};
      }
      case Op::kNeg: {
        const Text& t = text_[n.args[0]];
        if (leading_minus(t)) return without_minus(t);  // -(-x) is x
        return {"-" + wrap(t, kMulP), kUnaryP, t.prec < kMulP ? kAtomP : t.prec};
      }
      case Op::kDiv: return {at(n.args[0], kMulP) + "/" + at(n.args[1], kAtomP), kMulP};
      case Op::kPow: {
        std::string base = at(n.args[0], kAtomP), s;
        int e = n.ival < 0 ? -n.ival : n.ival;
        for (int i = 0; i < e; ++i) s += (i ? "*" : "") + base;
        if (n.ival < 0) return {o_.precision.literal(1.0) + "/(" + s + ")", kMulP};
        return {s, kMulP};
      }
      case Op::kSin: return {"std::sin(" + text_[n.args[0]].s + ")", kAtomP};
      case Op::kCos: return {"std::cos(" + text_[n.args[0]].s + ")", kAtomP};
      case Op::kSqrt: return {"std::sqrt(" + text_[n.args[0]].s + ")", kAtomP};
      case Op::kAtan2: return {"std::atan2(" + text_[n.args[0]].s + ", " + text_[n.args[1]].s + ")", kAtomP};
      case Op::kPack: return {"Pair{" + text_[n.args[0]].s + ", " + text_[n.args[1]].s + "}", kAtomP};
      case Op::kLane: return {at(n.args[0], kAtomP) + "[" + std::to_string(n.ival) + "]", kAtomP};
      case Op::kSelect:
        return {"(" + at(n.args[0], kAddP) + " > " + o_.precision.literal(0.0) + " ? " + text_[n.args[1]].s + " : " + text_[n.args[2]].s + ")", kAtomP};
      default: return {"?", kAtomP};
    }
  }
};

using kernels::KernelSpec;

// A kernel's arrays as parameters, in signature order: "const double* q, ..., double* tau".
std::string array_params(const KernelSpec& s, const Precision& p) {
  std::string r;
  for (const kernels::Arg& a : s.args) r += fmt::format("{}{}{}* {}", r.empty() ? "" : ", ", a.output ? "" : "const ", p.real(), a.name);
  return r;
}

// The entries of one state's array, as an expression of the model's constants ("kDof * kDof").
std::string entries_of(const kernels::Arg& a) {
  std::string e = a.shape;
  for (std::size_t at; (at = e.find(", ")) != std::string::npos;) e.replace(at, 2, " * ");
  return e;
}

// The arguments of a kernel table's call through one signature: "in[0], in[1], out[0]".
std::string table_call_args(const KernelSpec& s) {
  std::string r;
  int in = 0, out = 0;
  for (const kernels::Arg& a : s.args) r += fmt::format("{}{}[{}]", r.empty() ? "" : ", ", a.output ? "out" : "in", a.output ? out++ : in++);
  return r;
}

// `(void)x;` for every input of k's signature its body does not read (the graph may hold unused
// ones), and for p.
std::string unused_inputs(const ir::Kernel& k, const KernelSpec& s, bool has_params) {
  std::set<std::string> used;
  for (NodeId id : ir::topo_order(k)) {
    const Node& n = k.graph.node(id);
    if (n.op != Op::kInput) continue;
    const std::string& access = k.graph.inputs()[static_cast<std::size_t>(n.ival)].access;
    used.insert(access.substr(0, access.find_first_of("[.")));
  }
  std::string unused;
  for (const kernels::Arg& a : s.args)
    if (!a.output && !used.count(a.name)) unused += fmt::format("  (void){};\n", a.name);
  if (has_params && !used.count("p")) unused += "  (void)p;\n";
  return unused;
}

std::string signature(const KernelSpec& s, bool has_params, const Precision& p) {
  return fmt::format("void {}({}{}) noexcept", s.name, array_params(s, p), has_params ? ", const Params& p" : "");
}

// The doc comment of a kernel (lines of "// ...", each ending in a newline): what it computes,
// the layout of its outputs, the units.
std::string kernel_doc(const KernelSpec& s) { return std::string(s.doc) + "\n"; }

// `tree`: the model branches, and M's doc comment gives its structural zeros.
std::string definition(const ir::Kernel& paired, bool has_params, bool tree, const EmitOptions& o, const BodyOptions& bo) {
  // No pairs in the form as a computer-algebra system prints it, nor in float kernels: those are
  // for FPUs without vectors, and their batched form (which has none) then sums in the same order.
  const ir::Kernel k = bo.tree || bo.precision.single ? ir::unlift(paired) : paired;
  const KernelSpec& s = kernels::spec(k.name);
  std::string body = BodyEmitter(k, bo).run();
  const std::string unused = unused_inputs(k, s, has_params);
  std::string note;
  if (k.name == "forward_dynamics")
    note = o.forward_dynamics_aba ? "// Here by the articulated-body algorithm (fewer operations than M factored in the kernel).\n"
                                  : "// Here M factored in the kernel (LDL^T; fewer operations than the articulated-body algorithm).\n";
  if (std::find(o.regrouped.begin(), o.regrouped.end(), k.name) != o.regrouped.end())
    note += "// From the inertial parameters regrouped into base parameters: the part of each link that looks the\n"
           "// same at every angle of its joint rides on the link before (same results as the model as written;\n"
           "// gendyn --no-regroup keeps them).\n";
  if (tree) {
    // Entries of M between joints on different branches are zero by the tree's structure.
    int zeros = 0, entries = 0;
    for (const ir::Output& out : k.outputs)
      if (out.array == "M") {
        ++entries;
        zeros += k.graph.is_const(out.node, 0.0);
      }
    if (entries > 0)
      note += fmt::format("// A kinematic tree: M(r, c) between joints on different branches (neither joint on the other's path\n"
                          "// to the base) is zero and costs nothing; {} of its {} entries are.\n",
                          zeros, entries);
  }
  return fmt::format("{}{}{} {{\n{}{}}}\n", kernel_doc(s), note, signature(s, has_params, bo.precision), unused, body);
}

// The batched form of kernel k: its block over kLanes states (the body on vectors) and the
// driver that runs the blocks over the padded(n) states.
std::string batch_definition(const ir::Kernel& paired, bool has_params, BodyOptions bo) {
  // The batch's lanes are states: a kernel's pairs are split back into scalars (of Packs).
  const ir::Kernel k = ir::unlift(paired);
  const KernelSpec& s = kernels::spec(k.name);
  bo.batch = true;
  const std::string body = BodyEmitter(k, bo).run(), params = array_params(s, bo.precision), unused = unused_inputs(k, s, has_params);
  const std::string pa = has_params ? ", const Params& p" : "", pc = has_params ? ", p" : "";
  std::string offset, checks;
  for (const kernels::Arg& a : s.args) offset += fmt::format("{}{} + i", offset.empty() ? "" : ", ", a.name);
  for (const kernels::Arg& o : s.args) {
    if (!o.output) continue;
    for (const kernels::Arg& a : s.args)
      if (&a != &o && (!a.output || &a > &o))
        checks += fmt::format("  assert(!overlap({}, ({}) * stride, {}, ({}) * stride));\n", o.name, entries_of(o), a.name, entries_of(a));
  }
  std::string block = fmt::format("namespace block {{\n// {0}() on the kLanes states at the arrays' starts; rows `stride` apart.\n"
                                  "void {0}({1}{2}, std::size_t stride) noexcept {{\n{3}{4}}}\n}}  // namespace block\n",
                                  s.name, params, pa, unused, body);
  std::string driver = fmt::format(
      "{}void {}(std::size_t n, {}{}) noexcept {{\n  const std::size_t stride = padded(n);\n#ifndef NDEBUG\n{}#endif\n"
      "  for (std::size_t i = 0; i < stride; i += kLanes) block::{}({}{}, stride);\n}}\n",
      kernel_doc(s), s.name, params, pa, checks, s.name, offset, pc);
  return block + "\n" + driver;
}

// batch::kKernelTable: kKernelTable's kernels in its order, each called through one signature
// over n states (its arrays in the batch layout), for generic code (tests, bindings).
std::string batch_kernel_table(const kernels::KernelSet& ks, bool has_params, const Precision& p) {
  std::string t = "\n// kKernelTable's kernels, in its order, over n states (arrays in the layout above).\nstruct KernelInfo {\n"
                  "  const char* name;\n"
                  "  void (*call)(std::size_t n, const @real@* const* in, @real@* const* out, const Params& p) noexcept;\n};\n"
                  "inline constexpr KernelInfo kKernelTable[] = {\n";
  for (const KernelSpec& s : kernels::kernel_registry()) {
    if (s.alternative_of || !ks.find(s.name)) continue;
    t += fmt::format("    {{\"{0}\", [](std::size_t n, const @real@* const* in, @real@* const* out, const Params&{1}) noexcept {{\n"
                     "       {0}(n, {2}{3});\n     }}}},\n",
                     s.name, has_params ? " p" : "", table_call_args(s), has_params ? ", p" : "");
  }
  return p.fill(t + "};\n");
}

std::string batch_signature(const KernelSpec& s, bool has_params, const Precision& p) {
  return fmt::format("void {}(std::size_t n, {}{}) noexcept", s.name, array_params(s, p), has_params ? ", const Params& p" : "");
}

std::string banner(const std::string& file, const model::RobotModel& m, const EmitOptions& o) {
  std::string src = std::filesystem::path(m.source_file).filename().string();
  return fmt::format(
      "// {} - generated by gendyn {} from {}; do not edit.\n"
      "// model: {}  hash: {}  passes: {}\n",
      file, o.tool_version, src, m.name, m.hash, o.passes);
}

struct Namespace {
  std::string open, close;
};
Namespace namespaces(const std::string& ns) {
  return {fmt::format("namespace {} {{\n", ns), fmt::format("}}  // namespace {}\n", ns)};
}

// The full and base parameter vectors of the regressor and the map between them, as constants
// and one inline function in the regressor header.
std::string base_parameter_table(const kernels::BaseParameters& b, const Precision& p) {
  const std::size_t P = b.full_names.size(), nb = b.base_columns.size();
  std::string s = fmt::format(
      "// Full parameters pi: per link (frame-i axes, about the frame origin) mass m, first moment m*c\n"
      "// and inertia; then reflected rotor inertias and friction coefficients. Base parameters beta:\n"
      "// the combinations that inverse dynamics depends on, each named after the full parameter\n"
      "// it keeps (the others fold into it).\n"
      "inline constexpr int kNumFullParams = {};\ninline constexpr int kNumBaseParams = {};\n\n", P, nb);
  s += "inline constexpr const char* kFullParamNames[kNumFullParams] = {\n";
  for (std::size_t k = 0; k < P; ++k) s += fmt::format("    \"{}\",  // {}\n", b.full_names[k], b.full_about[k]);
  s += fmt::format("}};\n// The model's values.\ninline constexpr {} kFullParamDefaults[kNumFullParams] = {{\n", p.real());
  for (std::size_t k = 0; k < P; ++k) s += fmt::format("    {},  // {}\n", p.literal(b.full_defaults[k]), b.full_names[k]);
  s += "};\n\n// beta = K pi.\ninline constexpr const char* kBaseParamNames[kNumBaseParams] = {\n";
  std::string fn = p.fill("inline void base_parameters(const @real@* pi, @real@* beta) noexcept {\n");
  std::vector<double> defaults(nb, 0.0);
  for (std::size_t i = 0; i < nb; ++i) {
    std::string formula = b.full_names[static_cast<std::size_t>(b.base_columns[i])];
    std::string code = fmt::format("pi[{}]", b.base_columns[i]);
    for (std::size_t k = 0; k < P; ++k) {
      double v = b.K[i][k];
      defaults[i] += v * b.full_defaults[k];
      if (v == 0.0 || static_cast<int>(k) == b.base_columns[i]) continue;
      if (std::abs(v) == 1.0) formula += fmt::format(" {} {}", v < 0 ? "-" : "+", b.full_names[k]);
      else formula += fmt::format(" {} {:.6g} {}", v < 0 ? "-" : "+", std::abs(v), b.full_names[k]);
      if (v == 1.0) code += fmt::format(" + pi[{}]", k);
      else if (v == -1.0) code += fmt::format(" - pi[{}]", k);
      else code += fmt::format(" {} {}*pi[{}]", v < 0 ? "-" : "+", p.literal(std::abs(v)), k);
    }
    s += fmt::format("    \"{}\",\n", formula);
    fn += fmt::format("  beta[{}] = {};\n", i, code);
  }
  s += "};\n";
  s += fmt::format("// base_parameters(kFullParamDefaults).\ninline constexpr {} kBaseParamDefaults[kNumBaseParams] = {{", p.real());
  for (std::size_t i = 0; i < nb; ++i) s += fmt::format("{}{}", i ? ", " : "", p.literal(defaults[i]));
  s += "};\n\n" + fn + "}\n\n";
  return s;
}

// Eigen overloads of the optional kernels that were generated and have one (the registry's
// `eigen`: the result type; every input a Vector).
std::string optional_eigen(const kernels::KernelSet& ks, const std::string& pa, const std::string& pc) {
  std::string b;
  for (const KernelSpec& s : kernels::kernel_registry()) {
    if (s.core || !s.eigen || !ks.find(s.name)) continue;
    std::string params, args, out;
    for (const kernels::Arg& a : s.args) {
      if (a.output) {
        out = a.name;
      } else {
        params += fmt::format("{}const {}& {}", params.empty() ? "" : ", ", std::string(a.shape) == "kNq" ? "Configuration" : "Vector", a.name);
      }
      args += fmt::format("{}.data(), ", a.name);
    }
    args.resize(args.size() - 2);
    b += fmt::format("inline {0} {1}({2}{3}) noexcept {{\n  {0} {4};\n  {1}({5}{6});\n  return {4};\n}}\n\n", s.eigen, s.name, params, pa,
                     out, args, pc);
  }
  return b;
}

// The closed-form inverse kinematics' constants and how it was derived, before the kinematics
// declarations (or a note that the model has none).
std::string ik_constants(const kernels::KernelSet& ks) {
  if (!ks.find("inverse_kinematics")) return "";
  std::string s = fmt::format(
      "// Closed-form inverse kinematics, derived by gendyn from the chain. inverse_kinematics(target, q_sol)\n"
      "// writes kIkSolutions candidates, candidate k in q_sol[k*kDof .. k*kDof + kDof). The target is a\n"
      "// 4x4 row-major pose like transforms() writes for the tool{}.\n"
      "// Every candidate is finite; it is a solution only if its forward kinematics reproduces the\n"
      "// target (squared lengths admit spurious ones, and an unreachable target gives clamped ones):\n"
      "// runtime::control::ClosedFormIk checks them, moves angles by whole turns, and picks the one\n"
      "// nearest the current configuration. The joints, in solution order:\n",
      ks.ik.position_only ? ";\n// only its position (target[3], target[7], target[11]) is read: the arm has three joints or fewer" : "");
  for (const std::string& step : ks.ik.steps) s += "//   " + step + "\n";
  s += fmt::format("inline constexpr int kIkSolutions = {};\ninline constexpr bool kIkPositionOnly = {};\n", ks.ik.solutions,
                   ks.ik.position_only ? "true" : "false");
  return s;
}

// Kernels:: members for the optional kernels that were generated, and a flag per kernel so
// generic code can ask (`if constexpr (Model::kHasForwardDynamics)`).
// One static member of Kernels forwarding to the kernel `s`: on one line when it fits, else its
// body on lines of its own.
std::string binding_member(const KernelSpec& s, const std::string& ns, const std::string& pc, const std::string& unused) {
  std::string args;
  for (const kernels::Arg& a : s.args) args += (args.empty() ? "" : ", ") + std::string(a.name);
  const std::string head = fmt::format("  static void {}({}, const Params& p) noexcept", s.name, array_params(s, Precision{}));
  const std::string call = fmt::format("{}::{}({}{});", ns, s.name, args, pc);
  const std::string one = fmt::format("{} {{{} {} }}\n", head, unused, call);
  if (one.size() <= kMaxLine + 1) return one;
  return fmt::format("{} {{\n{}    {}\n  }}\n", head, unused.empty() ? "" : "    (void)p;\n", call);
}

std::string optional_binding(const kernels::KernelSet& ks, const std::string& ns, const std::string& pc, const std::string& unused) {
  std::string b;
  // Every optional kernel of the registry; its flag is its name in PascalCase (jacobian_dot ->
  // kHasJacobianDot).
  for (const KernelSpec& s : kernels::kernel_registry()) {
    const std::string name = s.name;
    if (s.core || s.alternative_of) continue;
    std::string flag = "kHas";
    for (std::size_t i = 0; i < name.size(); ++i)
      if (name[i] != '_') flag += (i == 0 || name[i - 1] == '_') ? static_cast<char>(std::toupper(static_cast<unsigned char>(name[i]))) : name[i];
    const bool has = ks.find(name) != nullptr;
    b += fmt::format("  static constexpr bool {} = {};\n", flag, has ? "true" : "false");
    if (!has) continue;
    b += binding_member(s, ns, pc, unused);
  }
  b += fmt::format("  static constexpr const bool* kPrismatic = {0}::kPrismatic;  // per joint\n", ns);
  if (ks.find("inverse_kinematics"))
    b += fmt::format("  static constexpr int kIkSolutions = {0}::kIkSolutions;\n  static constexpr bool kIkPositionOnly = {0}::kIkPositionOnly;\n", ns);
  if (ks.find("regressor"))
    b += fmt::format("  static constexpr int kNumBaseParams = {0}::kNumBaseParams;\n  static constexpr int kNumFullParams = {0}::kNumFullParams;\n"
                     "  static void base_parameters(const double* pi, double* beta) noexcept {{ {0}::base_parameters(pi, beta); }}\n"
                     "  static constexpr const char* const* kFullParamNames = {0}::kFullParamNames;\n"
                     "  static constexpr const double* kFullParamDefaults = {0}::kFullParamDefaults;\n"
                     "  static constexpr const double* kBaseParamDefaults = {0}::kBaseParamDefaults;\n", ns);
  return b;
}

// The table of every generated kernel for generic code (Python bindings, loops in tests and
// benchmarks): name, doc, arrays with their shapes, and a call through one signature; from the
// registry, in its order.
std::string kernel_table(const kernels::KernelSet& ks, bool has_params, const Precision& p) {
  std::size_t max_args = 0;
  for (const KernelSpec& s : kernels::kernel_registry()) max_args = std::max(max_args, s.args.size());
  std::string t = fmt::format(
      "// Every generated kernel, for generic code (gendyn_add_python_module's bindings, loops in tests and\n"
      "// benchmarks): its name, its doc comment, its arrays in signature order with their row-major shapes, and\n"
      "// a call through one signature (inputs, then outputs, in that order).@same@\n"
      "struct KernelArg {{\n  const char* name;\n  bool output;\n"
      "  bool optional;  // bindings may leave it out: zeros (the base acceleration, the tool wrench)\n"
      "  int rank;\n  int shape[3];\n}};\n"
      "struct KernelInfo {{\n  const char* name;\n  const char* doc;\n  int num_args;\n  KernelArg args[{}];\n"
      "  void (*call)(const @real@* const* in, @real@* const* out, const Params& p) noexcept;\n}};\n"
      "inline constexpr KernelInfo kKernelTable[] = {{\n",
      max_args);
  int count = 0;
  for (const KernelSpec& s : kernels::kernel_registry()) {
    if (s.alternative_of || !ks.find(s.name)) continue;
    ++count;
    std::string doc;
    std::istringstream lines(s.doc);
    for (std::string line; std::getline(lines, line);) doc += (doc.empty() ? "" : " ") + line.substr(line.rfind("// ", 0) == 0 ? 3 : 0);
    std::string args;
    for (const kernels::Arg& a : s.args) {
      const std::string shape = a.shape;
      const int rank = 1 + static_cast<int>(std::count(shape.begin(), shape.end(), ','));
      args += fmt::format("{}{{\"{}\", {}, {}, {}, {{{}}}}}", args.empty() ? "" : ", ", a.name, a.output ? "true" : "false",
                          a.optional ? "true" : "false", rank, shape);
    }
    const std::string call = table_call_args(s);
    t += fmt::format("    {{\"{0}\",\n     \"{1}\",\n     {2},\n     {{{3}}},\n"
                     "     [](const @real@* const* in, @real@* const* out, const Params&{4}) noexcept {{ {0}({5}{6}); }}}},\n",
                     s.name, doc, s.args.size(), args, has_params ? " p" : "", call, has_params ? ", p" : "");
  }
  return p.fill(t + fmt::format("}};\ninline constexpr int kNumKernels = {};\n", count),
                {{"@same@", p.single ? "" : " The same kernels as Kernels::."}});
}

// What a parameter-only expression computes, for a reader: the expression in the parameters'
// names and the constants' origins ("A2*M3 + 0.5*L2*M2"), or, when that would be long, the
// quantities it is made of ("from M3, KZZ, JZZ, ...").
std::string describe_expr(const ir::Graph& g, NodeId root) {
  constexpr std::size_t kMax = 72;
  struct R {
    std::string s;
    int prec = kAtomP;
  };
  std::map<NodeId, R> memo;
  bool too_long = false;
  // A description, not code: sums and products need no brackets inside sums and products, and a
  // factor's sign goes in front ("-M3*0.015625 - KYY + KXX").
  auto paren = [](const R& r, int min_prec) { return r.prec < min_prec ? "(" + r.s + ")" : r.s; };
  auto minus = [](const R& r) { return r.prec >= kMulP && !r.s.empty() && r.s[0] == '-'; };
  std::function<R(NodeId)> go = [&](NodeId id) -> R {
    if (too_long) return {};
    if (auto it = memo.find(id); it != memo.end()) return it->second;
    const Node& n = g.node(id);
    R r;
    switch (n.op) {
      case Op::kConst: {
        if (g.label(id).empty()) {
          r = {fmt::format("{:.6g}", n.value), n.value < 0 ? kUnaryP : kAtomP};
        } else {
          // A note naming the fields a quantity fills ("T1.viscous+ = f1") is not a formula: its label is.
          const std::string& note = g.note(id);
          const Origin o = origin_of(note.find(" = ") == std::string::npos ? note : g.label(id));
          const int prec = has_binary_sum(o.text) || o.text.find('/') != std::string::npos ? kAddP
                           : o.text.find('*') != std::string::npos                         ? kMulP
                                                                                           : kAtomP;
          r = o.negated ? R{"-" + paren({o.text, prec}, kMulP), kUnaryP} : R{o.text, prec};
        }
        break;
      }
      case Op::kInput: r = {g.inputs()[static_cast<std::size_t>(n.ival)].name, kAtomP}; break;
      case Op::kAdd:
        for (std::size_t i = 0; i < n.args.size(); ++i) {
          const R a = go(n.args[i]);
          if (i == 0) r.s = a.s;
          else if (!a.s.empty() && a.s[0] == '-') r.s += " - " + a.s.substr(1);
          else r.s += " + " + a.s;
        }
        r.prec = kAddP;
        break;
      case Op::kMul: {
        bool negative = false;
        for (std::size_t i = 0; i < n.args.size(); ++i) {
          const Node& f = g.node(n.args[i]);
          if (i > 0 && f.op == Op::kDiv && g.is_const(f.args[0], 1.0)) {  // x*(1/y) reads x/y
            r.s += "/" + paren(go(f.args[1]), kAtomP);
            continue;
          }
          R a = go(n.args[i]);
          if (minus(a)) {
            negative = !negative;
            a.s = a.s.substr(1);
            a.prec = a.s.size() > 1 && a.s.front() == '(' ? kAtomP : kMulP;
          }
          r.s += (i ? "*" : "") + paren(a, kMulP);
        }
        if (negative) r.s = "-" + r.s;
        r.prec = negative ? kUnaryP : kMulP;
        break;
      }
      case Op::kNeg: {
        const R a = go(n.args[0]);
        r = minus(a) ? R{a.s.substr(1), kMulP} : R{"-" + paren(a, kMulP), kUnaryP};
        break;
      }
      case Op::kDiv: r = {paren(go(n.args[0]), kMulP) + "/" + paren(go(n.args[1]), kAtomP), kMulP}; break;
      case Op::kPow: r = {paren(go(n.args[0]), kAtomP) + "^" + std::to_string(n.ival), kAtomP}; break;
      case Op::kSqrt: r = {"sqrt(" + go(n.args[0]).s + ")", kAtomP}; break;
      case Op::kSin: r = {"sin(" + go(n.args[0]).s + ")", kAtomP}; break;
      case Op::kCos: r = {"cos(" + go(n.args[0]).s + ")", kAtomP}; break;
      default: too_long = true; break;  // not in parameter-only terms; the summary says enough
    }
    if (r.s.size() > kMax) too_long = true;
    memo.emplace(id, r);
    return r;
  };
  const R whole = go(root);
  if (!too_long) return whole.s;
  // The parameters, then the model quantities in the constants' origins, in order of appearance.
  std::vector<std::string> names;
  auto add = [&](const std::string& name) {
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  };
  std::vector<NodeId> consts;
  std::vector<char> seen(g.size(), 0);
  std::function<void(NodeId)> walk = [&](NodeId id) {
    if (seen[id]) return;
    seen[id] = 1;
    const Node& n = g.node(id);
    if (n.op == Op::kInput) add(g.inputs()[static_cast<std::size_t>(n.ival)].name);
    if (n.op == Op::kConst && !g.label(id).empty()) consts.push_back(id);
    for (NodeId a : n.args) walk(a);
  };
  walk(root);
  for (NodeId c : consts) {
    const std::string& t = g.note(c);
    for (std::size_t i = 0; i < t.size();) {
      if (!(std::isalpha(static_cast<unsigned char>(t[i])) || t[i] == '_')) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < t.size() && (std::isalnum(static_cast<unsigned char>(t[j])) || t[j] == '_' || t[j] == '.')) ++j;
      const std::string w = t.substr(i, j - i);
      if (w != "from" && w != "e") add(w);
      i = j;
    }
  }
  std::string out = "from";
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (out.size() + names[k].size() + 2 > kMax) return out + ", ...";
    out += (k ? ", " : " ") + names[k];
  }
  return out;
}

// The comment beside each output of kernel k: where it sits in its matrix, whose joint or frame
// it belongs to.
std::function<std::string(const ir::Output&)> describer(const ir::Kernel& k, const std::vector<std::string>& joints,
                                                        const std::vector<std::string>& frames,
                                                        const std::map<int, std::string>& slots) {
  const int n = static_cast<int>(joints.size());
  std::map<std::string, int> size;  // entries per output array
  for (const ir::Output& o : k.outputs) size[o.array] = std::max(size[o.array], o.index + 1);
  const KernelSpec* spec = kernels::find_spec(k.name);  // null for update_params
  const bool blocks = spec && spec->frame_blocks;
  return [=](const ir::Output& o) -> std::string {
    const int i = o.index;
    const std::string& a = o.array;
    auto rc = [](int cols, int idx) { return fmt::format("({}, {})", idx / cols, idx % cols); };
    auto name_of = [](const std::vector<std::string>& v, int idx) {
      return idx >= 0 && idx < static_cast<int>(v.size()) ? v[static_cast<std::size_t>(idx)] : std::to_string(idx);
    };
    if (n <= 0) return "";
    if (a == "p.d") {
      auto it = slots.find(i);
      return it == slots.end() ? "" : it->second;
    }
    if (a == "T") return name_of(frames, i / 16) + " " + rc(4, i % 16);
    if (a == "J" && blocks) return name_of(frames, i / (6 * n)) + " " + rc(n, i % (6 * n));
    if (a == "M" || a == "C" || a == "J" || a == "Jd" || a == "dtau_dq" || a == "dtau_dqd" || a == "dqdd_dq" ||
        a == "dqdd_dqd" || a == "Minv")
      return rc(n, i);
    if (a == "Y") return rc(std::max(1, size.at(a) / n), i);
    if (a == "A") return rc(n, i);
    if (a == "com") return i >= 0 && i < 3 ? std::string(1, static_cast<char>('x' + i)) : "";
    if (a == "Adqd") {
      static const char* const kMomentum[] = {"p_x", "p_y", "p_z", "L_x", "L_y", "L_z"};
      return i >= 0 && i < 6 ? kMomentum[i] : "";
    }
    if (a == "Jdqd") {
      static const char* const kAxes[] = {"v_x", "v_y", "v_z", "w_x", "w_y", "w_z"};
      if (blocks) return name_of(frames, i / 6) + " " + kAxes[i % 6];
      return i >= 0 && i < 6 ? kAxes[i] : "";
    }
    if (a == "q_sol") return fmt::format("candidate {}, {}", i / n, name_of(joints, i % n));
    if (a == "reach") return fmt::format("candidate {}", i);
    if (a == "V" || a == "G" || a == "F" || a == "tau" || a == "qdd") return name_of(joints, i);
    return "";
  };
}

}  // namespace

std::string emit_body(const ir::Kernel& k, bool tree, bool std_trig) {
  BodyOptions o;
  o.tree = tree;
  o.std_trig = std_trig;
  return BodyEmitter(tree ? ir::unlift(k) : k, o).run();
}

std::vector<GeneratedFile> emit_cpp(const model::RobotModel& m, const std::vector<std::pair<std::string, double>>& params,
                                    const std::vector<double>& derived, const kernels::KernelSet& ks, const EmitOptions& opt) {
  const std::string ns = opt.cpp_namespace.empty() ? m.name : opt.cpp_namespace;
  const Namespace nsp = namespaces(ns);
  const Precision& real = opt.precision;
  const bool hp = !params.empty();
  // The kernels' coordinates: the independent joints (a coupled joint follows one of them).
  const std::vector<int> ind = m.independent_joints();
  const int n = static_cast<int>(ind.size());
  const int nf = m.dof();  // link frames: one per chain joint
  std::vector<GeneratedFile> files;
  auto file = [&](const std::string& name, const std::string& body) {
    files.push_back({name, wrap_lines(banner(name, m, opt) + body)});
  };

  // Frame names (links, the tool, named frames) and joint names, for the comments beside outputs.
  std::vector<std::string> frame_names, joint_names;
  for (int i = 0; i < nf; ++i) frame_names.push_back(m.links[static_cast<std::size_t>(i)].name);
  frame_names.push_back(m.tool.name);
  for (const model::NamedFrame& f : m.frames) frame_names.push_back(f.name);
  // The velocity coordinates' names (the floating base's twist first): rows and columns of M, J.
  if (m.floating()) joint_names.assign(model::kBaseTwistNames.begin(), model::kBaseTwistNames.end());
  for (int i : ind) joint_names.push_back(m.joints[static_cast<std::size_t>(i)].name);
  const int nv = static_cast<int>(joint_names.size());
  // What each p.d[k] holds, in the parameters' names and the constants' origins.
  std::map<int, std::string> slot_notes;
  for (const ir::Output& o : ks.update_params.outputs) slot_notes[o.index] = describe_expr(ks.update_params.graph, o.node);
  auto body_options = [&](const ir::Kernel& k) {
    BodyOptions bo;
    bo.tree = opt.tree;
    bo.std_trig = opt.std_trig;
    bo.precision = real;
    bo.describe = describer(k, joint_names, frame_names, slot_notes);
    bo.slot_notes = &slot_notes;
    return bo;
  };

  // Model constants and Params.
  {
    std::string b = std::string("#pragma once\n\n") + ((!opt.std_trig && !opt.tree) || opt.batch ? "#include <cmath>\n#include <cstddef>\n#include <cstdint>\n#include <cstring>\n#include <utility>\n\n" : "") + nsp.open;
    if (m.floating()) {
      b += fmt::format(
          "\n// A floating base: q (kNq) = (x, y, z, qx, qy, qz, qw, joints): the base origin in the world and the\n"
          "// unit quaternion of the base's orientation (base axes -> world axes), then the joints; qd (kDof) =\n"
          "// (vx, vy, vz, wx, wy, wz, joints): the base origin's velocity and the angular velocity, both in base\n"
          "// axes (Pinocchio's free-flyer), then the joints, and qdd their rates. tau's first six rows are the\n"
          "// force and moment on the base (base axes, about its origin; zero for a free-flying robot). M, the\n"
          "// bias and tau are in base axes; transforms() and the Jacobians in world axes. The quaternion is used\n"
          "// as given: its rotation is 1 - 2(y^2 + z^2), 2(xy - zw), ... which is a rotation only at unit norm;\n"
          "// normalise it (the runtime checks |q| within 1e-9 of 1 before a call).\n"
          "inline constexpr int kDof = {};\ninline constexpr int kNq = kDof + 1;\ninline constexpr bool kFloatingBase = true;\n",
          nv);
      b += "// The position coordinates' names (q).\ninline constexpr const char* kConfigurationNames[kNq] = {";
      for (std::size_t k = 0; k < model::kBasePoseNames.size(); ++k) b += fmt::format("{}\"{}\"", k ? ", " : "", model::kBasePoseNames[k]);
      for (int i = 0; i < n; ++i) b += fmt::format(", \"{}\"", joint_names[static_cast<std::size_t>(i + 6)]);
      b += "};\n";
    } else {
      b += fmt::format("\ninline constexpr int kDof = {};\ninline constexpr int kNq = kDof;  // position coordinates (q): the joints'\n"
                       "inline constexpr bool kFloatingBase = false;\n", n);
    }
    b += fmt::format("// Frames of transforms() (kFrameNames): the link frame of each of the {} chain joints, the tool,\n"
                     "// then every other frame rigidly attached to the chain.\n"
                     "inline constexpr int kFrames = {};\ninline constexpr int kToolFrame = {};  // the tool's index\n",
                     nf, nf + 1 + static_cast<int>(m.frames.size()), nf);
    b += m.floating() ? "\n// The velocity coordinates' names (qd): the base's twist, then the joints base to tip.\n"
                      : "\n// Joint names, base to tip (the independent coordinates q).\n";
    b += "inline constexpr const char* kJointNames[kDof] = {";
    for (int i = 0; i < nv; ++i) b += fmt::format("{}\"{}\"", i ? ", " : "", joint_names[static_cast<std::size_t>(i)]);
    b += "};\n";
    b += m.floating() ? "// true for the coordinates in metres (the base's linear velocity, prismatic joints), false for radians.\n"
                      : "// true for prismatic joints (coordinate in metres), false for revolute (radians).\n";
    b += "inline constexpr bool kPrismatic[kDof] = {";
    for (int i = 0; i < nv; ++i) {
      const bool metres = m.floating() && i < 6 ? i < 3
                                                : m.joints[static_cast<std::size_t>(ind[static_cast<std::size_t>(i - (m.floating() ? 6 : 0))])].type ==
                                                      model::JointType::kPrismatic;
      b += fmt::format("{}{}", i ? ", " : "", metres ? "true" : "false");
    }
    b += "};\n";
    if (m.coupled()) {
      // θ_j of every chain joint in the coordinates q, when they are not the joints' own.
      b += "// Coupled joints: the chain's joint positions in the coordinates q (mimic joints have none).\n";
      auto qname = [&](int joint) {
        const auto k = std::find(ind.begin(), ind.end(), joint) - ind.begin();
        return fmt::format("q[{}] ({})", k + (m.floating() ? 7 : 0), m.joints[static_cast<std::size_t>(joint)].name);
      };
      for (int i = 0; i < nf; ++i) {
        const model::Coupling& c = m.joints[static_cast<std::size_t>(i)].coupling;
        if (c.master < 0 && c.plus.empty()) continue;
        std::string rhs = c.master < 0 ? qname(i) : fmt::format("{} * {}", literal(c.multiplier), qname(c.master));
        for (const auto& [k, a] : c.plus) rhs += fmt::format(" + {} * {}", literal(a), qname(k));
        if (c.master >= 0 && c.offset != 0.0) rhs += " + " + literal(c.offset);
        b += fmt::format("//   {} = {}\n", m.joints[static_cast<std::size_t>(i)].name, rhs);
      }
    }
    b += fmt::format("// true when the joints branch (M has structural zeros between the branches).\ninline constexpr bool kKinematicTree = {};\n",
                     m.is_tree() ? "true" : "false");
    // A tree's M: which entries the kernel computes, as known here (the final kernel's outputs that
    // are the constant 0 are the coordinates on different branches).
    if (const ir::Kernel* M = ks.find("mass_matrix"); m.is_tree() && M && !M->name.empty()) {
      std::vector<int> nonzero(static_cast<std::size_t>(nv * nv), 1);
      for (const ir::Output& o : M->outputs)
        if (o.array == "M" && o.index >= 0 && o.index < nv * nv) nonzero[static_cast<std::size_t>(o.index)] = M->graph.is_const(o.node, 0) ? 0 : 1;
      int count = 0;
      for (int x : nonzero) count += x;
      b += fmt::format("// M's structure (mass_matrix(), row-major as M): 1 where the kernel computes the entry, 0 where it\n"
                       "// is zero at every q (stored, never computed): the two coordinates are on different branches,\n"
                       "// or the geometry makes it vanish.\n"
                       "inline constexpr int kMassMatrixNonzeros = {};  // of kDof * kDof = {}\n"
                       "inline constexpr unsigned char kMassMatrixStructure[kDof * kDof] = {{\n", count, nv * nv);
      for (int r = 0; r < nv; ++r) {
        b += "   ";
        for (int c = 0; c < nv; ++c) b += fmt::format(" {},", nonzero[static_cast<std::size_t>(r * nv + c)]);
        b += fmt::format("  // {}\n", joint_names[static_cast<std::size_t>(r)]);
      }
      b += "};\n";
    }
    // Frame names and indices: links, the tool, named frames (identifiers made of the names).
    b += "\n// Frame names, in transforms() order.\ninline constexpr const char* kFrameNames[kFrames] = {";
    for (std::size_t i = 0; i < frame_names.size(); ++i) b += fmt::format("{}\"{}\"", i ? ", " : "", frame_names[i]);
    b += "};\n// Frame indices by name: T + 16 * frame::NAME is that frame's pose in transforms()' output.\nnamespace frame {\n";
    std::set<std::string> used;
    for (std::size_t i = 0; i < frame_names.size(); ++i) {
      std::string id = model::identifier_of(frame_names[i], "f_");
      while (!used.insert(id).second) id += '_';
      b += fmt::format("inline constexpr int {} = {};\n", id, i);
    }
    b += "}  // namespace frame\n";
    b += fmt::format("\n// true when the kernels take a trailing `const Params& p`.\ninline constexpr bool kHasParams = {};\n", hp ? "true" : "false");
    if (hp) {
      b += "\n// Symbolic parameters: runtime inputs of every kernel (defaults: the model's values).\nstruct Params {\n";
      for (const auto& [name, v] : params) b += fmt::format("  {} {} = {};\n", real.real(), name, real.literal(v));
      if (!derived.empty()) {
        b += fmt::format("  // Derived by update_params() from the values above; the defaults match them.\n  {} d[{}] = {{\n", real.real(), derived.size());
        for (std::size_t i = 0; i < derived.size(); ++i) {
          auto note = slot_notes.find(static_cast<int>(i));
          b += fmt::format("      {},  // d[{}] = {}\n", real.literal(derived[i]), i, note == slot_notes.end() ? "?" : note->second);
        }
        b += "  };\n";
      }
      b += "};\n";
    } else {
      b += "// The model has no symbolic parameters; Params exists for generic code only.\nstruct Params {};\n";
    }
    if ((!opt.std_trig && !opt.tree) || opt.batch) b += sin_cos_source(real);
    bool lanes = false;
    for (const ir::Kernel& k : ks.kernels) lanes |= !opt.tree && !real.single && !k.name.empty() && ir::has_lanes(k);
    if (lanes) b += pair_source(real);
    b += "\n// Recomputes the parameter-only terms (Params::d) after any change to a Params member; call it\n"
         "// outside the control cycle. The kernels read them instead of recomputing them each cycle.\n"
         "void update_params(Params& p) noexcept;\n";
    b += "\n" + nsp.close;
    file(m.name + "_model.hpp", b);
  }
  struct Family {
    std::string suffix;
    std::vector<const ir::Kernel*> kernels;
  };
  // Every file exists whichever optional kernels were chosen (build scripts can list them); a
  // family whose kernels were all left out is an empty header.
  std::vector<Family> fams;
  for (const std::string& f : kernels::families()) {
    fams.push_back({f, {}});
    for (const KernelSpec& s : kernels::kernel_registry())
      if (s.family == f && !s.alternative_of && ks.find(s.name)) fams.back().kernels.push_back(ks.find(s.name));
  }

  for (const Family& f : fams) {
    std::string hdr = m.name + "_" + f.suffix + ".hpp";
    std::string h = fmt::format("#pragma once\n\n#include \"{}_model.hpp\"\n\n{}\n", m.name, nsp.open);
    if (f.kernels.empty()) h += "// (none of this family's kernels was generated: see gendyn --kernels)\n";
    if (f.suffix == "regressor" && !f.kernels.empty()) h += base_parameter_table(ks.base, real);
    if (f.suffix == "kinematics") h += ik_constants(ks);
    for (const ir::Kernel* k : f.kernels) h += kernel_doc(kernels::spec(k->name)) + signature(kernels::spec(k->name), hp, real) + ";\n";
    h += "\n" + nsp.close;
    file(hdr, h);
    std::string c = fmt::format("#include \"{}\"\n\n#include <cmath>\n\n{}\n", hdr, nsp.open);
    for (std::size_t i = 0; i < f.kernels.size(); ++i)
      c += (i ? "\n" : "") + definition(*f.kernels[i], hp, m.is_tree(), opt, body_options(*f.kernels[i]));
    if (f.suffix == "dynamics") {
      std::string body = ks.update_params.outputs.empty() ? "  (void)p;\n" : BodyEmitter(ks.update_params, body_options(ks.update_params)).run();
      c += "\n// p.d[k]: the terms of the kernels that depend on Params only (see Params::d).\n"
           "void update_params(Params& p) noexcept {\n" + body + "}\n";
    }
    c += "\n" + nsp.close;
    file(m.name + "_" + f.suffix + ".cpp", c);
  }
  // The batched kernels (gendyn --batch): every generated kernel over n states; otherwise the two
  // files say how to get them (the file list is the same either way).
  std::vector<const ir::Kernel*> all;  // every generated kernel, in the families' order
  for (const Family& f : fams) all.insert(all.end(), f.kernels.begin(), f.kernels.end());
  {
    std::string h = fmt::format("#pragma once\n\n#include <cstddef>\n\n#include \"{}_model.hpp\"\n", m.name);
    if (opt.batch)  // their constants (kIkSolutions, kNumBaseParams, ...)
      for (const Family& f : fams) h += fmt::format("#include \"{}_{}.hpp\"\n", m.name, f.suffix);
    h += "\n" + nsp.open;
    std::string c = fmt::format("#include \"{}_batch.hpp\"\n\n#include <cassert>\n#include <cmath>\n#include <cstdint>\n#include <cstring>\n\n{}",
                                m.name, nsp.open);
    if (!opt.batch) {
      h += "\n// (no batched kernels: gendyn --batch generates them)\n";
    } else {
      h += "namespace batch {\n\n" + batch_header_source(real) + "\n";
      std::string support = batch_support_source(real);
      support.replace(support.find("NAMESPACE"), 9, ns);
      c += "namespace batch {\n\n" + support;
      for (const ir::Kernel* k : all) {
        h += "\n" + kernel_doc(kernels::spec(k->name)) + batch_signature(kernels::spec(k->name), hp, real) + ";\n";
        c += "\n" + batch_definition(*k, hp, body_options(*k));
      }
      h += batch_kernel_table(ks, hp, real);
      h += "\n}  // namespace batch\n";
      c += "\n}  // namespace batch\n";
    }
    file(m.name + "_batch.hpp", h + nsp.close);
    file(m.name + "_batch.cpp", c + nsp.close);
  }
  // Eigen overloads, with the headers of the families that have one (the core kernels' or the
  // registry's `eigen`).
  {
    std::string pa = hp ? ", const Params& p" : "", pc = hp ? ", p" : "";
    std::vector<std::string> with_eigen;
    for (const KernelSpec& s : kernels::kernel_registry())
      if ((s.core || s.eigen) && std::find(with_eigen.begin(), with_eigen.end(), s.family) == with_eigen.end()) with_eigen.push_back(s.family);
    std::sort(with_eigen.begin(), with_eigen.end());
    std::string eigen_includes;
    for (const std::string& f : with_eigen) eigen_includes += fmt::format("#include \"{}_{}.hpp\"\n", m.name, f);
    std::string b = fmt::format(
        "#pragma once\n// Thin Eigen overloads of the array kernels.\n\n#include <Eigen/Core>\n#include <array>\n\n{6}\n{1}\n"
        "using Vector = Eigen::Matrix<@real@, kDof, 1>;\n"
        "using Configuration = Eigen::Matrix<@real@, kNq, 1>;  // q (Vector but on a floating base)\n"
        "using Matrix = Eigen::Matrix<@real@, kDof, kDof, Eigen::RowMajor>;\n"
        "using Transform = Eigen::Matrix<@real@, 4, 4, Eigen::RowMajor>;\n"
        "// Row-major like the kernels' buffers (a single column is the same either way; Eigen insists on ColMajor).\n"
        "using Jacobian = Eigen::Matrix<@real@, 6, kDof, kDof == 1 ? Eigen::ColMajor : Eigen::RowMajor>;\n\n"
        "inline std::array<Transform, kFrames> transforms(const Configuration& q{2}) noexcept {{\n"
        "  std::array<Transform, kFrames> T;\n  @real@ raw[16 * kFrames];\n  transforms(q.data(), raw{3});\n"
        "  for (int i = 0; i < kFrames; ++i) T[static_cast<std::size_t>(i)] = Eigen::Map<const Transform>(raw + 16 * i);\n  return T;\n}}\n\n"
        "inline Matrix mass_matrix(const Configuration& q{2}) noexcept {{\n  Matrix M;\n  mass_matrix(q.data(), M.data(){3});\n  return M;\n}}\n\n"
        "inline Vector gravity(const Configuration& q{2}) noexcept {{\n  Vector G;\n  gravity(q.data(), G.data(){3});\n  return G;\n}}\n\n"
        "inline Vector inverse_dynamics(const Configuration& q, const Vector& qd, const Vector& qdd{2}) noexcept {{\n"
        "  Vector tau;\n  inverse_dynamics(q.data(), qd.data(), qdd.data(), tau.data(){3});\n  return tau;\n}}\n\n"
        "inline void dynamics(const Configuration& q, const Vector& qd, const @vec3@& base_acc, const @vec3@& f_ext,\n"
        "                     const @vec3@& m_ext, Matrix& M, Vector& V, Vector& G, Vector& F{2}) noexcept {{\n"
        "  dynamics(q.data(), qd.data(), base_acc.data(), f_ext.data(), m_ext.data(), M.data(), V.data(), G.data(), F.data(){3});\n}}\n\n{5}{4}",
        m.name, nsp.open, pa, pc, nsp.close, optional_eigen(ks, pa, pc), eigen_includes);
    if (opt.batch) {  // the batched kernels on Eigen matrices whose data() is the batch layout
      b.insert(b.find("\n", b.find("#include <array>")) + 1, fmt::format("#include <cstddef>\n\n#include \"{}_batch.hpp\"\n", m.name));
      std::string e = nsp.open + "namespace batch {\n\n"
          "// A batch argument as an Eigen matrix: padded(n) rows (one per state), a column per entry of the\n"
          "// single-state array (column-major: its data() is the batch layout). states(n, kDof) makes one.\n"
          "using States = Eigen::Matrix<@real@, Eigen::Dynamic, Eigen::Dynamic>;\n"
          "inline States states(std::size_t n, Eigen::Index entries) { return States(static_cast<Eigen::Index>(padded(n)), entries); }\n\n"
          "// The batched kernels on States: inputs of padded(n) x entries (asserted), outputs resized to that\n"
          "// when they are not (the only allocation; not for inside a control loop, then).\n";
      for (const ir::Kernel* k : all) {
        const KernelSpec& s = kernels::spec(k->name);
        std::string params, checks, args;
        for (const kernels::Arg& a : s.args) {
          const std::string entries = entries_of(a);
          params += fmt::format(", {} {}", a.output ? "States&" : "const States&", a.name);
          if (a.output)
            checks += fmt::format("  if ({0}.rows() != rows || {0}.cols() != {1}) {0}.resize(rows, {1});\n", a.name, entries);
          else
            checks += fmt::format("  eigen_assert({0}.rows() == rows && {0}.cols() == {1});\n", a.name, entries);
          args += fmt::format(", {}.data()", a.name);
        }
        e += fmt::format("inline void {}(std::size_t n{}{}) {{\n  const auto rows = static_cast<Eigen::Index>(padded(n));\n{}  {}(n{}{});\n}}\n\n",
                         s.name, params, pa, checks, s.name, args, pc);
      }
      b += "\n" + e + "}  // namespace batch\n" + nsp.close;
    }
    b = real.fill(b, {{"@vec3@", real.single ? "Eigen::Vector3f" : "Eigen::Vector3d"}});
    file(m.name + "_eigen.hpp", b);
  }
  {
    // A binding with one signature for every model (the runtime is a template over it): kernels
    // always take a Params, which models without symbolic parameters ignore.
    std::string pc = hp ? ", p" : "", unused = hp ? "" : " (void)p;";
    std::string core;
    for (const char* name : {"transforms", "dynamics", "inverse_dynamics", "mass_matrix", "gravity"})
      core += binding_member(kernels::spec(name), ns, pc, unused);
    std::string binding = real.single ? fmt::format(
        "\n{}\n{}\n// No uniform binding (Kernels) for the runtime's templates: they take double kernels (gendyn --precision\n"
        "// double).\n\n{}", nsp.open, kernel_table(ks, hp, real), nsp.close) : fmt::format(
        "\n{0}\n{7}\n// Uniform binding for generic code: `template <class Model>` uses Model::kDof, Model::Params and\n"
        "// these functions, whatever the model.\nstruct Kernels {{\n"
        "  static constexpr int kDof = {1}::kDof;\n  static constexpr int kNq = {1}::kNq;\n"
        "  static constexpr bool kFloatingBase = {1}::kFloatingBase;\n  static constexpr bool kKinematicTree = {1}::kKinematicTree;\n"
        "  static constexpr int kFrames = {1}::kFrames;\n"
        "  static constexpr int kToolFrame = {1}::kToolFrame;\n  using Params = {1}::Params;\n"
        "{6}"
        "  static void update_params(Params& p) noexcept {{ {1}::update_params(p); }}\n{5}"
        "  using KernelInfo = {1}::KernelInfo;\n  static constexpr int kNumKernels = {1}::kNumKernels;\n"
        "  static constexpr const KernelInfo* kKernelTable = {1}::kKernelTable;\n}};\n\n{4}",
        nsp.open, ns, pc, unused, nsp.close, optional_binding(ks, ns, pc, unused), core, kernel_table(ks, hp, real));
    std::vector<std::string> headers{"model", "batch"};
    headers.insert(headers.end(), kernels::families().begin(), kernels::families().end());
    std::sort(headers.begin(), headers.end());
    std::string umbrella_includes;
    for (const std::string& h : headers) umbrella_includes += fmt::format("#include \"{}_{}.hpp\"\n", m.name, h);
    std::string b = fmt::format(
        "#pragma once\n// Umbrella header: every kernel of model {0}.\n\n{1}"
        "\n#if defined(GENDYN_WITH_EIGEN) || (!defined(GENDYN_NO_EIGEN) && __has_include(<Eigen/Core>))\n"
        "#include \"{0}_eigen.hpp\"\n#endif\n",
        m.name, umbrella_includes);
    file(m.name + ".hpp", b + binding);
  }
  return files;
}

}  // namespace gendyn::emit
