#include "gendyn/passes/fold_constants.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <unordered_map>

#include "gendyn/ir/rewrite.hpp"
#include "gendyn/passes/count_ops.hpp"

namespace gendyn::passes {
namespace {

using ir::Graph;
using ir::Node;
using ir::NodeId;
using ir::Op;

constexpr std::size_t kMaxLabel = 60;

// Canonical operand order that does not depend on node ids (see Graph::structural_less).
void canonical_sort(const Graph& g, std::vector<NodeId>::iterator b, std::vector<NodeId>::iterator e) {
  std::sort(b, e, [&](NodeId x, NodeId y) { return g.structural_less(x, y); });
}

std::string label_text(const Graph& g, NodeId c) {
  const std::string& l = g.label(c);
  if (!l.empty()) return l;
  return fmt::format("{:.6g}", g.node(c).value);
}

bool plain_number(const Graph& g, NodeId c) { return g.label(c).empty(); }

// A constant's note as part of a longer one: a note that names the fields a quantity fills
// ("T1.viscous+ = T1.viscous- = f1") says nothing true of a multiple of it, so only its label
// ("f1") goes on.
std::string origin(const Graph& g, NodeId c) {
  const std::string& n = g.note(c);
  return n.find(" = ") == std::string::npos ? n : label_text(g, c);
}

// "-x" for a label x, without piling up signs and parentheses.
std::string negate_label(const std::string& l) {
  if (l.compare(0, 5, "from ") == 0) return l;  // a summary names provenance, not a formula
  if (l.size() > 3 && l.compare(0, 2, "-(") == 0 && l.back() == ')') return l.substr(2, l.size() - 3);
  bool sum = l.find_first_of("+-", 1) != std::string::npos;
  if (!l.empty() && l[0] == '-' && !sum) return l.substr(1);
  if (sum) return l.front() == '(' && l.back() == ')' ? "-" + l : "-(" + l + ")";
  return "-" + l;
}

// Constants in an order that does not depend on how the operands arrived (GiNaC orders terms
// by hash values that vary from run to run): floating-point sums and products of them, and
// the labels joined from them, are then the same bytes every run.
std::vector<NodeId> sorted_consts(const Graph& g, std::vector<NodeId> c) {
  std::sort(c.begin(), c.end(), [&](NodeId x, NodeId y) {
    double vx = g.node(x).value, vy = g.node(y).value;
    if (vx != vy) return vx < vy;
    return g.label(x) < g.label(y);
  });
  return c;
}

// A note too long to help a reader, cut down to the model quantities it names, in order of
// appearance: "from a2, forearm.mass, forearm.com.z, ...".
std::string summary(const std::string& text) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < text.size();) {
    if (!(std::isalpha(static_cast<unsigned char>(text[i])) || text[i] == '_')) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_' || text[j] == '.')) ++j;
    std::string name = text.substr(i, j - i);
    if (name != "from" && std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    i = j;
  }
  std::string out = "from";
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (out.size() + names[k].size() + 2 > kMaxLabel) return out + ", ...";
    out += (k ? ", " : " ") + names[k];
  }
  return out;
}

// A constant whose label combines the labels of what it came from, when those are short.
NodeId folded(Graph& g, double v, std::vector<NodeId> from, const char* sep) {
  from = sorted_consts(g, std::move(from));
  bool any_label = false;
  for (NodeId f : from) any_label = any_label || !plain_number(g, f);
  if (!any_label) return g.constant(v);
  // The label (identity: what the passes see) and the note (what a reader sees) are built the
  // same way, the note from the operands' notes; a long label becomes "folded", a long note the
  // list of model quantities it came from.
  std::string label, note;
  bool product = std::string(sep) == "*", negative = false;
  for (NodeId f : from) {
    if (product && plain_number(g, f) && g.node(f).value == 1.0) continue;
    if (product && plain_number(g, f) && g.node(f).value == -1.0) {
      negative = !negative;
      continue;
    }
    auto join = [&](std::string& out, const std::string& t) {
      bool paren = product && t.find_first_of("+-", 1) != std::string::npos;
      out += (out.empty() ? "" : sep) + (paren ? "(" + t + ")" : t);
    };
    join(label, label_text(g, f));
    const std::string t = plain_number(g, f) ? label_text(g, f) : origin(g, f);
    // The note reads "a - b", not "a + -b" (the label, the constant's identity, stays as it is).
    if (!product && !note.empty() && t.size() > 1 && t[0] == '-') note += " - " + t.substr(1);
    else join(note, t);
  }
  if (negative) {
    label = negate_label(label);
    note = negate_label(note);
  }
  if (label.size() > kMaxLabel) label = "folded";  // too long to help a reader
  if (note.size() > kMaxLabel || note.find("from ") != std::string::npos) note = summary(note);
  return g.constant(v, label, note);
}

