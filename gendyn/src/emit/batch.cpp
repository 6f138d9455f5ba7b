#include "gendyn/emit/batch.hpp"

namespace gendyn::emit {
namespace {

// The words of the batch texts that depend on the precision: the layout's width is 8 doubles or
// 16 floats (an AVX-512 vector either way), the power-of-two rows 1 KiB.
std::vector<std::pair<std::string, std::string>> words(const Precision& p) {
  if (p.single) return {{"@width@", "16"}, {"@kib@", "256"}, {"@lanes_doc@", "SSE2 4, AVX 8, AVX-512 16"}};
  return {{"@width@", "8"}, {"@kib@", "128"}, {"@lanes_doc@", "SSE2 2, AVX 4, AVX-512 8"}};
}

}  // namespace

std::string batch_header_source(const Precision& p) {
  return p.fill(R"(// Batched kernels: every kernel of this model over n states in one call, batch::KERNEL(n, ...), with
// the single-state kernel's arguments in the same order and the same pass pipeline's statements.
//
// Layout: structure of arrays, rows of padded(n) states. Each argument holds its single-state array's
// entries one after the other, each entry a row: entry k of state i is at x[k * padded(n) + i] (q: kNq
// rows, tau: kDof rows, M: kDof * kDof rows in M's row-major order, ...). padded(n) rounds n up to a
// multiple of kWidth = @width@ states, the layout's fixed lane width (whatever vectors the target has), and
// adds kWidth more where that is a multiple of @kib@ (1 KiB of @real@s): rows a power of two apart fall
// on the same cache sets (measured: UR3's mass matrix at n = 1024 6x slower per state than at 1000).
// Every array holds (its single-state size) * padded(n) @real@s. The kernels compute whole groups of
// kWidth states: the padding states (i from n to padded(n)) are computed on whatever they hold and
// their outputs are written, never read back (give them finite values, zeros or a copy of a state,
// where floating-point exceptions are trapped). n = 0 does nothing. Any alignment (unaligned loads and
// stores; 64-byte alignment is a little faster). Outputs must not overlap inputs or each other (a
// build without NDEBUG asserts it). Params, where the model has them, are the same for every state.
//
// kLanes (<= kWidth) states are computed at once: the widest @real@ vector of the target the kernels
// are compiled for (@lanes_doc@; GCC's and Clang's vector extensions, chosen at compile
// time). Without them (another compiler, or -ffast-math) it is 1, the same code on @real@s. Read here,
// kLanes is what this translation unit's flags give; the layout does not depend on it.
inline constexpr std::size_t kWidth = @width@;
constexpr std::size_t padded(std::size_t n) noexcept {
  const std::size_t rows = (n + kWidth - 1) / kWidth * kWidth;
  return rows % @kib@ == 0 && rows > 0 ? rows + kWidth : rows;
}
#if defined(__GNUC__) && !defined(__FAST_MATH__)
inline constexpr std::size_t kLanes = kTrigLanes;
#else
inline constexpr std::size_t kLanes = 1;
#endif
static_assert(kWidth % kLanes == 0);
)", words(p));
}

std::string batch_support_source(const Precision& p) {
  return p.fill(R"(namespace {
#if defined(__GNUC__) && !defined(__FAST_MATH__)
using Pack = trig_detail::Lanes<kLanes>::V;  // one value of kLanes states
using Bits = trig_detail::Lanes<kLanes>::U;

__attribute__((always_inline)) inline Pack load(const @real@* p) noexcept {
  Pack v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
__attribute__((always_inline)) inline void store(@real@* p, Pack v) noexcept { std::memcpy(p, &v, sizeof v); }
// x in every lane (x - 0 is x, -0 and NaN included), or the vector itself.
__attribute__((always_inline)) inline Pack splat(@real@ x) noexcept { return x - Pack{}; }
__attribute__((always_inline)) inline Pack splat(Pack x) noexcept { return x; }
__attribute__((always_inline)) inline void store(@real@* p, @real@ x) noexcept { store(p, splat(x)); }

template <std::size_t N>
struct SinCosPacks {
  Pack s[N], c[N];
};
// The single-state sin_cos() lane by lane, for N angles: the same polynomials, within the same
// 2 ulp. `small` keeps the lanes whose angles are not for the library.
template <std::size_t N, std::size_t... I>
__attribute__((always_inline)) inline SinCosPacks<N> polynomials(const Pack (&x)[N], Bits& small, std::index_sequence<I...>) noexcept {
  SinCosPacks<N> r;
  ((small &= trig_detail::lanes<kLanes>(x[I], r.s[I], r.c[I])), ...);
  return r;
}
// Angles of @limit@ and more, or not finite, in some lane: everything again, those lanes from the
// standard library, as sin_cos(@real@) does. Out of line and rare, so that the common path keeps
// its vectors in registers.
template <std::size_t N>
__attribute__((noinline, cold)) SinCosPacks<N> sin_cos_wide(const Pack (&x)[N]) noexcept {
  Bits small = ~Bits{};
  SinCosPacks<N> r = polynomials(x, small, std::make_index_sequence<N>{});
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t l = 0; l < kLanes; ++l)
      if (!(std::fabs(x[i][l]) < @limit@)) {
        r.s[i][l] = std::sin(x[i][l]);
        r.c[i][l] = std::cos(x[i][l]);
      }
  return r;
}
template <std::size_t N, std::size_t... I>
__attribute__((always_inline)) inline SinCosPacks<N> sin_cos(const Pack (&x)[N], std::index_sequence<I...> in_order) noexcept {
  Bits small = ~Bits{};
  SinCosPacks<N> r = polynomials(x, small, in_order);
  @bits@ lane[kLanes], all = ~@bits@{0};
  std::memcpy(lane, &small, sizeof small);
  for (std::size_t l = 0; l < kLanes; ++l) all &= lane[l];
  if (all == 0) {
    const Pack copy[N] = {x[I]...};  // the call takes a copy: x itself stays in registers
    r = sin_cos_wide(copy);
  }
  return r;
}
template <std::size_t N>
__attribute__((always_inline)) inline SinCosPacks<N> sin_cos(const Pack (&x)[N]) noexcept {
  return sin_cos(x, std::make_index_sequence<N>{});
}
// Lane by lane (inverse kinematics only; the compiler packs the square roots).
__attribute__((always_inline)) inline Pack sqrt(Pack x) noexcept {
  Pack r;
  for (std::size_t l = 0; l < kLanes; ++l) r[l] = std::sqrt(x[l]);
  return r;
}
template <class A, class B>
__attribute__((always_inline)) inline Pack atan2(A a, B b) noexcept {
  const Pack y = splat(a), x = splat(b);
  Pack r;
  for (std::size_t l = 0; l < kLanes; ++l) r[l] = std::atan2(y[l], x[l]);
  return r;
}
// a > 0 ? b : c in each lane, by a mask (the same in GCC and Clang).
template <class A, class B, class C>
__attribute__((always_inline)) inline Pack select(A a, B b, C c) noexcept {
  const Bits pick = (Bits)(splat(a) > @zero@);
  return (Pack)(((Bits)splat(b) & pick) | ((Bits)splat(c) & ~pick));
}
#else
using Pack = @real@;
inline Pack load(const @real@* p) noexcept { return *p; }
inline void store(@real@* p, Pack v) noexcept { *p = v; }
template <std::size_t N>
struct SinCosPacks {
  Pack s[N], c[N];
};
template <std::size_t N>
inline SinCosPacks<N> sin_cos(const Pack (&x)[N]) noexcept {
  const SinCosN<N> r = ::NAMESPACE::sin_cos(x);
  SinCosPacks<N> out;
  for (std::size_t i = 0; i < N; ++i) {
    out.s[i] = r.s[i];
    out.c[i] = r.c[i];
  }
  return out;
}
inline Pack sqrt(Pack x) noexcept { return std::sqrt(x); }
inline Pack atan2(Pack y, Pack x) noexcept { return std::atan2(y, x); }
inline Pack select(Pack a, Pack b, Pack c) noexcept { return a > @zero@ ? b : c; }
#endif

#ifndef NDEBUG
// Whether [a, a + na) and [b, b + nb) share a @real@.
inline bool overlap(const @real@* a, std::size_t na, const @real@* b, std::size_t nb) noexcept {
  const auto x = reinterpret_cast<std::uintptr_t>(a), y = reinterpret_cast<std::uintptr_t>(b);
  return na > 0 && nb > 0 && x < y + nb * sizeof(@real@) && y < x + na * sizeof(@real@);
}
#endif
}  // namespace

#if defined(__GNUC__) && !defined(__clang__)
// GCC's RTL dead-store elimination compares the blocks' stores pairwise (rows a runtime stride
// apart, which it cannot tell apart) and finds none dead: half of the compile time of a large model.
#pragma GCC optimize("no-dse")
#endif
)", words(p));
}

}  // namespace gendyn::emit
