#include "gendyn/sym/trig_reduce.hpp"

#include <map>
#include <stdexcept>
#include <utility>

namespace gendyn::sym {
namespace {

using namespace GiNaC;

// A trig polynomial in canonical terms: 1, sin(arg) or cos(arg) -> coefficient (numeric, or a
// constant such as cos(c1 - c2) when two offsets meet).
using TrigSum = std::map<ex, ex, ex_is_less>;

class Reducer {
 public:
  explicit Reducer(const std::vector<symbol>& angles) : angles_(angles) {}

  // The terms of one monomial of the expanded input, appended to `out`.
  void monomial(const ex& m, exvector& out) {
    ex coeff = 1;
    exvector trig;
    auto factor = [&](const ex& f) {
      if (is_angle_trig(f)) {
        trig.push_back(f);
      } else if (is_a<power>(f) && is_angle_trig(f.op(0))) {
        const ex& k = f.op(1);
        if (!is_a<numeric>(k) || !ex_to<numeric>(k).is_pos_integer())
          throw std::domain_error("trig_reduce: non-positive or non-integer power of a trig function of an angle");
        trig.push_back(f);
      } else if (has_angle_trig(f)) {
        throw std::domain_error("trig_reduce: trig function of an angle outside a product of powers");
      } else {
        coeff *= f;
      }
    };
    if (is_a<mul>(m))
      for (std::size_t i = 0; i < m.nops(); ++i) factor(m.op(i));
    else
      factor(m);
    for (const auto& [t, c] : reduce(trig)) {
      ex term = coeff * c * t;
      out.push_back(is_a<numeric>(c) ? term : term.expand());
    }
  }

 private:
  const std::vector<symbol>& angles_;
  // Many monomials share their trig part (6 DOF: ~10^5 monomials), so each product is reduced once.
  std::map<ex, TrigSum, ex_is_less> memo_;

  // The product of `factors` (sin/cos of angles and positive integer powers of them).
  const TrigSum& reduce(const exvector& factors) {
    ex key = dynallocate<mul>(factors);
    auto it = memo_.find(key);
    if (it != memo_.end()) return it->second;
    TrigSum s{{ex(1), ex(1)}};
    for (const ex& f : factors) {
      const bool pw = is_a<power>(f);
      const ex& t = pw ? f.op(0) : f;
      for (int i = pw ? ex_to<numeric>(f.op(1)).to_int() : 1; i > 0; --i) s = times(s, is_ex_the_function(t, sin), t.op(0));
    }
    return memo_.emplace(key, std::move(s)).first->second;
  }

  bool has_angle(const ex& e) const {
    for (const symbol& a : angles_)
      if (e.has(a)) return true;
    return false;
  }
  bool is_angle_trig(const ex& e) const {
    return (is_ex_the_function(e, sin) || is_ex_the_function(e, cos)) && has_angle(e.op(0));
  }
  bool has_angle_trig(const ex& e) const {
    if (is_angle_trig(e) || (is_ex_the_function(e, tan) && has_angle(e.op(0)))) return true;
    for (std::size_t i = 0; i < e.nops(); ++i)
      if (has_angle_trig(e.op(i))) return true;
    return false;
  }

  // sin(arg) or cos(arg) as {coefficient, canonical term}: the argument expanded, its first
  // angle coefficient positive (sin is odd, cos even), a rational multiple of pi in it reduced
  // modulo 2 pi and quarter turns turned into sin <-> cos, so that equal functions meet as
  // equal map keys and a second reduction changes nothing.
  std::pair<ex, ex> term(bool is_sin, ex arg) const {
    arg = arg.expand();
    if (!has_angle(arg)) return {is_sin ? sin(arg) : cos(arg), 1};
    ex linear = 0, sign = 1;
    bool first = true;
    for (const symbol& a : angles_) {
      ex k = arg.coeff(a, 1);
      if (!is_a<numeric>(k)) throw std::domain_error("trig_reduce: trig argument not linear in the angles");
      if (k.is_zero()) continue;
      if (first && ex_to<numeric>(k).is_negative()) {
        arg = (-arg).expand();
        k = -k;
        if (is_sin) sign = -1;
      }
      first = false;
      linear += k * a;
    }
    ex rest = (arg - linear).expand();
    if (has_angle(rest)) throw std::domain_error("trig_reduce: trig argument not linear in the angles");
    ex r = rest.coeff(Pi, 1);
    if (is_a<numeric>(r) && ex_to<numeric>(r).is_rational() && !(rest - r * Pi).expand().has(Pi)) {
      const numeric& n = ex_to<numeric>(r);
      numeric turns = mod(n.numer(), 2 * n.denom()) / n.denom();  // in [0, 2): multiples of pi
      rest = (rest - r * Pi).expand();
      numeric quarters = 2 * turns;
      if (quarters.is_integer()) {
        for (int i = quarters.to_int(); i > 0; --i) {  // sin(x + pi/2) = cos x, cos(x + pi/2) = -sin x
          if (!is_sin) sign = -sign;
          is_sin = !is_sin;
        }
      } else {
        rest += turns * Pi;
      }
    }
    arg = linear + rest;
    ex t = is_sin ? sin(arg) : cos(arg);
    if (!is_angle_trig(t)) return {sign * t, 1};
    return {sign, t};
  }

  // s * sin(b) (or cos(b)) by the product-to-sum identities.
  TrigSum times(const TrigSum& s, bool sin_b, const ex& b) const {
    TrigSum out;
    auto put = [&](const ex& c, bool is_sin, const ex& arg) {
      auto [k, t] = term(is_sin, arg);
      out[t] += c * k;
    };
    for (const auto& [t, c] : s) {
      if (t.is_equal(1)) {
        put(c, sin_b, b);
        continue;
      }
      const bool sin_a = is_ex_the_function(t, sin);
      const ex& a = t.op(0);
      const ex h = c / 2;
      if (!sin_a && !sin_b) {  // cos a cos b = (cos(a - b) + cos(a + b)) / 2
        put(h, false, a - b);
        put(h, false, a + b);
      } else if (sin_a && sin_b) {  // sin a sin b = (cos(a - b) - cos(a + b)) / 2
        put(h, false, a - b);
        put(-h, false, a + b);
      } else if (sin_a) {  // sin a cos b = (sin(a + b) + sin(a - b)) / 2
        put(h, true, a + b);
        put(h, true, a - b);
      } else {  // cos a sin b = (sin(a + b) - sin(a - b)) / 2
        put(h, true, a + b);
        put(-h, true, a - b);
      }
    }
    for (auto it = out.begin(); it != out.end();)
      it = it->second.expand().is_zero() ? out.erase(it) : std::next(it);
    return out;
  }
};

}  // namespace

ex trig_reduce(const ex& e, const std::vector<symbol>& angles) {
  Reducer r(angles);
  const ex x = e.expand();
  exvector terms;
  if (is_a<add>(x))
    for (std::size_t i = 0; i < x.nops(); ++i) r.monomial(x.op(i), terms);
  else
    r.monomial(x, terms);
  return dynallocate<add>(terms);  // collects equal monomials
}

}  // namespace gendyn::sym
