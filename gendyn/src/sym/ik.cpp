#include "gendyn/sym/ik.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "gendyn/sym/lower.hpp"

namespace gendyn::sym {
namespace {

using GiNaC::ex;
using GiNaC::ex_to;
using GiNaC::exmap;
using GiNaC::is_a;
using GiNaC::matrix;
using GiNaC::numeric;
using GiNaC::symbol;

constexpr int kSamples = 4;  // random configurations every step is checked at

// Thrown when the search has spent its budget; run() turns it into the plan's reason.
struct Exhausted {
  std::string why;
};

matrix identity4() {
  matrix I(4, 4);
  for (unsigned i = 0; i < 4; ++i) I(i, i) = 1;
  return I;
}

// Inverse of a rigid transform [R p; 0 1]: [Rᵀ −Rᵀp; 0 1] (no cancellation needed).
matrix rigid_inverse(const matrix& T) {
  matrix r(4, 4);
  for (unsigned i = 0; i < 3; ++i) {
    ex p = 0;
    for (unsigned k = 0; k < 3; ++k) {
      r(i, k) = T(k, i);
      p -= T(k, i) * T(k, 3);
    }
    r(i, 3) = p;
  }
  r(3, 3) = 1;
  return r;
}

// A cut of the factor list: before factor `pos` (0 … 3n+1).
std::string cut_name(const model::RobotModel& m, int pos) {
  const int n = m.dof();
  if (pos == 0) return "the base";
  if (pos == 3 * n + 1) return "the tool";
  const int j = (pos - 1) / 3;
  const std::string& name = m.joints[static_cast<std::size_t>(j)].name;
  return (pos - 1) % 3 == 0 ? "before " + name + "'s motion" : "after " + name + "'s motion";
}

struct Equation {
  ex e;  // = 0
  std::string source;
  std::set<int> joints;  // joints whose variables occur
  std::size_t size = 0;  // terms, for preferring the simpler of two equations
};

std::size_t terms(const ex& e) { return is_a<GiNaC::add>(e) ? e.nops() : (e.is_zero() ? 0 : 1); }

class Solver {
 public:
  Solver(const model::RobotModel& m, const Derivation& d, const IkOptions& opt)
      : m_(m), d_(d), n_(d.dof), opt_(opt), start_(std::chrono::steady_clock::now()) {}

  IkPlan run() {
    try {
      search();
    } catch (const Exhausted& e) {
      plan_.solved = false;
      plan_.budget_exhausted = true;
      plan_.reason = e.why;
      plan_.steps.clear();
    }
    plan_.work = work_;
    return plan_;
  }

 private:
  void search() {
    plan_.position_only = n_ <= 3;
    make_symbols();
    make_samples();
    build_pool();
    std::vector<bool> known(static_cast<std::size_t>(n_), false);
    for (int solved = 0; solved < n_; ++solved) {
      std::optional<IkStep> step = best_step(known);
      if (!step) {
        std::string left;
        for (int j = 0; j < n_; ++j)
          if (!known[static_cast<std::size_t>(j)]) left += (left.empty() ? "" : ", ") + m_.joints[static_cast<std::size_t>(j)].name;
        plan_.reason = fmt::format("no equation of the {} target in a single unknown is left for {} (the chain's cuts give none{})",
                                   plan_.position_only ? "position" : "pose", left,
                                   skipped_ ? fmt::format("; {} products or squared lengths over the size limits were not formed", skipped_)
                                            : "");
        plan_.steps.clear();
        return;
      }
      known[static_cast<std::size_t>(step->joint)] = true;
      plan_.steps.push_back(std::move(*step));
    }
    plan_.solved = true;
    plan_.solutions = 1;
    for (const IkStep& s : plan_.steps) plan_.solutions *= s.branches();
  }

  // Spends `units` of the budget; past it (or past the safety-net time) the search ends.
  void charge(long units) {
    work_ += units;
    if (work_ > opt_.budget)
      // The budget, not the work at the charge that passed it: that depends on which equation the
      // search tried first, which follows GiNaC's term order (memory addresses).
      throw Exhausted{fmt::format("search budget exhausted: {} work units (terms multiplied out; --ik-budget raises it)", opt_.budget)};
    if (++checks_ % 64 == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() > opt_.max_seconds)
      throw Exhausted{fmt::format("search time limit of {} s reached after {} work units", opt_.max_seconds, work_)};
  }

  bool revolute(int j) const { return m_.joints[static_cast<std::size_t>(j)].type == model::JointType::kRevolute; }

