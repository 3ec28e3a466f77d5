#!/bin/sh
# Study throughput (issue 14), not a test: a 40-variant study of 60 s
# sessions with -j 2, against the same 40 runs as two independent loops of
# `kneexo run` started side by side; the collector's share of the study's
# wall time (kneexo study collect over the finished folders); the check
# before the runs.  usage: sh bench/bench_study.sh [build/kneexo]
# Targets: -j 2 at >= 95 % of the side-by-side rate; collector <= 5 %.
#
# The machine may be shared: KX_BENCH_ROUNDS rounds (default 3) alternate
# the order (study first, then the loops first), each round gives a ratio
# and the median is the figure; the CPU time (user + sys of the children)
# of both, per variant, shows the study's own overhead independently of
# the load; the load average is printed before and after.
set -eu
KX=$(realpath "${1:-build/kneexo}")
ROUNDS=${KX_BENCH_ROUNDS:-3}
W=$(mktemp -d "${TMPDIR:-/tmp}/kxbench.XXXXXX")
trap 'rm -rf "$W"' EXIT
now() { date +%s.%N; }
load() { cut -d' ' -f1 /proc/loadavg; }
# cpu FILE: the children's user + sys seconds from the `times` builtin's
# output (called in the shell that waited for them)
cpu() { sed -n 2p "$1" | awk '{ u = $1; s = $2; sub(/s$/, "", u); sub(/s$/, "", s)
  split(u, a, "m"); split(s, b, "m"); printf "%.3f\n", a[1] * 60 + a[2] + b[1] * 60 + b[2] }'; }
B=bench/study_session_60s.yaml

study() {  # $1: out folder; prints "WALL CPU"
  ( t0=$(now); "$KX" study bench/study_40.yaml --out "$1" -j 2 --quiet; t1=$(now)
    times > "$1.times"; echo "$t0 $t1 $(cpu "$1.times")" ) | awk '{ printf "%.3f %.3f\n", $2 - $1, $3 }'
}
loop() {  # $1: first variant (0 or 1), steps of 2; $2: out folder
  i=$1
  while [ $i -lt 40 ]; do
    h=$(awk -v i=$i 'BEGIN { printf "%.10g", 1.5 + 0.4 * i / 39 }')
    "$KX" run $B --set patient.height_m=$h --out "$2/side$1" --quiet >/dev/null
    i=$((i + 2))
  done
}
side() {  # $1: out folder; prints "WALL CPU"
  mkdir -p "$1"
  ( t0=$(now); loop 0 "$1" & p0=$!; loop 1 "$1" & p1=$!; wait $p0 $p1; t1=$(now)
    times > "$1.times"; echo "$t0 $t1 $(cpu "$1.times")" ) | awk '{ printf "%.3f %.3f\n", $2 - $1, $3 }'
}

echo "load average before: $(load)"
r=1
: > "$W/ratios"
while [ $r -le "$ROUNDS" ]; do
  if [ $((r % 2)) = 1 ]; then s=$(study "$W/study$r"); d=$(side "$W/side$r")
  else d=$(side "$W/side$r"); s=$(study "$W/study$r"); fi
  echo "$s $d" | awk -v r=$r -v l="$(load)" '{
    printf "round %d (%s first): study -j 2 %.1f s (%.1f s CPU), two loops %.1f s (%.1f s CPU): %.1f %% (load %s)\n",
      r, r % 2 ? "study" : "loops", $1, $2, $3, $4, 100 * $3 / $1, l }'
  echo "$s $d" | awk '{ printf "%.2f %.3f %.3f %.3f\n", 100 * $3 / $1, $1, $2 / 40, $4 / 40 }' >> "$W/ratios"
  r=$((r + 1))
done
# the collector: every variant collected again into the database
t4=$(now)
"$KX" study collect "$W/study1" >/dev/null
t5=$(now)
# the check before the runs (base + 40 levels validated), on a finished study
t6=$(now)
"$KX" study bench/study_40.yaml --out "$W/study1" -j 2 --quiet
t7=$(now)
sort -n "$W/ratios" | awk -v n="$ROUNDS" -v c0="$t4" -v c1="$t5" -v k0="$t6" -v k1="$t7" -v l="$(load)" '
  { ratio[NR] = $1; ws += $2; cs += $3; cl += $4 }
  END {
    m = ratio[int((n + 1) / 2)]
    printf "study rate / side-by-side rate: median %.1f %% of %d rounds (min %.1f, max %.1f; target >= 95 %%)\n", m, n, ratio[1], ratio[n]
    printf "CPU per variant: study %.3f s, side-by-side runs %.3f s (%.1f %% more in the study)\n", cs / n, cl / n, 100 * (cs - cl) / cl
    col = c1 - c0
    printf "collect of 40 variants: %.2f s = %.2f %% of the study wall time (mean %.1f s; target <= 5 %%)\n", col, 100 * col / (ws / n), ws / n
    printf "check + resume scan of a finished study: %.2f s\n", k1 - k0
    printf "load average after: %s\n", l
  }'
