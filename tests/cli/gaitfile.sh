#!/bin/sh
# The gait CSV of a script (issue 10, item 4): a path resolved relative to the
# script's folder everywhere (run, live --replay from another folder); run.json
# records the file (absolute), the folder it resolved against and its SHA-256,
# and a replay refuses a changed or missing curve instead of picking up
# another file of the same name.  Messages never quote the raw lines of a file
# that is not a gait CSV (or not a YAML script).
. "$(dirname "$0")/lib.sh"
ROOT=$(pwd)
KXA=$KX; case $KXA in /*) ;; *) KXA="$ROOT/$KX";; esac

# ---- no raw file contents in messages ----
printf 'root:x:0:0:s3cr3t-pw:/root:/bin/sh\nbob:$6$hash-of-bob\n' > "$TMP/passwd"
printf 'session: g\ngait: %s\nphases:\n  - {cycles: 1, cycle_s: 2}\n' "$TMP/passwd" > "$TMP/g.yaml"
expect_rc 2 "$KX" validate "$TMP/g.yaml"; expect_err "g.yaml:2:7: gait: .*passwd:1: not a gait CSV"
grep -q 's3cr3t\|hash-of-bob' "$TMP/err" && bad "the gait refusal quotes the file: $(cat "$TMP/err")" || ok
expect_rc 2 "$KX" validate "$TMP/passwd"; expect_err "passwd:1:1: expected a mapping at the top level"
grep -q 's3cr3t\|hash-of-bob' "$TMP/err" && bad "the script refusal quotes the file: $(cat "$TMP/err")" || ok
# a gait CSV with a bad value: a short, escaped excerpt only
S="$TMP/csvbad"; mkdir -p "$S"
printf 'cycle_pct,knee_deg\n0,5\n50,%s\n100,5\n' "$(printf 'x%.0s' $(seq 1 100))" > "$S/c.csv"
printf 'session: g\ngait: c.csv\nphases:\n  - {cycles: 1, cycle_s: 2}\n' > "$S/s.yaml"
expect_rc 2 "$KX" validate "$S/s.yaml"; expect_err "c.csv:3: column 'knee_deg': 'xxxxxxxxxxxxxxxxxxxxxxxx\.\.\.' is not"

# ---- resolved against the script's folder, recorded in run.json ----
S="$TMP/sess"; mkdir -p "$S/gait"
cp tests/scripts/knee_sine.csv "$S/gait/ok.csv"
printf 'session: gaitfile\ngait: gait/ok.csv\nphases:\n  - {cycles: 1, cycle_s: 2}\n' > "$S/s.yaml"
mkdir -p "$TMP/elsewhere/gait"
cd "$TMP/elsewhere" || exit 1
expect_rc 0 "$KXA" run "$S/s.yaml" --out "$TMP/runs" --quiet
RUN="$TMP/runs/$(runs_in "$TMP/runs")"
sha=$(sha256sum "$S/gait/ok.csv" | cut -c1-64)
grep -qF "\"file\":	\"$(cd "$S/gait" && pwd -P)/ok.csv\"" "$RUN/run.json" && ok || bad "run.json lacks the gait file"
grep -qF "\"sha256\":	\"$sha\"" "$RUN/run.json" && ok || bad "run.json lacks the gait file's SHA-256"
# a replay from another folder holding a different gait/ok.csv uses the run's
awk -F, 'NR > 1 && $1 == 50 { $2 = $2 + 7 } { print }' OFS=, "$S/gait/ok.csv" > gait/ok.csv
expect_rc 0 "$KXA" live --headless --replay "$RUN" --out "$TMP/replay" --quiet
RP="$TMP/replay/$(runs_in "$TMP/replay")"
cmp -s "$RP/samples.csv" "$RUN/samples.csv" && ok || bad "the replay's samples differ from the run's"
grep -qF "\"sha256\":	\"$sha\"" "$RP/run.json" && ok || bad "the replay used another curve"
# the run's curve changed: refused, nothing written
cp gait/ok.csv "$S/gait/ok.csv"
expect_rc 2 "$KXA" live --headless --replay "$RUN" --out "$TMP/replay2" --quiet
expect_err "run.json: the gait curve .*ok.csv changed since the run"
[ -z "$(ls -A "$TMP/replay2" 2>/dev/null)" ] && ok || bad "a refused replay left a run directory"
# ... or gone
rm "$S/gait/ok.csv"
expect_rc 2 "$KXA" live --headless --replay "$RUN" --out "$TMP/replay3" --quiet
expect_err "ok.csv"
cd "$ROOT" || exit 1
done_tests
