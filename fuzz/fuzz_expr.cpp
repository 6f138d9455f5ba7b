// libFuzzer target: see fuzz/entry_points.hpp for what counts as a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "entry_points.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  gendyn::fuzz::run_expr(text);
  return 0;
}