  void make_symbols() {
    for (int j = 0; j < n_; ++j) {
      const std::string k = std::to_string(j + 1);
      plan_.c.emplace_back("c" + k);
      plan_.s.emplace_back("s" + k);
      plan_.x.emplace_back("x" + k);
      if (revolute(j)) circle_.emplace(ex(plan_.s.back()), ex(plan_.c.back()));
    }
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) plan_.target.emplace_back(fmt::format("t{}{}", r, c));
    // The whole pose as the target: a tool other than the identity comes off it (T_d · tool⁻¹ targets
    // link frame n), so its rotation's constants never multiply into the cut products. The
    // position-only target cannot: its tool offset would need the target's rotation.
    bool identity = true;
    for (unsigned r = 0; r < 4; ++r)
      for (unsigned c = 0; c < 4; ++c) identity = identity && d_.tool(r, c).is_equal(r == c ? 1 : 0);
    tool_off_ = !plan_.position_only && !identity;
    if (tool_off_) {
      matrix Td = identity4();
      for (unsigned r = 0; r < 3; ++r)
        for (unsigned c = 0; c < 4; ++c) Td(r, c) = plan_.target[r * 4 + c];
      const matrix F = Td.mul(rigid_inverse(d_.tool));
      for (unsigned r = 0; r < 3; ++r)
        for (unsigned c = 0; c < 4; ++c) {
          plan_.frame_target.emplace_back(fmt::format("u{}{}", r, c));
          plan_.frame_target_of.push_back(F(r, c).expand());
        }
    } else {
      plan_.frame_target = plan_.target;
      plan_.frame_target_of.assign(plan_.target.begin(), plan_.target.end());
    }
    big_ = symbol("ik_entry_too_long");
  }

  // Expanded, with s_j² = 1 − c_j²: a canonical form on the circle, so an invariant shows up as
  // an expression free of that joint.
  // (What subs(s² == 1 − c², algebraic) does, term by term: s^k -> s^(k mod 2) (1 − c²)^(k div 2); GiNaC's
  // algebraic pattern matching took most of the search's time.)
  // The terms (1 − c²)^m multiply out into are charged first: squares of long sums have many.
  ex reduce(const ex& e) {
    const ex x = e.expand();
    if (!is_a<GiNaC::add>(x)) return off_circle(x) ? ex(on_circle(x)).expand() : x;
    std::size_t i = 0;
    while (i < x.nops() && !off_circle(x.op(i))) ++i;
    if (i == x.nops()) return x;  // already reduced (most entries: sums of reduced ones)
    long spread = 0;
    for (std::size_t k = i; k < x.nops(); ++k) spread += circle_terms(x.op(k));
    charge(spread);
    GiNaC::exvector out;
    out.reserve(x.nops());
    for (std::size_t k = 0; k < x.nops(); ++k) out.push_back(k < i ? x.op(k) : on_circle(x.op(k)));
    return ex(GiNaC::add(out)).expand();
  }
  // Terms of on_circle(t) multiplied out: (1 − c²)^m has m + 1.
  long circle_terms(const ex& t) const {
    if (is_a<GiNaC::mul>(t)) {
      long n = 1;
      for (std::size_t i = 0; i < t.nops(); ++i) n *= circle_terms(t.op(i));
      return n;
    }
    return off_circle(t) ? ex_to<numeric>(t.op(1)).to_long() / 2 + 1 : 1;
  }
  // A power s_j^k, k ≥ 2, of a revolute joint's sine: the term is not yet reduced.
  bool off_circle(const ex& t) const {
    if (is_a<GiNaC::mul>(t)) {
      for (std::size_t i = 0; i < t.nops(); ++i)
        if (off_circle(t.op(i))) return true;
      return false;
    }
    if (!is_a<GiNaC::power>(t) || !is_a<symbol>(t.op(0)) || !circle_.count(t.op(0))) return false;
    const ex& k = t.op(1);
    return is_a<numeric>(k) && ex_to<numeric>(k).is_integer() && ex_to<numeric>(k).to_long() >= 2;
  }
  ex on_circle(const ex& t) const {
    if (!off_circle(t)) return t;
    if (is_a<GiNaC::power>(t)) {
      const long p = ex_to<numeric>(t.op(1)).to_long();
      return GiNaC::pow(t.op(0), p % 2) * GiNaC::pow(1 - GiNaC::pow(circle_.at(t.op(0)), 2), p / 2);
    }
    GiNaC::exvector f;
    for (std::size_t i = 0; i < t.nops(); ++i) f.push_back(on_circle(t.op(i)));
    return ex(GiNaC::mul(f));
  }

