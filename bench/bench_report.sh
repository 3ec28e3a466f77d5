#!/bin/sh
# The report's size and speed targets (issue 15), a benchmark, not a test:
# a 45-minute session (bench/session_45min.yaml, 540,000 samples at 200 Hz)
# is run once, then `kneexo report` is timed (best of 3: wall, user+sys),
# its size printed, and the page opened in headless Chromium
# (tests/browser/check_report.py --bench: the page's own performance
# measure from <head> to every figure drawn).
#   sh bench/bench_report.sh [RUN_DIR]     (default: run the session first)
# Targets: written in <= 3 s, <= 15 MB without video, opens in <= 2 s.
set -eu
cd "$(dirname "$0")/.."
KX=${KNEEXO:-build/kneexo}
TMP=$(mktemp -d "${TMPDIR:-/tmp}/kxbrep.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
if [ $# -gt 0 ]; then RUN=$1; else
  "$KX" run bench/session_45min.yaml --out "$TMP/runs" --quiet
  RUN="$TMP/runs/$(ls "$TMP/runs" | grep -vx latest)"
fi
echo "run: $RUN ($(($(wc -l < "$RUN/samples.csv") - 1)) samples)"
best=""
for i in 1 2 3; do
  /usr/bin/time -f "%e %U %S" -o "$TMP/t" "$KX" report "$RUN" --out "$TMP/r.html" 2>"$TMP/err" >/dev/null
  cat "$TMP/err"
  read -r e u s < "$TMP/t"
  echo "  wall $e s, cpu $(awk -v u="$u" -v s="$s" 'BEGIN { printf "%.2f", u + s }') s"
  best=$(printf '%s\n%s\n' "${best:-$e}" "$e" | sort -n | head -1)
done
echo "report written in $best s (best of 3, target <= 3 s); $(wc -c < "$TMP/r.html") bytes (target <= 15 MB)"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 tests/browser/check_report.py --bench "$TMP/r.html" "$RUN"