// A sum of constants that cancels to within its own rounding error (|Σ cᵢ| ≤ 8ε Σ|cᵢ|) is taken
// as zero: evaluated as written, the terms would carry that much error anyway, and the residue
// (a 1e-20 coefficient from two products that agree but for rounding) is noise that costs
// operations and breaks the symmetry between a left and a right limb (passes/pair_lanes.hpp).
bool cancelled(double sum, double size) { return std::abs(sum) <= 8 * std::numeric_limits<double>::epsilon() * size; }

struct Folder {
  const ir::RewriteCtx& c;
  Graph& g;
  const Node& orig;
  bool flatten_shared;  // flatten shared products into scaled ones (the canonical, flat form)
  const std::vector<int>& divisions_by;  // per node of `in`: how many a/x (a ≠ 1) divide by it

  bool single_use(std::size_t arg_index) const { return c.uses[orig.args[arg_index]] == 1; }
  const Node& n(NodeId id) const { return g.node(id); }
  bool is_const(NodeId id) const { return n(id).op == Op::kConst; }

  // -c, keeping the origin of a labelled constant ("-T1.band_velocity"): a negated model
  // quantity must still say which one it is.
  NodeId negated_constant(NodeId c) const {
    if (plain_number(g, c)) return g.constant(-n(c).value);
    return g.constant(-n(c).value, negate_label(label_text(g, c)), negate_label(origin(g, c)));
  }

  // Splits `id` into (coefficient constants, rest) where id = coef * rest. Returns true when
  // rest is a product made here from the term's own factors, false when it is an existing node.
  bool split_term(NodeId id, std::vector<NodeId>& coefs, NodeId& rest) const {
    const Node& t = n(id);
    if (t.op == Op::kNeg) {
      const bool fresh = split_term(t.args[0], coefs, rest);
      coefs.push_back(g.constant(-1));
      return fresh;
    }
    if (t.op == Op::kMul) {
      std::vector<NodeId> others;
      for (NodeId a : t.args) (is_const(a) ? coefs : others).push_back(a);
      if (!coefs.empty()) {
        rest = others.size() == 1 ? others[0] : g.make(Op::kMul, others);
        return others.size() > 1;
      }
    }
    rest = id;
    return false;
  }

  // coef * rest. A product made here is flattened into it (one n-ary product); an existing one is
  // not, since it may be shared and flattening would compute it again.
  NodeId scaled(double coef, NodeId coef_node, NodeId rest, bool flatten_rest) {
    if (coef == 1.0) return rest;
    if (coef == -1.0) return g.neg(rest);
    std::vector<NodeId> f{coef_node};
    if ((flatten_rest || flatten_shared) && n(rest).op == Op::kMul) f.insert(f.end(), n(rest).args.begin(), n(rest).args.end());
    else f.push_back(rest);
    canonical_sort(g, f.begin() + 1, f.end());
    return g.make(Op::kMul, f);
  }

  NodeId sum() {
    std::vector<NodeId> terms;
    for (std::size_t i = 0; i < c.args.size(); ++i) {
      NodeId a = c.args[i];
      if (n(a).op == Op::kAdd && single_use(i)) terms.insert(terms.end(), n(a).args.begin(), n(a).args.end());
      else terms.push_back(a);
    }
    double k = 0;
    std::vector<NodeId> kparts;
    std::vector<NodeId> order;
    std::unordered_map<NodeId, std::vector<NodeId>> coef_of;  // rest -> coefficient constants (summed)
    std::unordered_map<NodeId, bool> fresh_of;                 // rest -> made here by every term
    for (NodeId t : terms) {
      if (is_const(t)) {
        kparts.push_back(t);
        continue;
      }
      std::vector<NodeId> coefs;
      NodeId rest = t;
      const bool fresh = split_term(t, coefs, rest);
      auto [it, inserted] = fresh_of.emplace(rest, fresh);
      if (!inserted) it->second = it->second && fresh;
      coefs = sorted_consts(g, coefs);
      double v = 1;
      for (NodeId f : coefs) v *= n(f).value;
      NodeId cn = coefs.empty() ? g.constant(1) : (coefs.size() == 1 ? coefs[0] : folded(g, v, coefs, "*"));
      if (!coef_of.count(rest)) order.push_back(rest);
      coef_of[rest].push_back(cn);
    }
    std::vector<NodeId> out;
    for (NodeId rest : order) {
      const auto cs = sorted_consts(g, coef_of[rest]);
      double v = 0, size = 0;
      for (NodeId f : cs) {
        v += n(f).value;
        size += std::abs(n(f).value);
      }
      if (cancelled(v, size)) continue;
      NodeId cn = cs.size() == 1 ? cs[0] : folded(g, v, cs, " + ");
      out.push_back(scaled(v, cn, rest, fresh_of[rest]));
    }
    kparts = sorted_consts(g, kparts);
    double ksize = 0;
    for (NodeId t : kparts) {
      k += n(t).value;
      ksize += std::abs(n(t).value);
    }
    if (!cancelled(k, ksize)) out.push_back(kparts.size() == 1 ? kparts[0] : folded(g, k, kparts, " + "));
    if (out.empty()) return g.constant(0);
    if (out.size() == 1) return out[0];
    canonical_sort(g, out.begin(), out.end());
    return g.make(Op::kAdd, out);
  }

