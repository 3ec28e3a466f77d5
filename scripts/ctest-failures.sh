#!/bin/sh
# After a ctest run that failed: prints the last lines of each failed
# test's output again, from BUILD/Testing/Temporary/LastTest.log, so that
# they stand at the end of the log (a CI log shown by its tail keeps the
# summary and loses ctest's inline --output-on-failure text).
#   sh scripts/ctest-failures.sh BUILD [LINES]   (LINES per test, default 60)
B=$1; N=${2:-60}
f="$B/Testing/Temporary/LastTestsFailed.log"
log="$B/Testing/Temporary/LastTest.log"
[ -s "$f" ] && [ -s "$log" ] || exit 0
echo "=== the failed tests' output again (last $N lines each; all of it in $log) ==="
cut -d: -f2- "$f" | while read -r name; do
  echo "--- $name"
  # a test's section: "K/M Testing: NAME", ..., "Output:", a rule of
  # dashes, the output up to "<end of output>" (on the output's last line
  # when that has no newline)
  awk -v t="$name" '
    $0 ~ /^[0-9]+\/[0-9]+ Testing: / && substr($0, index($0, ": ") + 2) == t { on = 1; out = 0; next }
    on && !out && $0 == "Output:" { out = 1; getline; next }
    on && out && (i = index($0, "<end of output>")) { if (i > 1) print substr($0, 1, i - 1); exit }
    on && out { print }' "$log" | tail -n "$N"
done
