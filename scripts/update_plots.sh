#!/usr/bin/env bash
# Copies the plots that `ctest -L example` wrote under build/examples/ into docs/images/, where
# the README shows them. Run after an example changes: scripts/test.sh -L example && scripts/update_plots.sh
set -euo pipefail
cd "$(dirname "$0")/.."
for svg in build/examples/*/*.svg; do
  cp "$svg" docs/images/
  echo "docs/images/$(basename "$svg")"
done