  // The product, reduced, entry by entry. Before an entry is formed its term count is bounded (the
  // products of its summands' term counts) and charged; an entry over max_terms, or one built from
  // such an entry, is not formed but left as the placeholder `big_`, and no equation uses it.
  matrix mul(const matrix& a, const matrix& b) {
    matrix r(a.rows(), b.cols());
    for (unsigned i = 0; i < a.rows(); ++i)
      for (unsigned j = 0; j < b.cols(); ++j) {
        long bound = 0;
        bool big = false;
        for (unsigned k = 0; k < a.cols(); ++k) {
          const ex &x = a(i, k), &y = b(k, j);
          if (x.is_zero() || y.is_zero()) continue;
          if (x.is_equal(big_) || y.is_equal(big_)) big = true;
          bound += static_cast<long>(terms(x) * terms(y));
        }
        if (big || bound > opt_.max_terms) {
          r(i, j) = big_;
          ++skipped_;
          continue;
        }
        charge(bound);
        std::vector<GiNaC::exvector> products;
        for (unsigned k = 0; k < a.cols(); ++k)
          if (!a(i, k).is_zero() && !b(k, j).is_zero()) products.push_back({a(i, k), b(k, j)});
        r(i, j) = reduce(multiply_out(products));
        charge(static_cast<long>(terms(r(i, j))));
      }
    return r;
  }

  matrix motion(int j) const {
    matrix J = identity4();
    const auto u = static_cast<std::size_t>(j);
    if (revolute(j)) {
      J(0, 0) = plan_.c[u];
      J(0, 1) = -plan_.s[u];
      J(1, 0) = plan_.s[u];
      J(1, 1) = plan_.c[u];
    } else {
      J(2, 3) = plan_.x[u];
    }
    return J;
  }

  // Random configurations within the limits, with every symbol's value: the model's constants and
  // parameter defaults, the joints' c, s, x, and the target the configuration reaches.
  void make_samples() {
    std::mt19937_64 rng(0x1c0ffee);
    std::map<std::string, double> defaults(d_.params.begin(), d_.params.end());
    exmap consts;
    for (const auto& [s, info] : d_.symbols) {
      if (info.kind == SymbolInfo::Kind::kConstant) consts[s] = info.value;
      else if (info.input.kind == ir::InputKind::kParam) consts[s] = defaults.at(info.input.name);
    }
    for (int k = 0; k < kSamples; ++k) {
      exmap v = consts, qv = consts;
      for (int j = 0; j < n_; ++j) {
        const auto u = static_cast<std::size_t>(j);
        const model::Limits& lim = m_.joints[u].limits;
        double lo = revolute(j) ? -3.0 : 0.05, hi = revolute(j) ? 3.0 : 0.5;
        if (lim.has_position && std::isfinite(lim.lower.value) && std::isfinite(lim.upper.value) && lim.upper.value > lim.lower.value) {
          lo = std::max(lo, lim.lower.value);
          hi = std::min(hi, lim.upper.value);
          if (hi <= lo) lo = lim.lower.value, hi = lim.upper.value;
        }
        const double q = std::uniform_real_distribution<double>(lo, hi)(rng);
        qv[d_.q[u]] = q;
        const double th = q + value(d_.offset[u], consts);
        v[plan_.c[u]] = std::cos(th);
        v[plan_.s[u]] = std::sin(th);
        v[plan_.x[u]] = th;
      }
      const matrix& T = d_.transforms[static_cast<std::size_t>(n_)];  // the tool frame (link frames 1..n first)
      for (unsigned r = 0; r < 3; ++r)
        for (unsigned c = 0; c < 4; ++c) v[plan_.target[r * 4 + c]] = value(T(r, c), qv);
      if (tool_off_)
        for (std::size_t i = 0; i < 12; ++i) v[plan_.frame_target[i]] = value(plan_.frame_target_of[i], v);
      samples_.push_back(std::move(v));
    }
  }

  // A value at a sample and the sum of its terms' magnitudes: a value far below that size is
  // rounding noise left by cancellation, i.e. zero at that sample.
  struct Num {
    double value = 0, size = 0;
  };
  static Num num(const ex& e, const exmap& at) {
    if (!is_a<GiNaC::add>(e)) {
      const double v = value(e, at);
      return {v, std::abs(v)};
    }
    std::vector<double> v;
    v.reserve(e.nops());
    for (std::size_t i = 0; i < e.nops(); ++i) v.push_back(value(e.op(i), at));
    std::sort(v.begin(), v.end());  // the terms' order, not GiNaC's
    Num r;
    for (double x : v) {
      r.value += x;
      r.size += std::abs(x);
    }
    return r;
  }

  // Every equation holds at the samples by construction; one that does not is a bug here.
  static void check_holds(const Equation& q, const exmap& at) {
    const Num r = num(q.e, at);
    if (std::abs(r.value) > 1e-9 * r.size + 1e-300) throw std::logic_error("ik: a derived equation does not hold: " + q.source);
  }

