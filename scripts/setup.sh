#!/usr/bin/env bash
# One command from a fresh Debian 12 machine: install what is missing, build, and run gendyn on the
# default model (prints the operation-count table, writes the kernels to out/<model>/).
set -euo pipefail
cd "$(dirname "$0")/.."
model=${1:-models/report_rrr.yaml}
scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DGENDYN_BUILD_TESTS=OFF >/dev/null
cmake --build build -j"$(nproc)" --target gendyn
name=$(basename "$model" .yaml)
./build/gendyn/gendyn "$model" -o "out/$name" --report
echo "kernels written to out/$name/"
