#pragma once
// The order in which a kernel's statements are written. A flat kernel of thousands of statements
// is bound by the bytes the core fetches, and those grow with the values the compiler must keep
// across statements: each value live past the sixteen (SSE2) or thirty-two (AVX-512) vector
// registers is spilled and reloaded with a longer instruction. schedule_for_pressure() writes the
// statements in a dependency order chosen greedily, as list schedulers for register pressure do:
// of the statements whose operands exist, the one that leaves the fewest values live (it defines a
// value and ends the fewest, or stores an output and ends others), ties in the order given. The
// humanoid's mass matrix (bench/humanoid) went from 37.2 to 31.0 KB with AVX-512 and from 56.5 to
// 51.7 KB on baseline x86-64, with outputs stored as soon as they are known (bench/README.md).

#include <cstddef>
#include <vector>

namespace gendyn::emit {

// Statement i reads the values of statements refs[i] (each earlier in the given order) and
// defines a value if defines[i]; the result is a permutation of 0..n-1 that keeps every
// statement after those it reads.
std::vector<std::size_t> schedule_for_pressure(const std::vector<std::vector<std::size_t>>& refs,
                                               const std::vector<char>& defines);

}  // namespace gendyn::emit