  // The value of `e` with the symbols of `at`. A sum or product adds or multiplies its operands'
  // values in sorted order, so the rounding (and every decision made on it) does not depend on
  // GiNaC's term order, which follows memory addresses.
  static double value(const ex& e, const exmap& at) {
    using namespace GiNaC;
    double r;
    if (is_a<numeric>(e)) {
      if (!ex_to<numeric>(e).is_real()) throw std::logic_error("ik: expression did not evaluate to a number");
      r = ex_to<numeric>(e).to_double();
    } else if (is_a<symbol>(e)) {
      auto it = at.find(e);
      if (it == at.end() || !is_a<numeric>(it->second)) throw std::logic_error("ik: expression did not evaluate to a number");
      r = ex_to<numeric>(it->second).to_double();
    } else if (is_a<GiNaC::constant>(e)) {
      r = ex_to<numeric>(e.evalf()).to_double();
    } else if (is_a<GiNaC::add>(e) || is_a<GiNaC::mul>(e)) {
      std::vector<double> v;
      v.reserve(e.nops());
      for (std::size_t i = 0; i < e.nops(); ++i) v.push_back(value(e.op(i), at));
      std::sort(v.begin(), v.end());
      const bool sum = is_a<GiNaC::add>(e);
      r = sum ? 0.0 : 1.0;
      for (double x : v) r = sum ? r + x : r * x;
    } else if (is_a<GiNaC::power>(e)) {
      const ex& k = e.op(1);
      const double b = value(e.op(0), at);
      if (is_a<numeric>(k) && ex_to<numeric>(k).is_integer()) {
        const long n = ex_to<numeric>(k).to_long();
        double p = 1.0;
        for (long i = 0; i < std::labs(n); ++i) p *= b;
        r = n < 0 ? 1.0 / p : p;
      } else {
        r = std::pow(b, value(k, at));
      }
    } else if (is_ex_the_function(e, sin)) {
      r = std::sin(value(e.op(0), at));
    } else if (is_ex_the_function(e, cos)) {
      r = std::cos(value(e.op(0), at));
    } else if (is_ex_the_function(e, tan)) {
      r = std::tan(value(e.op(0), at));
    } else {
      throw std::logic_error("ik: expression did not evaluate to a number");
    }
    if (std::isnan(r)) throw std::logic_error("ik: expression did not evaluate to a number");
    return r;
  }

  // False when it was not formed (built from an entry over max_terms).
  bool add_equation(const ex& raw, const std::string& source) {
    if (raw.has(big_)) return false;
    charge(static_cast<long>(terms(raw)));
    ex e = reduce(raw);
    if (e.is_zero()) return true;
    if (!seen_.insert(e).second || !seen_.insert((-e).expand()).second) return true;
    Equation q{e, source, {}, terms(e)};
    for (int j = 0; j < n_; ++j) {
      const auto u = static_cast<std::size_t>(j);
      if (e.has(plan_.c[u]) || e.has(plan_.s[u]) || e.has(plan_.x[u])) q.joints.insert(j);
    }
    if (!q.joints.empty()) pool_.push_back(std::move(q));
    return true;
  }

