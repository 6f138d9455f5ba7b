#!/usr/bin/env bash
# Draws the examples' plots (scripts/plot_examples.py, matplotlib) from the CSV files that
# `ctest -L example` wrote under build/examples/, as PNG and SVG into docs/images/, where the
# README shows them. Run after an example changes: scripts/test.sh -L example && scripts/update_plots.sh
set -euo pipefail
cd "$(dirname "$0")/.."
python=/usr/bin/python3  # Debian's, with python3-matplotlib (scripts/install_deps.sh)
[ -x "$python" ] || python=python3
"$python" scripts/plot_examples.py build/examples docs/images "$@"
