// sanitized_kernels: every shipped model's generated kernels built with ASan + UBSan and strict
// warnings, run at finite, NaN, ±Inf and huge inputs (see exercise_kernels.hpp). Exit status 0
// only if no sanitizer fired (they abort) and finite inputs always gave finite outputs.
#include <cstdio>

#include "sanitize_models.inc"

int main() {
  const int bad = exercise_all();
  std::printf("sanitized_kernels: %d non-finite outputs from finite inputs\n", bad);
  return bad == 0 ? 0 : 1;
}