  // The equations of every pair of cuts (see ik.hpp).
  void build_pool() {
    std::vector<matrix> f;
    for (int j = 0; j < n_; ++j) {
      const auto u = static_cast<std::size_t>(j);
      f.push_back(d_.pre[u]);
      f.push_back(motion(j));
      f.push_back(d_.post[u]);
    }
    f.push_back(tool_off_ ? identity4() : d_.tool);  // taken off the target (make_symbols)
    const int end = static_cast<int>(f.size());  // 3n + 1
    std::vector<int> cuts{0};
    for (int j = 0; j < n_; ++j) cuts.insert(cuts.end(), {3 * j + 1, 3 * j + 2});
    cuts.push_back(end);
    // Left inverses (f_0 … f_{p−1})⁻¹ and right inverses (f_p … f_end−1)⁻¹.
    std::vector<matrix> left(static_cast<std::size_t>(end + 1)), right(static_cast<std::size_t>(end + 1));
    left[0] = identity4();
    for (int p = 0; p < end; ++p) left[static_cast<std::size_t>(p + 1)] = mul(rigid_inverse(f[static_cast<std::size_t>(p)]), left[static_cast<std::size_t>(p)]);
    right[static_cast<std::size_t>(end)] = identity4();
    for (int p = end - 1; p >= 0; --p) right[static_cast<std::size_t>(p)] = mul(right[static_cast<std::size_t>(p + 1)], rigid_inverse(f[static_cast<std::size_t>(p)]));
    matrix Td = identity4();
    for (unsigned r = 0; r < 3; ++r)
      for (unsigned c = 0; c < 4; ++c) Td(r, c) = plan_.frame_target[r * 4 + c];
    const char* axis = "xyz";
    // Cuts on either side of a rotation about z repeat equations, which the pool drops as duplicates
    // (the same canonical form on the circle); they are not formed at all, which saves most of the
    // work (squared lengths above all). A cut b just after revolute joint j's motion, with the cut
    // just before it in the same row: columns 2 and 3 of both sides are those of that cut (a rotation
    // on the right leaves them). A cut a just after the motion: every squared length is that of the
    // row before (a rotation on the left keeps lengths), where it was formed (len_formed).
    auto after_rotation = [&](int cut) { return cut >= 2 && (cut - 2) % 3 == 0 && revolute((cut - 2) / 3); };
    std::vector<char> len_formed(static_cast<std::size_t>(end + 1), 0), row_formed = len_formed;
    for (int a : cuts) {
      row_formed.assign(row_formed.size(), 0);
      const matrix LT = mul(left[static_cast<std::size_t>(a)], Td);
      // Middle products f_a … f_{b−1} for every b ≥ a.
      matrix mid = identity4();
      int b = a;
      for (int bc : cuts) {
        if (bc < a) continue;
        for (; b < bc; ++b) mid = mul(mid, f[static_cast<std::size_t>(b)]);
        if (plan_.position_only && bc != end) continue;
        const std::string where = fmt::format("chain cut at {} and {}", cut_name(m_, a), cut_name(m_, bc));
        // (Position only: bc is the end, right[bc] = I, and only L's position column is used.)
        const matrix L = mul(LT, right[static_cast<std::size_t>(bc)]);
        const bool b_repeats = after_rotation(bc) && bc - 1 >= a;
        const unsigned last_col = b_repeats ? 1 : 3;
        ex len = 0;
        long len_bound = 0;  // terms of the squares multiplied out, bounded as in mul()
        for (unsigned r = 0; r < 3; ++r) {
          len_bound += static_cast<long>(terms(L(r, 3)) * terms(L(r, 3)) + terms(mid(r, 3)) * terms(mid(r, 3)));
          len += GiNaC::pow(L(r, 3), 2) - GiNaC::pow(mid(r, 3), 2);
          for (unsigned c = plan_.position_only ? 3 : 0; c <= last_col; ++c)
            add_equation(L(r, c) - mid(r, c), c == 3 ? fmt::format("{} of the tool position, {}", axis[r], where)
                                                     : fmt::format("rotation entry ({}, {}), {}", r, c, where));
        }
        auto& formed = row_formed[static_cast<std::size_t>(bc)];
        if (b_repeats) {
          formed = row_formed[static_cast<std::size_t>(bc - 1)];
        } else if (after_rotation(a) && len_formed[static_cast<std::size_t>(bc)]) {
          formed = 1;
        } else if (len_bound > opt_.max_square_terms) {
          ++skipped_;
        } else if (!len.has(big_)) {
          charge(len_bound);
          formed = add_equation(len, "the squared length of the position, " + where);
        }
      }
      len_formed.swap(row_formed);
    }
  }

  struct Single {
    const Equation* eq;
    ex A, B, C;
    std::vector<std::array<double, 3>> at;  // A, B, C at the samples
  };

  // What an equation offers for one unknown (the others known): its form and whether it passed the
  // checks at the samples. It depends on nothing else, so each (equation, unknown) is examined once.
  struct Offer {
    bool usable = false;
    Single single{};              // revolute: A c + B s = C
    std::vector<ex> k;            // prismatic: coefficients, highest degree first
    std::size_t size = 0;         // terms of the coefficients
  };

