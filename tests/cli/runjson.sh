#!/bin/sh
# The truth of run.json and of the summary table: the speed as given
# (speed_kmh, as sessions/README.md says), valid UTF-8 whatever bytes the
# paths hold (invalid bytes escaped as \xHH), names cut at a character (never
# inside a UTF-8 sequence) in the summary table, and the table saying that a
# phase's row includes its ramp.
. "$(dirname "$0")/lib.sh"
utf8() { iconv -f UTF-8 -t UTF-8 "$1" >/dev/null 2>&1; }
# A folder with a Latin-1 byte (0xE9) in its name holds the script and the runs.
D="$TMP/caf$(printf '\351')"
mkdir -p "$D"
# a phase name of 20 two-byte characters: a cut at 18 bytes was mid-character
NAME=$(awk 'BEGIN { for (i = 0; i < 20; i++) printf "\303\251" }')
printf 'session: utf\nphases:\n  - {name: %s, cycles: 1, cycle_s: 1.6, knee_deg: [0, 40], ramp_s: 1}\n  - {name: brisk, duration_s: 2, speed_kmh: 3.5, knee_deg: [0, 45], ramp_s: 1}\n' \
  "$NAME" > "$D/s.yaml"
expect_rc 0 "$KX" run "$D/s.yaml" --out "$D/runs"
R="$D/runs/$(runs_in "$D/runs" | head -1)"
[ -s "$R/run.json" ] && ok || bad "no run.json"
utf8 "$R/run.json" && ok || bad "run.json is not valid UTF-8 (a path with byte 0xE9)"
grep -q 'caf\\\\xE9' "$R/run.json" && ok || bad "run.json does not escape the 0xE9 byte as \\xE9: $(grep -m1 run_dir "$R/run.json")"
grep -q "$NAME" "$R/run.json" && ok || bad "run.json lost the UTF-8 phase name"
# speed_kmh: the speed as given, null where the phase gave cycle_s
grep -q '"speed_kmh":[[:space:]]*3.5' "$R/run.json" && ok || bad "run.json lacks speed_kmh 3.5"
grep -q '"speed_kmh":[[:space:]]*null' "$R/run.json" && ok || bad "run.json lacks speed_kmh null for a cycle_s phase"
# the summary table: valid UTF-8, the name cut at 18 characters, the ramp said
expect_rc 0 "$KX" summary "$R"
utf8 "$TMP/out" && ok || bad "the summary table is not valid UTF-8"
cut18=$(awk 'BEGIN { for (i = 0; i < 18; i++) printf "\303\251" }')
grep -q "^$cut18 " "$TMP/out" && ok || bad "the long name is not cut at 18 characters: $(sed -n 3p "$TMP/out")"
expect_out "each phase's row includes its ramp at its start"
done_tests
