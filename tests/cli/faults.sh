#!/bin/sh
# Faults while a run writes its directory (issue 10, item 8), injected with
# tests/cli/fault_preload.c under LD_PRELOAD: a full disk in the middle of a
# row (rows reach samples.csv whole or not at all), a file that cannot be
# created (no folder left behind), kill -9 during the first fsync (run.json,
# never only its temporary); and readers of a run that ends in a torn row
# (the row dropped with a note).
. "$(dirname "$0")/lib.sh"
EX=sessions/examples
CC=${CC:-cc}
command -v "$CC" >/dev/null 2>&1 || { echo "FAIL: no C compiler ($CC) for the fault library"; exit 1; }
"$CC" -shared -fPIC -o "$TMP/fault.so" "$(dirname "$0")/fault_preload.c" -ldl ||
  { echo "FAIL: cannot build the fault library"; exit 1; }
# a sanitized kneexo accepts a preloaded library before its runtime
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0"
# faulty ENV... CMD: CMD with the fault library and ENV
faulty() { env LD_PRELOAD="$TMP/fault.so" "$@"; }
# whole_rows CSV: every line has the header's field count and the file ends
# with a line end
whole_rows() {
  awk -F, 'NR==1{n=NF} NF!=n{bad=1} END{exit bad}' "$1" && ok || bad "$1: a partial row"
  [ "$(tail -c1 "$1" | od -An -c | tr -d ' ')" = '\n' ] && ok || bad "$1 ends mid-line"
}

# ---- a full disk in the middle of a row ----
F="$TMP/full"
for cap in 3000 300011; do
  expect_rc 4 faulty KX_FAULT_FULL="samples.csv:$cap" "$KX" run "$EX/short_demo.yaml" --out "$F$cap" --quiet
  expect_err "No space left"
  D="$F$cap/$(runs_in "$F$cap")"
  whole_rows "$D/samples.csv"
  sz=$(wc -c < "$D/samples.csv")
  # the whole rows that fitted are kept (the header is 247 bytes, a row ~200)
  [ "$sz" -le "$cap" ] && [ "$sz" -gt $((cap - 300)) ] && ok || bad "samples.csv is $sz bytes after a disk full at $cap"
  grep -q '"status":	"failed"' "$D/run.json" && ok || bad "full-disk run not marked failed"
  # what was written is a readable run
  if [ "$(wc -l < "$D/samples.csv")" -gt 2 ]; then
    expect_rc 0 "$KX" plot "$D" --out "$TMP/fplots$cap" --format svg
  fi
done

# ---- a file that cannot be created: no run directory ----
for f in events.csv samples.csv; do
  O="$TMP/noopen_$f"
  expect_rc 4 faulty KX_FAULT_OPEN="$f" "$KX" run "$EX/short_demo.yaml" --out "$O" --quiet
  expect_err "$f"
  [ -z "$(ls -A "$O" 2>/dev/null)" ] && ok || bad "run that could not create $f left $(ls "$O")"
done

# ---- kill -9 during the first fsync: run.json (incomplete), no sample yet ----
K="$TMP/killed"
faulty KX_FAULT_KILL_FSYNC=1 "$KX" run "$EX/short_demo.yaml" --out "$K" --quiet >/dev/null 2>&1
rc=$?
[ "$rc" = 137 ] && ok || bad "the fsync fault did not kill the run (exit $rc)"
KD="$K/$(runs_in "$K")"
[ -f "$KD/run.json" ] && ok || bad "killed in the first fsync: no run.json ($(ls "$KD"))"
ls -A "$KD" | grep -q '^\.run\.json\.' && bad "killed in the first fsync: a temporary left ($(ls -A "$KD"))" || ok
grep -q '"status":	"incomplete"' "$KD/run.json" && ok || bad "killed run not incomplete"
[ "$(wc -l < "$KD/samples.csv")" = 1 ] && ok || bad "samples written before run.json existed"
expect_rc 0 "$KX" summary "$KD"; expect_out "incomplete"

# ---- readers: a run that ends in a torn row drops it, with a note ----
expect_rc 0 "$KX" run "$EX/short_demo.yaml" --out "$TMP/runs" --quiet
RUN="$TMP/runs/$(runs_in "$TMP/runs")"
T="$TMP/torn"; cp -r "$RUN" "$T"
n=$(wc -l < "$T/samples.csv")
sz=$(wc -c < "$T/samples.csv")
truncate -s $((sz - 40)) "$T/samples.csv"        # the last row: 18 of 22 fields or so
expect_rc 0 "$KX" plot "$T" --out "$TMP/tplots" --format svg
expect_err "note: .*samples.csv:$n: the last row is torn"
expect_rc 0 "$KX" render "$T" --to 0.5 --size 160x120 --out "$TMP/torn.mp4" --quiet
expect_err "samples.csv:$n: the last row is torn"
expect_rc 0 "$KX" snapshot "$T" --t 1 --size 160x120 --out "$TMP/torn.png"
expect_err "the last row is torn"
# (one row fewer than the run it came from: a failed comparison, not a refusal)
expect_rc 1 "$KX" compare "$T" "$RUN"
expect_err "the last row is torn"
# a torn events.csv as well
ev=$(wc -c < "$T/events.csv"); truncate -s $((ev - 5)) "$T/events.csv"
expect_rc 0 "$KX" snapshot "$T" --t 1 --size 160x120 --out "$TMP/torn2.png"
expect_err "events.csv:.*the last row is torn"
# a row with too few fields that is not the last stays an error
B="$TMP/broken"; cp -r "$RUN" "$B"
awk -F, -v OFS=, 'NR == 5 { NF = 18 } { print }' "$RUN/samples.csv" > "$B/samples.csv"
expect_rc 2 "$KX" plot "$B" --out "$TMP/bplots"; expect_err "samples.csv:5: 18 fields"
done_tests