  // x · (a/x) → a and x · x⁻¹ → 1 among the factors of one product (x ≠ 0 is assumed, as any
  // computer-algebra system does).
  void cancel_reciprocals(std::vector<NodeId>& factors) {
    for (std::size_t i = 0; i < factors.size(); ++i) {
      const Node& d = n(factors[i]);
      if (d.op != Op::kDiv) continue;
      auto it = std::find(factors.begin(), factors.end(), d.args[1]);
      if (it == factors.end()) continue;
      const NodeId num = d.args[0];
      const std::size_t j = static_cast<std::size_t>(it - factors.begin());
      factors[i] = num;
      factors.erase(factors.begin() + static_cast<std::ptrdiff_t>(j));
      if (j < i) --i;
      if (is_const(num) && n(num).value == 1.0) {  // x · (1/x): nothing left of the pair
        factors.erase(factors.begin() + static_cast<std::ptrdiff_t>(i));
      }
      i = static_cast<std::size_t>(-1);  // rescan: a cancelled pair can expose another
    }
  }

  NodeId product(const std::vector<NodeId>& in_args, const std::vector<bool>& may_flatten) {
    std::vector<NodeId> work, factors, consts;
    for (std::size_t i = 0; i < in_args.size(); ++i) {
      NodeId a = in_args[i];
      if (n(a).op == Op::kMul && may_flatten[i]) work.insert(work.end(), n(a).args.begin(), n(a).args.end());
      else work.push_back(a);
    }
    bool negate = false;
    double mag = 1;  // product of the constants other than ±1
    for (NodeId a : work) {
      while (n(a).op == Op::kNeg) {
        negate = !negate;
        a = n(a).args[0];
      }
      if (is_const(a)) {
        double v = n(a).value;
        if (v == 0.0) return g.constant(0);
        if (v == -1.0) negate = !negate;
        else if (v != 1.0) consts.push_back(a);
        continue;
      }
      factors.push_back(a);
    }
    cancel_reciprocals(factors);
    consts = sorted_consts(g, consts);
    for (NodeId cst : consts) mag *= n(cst).value;
    canonical_sort(g, factors.begin(), factors.end());
    NodeId cn = consts.empty() ? g.constant(1) : (consts.size() == 1 ? consts[0] : folded(g, mag, consts, "*"));
    NodeId r;
    if (factors.empty()) r = cn;
    else r = factors.size() == 1 ? scaled(mag, cn, factors[0], false) : scaled(mag, cn, g.make(Op::kMul, factors), true);
    if (!negate) return r;
    if (is_const(r)) return negated_constant(r);
    // The sign stays a negation so the constant keeps the model's value and label.
    return n(r).op == Op::kNeg ? n(r).args[0] : g.neg(r);
  }

