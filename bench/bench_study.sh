#!/bin/sh
# Study throughput (issue 14), not a test: a 40-variant study of 60 s
# sessions with -j 2, against the same 40 runs as two independent loops of
# `kneexo run` started side by side; the collector's share of the study's
# wall time (kneexo study collect over the finished folders); the check
# before the runs.  usage: sh bench/bench_study.sh [build/kneexo]
# Targets: -j 2 at >= 95 % of the side-by-side rate; collector <= 5 %.
set -eu
KX=$(realpath "${1:-build/kneexo}")
W=$(mktemp -d "${TMPDIR:-/tmp}/kxbench.XXXXXX")
trap 'rm -rf "$W"' EXIT
now() { date +%s.%N; }
B=bench/study_session_60s.yaml

t0=$(now)
"$KX" study bench/study_40.yaml --out "$W/study" -j 2 --quiet
t1=$(now)
# the same 40 runs, two independent loops side by side
loop() {  # $1: first variant (0 or 1), steps of 2
  i=$1
  while [ $i -lt 40 ]; do
    h=$(awk -v i=$i 'BEGIN { printf "%.10g", 1.5 + 0.4 * i / 39 }')
    "$KX" run $B --set patient.height_m=$h --out "$W/side$1" --quiet >/dev/null
    i=$((i + 2))
  done
}
t2=$(now)
loop 0 & p0=$!
loop 1 & p1=$!
wait $p0 $p1
t3=$(now)
# the collector: every variant collected again into the database
t4=$(now)
"$KX" study collect "$W/study" >/dev/null
t5=$(now)
# the check before the runs (base + 40 levels validated), on a finished study
t6=$(now)
"$KX" study bench/study_40.yaml --out "$W/study" -j 2 --quiet
t7=$(now)
awk -v s="$t0" -v e="$t1" -v a="$t2" -v b="$t3" -v c0="$t4" -v c1="$t5" -v k0="$t6" -v k1="$t7" 'BEGIN {
  st = e - s; side = b - a; col = c1 - c0; chk = k1 - k0
  printf "study -j 2:          %.1f s for 40 variants (%.3f variants/s)\n", st, 40 / st
  printf "two loops of run:    %.1f s for 40 runs (%.3f runs/s)\n", side, 40 / side
  printf "study rate / side-by-side rate: %.1f %% (target >= 95 %%)\n", 100 * side / st
  printf "collect of 40 variants: %.2f s = %.2f %% of the study wall time (target <= 5 %%)\n", col, 100 * col / st
  printf "check + resume scan of a finished study: %.2f s\n", chk
}'
