#pragma once
// The model hash printed in every generated banner: FNV-1a of the source bytes, 16 hex digits.
// Shared by the YAML and the URDF loader so the same bytes always give the same hash.

#include <cstdint>
#include <cstdio>
#include <string>

namespace gendyn::model::detail {

inline std::string source_hash(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace gendyn::model::detail
