#!/usr/bin/env bash
# Builds the libFuzzer targets in build-fuzz/ (clang++-14, everything under ASan + UBSan) and runs
# each for SECONDS (default 60) over its seed corpus with its dictionary. New inputs go to
# build-fuzz/corpus/<target>/ (the seeds in fuzz/corpus/ stay as committed); crashes to
# build-fuzz/findings/<target>/. Exits nonzero if any target found something.
# FUZZ_JOBS=N runs N targets at once (default 1); FUZZ_TARGETS="expr urdf" picks targets.
set -uo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
cxx=${CXX_FUZZ:-clang++-14}
build=build-fuzz
targets=${FUZZ_TARGETS:-"model_yaml expr urdf"}
jobs=${FUZZ_JOBS:-1}

cmake -S . -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGENDYN_FUZZ=ON \
  -DGENDYN_BUILD_TESTS=OFF -DGENDYN_BUILD_EXAMPLES=OFF -DGENDYN_BUILD_BENCH=OFF >/dev/null || exit 2
cmake --build "$build" -j"$(nproc)" --target $(for t in $targets; do echo "fuzz_$t"; done) || exit 2

# Third-party leaks (fuzz/lsan.supp) are not findings; everything else is.
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0"

run_one() {
  local t=$1 dict=$2
  mkdir -p "$build/corpus/$t" "$build/findings/$t"
  "$build/fuzz/fuzz_$t" "$build/corpus/$t" "fuzz/corpus/$t" "fuzz/regressions/$t" \
    -dict="fuzz/dict/$dict.dict" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 \
    -artifact_prefix="$build/findings/$t/" -print_final_stats=1 >"$build/fuzz_$t.log" 2>&1
  echo $? >"$build/fuzz_$t.rc"
}

running=0
for t in $targets; do
  case $t in model_yaml) dict=yaml ;; *) dict=$t ;; esac
  mkdir -p "fuzz/regressions/$t"
  run_one "$t" "$dict" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then wait -n; running=$((running - 1)); fi
done
wait

status=0
for t in $targets; do
  rc=$(cat "$build/fuzz_$t.rc")
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$build/fuzz_$t.log" | grep -o '[0-9]*$')
  cov=$(grep -o 'cov: [0-9]*' "$build/fuzz_$t.log" | tail -1)
  if [ "$rc" = 0 ]; then
    echo "fuzz_$t: ${execs:-?} executions, $cov, no findings"
  else
    echo "fuzz_$t: FINDING (exit $rc) after ${execs:-?} executions; see $build/fuzz_$t.log and $build/findings/$t/"
    status=1
  fi
done
exit $status