  NodeId run() {
    const auto& a = c.args;
    switch (orig.op) {
      case Op::kAdd: return sum();
      case Op::kMul: {
        std::vector<bool> fl(a.size());
        for (std::size_t i = 0; i < a.size(); ++i) fl[i] = single_use(i);
        return product(a, fl);
      }
      case Op::kNeg:
        // A plain number: labelled, −c would stay apart from equal plain numbers and change what
        // later passes share (forward_dynamics_aba's counts move, both ways). Friction's −v_b,
        // the negated constant a reader must recognise, comes labelled from lowering.
        if (is_const(a[0])) return g.constant(-n(a[0]).value);
        if (n(a[0]).op == Op::kNeg) return n(a[0]).args[0];
        return g.neg(a[0]);
      case Op::kDiv: {
        NodeId num = a[0], den = a[1];
        if (num == den) return g.constant(1);
        if (is_const(num) && n(num).value == 0.0) return g.constant(0);
        if (is_const(den)) {
          double r = 1.0 / n(den).value;
          NodeId rc = plain_number(g, den) ? g.constant(r) : g.constant(r, "1/(" + label_text(g, den) + ")", "1/(" + origin(g, den) + ")");
          return product({num, rc}, {false, false});
        }
        bool neg = false;
        while (n(num).op == Op::kNeg) { neg = !neg; num = n(num).args[0]; }
        while (n(den).op == Op::kNeg) { neg = !neg; den = n(den).args[0]; }
        // A divisor shared by several quotients: one reciprocal, then products (k divisions
        // become one division and k multiplications).
        const bool unit = is_const(num) && n(num).value == 1.0;
        NodeId q = !unit && divisions_by[orig.args[1]] > 1 ? product({num, g.div(g.constant(1), den)}, {false, false}) : g.div(num, den);
        return neg ? g.neg(q) : q;
      }
      case Op::kPow: {
        int e = orig.ival;
        NodeId b = a[0];
        if (e == 0) return g.constant(1);
        if (e == 1) return b;
        if (is_const(b)) return g.constant(std::pow(n(b).value, e));
        if (n(b).op == Op::kNeg) {
          NodeId p = g.pow(n(b).args[0], e);
          return e % 2 == 0 ? p : g.neg(p);
        }
        if (n(b).op == Op::kPow) return g.pow(n(b).args[0], e * n(b).ival);
        return g.pow(b, e);
      }
      case Op::kSin:
        if (is_const(a[0])) return g.constant(std::sin(n(a[0]).value));
        if (n(a[0]).op == Op::kNeg) return g.neg(g.sin(n(a[0]).args[0]));
        return g.sin(a[0]);
      case Op::kCos:
        if (is_const(a[0])) return g.constant(std::cos(n(a[0]).value));
        if (n(a[0]).op == Op::kNeg) return g.cos(n(a[0]).args[0]);
        return g.cos(a[0]);
      case Op::kSqrt:
        if (is_const(a[0])) return g.constant(std::sqrt(n(a[0]).value));
        return g.sqrt(a[0]);
      case Op::kSelect:
        if (is_const(a[0])) return n(a[0]).value > 0 ? a[1] : a[2];
        if (a[1] == a[2]) return a[1];
        return g.select(a[0], a[1], a[2]);
      case Op::kAtan2:
        if (is_const(a[0]) && is_const(a[1])) return g.constant(std::atan2(n(a[0]).value, n(a[1]).value));
        return g.atan2(a[0], a[1]);
      default: return ir::copy_node(c);
    }
  }
};

}  // namespace

namespace {

ir::Kernel fold_once(const ir::Kernel& in, bool flatten_shared) {
  std::vector<int> divisions_by(in.graph.size(), 0);
  for (NodeId id : ir::topo_order(in)) {
    const Node& d = in.graph.node(id);
    const Node* num = d.op == Op::kDiv ? &in.graph.node(d.args[0]) : nullptr;
    if (num && !(num->op == Op::kConst && num->value == 1.0)) ++divisions_by[d.args[1]];
  }
  return ir::rebuild(in, [&](const ir::RewriteCtx& c) {
    Folder f{c, c.out, in.graph.node(c.orig), flatten_shared, divisions_by};
    return f.run();
  });
}

// Cheap structural fingerprint: reachable size and the outputs' structural hashes.
std::vector<std::uint64_t> fingerprint(const ir::Kernel& k) {
  std::vector<std::uint64_t> f{ir::topo_order(k).size()};
  for (const auto& o : k.outputs) f.push_back(k.graph.shash(o.node));
  return f;
}

// One round can enable another (a term cancels, so a shared sum becomes single-use and may be
// flattened): iterate to a fixed point so the pass is idempotent.
ir::Kernel fold_to_fixed_point(const ir::Kernel& in, bool flatten_shared) {
  constexpr int kMaxRounds = 16;
  ir::Kernel cur = fold_once(in, flatten_shared);
  for (int i = 0; i < kMaxRounds; ++i) {
    ir::Kernel next = fold_once(cur, flatten_shared);
    bool same = fingerprint(next) == fingerprint(cur);
    cur = std::move(next);
    if (same) break;
  }
  return cur;
}

}  // namespace

// The flat form (every constant multiple a single n-ary product) is the canonical one: equal
// products become one node and later passes see whole factor lists. But flattening a product
// that is shared computes it again, and after `factor` that can cost more than it saves; then
// shared products are kept whole. (If that too costs more than the input, the pipeline's rule
// keeps the input: passes/pipeline.hpp, run_pass.)
ir::Kernel fold_constants(const ir::Kernel& in) {
  ir::Kernel flat = fold_to_fixed_point(in, true);
  if (cost(flat) <= cost(in)) return flat;
  return fold_to_fixed_point(in, false);
}

}  // namespace gendyn::passes
