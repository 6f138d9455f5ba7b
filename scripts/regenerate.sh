#!/usr/bin/env bash
# Rewrites generated/ and cmake/GendynManifest.cmake from the current generator (run after
# changing the generator, its kernel registry or a model).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build >/dev/null
cmake --build build -j"$(nproc)" --target gendyn
for yaml in models/*.yaml; do
  name=$(basename "$yaml" .yaml)
  rm -rf "generated/$name"
  ./build/gendyn/gendyn "$yaml" -o "generated/$name" --batch --report=json > "generated/$name.report.json.tmp"
  mv "generated/$name.report.json.tmp" "generated/$name/${name}_report.json"
done
./build/gendyn/gendyn --manifest > cmake/GendynManifest.cmake.tmp
mv cmake/GendynManifest.cmake.tmp cmake/GendynManifest.cmake
