#!/usr/bin/env bash
# Period jitter of runtime::core::FixedRateLoop on this machine beside cyclictest (rt-tests), run
# the same way: one thread, SCHED_FIFO at the same priority, the same interval and number of
# cycles, memory locked, the same /dev/cpu_dma_latency request, CLOCK_MONOTONIC absolute sleeps.
# The two runs are made one after the other, never at the same time.
#
# Both report wakeup latency: the time read right after the wakeup minus the absolute time slept
# until. (loop_jitter reads it at the top of the cycle's step(), so its figure also includes the
# loop's few instructions between the wakeup and the cycle.) The ratio printed is ours / cyclictest.
#
#   scripts/jitter.sh [-s SECONDS] [-p PRIO] [-i INTERVAL_US] [-H HIST_MAX_US] [-b BUILD_DIR]
#                     [-r REPEATS] [--default-system]
#     -s SECONDS        length of each run (default 30)
#     -p PRIO           SCHED_FIFO priority of both (default 80)
#     -i INTERVAL_US    period / interval in microseconds (default 1000)
#     -H HIST_MAX_US    cyclictest histogram range, for its p99 (default 20000)
#     -b BUILD_DIR      build directory holding bench/loop_jitter (default: build, then build-bench)
#     -r REPEATS        run the pair REPEATS times, alternating, and summarise them (default 1)
#     --default-system  neither program touches /dev/cpu_dma_latency (cyclictest --default-system)
#
# Needs root (or CAP_SYS_NICE + CAP_IPC_LOCK) for SCHED_FIFO and mlockall; without them both run
# with normal scheduling and say so. cyclictest is in the rt-tests package; if it is missing, only
# loop_jitter runs and the script exits with status 3. CYCLICTEST=/path/to/cyclictest overrides
# the one found on PATH.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=30
prio=80
interval=1000
histmax=20000
build=""
default_system=0
repeats=1

while [[ $# -gt 0 ]]; do
  case "$1" in
    -s) seconds=$2; shift 2 ;;
    -p) prio=$2; shift 2 ;;
    -i) interval=$2; shift 2 ;;
    -H) histmax=$2; shift 2 ;;
    -b) build=$2; shift 2 ;;
    -r) repeats=$2; shift 2 ;;
    --default-system) default_system=1; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "jitter.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for v in "$seconds:-s" "$prio:-p" "$interval:-i" "$histmax:-H" "$repeats:-r"; do
  [[ ${v%%:*} =~ ^[0-9]+$ && ${v%%:*} -gt 0 ]] || { echo "jitter.sh: ${v##*:} needs a positive integer" >&2; exit 2; }
done

if [[ -z $build ]]; then
  for d in "$repo/build" "$repo/build-bench"; do
    [[ -x $d/bench/loop_jitter ]] && { build=$d; break; }
  done
fi
ours=${build:+$build/bench/loop_jitter}
if [[ -z $ours || ! -x $ours ]]; then
  echo "jitter.sh: loop_jitter not built; run: cmake --build <build> --target loop_jitter (and pass -b <build>)" >&2
  exit 2
fi

loops=$(( seconds * 1000000 / interval ))
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

ct=${CYCLICTEST:-$(command -v cyclictest || true)}
[[ -n $ct && -x $ct ]] || ct=""
if [[ -z $ct ]]; then
  echo "jitter.sh: cyclictest not found (it is in the rt-tests package: apt-get install rt-tests);" \
       "running loop_jitter alone, no comparison" >&2
fi

echo "jitter: $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), $(nproc) CPUs, kernel $(uname -r)," \
     "realtime kernel: $( [[ $(cat /sys/kernel/realtime 2>/dev/null || echo 0) == 1 ]] && echo yes || echo no )," \
     "load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "each run: ${loops} cycles of ${interval} us (${seconds} s), SCHED_FIFO ${prio}, mlockall," \
     "$( ((default_system)) && echo 'no /dev/cpu_dma_latency request' || echo '/dev/cpu_dma_latency held at 0')"
echo

# --- ours: sets o_min o_mean o_p99 o_max o_over o_skip o_rt ---------------------------------------
ours_args=(--seconds "$seconds" --period-us "$interval" --priority "$prio")
((default_system)) || ours_args+=(--cpu-dma-latency)
run_ours() {
  echo "\$ $ours ${ours_args[*]}"
  local rc=0
  "$ours" "${ours_args[@]}" > "$tmp/ours.txt" 2> "$tmp/ours.err" || rc=$?
  grep -v '^RESULT' "$tmp/ours.txt" || true
  sed 's/^/  (stderr) /' "$tmp/ours.err"
  if [[ $rc -ne 0 ]]; then
    echo "jitter.sh: loop_jitter failed (status $rc)" >&2
    exit 1
  fi
  read -r o_min o_mean o_p99 o_max < <(awk '$1 == "RESULT" && $2 == "latency_us" {print $3, $4, $5, $6}' "$tmp/ours.txt")
  read -r o_over o_skip < <(awk '$1 == "RESULT" && $2 == "overruns" {print $3, $4}' "$tmp/ours.txt")
  o_rt=$(awk '$1 == "RESULT" && $2 == "realtime" {print $3, $4}' "$tmp/ours.txt")
  echo
}

# --- cyclictest: sets c_min c_mean c_p99 c_max c_over c_late ---------------------------------------
ct_args=(-m -p "$prio" -i "$interval" -l "$loops" -q -t1 -h "$histmax")
((default_system)) && ct_args+=(--default-system)
have_json=0
if [[ -n $ct ]] && "$ct" --help 2>&1 | grep -q -- '--json'; then
  ct_args+=(--json="$tmp/ct.json")
  have_json=1
