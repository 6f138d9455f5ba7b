#include "gendyn/emit/trig.hpp"

#include <fmt/format.h>

#include <initializer_list>
#include <utility>
#include <vector>

namespace gendyn::emit {
namespace {

// The joint angles' sine and cosine, emitted into every model header: within 2 ulp of std::sin and
// std::cos (tests/test_sin_cos.cpp). The angle is reduced by π/2 in four parts (Cody–Waite: no
// digits lost even next to a multiple of π/2, for |x| < 1e5); the first two subtractions are exact
// and stay in sequence, the two smallest parts are summed beside them. Both functions then come
// from fdlibm's minimax polynomials on [−π/4, π/4], evaluated by Estrin's scheme, and the quadrant
// picks and signs them by bit operations. Why: a kernel's critical path starts with these sines,
// so the chain of dependent operations is kept short (about a third shorter than Horner's rule
// with a sequential reduction), and without data-dependent branches the time does not depend on
// the angle. Larger or non-finite angles go to the standard library, so NaN stays NaN.
//
// The float kernels' version (--precision float) uses float arithmetic only, for FPUs without
// double: the angle reduced by π/2 in four parts, the first three of at most 11 bits (k times each
// is exact for |k| < 2^13) and all four subtracted in sequence, so that no digits are lost next to
// a multiple of π/2; then Cephes' minimax polynomials for sinf and cosf on [−π/4, π/4]. For
// |x| < 512 the result is within 2 ulp of the exact sine and cosine (1.61 ulp at most, measured on
// every non-negative float below 512; from 581 on, a few angles exceed 2 ulp); larger or non-finite
// angles go to the standard library's float functions.
// The reduction and both polynomials, once for sin_cos(real) and once for its vector overload:
// `x` the angle, `k` its nearest multiple of π/2, both of type `real`.
std::string float_polynomials(const std::string& indent, const std::string& real, const std::string& x) {
  std::string r;
  auto line = [&](const std::string& text) { r += indent + text + "\n"; };
  line("const " + real + " r = (((" + x + " - k * 1.5703125f) - k * 4.8375129699707031e-04f) - k * 7.5495336204767227e-08f) -");
  line(std::string(real.size() + 11, ' ') + "k * 2.5633440682570896e-12f;");
  line("const " + real + " z = r * r, z2 = z * z;");
  line("const " + real + " ps = (-1.6666654611e-01f + z * 8.3321608736e-03f) + z2 * -1.9515295891e-04f;");
  line("const " + real + " pc = (4.166664568298827e-02f + z * -1.388731625493765e-03f) + z2 * 2.443315711809948e-05f;");
  return r;
}

std::string sin_cos_polynomials(const std::string& indent, const std::string& real, const std::string& x, const Precision& p) {
  if (p.single) return float_polynomials(indent, real, x);
  const std::string pad(real.size() + 12, ' ');  // continuation lines under the first operand
  std::string r;
  auto line = [&](const std::string& text) { r += indent + text + "\n"; };
  line("const " + real + " tail = k * 2.02226624871116645580e-21 + k * 8.47842766036889956997e-32;");
  line("const " + real + " r = ((" + x + " - k * 1.57079632673412561417e+00) - k * 6.07710050630396597660e-11) - tail;");
  line("const " + real + " z = r * r, z2 = z * z, z4 = z2 * z2;");
  line("const " + real + " ps = (-1.66666666666666324348e-01 + z * 8.33333333332248946124e-03) +");
  line(pad + "z2 * (-1.98412698298579493134e-04 + z * 2.75573137070700676789e-06) +");
  line(pad + "z4 * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10);");
  line("const " + real + " pc = (4.16666666666666019037e-02 + z * -1.38888888888741095749e-03) +");
  line(pad + "z2 * (2.48015872894767294178e-05 + z * -2.75573143513906633035e-07) +");
  line(pad + "z4 * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11);");
  return r;
}

// Lanes<W> for each width: W reals (V) and their bits (U) as one vector.
std::string lanes_structs(const std::string& real, const std::string& bits, std::initializer_list<int> widths) {
  const int size = real == "float" ? 4 : 8;
  std::string r;
  for (int w : widths)
    r += fmt::format("template <>\nstruct Lanes<{0}> {{\n  typedef {1} V __attribute__((vector_size({3})));\n"
                     "  typedef {2} U __attribute__((vector_size({3})));\n}};\n",
                     w, real, bits, w * size);
  r.pop_back();  // the text goes on with its own newline
  return r;
}

// The words of sin_cos_source()'s text that depend on the precision.
const std::vector<std::pair<std::string, std::string>> kDoubleWords = {
    {"@scalar_doc@", "// sin(x) and cos(x) together, within 2 ulp of std::sin/std::cos (gendyn --std-trig calls those)."},
    {"@round_doc@", "1.5 * 2^52"},
    {"@mantissa_doc@", "2^51"},
    {"@quadrant@", "long long"},
    {"@two_over_pi@", "0.63661977236758134308"},
    {"@round@", "6755399441055744.0"},
    {"@sign@", "62"},
    {"@abs_mask@", "0x7fffffffffffffffULL"},
    {"@lanes_doc@", "SSE2 2,\n// AVX 4, AVX-512 8"},
    {"@lanes512@", "8"},
    {"@lanes256@", "4"},
    {"@lanes128@", "2"},
    {"@lanes_structs@", lanes_structs("double", "std::uint64_t", {2, 4, 8})}};
const std::vector<std::pair<std::string, std::string>> kFloatWords = {
    {"@scalar_doc@",
     "// sin(x) and cos(x) together in float arithmetic only: within 2 ulp of the exact values for |x| < 512;\n"
     "// beyond, std::sin/std::cos (gendyn --std-trig calls those)."},
    {"@round_doc@", "1.5 * 2^23"},
    {"@mantissa_doc@", "2^22"},
    {"@quadrant@", "int"},
    {"@two_over_pi@", "0.636619772f"},
    {"@round@", "12582912.0f"},
    {"@sign@", "30"},
    {"@abs_mask@", "0x7fffffffU"},
    {"@lanes_doc@", "SSE2 4,\n// AVX 8, AVX-512 16"},
    {"@lanes512@", "16"},
    {"@lanes256@", "8"},
    {"@lanes128@", "4"},
    {"@lanes_structs@", lanes_structs("float", "std::uint32_t", {2, 4, 8, 16})}};

}  // namespace

std::string sin_cos_source(const Precision& p) {
  const std::string text = std::string(R"(
struct SinCos {
  @real@ s, c;
};

@scalar_doc@
inline SinCos sin_cos(@real@ x) noexcept {
  if (!(std::fabs(x) < @limit@)) return {std::sin(x), std::cos(x)};
  // k: the nearest multiple of pi/2. Adding and subtracting @round_doc@ rounds in one step; under
  // -ffast-math that could be reassociated away, so there the (slower) truncation is used.
#ifdef __FAST_MATH__
  const @quadrant@ quadrant = static_cast<@quadrant@>(x * @two_over_pi@ + std::copysign(@half@, x));
  const @real@ k = static_cast<@real@>(quadrant);
#else
  constexpr @real@ kRound = @round@;
  const @real@ k = (x * @two_over_pi@ + kRound) - kRound;
  const @quadrant@ quadrant = static_cast<@quadrant@>(k);
#endif
)") + sin_cos_polynomials("  ", p.real(), "x", p) + R"(  const @real@ s = r + (r * z) * ps;
  const @real@ c = (@one@ - @half@ * z) + z2 * pc;
  // Odd quadrants swap sine and cosine; quadrants 2, 3 negate the sine and 1, 2 the cosine.
  @bits@ sb, cb;
  std::memcpy(&sb, &s, sizeof sb);
  std::memcpy(&cb, &c, sizeof cb);
  const @bits@ q = static_cast<@bits@>(quadrant);
  const @bits@ swap = (sb ^ cb) & (0 - (q & 1));
  const @bits@ ab = (sb ^ swap) ^ ((q & 2) << @sign@);
  const @bits@ bb = (cb ^ swap) ^ (((q + 1) & 2) << @sign@);
  SinCos out;
  std::memcpy(&out.s, &ab, sizeof ab);
  std::memcpy(&out.c, &bb, sizeof bb);
  return out;
}

template <std::size_t N>
struct SinCosN {
  @real@ s[N], c[N];
};

// The sines and cosines of N angles at once, within the same 2 ulp: sin_cos()'s arithmetic on
// vectors of kTrigLanes @real@s, the widest the target the kernels are compiled for has (@lanes_doc@; chosen at compile time, no runtime dispatch; GCC's and Clang's vector
// extensions, elsewhere one angle at a time). A rest of at most half a vector goes to narrower
// vectors, which cost less than a padded one. The quadrant comes from the rounded value's low bits,
// as there is no packed @real@-to-integer conversion before AVX-512.
#if defined(__GNUC__) && !defined(__FAST_MATH__)
#if defined(__AVX512F__)
inline constexpr std::size_t kTrigLanes = @lanes512@;
#elif defined(__AVX__)
inline constexpr std::size_t kTrigLanes = @lanes256@;
#else
inline constexpr std::size_t kTrigLanes = @lanes128@;
#endif
namespace trig_detail {
// W @real@s (V) and their bits (U) as one vector; spelled out per width, as GCC drops a vector
// size that depends on a template parameter.
template <std::size_t W>
struct Lanes;
@lanes_structs@

// Angles At .. At + W − 1 of x (those below N; the other lanes are 0) as one vector, built in
// registers: an element-wise fill goes through memory, and loading a wide vector from narrower
// stores stalls.
template <std::size_t W, std::size_t At, std::size_t N, std::size_t... L>
__attribute__((always_inline)) inline typename Lanes<W>::V load(const @real@ (&x)[N], std::index_sequence<L...>) noexcept {
  return typename Lanes<W>::V{(At + L < N ? x[At + L] : @zero@)...};
}

// sin_cos() on one vector of W angles (also the batched kernels' sin_cos); returns all ones in
// the lanes whose angle is not for the library.
template <std::size_t W>
__attribute__((always_inline)) inline typename Lanes<W>::U lanes(typename Lanes<W>::V xv, typename Lanes<W>::V& sv,
                                                                 typename Lanes<W>::V& cv) noexcept {
  using V = typename Lanes<W>::V;
  using U = typename Lanes<W>::U;
  constexpr @real@ kRound = @round@;
  const U small = (U)((V)((U)xv & @abs_mask@) < @limit@);  // all ones where |x| < @limit@
  const V kr = xv * @two_over_pi@ + kRound;
  const V k = kr - kRound;
  const U q = (U)kr;  // @mantissa_doc@ + k in the mantissa: its low bits are k's
)" + sin_cos_polynomials("  ", "V", "xv", p) + R"(  const U sb = (U)(r + (r * z) * ps), cb = (U)((@one@ - @half@ * z) + z2 * pc);
  const U swap = (sb ^ cb) & (0 - (q & 1));
  sv = (V)((sb ^ swap) ^ ((q & 2) << @sign@));
  cv = (V)((cb ^ swap) ^ (((q + 1) & 2) << @sign@));
  return small;
}

// Lane L of sv and cv to angle At + L, if there is one.
template <std::size_t At, std::size_t L, std::size_t N, class V>
__attribute__((always_inline)) inline void put(SinCosN<N>& out, const V& sv, const V& cv) noexcept {
  if constexpr (At + L < N) {
    out.s[At + L] = sv[L];
    out.c[At + L] = cv[L];
  }
}

// sin_cos() of the angles At .. At + W - 1 on one vector; `wide` is set if one is for the library.
// When one vector holds every angle, each result lane by a constant index, so that the kernel
// takes them from the registers: a loop over the lanes sends the vectors through the stack, two
// store-to-load forwards on a small kernel's critical path (UR3's inverse dynamics with AVX-512:
// 46.6 ns so, 42.2 this way). With more angles the loop: a large kernel is bound by its code's
// bytes, and the loads it then reads the angles by fold into its arithmetic where lane extracts
// are instructions of their own (the humanoid's forward dynamics with AVX-512: 849 ns by the loop,
// 899 by extracts). The test of `small` is a loop either way: off the critical path, it costs
// fewer instructions than extracts.
template <std::size_t W, std::size_t At, std::size_t N, std::size_t... L>
__attribute__((always_inline)) inline void block(const @real@ (&x)[N], SinCosN<N>& out, bool& wide,
                                                 std::index_sequence<L...>) noexcept {
  typename Lanes<W>::V sv, cv;
  const typename Lanes<W>::U small = lanes<W>(load<W, At>(x, std::make_index_sequence<W>{}), sv, cv);
  for (std::size_t l = 0; l < W; ++l) wide |= small[l] == 0;
  if constexpr (N <= W) {
    (put<At, L>(out, sv, cv), ...);
  } else {
    for (std::size_t l = 0; l < W && At + l < N; ++l) {
      out.s[At + l] = sv[l];
      out.c[At + l] = cv[l];
    }
  }
}
template <std::size_t W, std::size_t At, std::size_t N>
__attribute__((always_inline)) inline void block(const @real@ (&x)[N], SinCosN<N>& out, bool& wide) noexcept {
  block<W, At>(x, out, wide, std::make_index_sequence<W>{});
}

// Angles at .. at + W − 1 of x as one vector, at not known at compile time (built in registers,
// as load()).
template <std::size_t W, std::size_t N, std::size_t... L>
__attribute__((always_inline)) inline typename Lanes<W>::V load_at(const @real@ (&x)[N], std::size_t at,
                                                                   std::index_sequence<L...>) noexcept {
  return typename Lanes<W>::V{x[at + L]...};
}

// From kTrigLoopAngles angles and four whole vectors on, the whole vectors go through one loop,
// whose code is one vector's: a large kernel is bound by its code's bytes, and the humanoid's 30
// angles written out as 15 SSE2 vectors are 9 KB of each of its kernels, 1.4 KB as the loop
// (bench/README.md: its kernels on baseline x86-64 4 to 9% faster so; Solo-12's 12 angles so
// keep its forward dynamics below the size at which it ran either 272 or 425 ns by layout). Fewer
// are written out: UR3's transforms (6 angles, 3 SSE2 vectors) took 40.8 ns as the loop, 37.8
// written out; the humanoid's mass matrix with AVX-512 (30 angles, 3 vectors and a rest) 489 ns
// as the loop, 328 written out (medians of bench/placement.sh).
inline constexpr std::size_t kTrigLoopAngles = 12;

// The angles from At on: whole vectors of W lanes (a loop over them, see kTrigLoopAngles), then
// a padded one if the rest fills more than half of it, else narrower vectors; one angle alone by
// sin_cos(@real@).
template <std::size_t W, std::size_t At, std::size_t N>
__attribute__((always_inline)) inline void blocks(const @real@ (&x)[N], SinCosN<N>& out, bool& wide) noexcept {
  constexpr std::size_t kRest = N - At;
  if constexpr (kRest == 0) {
    return;
  } else if constexpr (W > 1 && kRest >= kTrigLoopAngles && kRest >= 4 * W) {
    constexpr std::size_t kEnd = At + kRest / W * W;
    typename Lanes<W>::U library{};  // all ones in a lane that had an angle for the library
    for (std::size_t at = At; at < kEnd; at += W) {
      typename Lanes<W>::V sv, cv;
      library |= ~lanes<W>(load_at<W>(x, at, std::make_index_sequence<W>{}), sv, cv);
      __builtin_memcpy(out.s + at, &sv, sizeof sv);
      __builtin_memcpy(out.c + at, &cv, sizeof cv);
    }
    for (std::size_t l = 0; l < W; ++l) wide |= library[l] != 0;
    blocks<W, kEnd>(x, out, wide);
  } else if constexpr (W == 1) {
    const SinCos r = sin_cos(x[At]);
    out.s[At] = r.s;
    out.c[At] = r.c;  // the library's answer already where it must be
  } else if constexpr (kRest >= W) {
    block<W, At>(x, out, wide);
    blocks<W, At + W>(x, out, wide);
  } else if constexpr (2 * kRest > W) {
    block<W, At>(x, out, wide);
  } else {
    blocks<W / 2, At>(x, out, wide);
  }
}

// When an angle is large or not finite and one vector held them all: every angle again by
// sin_cos(@real@), which gives such an angle to the standard library. Out of line and taking only
// x, so that the fast path neither stores its results for it nor keeps them in memory (a loop
// writing into the fast path's results did both: UR3's gravity with AVX-512 13.4 ns, 12.9 so; on
// baseline x86-64, where the results are in memory anyway, the loop was 0.6 ns faster and stays).
template <std::size_t N>
__attribute__((noinline, cold)) SinCosN<N> library(const @real@ (&x)[N]) noexcept {
  SinCosN<N> out;
  for (std::size_t i = 0; i < N; ++i) {
    const SinCos r = sin_cos(x[i]);
    out.s[i] = r.s;
    out.c[i] = r.c;
  }
  return out;
}
}  // namespace trig_detail

// Inlined, so that the kernel takes its sines and cosines out of the vector registers (a call would
// return them through memory).
template <std::size_t N>
__attribute__((always_inline)) inline SinCosN<N> sin_cos(const @real@ (&x)[N]) noexcept {
  SinCosN<N> out;
  bool wide = false;
  trig_detail::blocks<kTrigLanes, 0>(x, out, wide);
  if constexpr (N <= kTrigLanes) {
    if (__builtin_expect(wide, 0)) out = trig_detail::library(x);
  } else if (wide) {  // large or not finite: the standard library, as sin_cos(@real@) does
    for (std::size_t i = 0; i < N; ++i)
      if (!(std::fabs(x[i]) < @limit@)) {
        out.s[i] = std::sin(x[i]);
        out.c[i] = std::cos(x[i]);
      }
  }
  return out;
}
#else
inline constexpr std::size_t kTrigLanes = 1;
template <std::size_t N>
inline SinCosN<N> sin_cos(const @real@ (&x)[N]) noexcept {
  SinCosN<N> out;
  for (std::size_t i = 0; i < N; ++i) {
    const SinCos r = sin_cos(x[i]);
    out.s[i] = r.s;
    out.c[i] = r.c;
  }
  return out;
}
#endif
)";
  return p.fill(text, p.single ? kFloatWords : kDoubleWords);
}

std::string pair_source(const Precision& p) {
  const std::string r = p.real();
  std::string ops;
  for (const char* op : {"+", "-", "*", "/"})
    ops += fmt::format("inline Pair operator{0}(Pair a, Pair b) noexcept {{ return {{a.v[0] {0} b.v[0], a.v[1] {0} b.v[1]}}; }}\n"
                       "inline Pair operator{0}(Pair a, {1} b) noexcept {{ return {{a.v[0] {0} b, a.v[1] {0} b}}; }}\n"
                       "inline Pair operator{0}({1} a, Pair b) noexcept {{ return {{a {0} b.v[0], a {0} b.v[1]}}; }}\n",
                       op, r);
  return fmt::format(R"(
// Pair: two {0}s side by side, the values of two mirrored limbs (a humanoid's left and right legs)
// that a kernel computes with one vector instruction (gendyn's `lanes` pass): Pair{{a, b}} packs
// them, t[0] and t[1] take them back, and an operation with a {0} operand uses it in both lanes.
// GCC's and Clang's vector extensions, elsewhere a struct of two.
#if defined(__GNUC__)
typedef {0} Pair __attribute__((vector_size({1})));
#else
struct Pair {{
  {0} v[2];
  {0} operator[](int i) const noexcept {{ return v[i]; }}
}};
inline Pair operator-(Pair a) noexcept {{ return {{-a.v[0], -a.v[1]}}; }}
{2}#endif
)",
                     r, 2 * (p.single ? 4 : 8), ops);
}

}  // namespace gendyn::emit