  Offer examine(const Equation& q, int unknown) {
    charge(static_cast<long>(q.size) * kSamples);  // the sample evaluations below
    Offer o;
    const auto u = static_cast<std::size_t>(unknown);
    if (revolute(unknown)) {
      const symbol &c = plan_.c[u], &s = plan_.s[u];
      if (q.e.degree(c) > 1 || q.e.degree(s) > 1 || !q.e.coeff(c, 1).coeff(s, 1).is_zero()) return o;
      Single sg{&q, q.e.coeff(c, 1).coeff(s, 0), q.e.coeff(s, 1).coeff(c, 0), -q.e.coeff(c, 0).coeff(s, 0), {}};
      if (sg.A.is_zero() && sg.B.is_zero()) return o;
      bool ok = true;
      for (const exmap& v : samples_) {
        check_holds(q, v);
        const Num A = num(sg.A, v), B = num(sg.B, v), C = num(sg.C, v);
        // A and B must not both cancel to rounding noise (the angle would be free there).
        if (std::hypot(A.value, B.value) <= 1e-8 * std::hypot(A.size, B.size)) ok = false;
        sg.at.push_back({A.value, B.value, C.value});
      }
      if (!ok) return o;
      o.size = terms(sg.A) + terms(sg.B) + terms(sg.C);
      o.single = std::move(sg);
    } else {
      const symbol& x = plan_.x[u];
      const int deg = q.e.degree(x);
      if (deg < 1 || deg > 2) return o;
      for (int p = deg; p >= 0; --p) o.k.push_back(q.e.coeff(x, p));
      bool ok = true;
      for (const exmap& v : samples_) {
        check_holds(q, v);
        const Num lead = num(o.k[0], v);
        if (std::abs(lead.value) <= 1e-8 * lead.size) ok = false;
      }
      if (!ok) return o;
      for (const ex& t : o.k) o.size += terms(t);
    }
    o.usable = true;
    return o;
  }

  std::optional<IkStep> best_step(const std::vector<bool>& known) {
    std::optional<IkStep> linear, pair, cossin, quadratic;
    std::size_t linear_size = 0, pair_size = 0, cossin_size = 0, quadratic_size = 0;
    std::map<int, std::vector<Single>> singles;
    for (std::size_t i = 0; i < pool_.size(); ++i) {
      const Equation& q = pool_[i];
      int unknown = -1, count = 0;
      for (int j : q.joints)
        if (!known[static_cast<std::size_t>(j)]) unknown = j, ++count;
      if (count != 1) continue;
      auto it = offers_.find({i, unknown});
      if (it == offers_.end()) it = offers_.emplace(std::make_pair(i, unknown), examine(q, unknown)).first;
      const Offer& o = it->second;
      if (!o.usable) continue;
      if (revolute(unknown)) {
        const Single& sg = o.single;
        singles[unknown].push_back(sg);
        if (!cossin || o.size < cossin_size) {
          cossin = IkStep{IkStep::Kind::kCosSin, unknown, {sg.A, sg.B, sg.C}, q.source};
          cossin_size = o.size;
        }
      } else {
        const bool lin = o.k.size() == 2;
        auto& slot = lin ? linear : quadratic;
        auto& slot_size = lin ? linear_size : quadratic_size;
        if (!slot || o.size < slot_size) {
          slot = IkStep{lin ? IkStep::Kind::kLinear : IkStep::Kind::kQuadratic, unknown, o.k, q.source};
          slot_size = o.size;
        }
      }
    }
    // Two equations in the same angle that fix its cosine and sine: the rows (A, B) must be
    // independent at every sample (|det| against the product of their lengths).
    for (auto& [j, list] : singles) {
      std::stable_sort(list.begin(), list.end(), [](const Single& a, const Single& b) { return a.eq->size < b.eq->size; });
      for (std::size_t a = 0; a < list.size(); ++a)
        for (std::size_t b = a + 1; b < list.size(); ++b) {
          bool ok = true;
          for (int k = 0; k < kSamples && ok; ++k) {
            const auto& p = list[a].at[static_cast<std::size_t>(k)];
            const auto& r = list[b].at[static_cast<std::size_t>(k)];
            ok = std::abs(p[0] * r[1] - r[0] * p[1]) > 1e-6 * std::hypot(p[0], p[1]) * std::hypot(r[0], r[1]);  // rows already non-zero
          }
          if (!ok) continue;
          const std::size_t size = terms(list[a].A) + terms(list[a].B) + terms(list[a].C) + terms(list[b].A) + terms(list[b].B) + terms(list[b].C);
          if (!pair || size < pair_size) {
            pair = IkStep{IkStep::Kind::kPair, j, {list[a].A, list[a].B, list[a].C, list[b].A, list[b].B, list[b].C},
                          list[a].eq->source + "; " + list[b].eq->source};
            pair_size = size;
          }
        }
    }
    if (linear) return linear;
    if (pair) return pair;
    if (cossin) return cossin;
    return quadratic;
  }

  const model::RobotModel& m_;
  const Derivation& d_;
  const int n_;
  IkPlan plan_;
  std::unordered_map<ex, ex> circle_;  // s_j -> c_j of each revolute joint (by hash: no symbol copies per look-up)
  std::vector<exmap> samples_;
  std::vector<Equation> pool_;
  std::set<ex, GiNaC::ex_is_less> seen_;
  std::map<std::pair<std::size_t, int>, Offer> offers_;  // (equation, unknown) -> what it offers
  const IkOptions opt_;
  const std::chrono::steady_clock::time_point start_;
  long work_ = 0, checks_ = 0;
  long skipped_ = 0;    // entries and squared lengths not formed (over max_terms)
  bool tool_off_ = false;  // the tool was taken off the target (make_symbols)
  // Stands for an entry that was not formed (mul()).
  ex big_;
};

}  // namespace

