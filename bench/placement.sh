#!/usr/bin/env bash
# Runs bench_placement_0..7 (the same kernels at eight addresses, bench/placement.cpp) from the
# build's bench directory and prints, per model and operation, gendyn's and the numeric
# baseline's median ns over the eight with the fastest and slowest, and the ratio of the medians.
#   bench/placement.sh [BUILD_DIR]   (default: build)
set -euo pipefail
dir="${1:-build}/bench"
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for exe in "$dir"/bench_placement_[0-9]*; do
  "$exe" | grep -v '^#' >> "$out"
done
python3 - "$out" <<'PY'
import statistics, sys
runs = {}
for line in open(sys.argv[1]):
    model, op, g, n = line.split()
    runs.setdefault((model, op), []).append((float(g), float(n)))
print(f"{'model':9} {'operation':17} {'gendyn median [fastest-slowest]':>32} {'numeric median':>15} {'num/gen':>8}")
for (model, op), v in runs.items():
    g = [x[0] for x in v]; n = [x[1] for x in v]
    gm, nm = statistics.median(g), statistics.median(n)
    print(f"{model:9} {op:17} {gm:12.1f} [{min(g):7.1f}-{max(g):7.1f}] {nm:15.1f} {nm / gm:8.2f}   ({len(v)} layouts)")
PY
