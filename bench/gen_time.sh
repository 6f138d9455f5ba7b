#!/usr/bin/env bash
# Generation time and peak memory of gendyn itself (tracker issue 14), one model per row:
#   bench/gen_time.sh GENDYN [MODEL...] [-- EXTRA GENDYN ARGS]
# Default models: the general-geometry chains tests/models/general5.yaml and general7.yaml
# (non-right twists, non-zero a and d, a tool of generic orientation) and models/ur3.yaml. Every
# kernel is generated (--kernels=all, the default) into a scratch directory; wall and user time
# and the maximum resident set size come from /usr/bin/time -v. Figures are recorded, not
# asserted (ctest -L long runs it); bench/README.md has a table of them.
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: $0 GENDYN [MODEL...] [-- EXTRA GENDYN ARGS]" >&2
  exit 1
fi
gendyn=$1
shift
src=$(cd "$(dirname "$0")/.." && pwd)
models=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  models+=("$1")
  shift
done
[ $# -gt 0 ] && shift  # the --
extra=("$@")
if [ ${#models[@]} -eq 0 ]; then
  models=("$src/tests/models/general5.yaml" "$src/tests/models/general7.yaml" "$src/models/ur3.yaml")
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/gendyn_gen_time.XXXXXX")
trap 'rm -rf "$work"' EXIT

printf '%-14s %10s %10s %12s  %s\n' model "wall s" "user s" "max RSS MB" "notes"
status=0
for m in "${models[@]}"; do
  name=$(basename "$m" .yaml)
  name=${name%.urdf}
  if [ -x /usr/bin/time ]; then
    rc=0
    /usr/bin/time -v -o "$work/time.txt" "$gendyn" "$m" -o "$work/$name" ${extra[@]+"${extra[@]}"} \
      >"$work/out.txt" 2>"$work/err.txt" || rc=$?
    wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$work/time.txt" |
      awk -F: '{ s = 0; for (i = 1; i <= NF; ++i) s = s * 60 + $i; printf "%.2f", s }')
    user=$(sed -n 's/.*User time (seconds): //p' "$work/time.txt")
    rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$work/time.txt" | awk '{ printf "%.0f", $1 / 1024 }')
  else  # no GNU time: wall time only
    rc=0
    start=$(date +%s.%N)
    "$gendyn" "$m" -o "$work/$name" ${extra[@]+"${extra[@]}"} >"$work/out.txt" 2>"$work/err.txt" || rc=$?
    wall=$(echo "$(date +%s.%N) - $start" | bc)
    user=-
    rss=-
  fi
  note=""
  if grep -q 'search budget exhausted' "$work/err.txt"; then note="IK search: budget exhausted; "
  elif grep -q 'no closed-form inverse kinematics' "$work/err.txt"; then note="IK search: no closed form; "; fi
  if grep -q 'raw stage skipped' "$work/err.txt"; then note+="raw stage skipped (over budget); "; fi
  [ "$rc" -eq 0 ] || { note="FAILED (exit $rc): $(head -c 300 "$work/err.txt")"; status=1; }
  printf '%-14s %10s %10s %12s  %s\n' "$name" "$wall" "$user" "$rss" "$note"
done
exit $status