IkPlan derive_ik(const model::RobotModel& m, const Derivation& d, const IkOptions& opt) { return Solver(m, d, opt).run(); }

GiNaC::ex multiply_out(const std::vector<GiNaC::exvector>& products) {
  GiNaC::exvector sum;
  for (const GiNaC::exvector& factors : products) {
    GiNaC::exvector acc{ex(1)};
    ex plain = 1;  // the factors that are not sums, multiplied in last
    for (const ex& f : factors) {
      if (!is_a<GiNaC::add>(f)) {
        plain *= f;
        continue;
      }
      GiNaC::exvector next;
      next.reserve(acc.size() * f.nops());
      for (const ex& a : acc)
        for (std::size_t i = 0; i < f.nops(); ++i) next.push_back(a * f.op(i));
      const ex combined = GiNaC::add(next);  // like terms collected between factors
      acc.clear();
      if (is_a<GiNaC::add>(combined)) {
        for (std::size_t i = 0; i < combined.nops(); ++i) acc.push_back(combined.op(i));
      } else {
        acc.push_back(combined);
      }
    }
    for (const ex& a : acc) sum.push_back(a * plain);
  }
  // Terms are products of expanded factors; expand() is linear here and catches the rare product that
  // makes a sum reappear (a square root of a sum, squared).
  return ex(GiNaC::add(sum)).expand();
}