fi
ct_field() { awk -v k="$1" -F': *' '$1 == "# " k {print $2 + 0; exit}' "$tmp/ct.txt"; }
run_ct() {
  echo "\$ $ct ${ct_args[*]}"
  local rc=0
  "$ct" "${ct_args[@]}" > "$tmp/ct.txt" 2> "$tmp/ct.err" || rc=$?
  grep '^#' "$tmp/ct.txt" | grep -v -e '^# Histogram$' -e '^# Thread' -e 'Overflow at cycle' || true
  sed 's/^/  (stderr) /' "$tmp/ct.err"
  if [[ $rc -ne 0 ]]; then
    echo "jitter.sh: cyclictest failed (status $rc)" >&2
    exit 1
  fi
  c_min=$(ct_field "Min Latencies")
  c_max=$(ct_field "Max Latencies")
  c_mean=$(ct_field "Avg Latencies")   # integer us in the text output
  c_over=$(ct_field "Histogram Overflows")
  if ((have_json)); then                # the JSON has the mean to 0.01 us
    if command -v jq > /dev/null; then
      c_mean=$(jq '.thread."0".avg' "$tmp/ct.json")
    elif command -v python3 > /dev/null; then
      c_mean=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["thread"]["0"]["avg"])' "$tmp/ct.json")
    fi
  fi
  # p99 from the histogram (1 us bins, value = lower edge); ">H" when it falls among the overflows.
  c_p99=$(awk -v over="${c_over:-0}" -v hmax="$histmax" '
    /^[0-9]+[ \t]+[0-9]+$/ { bin[n] = $1 + 0; cnt[n] = $2 + 0; total += $2; n++ }
    END {
      total += over; need = int(0.99 * total); if (need < 0.99 * total) need++;
      for (i = 0; i < n; i++) { seen += cnt[i]; if (seen >= need) { print bin[i]; exit } }
      print ">" hmax
    }' "$tmp/ct.txt")
  # Wakeups later than one interval (our loop counts these as overruns: the empty cycle ended
  # after its deadline).
  c_late=$(awk -v over="${c_over:-0}" -v hmax="$histmax" -v iv="$interval" '
    /^[0-9]+[ \t]+[0-9]+$/ { if ($1 + 0 >= iv) late += $2 }
    END { if (hmax >= iv) late += over; print late + 0 }' "$tmp/ct.txt")
  echo
}

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b ~ /^>/ || a == "" || b + 0 <= 0) print "-"; else printf "%.2f", a / b }'; }

if [[ -z $ct ]]; then
  for ((r = 1; r <= repeats; r++)); do run_ours; done
  echo "jitter.sh: cyclictest not found (rt-tests); no comparison made" >&2
  exit 3
fi

pairs=()
for ((r = 1; r <= repeats; r++)); do
  ((repeats > 1)) && echo "=== pair $r of $repeats ($( ((r % 2)) && echo 'loop_jitter first' || echo 'cyclictest first'))"
  if ((r % 2)); then run_ours; run_ct; else run_ct; run_ours; fi
  echo "wakeup latency (us), same priority / interval / count / mlock:"
  printf '  %-12s %14s %14s %22s\n' "" "loop_jitter" "cyclictest" "ratio ours/cyclictest"
  printf '  %-12s %14.2f %14s %22s\n' "min" "$o_min" "$c_min" "$(ratio "$o_min" "$c_min")"
  printf '  %-12s %14.2f %14s %22s\n' "mean" "$o_mean" "$c_mean" "$(ratio "$o_mean" "$c_mean")"
  printf '  %-12s %14.2f %14s %22s\n' "p99" "$o_p99" "$c_p99" "$(ratio "$o_p99" "$c_p99")"
  printf '  %-12s %14.2f %14s %22s\n' "max" "$o_max" "$c_max" "$(ratio "$o_max" "$c_max")"
  printf '  %-12s %14s %14s\n' "> ${interval} us" "$o_over" "$c_late"
  echo "> ${interval} us: wakeups later than one interval (loop_jitter: its overruns, ${o_skip} periods skipped)."
  echo "loop_jitter realtime: $o_rt; cyclictest p99 is its histogram bin (1 us, lower edge), ours is exact."
  echo "ratio of the mean: $(ratio "$o_mean" "$c_mean"), ratio of the max: $(ratio "$o_max" "$c_max")"
  echo
  pairs+=("$r $o_min $o_mean $o_p99 $o_max $o_over $c_min $c_mean $c_p99 $c_max $c_late")
done

if ((repeats > 1)); then
  echo "all $repeats pairs (us; ratio = loop_jitter / cyclictest):"
  printf '%s\n' "${pairs[@]}" | awk '
    function r(a, b) { return (b ~ /^>/ || b + 0 <= 0) ? "-" : sprintf("%.2f", a / b) }
    BEGIN { printf "  %-5s %-29s %-29s %-29s %-29s %s\n", "pair", "min ours/ct/ratio", "mean ours/ct/ratio",
                   "p99 ours/ct/ratio", "max ours/ct/ratio", "late ours/ct" }
    { printf "  %-5s %8.2f %8s %9s   %8.2f %8s %9s   %8.2f %8s %9s   %8.2f %8s %9s   %s/%s\n", $1,
             $2, $7, r($2, $7), $3, $8, r($3, $8), $4, $9, r($4, $9), $5, $10, r($5, $10), $6, $11
      n++; om += $3; cm += $8; if ($5 > ox) ox = $5; if ($10 > cx) cx = $10 }
    END { printf "  all pairs: mean of the means %.2f / %.2f (ratio %s), largest max %.2f / %.2f (ratio %s)\n",
                 om / n, cm / n, r(om / n, cm / n), ox, cx, r(ox, cx) }'
fi
