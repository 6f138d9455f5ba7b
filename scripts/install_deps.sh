#!/usr/bin/env bash
# Installs the Debian 12 packages gendyn needs, only those that are missing.
set -euo pipefail
pkgs=(g++ cmake make pkg-config libeigen3-dev libginac-dev libfmt-dev libcli11-dev catch2
      libbenchmark-dev libyaml-cpp-dev libcomedi-dev rt-tests liborocos-kdl-dev libmujoco-dev liburdfdom-dev
      # The fuzz smoke run in .ci/run (scripts/fuzz.sh): clang++-14 builds the libFuzzer targets
      # under ASan + UBSan; libclang-rt-14-dev holds the libFuzzer and sanitizer runtimes
      # (libclang_rt.fuzzer-x86_64.a, libclang_rt.asan-x86_64.a), which clang-14 alone lacks.
      clang-14 libclang-rt-14-dev
      # gendyn_add_python_module (cmake/GendynAddPythonModule.cmake) builds a model's kernels as a
      # NumPy module with pybind11 against Debian's python3 (python3-dev is the headers); the test
      # 'python_kernels' runs pytest on them (tests/python/).
      pybind11-dev python3-dev python3-numpy python3-pytest
      # The examples' plots (scripts/plot_examples.py: the test example_plots, scripts/update_plots.sh).
      python3-matplotlib)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "installing: ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