ir::Kernel lower_ik(const Derivation& d, const IkPlan& plan) {
  ir::Kernel k;
  k.name = "inverse_kinematics";
  ir::Graph& g = k.graph;
  const int n = d.dof;
  ExNodeMap base;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      const int idx = r * 4 + c;
      base[plan.target[static_cast<std::size_t>(r * 4 + c)]] =
          g.input({ir::InputKind::kTarget, idx, fmt::format("target_{}{}", r, c), fmt::format("target[{}]", idx)});
    }
  // The tool taken off: the steps read link frame n's target, T_d · tool⁻¹ (a constant tool⁻¹).
  for (std::size_t i = 0; i < plan.frame_target.size(); ++i)
    if (!plan.frame_target[i].is_equal(plan.target[i])) base[plan.frame_target[i]] = lower_expr(d, plan.frame_target_of[i], g, base);
  std::vector<ir::NodeId> q(static_cast<std::size_t>(n));
  int leaf = 0;
  // Depth-first over the branches: candidate k is the k-th leaf, its sign choices in step order
  // (+ before −).
  // reach: the smallest normalised discriminant along the branch (sin²ψ of each acos step, the
  // quadratic's b² − 4ac over b²); negative: that branch does not reach the target.
  std::vector<std::pair<int, ir::NodeId>> reach;
  auto walk = [&](auto&& self, std::size_t step, const ExNodeMap& bound, ir::NodeId margin) -> void {
    if (step == plan.steps.size()) {
      for (int j = 0; j < n; ++j) k.outputs.push_back({"q_sol", leaf * n + j, q[static_cast<std::size_t>(j)]});
      reach.push_back({leaf, margin});
      ++leaf;
      return;
    }
    const IkStep& s = plan.steps[step];
    const auto u = static_cast<std::size_t>(s.joint);
    std::vector<ir::NodeId> co;
    for (const ex& e : s.coeff) co.push_back(lower_expr(d, e, g, bound));
    const ir::NodeId off = lower_expr(d, d.offset[u], g, bound);
    auto clamp0 = [&](ir::NodeId v) { return g.select(v, v, g.constant(0)); };  // max(v, 0)
    auto sq = [&](ir::NodeId v) { return g.pow(v, 2); };
    // Per branch: θ (or x), and for a revolute joint its cosine and sine for the later steps, in
    // closed form rather than as cos(θ), sin(θ): no trig call in the kernel beyond atan2. A
    // pivot that vanishes (a singular target: the angle is free) gives θ = 0, as atan2(0, 0) does.
    struct Branch {
      ir::NodeId value, c = 0, s = 0;
    };
    ir::NodeId step_margin = 0;
    bool has_margin = false;
    std::vector<Branch> branches;
    const ir::NodeId one = g.constant(1), zero = g.constant(0);
    auto guarded = [&](ir::NodeId pivot, ir::NodeId v, ir::NodeId fallback) { return g.select(pivot, v, fallback); };
    switch (s.kind) {
      case IkStep::Kind::kLinear: branches.push_back({g.div(g.neg(co[1]), co[0])}); break;
      case IkStep::Kind::kQuadratic: {
        const ir::NodeId raw = g.add({sq(co[1]), g.neg(g.mul({g.constant(4), co[0], co[2]}))});
        step_margin = g.mul({raw, g.div(one, guarded(sq(co[1]), sq(co[1]), one))});
        has_margin = true;
        const ir::NodeId disc = g.sqrt(clamp0(raw));
        const ir::NodeId den = g.mul({g.constant(2), co[0]});
        branches.push_back({g.div(g.add({g.neg(co[1]), disc}), den)});
        branches.push_back({g.div(g.add({g.neg(co[1]), g.neg(disc)}), den)});
        break;
      }
      case IkStep::Kind::kCosSin: {
        // A c + B s = R cos(θ − φ), R² = A² + B², φ = atan2(B, A): θ = φ ± ψ, ψ = atan2(√(R² − C²), C);
        // cos θ = (A C ∓ B √·) / R², sin θ = (B C ± A √·) / R².
        const ir::NodeId A = co[0], B = co[1], C = co[2];
        const ir::NodeId R2 = g.add({sq(A), sq(B)});
        const ir::NodeId D = g.add({R2, g.neg(sq(C))});
        const ir::NodeId root = g.sqrt(clamp0(D));
        const ir::NodeId phi = g.atan2(B, A), psi = g.atan2(root, C);
        const ir::NodeId inv = g.div(one, guarded(R2, R2, one));
        step_margin = g.mul({D, inv});
        has_margin = true;
        const ir::NodeId AC = g.mul({A, C}), BC = g.mul({B, C}), Br = g.mul({B, root}), Ar = g.mul({A, root});
        for (int sign : {1, -1}) {
          const ir::NodeId c = guarded(R2, g.mul({g.add({AC, sign > 0 ? g.neg(Br) : Br}), inv}), one);
          const ir::NodeId sn = guarded(R2, g.mul({g.add({BC, sign > 0 ? Ar : g.neg(Ar)}), inv}), zero);
          branches.push_back({g.add({phi, sign > 0 ? psi : g.neg(psi)}), c, sn});
        }
        break;
      }
      case IkStep::Kind::kPair: {
        // Cramer's rule for (cos θ, sin θ), both scaled by det so that atan2 needs no division.
        const ir::NodeId det = g.add({g.mul({co[0], co[4]}), g.neg(g.mul({co[3], co[1]}))});
        const ir::NodeId X = g.mul({det, g.add({g.mul({co[0], co[5]}), g.neg(g.mul({co[3], co[2]}))})});
        const ir::NodeId Y = g.mul({det, g.add({g.mul({co[2], co[4]}), g.neg(g.mul({co[5], co[1]}))})});
        const ir::NodeId N2 = g.add({sq(X), sq(Y)});
        const ir::NodeId inv = g.div(one, g.sqrt(guarded(N2, N2, one)));
        branches.push_back({g.atan2(X, Y), guarded(N2, g.mul({Y, inv}), one), guarded(N2, g.mul({X, inv}), zero)});
        break;
      }
    }
    for (const Branch& br : branches) {
      ExNodeMap next = bound;
      if (d.chain[u].revolute) {
        next[plan.c[u]] = br.c;
        next[plan.s[u]] = br.s;
      } else {
        next[plan.x[u]] = br.value;
      }
      q[u] = g.add({br.value, g.neg(off)});
      // min(margin, step_margin) = margin − step_margin > 0 ? step_margin : margin
      const ir::NodeId m = !has_margin ? margin : g.select(g.add({margin, g.neg(step_margin)}), step_margin, margin);
      self(self, step + 1, next, m);
    }
  };
  walk(walk, 0, base, g.constant(1));
  for (const auto& [i, node] : reach) k.outputs.push_back({"reach", i, node});
  return k;
}

std::vector<std::string> describe(const model::RobotModel& m, const IkPlan& plan) {
  std::vector<std::string> out;
  for (const IkStep& s : plan.steps) {
    const std::string& name = m.joints[static_cast<std::size_t>(s.joint)].name;
    const char* how = "";
    switch (s.kind) {
      case IkStep::Kind::kLinear: how = "1 solution, linear in it"; break;
      case IkStep::Kind::kQuadratic: how = "2 solutions, quadratic in it"; break;
      case IkStep::Kind::kCosSin: how = "2 solutions, A cos + B sin = C"; break;
      case IkStep::Kind::kPair: how = "1 solution, cos and sin from two equations"; break;
    }
    out.push_back(fmt::format("{}: {}: {}", name, how, s.source));
  }
  return out;
}

}  // namespace gendyn::sym
