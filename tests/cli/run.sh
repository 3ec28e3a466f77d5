#!/bin/sh
# kneexo run / validate / summary end to end: the paper's case, a safety
# stop, refusals that leave no run directory, a killed run, concurrent runs,
# an unwritable output folder and a full disk.
. "$(dirname "$0")/lib.sh"
EX=sessions/examples
OUT="$TMP/runs"

# The default job: the paper's case.
expect_rc 0 "$KX" run --out "$OUT" --quiet
n=$(runs_in "$OUT" | wc -l); [ "$n" = 1 ] && ok || bad "expected one run directory, got $n"
RUN="$OUT/$(runs_in "$OUT")"
for f in samples.csv events.csv run.json; do [ -s "$RUN/$f" ] && ok || bad "missing $f"; done
head -1 "$RUN/samples.csv" > "$TMP/hdr"
for c in t_s phase knee_cmd_deg knee_cmd_vel_deg_s knee_cmd_acc_deg_s2 knee_deg s1_cmd_mm s1_mm \
         actuator_force_N actuator_power_W b_fx_N b_fy_N i_x_mm i_y_mm loop_err_mm \
         ref_actuator_force_N ref_b_fx_N ref_b_fy_N ref_i_x_mm ref_i_y_mm; do
  grep -q "\(^\|,\)$c\(,\|$\)" "$TMP/hdr" && ok || bad "samples.csv lacks $c"
done
rows=$(($(wc -l < "$RUN/samples.csv") - 1))
[ "$rows" = 561 ] && ok || bad "paper run has $rows samples, want 561 (2.8 s at 200 Hz)"
grep -q '"status":	"complete"' "$RUN/run.json" && ok || bad "paper run not complete"
sha=$(sha256sum "$EX/paper.yaml" | cut -c1-64)
grep -q "\"sha256\":	\"$sha\"" "$RUN/run.json" && ok || bad "run.json sha256 is not the script's"
head -1 "$RUN/events.csv" | grep -q '^t_s,kind,phase,detail$' && ok || bad "events.csv header"
grep -q ',phase_start,' "$RUN/events.csv" && ok || bad "no phase_start event"
tail -1 "$RUN/events.csv" | grep -q ',end,' && ok || bad "events.csv does not end with end"
# every row has the header's field count
awk -F, 'NR==1{n=NF} NF!=n{bad=1} END{exit bad}' "$RUN/samples.csv" && ok || bad "ragged samples.csv"
# gait_pct: the motion law's phase in % of the cycle, 0 <= gait_pct < 100,
# rising through the paper's one 2.8 s cycle and wrapping to 0 at its end.
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  { g = $(c["gait_pct"]) + 0; if (g < 0 || g >= 100) bad = 1
    if (NR > 2 && g < p - 50) w++; else if (NR > 2 && g < p) bad = 1; p = g }
  NR == 282 && (g < 49.9 || g > 50.1) { bad = 1 }
  END { exit bad || w != 1 || !c["gait_pct"] }' "$RUN/samples.csv" \
  && ok || bad "gait_pct of the paper run is not one cycle 0..100 %"
expect_rc 0 "$KX" summary "$RUN"; expect_out TOTAL; expect_out "Bullet vs reference"
expect_rc 2 "$KX" summary "$TMP/nosuch"

# A safety stop: exit 3, logged with its cause, status stopped.
expect_rc 3 "$KX" run "$EX/safety_demo.yaml" --out "$OUT" --quiet; expect_err "safety stop"
SD="$OUT/$(ls "$OUT" | grep safety)"
grep -q ',safety_stop,.*force limit' "$SD/events.csv" && ok || bad "no safety_stop event with its cause"
grep -q '"status":	"stopped"' "$SD/run.json" && ok || bad "safety run status is not stopped"

# Refusals: exit 2, the location, no run directory left behind.
before=$(ls "$OUT" | wc -l)
printf 'session: x\nphases:\n  - {name: a, cycles: 2, cycle_s: nan}\n' > "$TMP/bad.yaml"
expect_rc 2 "$KX" run "$TMP/bad.yaml" --out "$OUT"; expect_err "bad.yaml:3:"
expect_rc 2 "$KX" validate "$TMP/bad.yaml"; expect_err "bad.yaml:3:"
expect_rc 2 "$KX" run "$TMP/nosuch.yaml" --out "$OUT"
expect_rc 2 "$KX" run "$TMP" --out "$OUT"
expect_rc 2 "$KX" run --rate 7 --out "$OUT"; expect_err "log rate"
printf 'session: r\nphases:\n  - {name: a, duration_s: 3, cycle_s: 2.8, ramp_s: 2.5}\n' > "$TMP/ramp.yaml"
expect_rc 2 "$KX" run "$TMP/ramp.yaml" --out "$OUT"; expect_err "ramp.yaml:3:5: phase 1 'a': ramp_s does not fit"
printf 'session: r\nphases:\n  - {name: a, duration_s: 3, cycle_s: 2.8}\noutput: {log_rate_hz: 3}\n' > "$TMP/rate.yaml"
expect_rc 2 "$KX" validate "$TMP/rate.yaml"; expect_err "rate.yaml:4:23: output.log_rate_hz"
after=$(ls "$OUT" | wc -l)
[ "$before" = "$after" ] && ok || bad "a refused run left a run directory"
expect_rc 0 "$KX" validate "$EX/first_session.yaml"; expect_out "valid"

# kill -9 in the middle: a parseable log, a status that is not complete.
K="$TMP/killed"
"$KX" run "$EX/first_session.yaml" --out "$K" --quiet >/dev/null 2>&1 &
pid=$!
# wait for the run itself (its samples.csv holding rows), not for a time
rows_over() {  # DIR N: DIR/*/samples.csv has more than N lines, or the run ended
  kill -0 $pid 2>/dev/null || return 0
  ro_d=$(runs_in "$1" 2>/dev/null | head -1)
  [ -n "$ro_d" ] && [ -f "$1/$ro_d/samples.csv" ] && [ "$(wc -l < "$1/$ro_d/samples.csv")" -gt "$2" ]
}
wait_for "$KX_HANG_S" rows_over "$K" 20 || bad "the run to kill logged no rows in $KX_HANG_S s"
kill -9 $pid 2>/dev/null && ok || bad "the run to kill ended before the kill"
wait $pid 2>/dev/null
KD="$K/$(runs_in "$K")"
[ -f "$KD/run.json" ] && ok || bad "killed run has no run.json"
grep -q '"status":	"incomplete"' "$KD/run.json" && ok || bad "killed run's status is not incomplete"
krows=$(($(wc -l < "$KD/samples.csv") - 1))
[ "$krows" -gt 10 ] && ok || bad "killed run logged only $krows rows"
# Every whole line is a whole row.  A SIGKILL can land inside the write of a
# block (the kernel stops a regular-file write between pages), so the last
# line may be torn (no line end); then the readers drop it with a note.
if [ "$(tail -c1 "$KD/samples.csv" | od -An -c | tr -d ' ')" = '\n' ]; then
  awk -F, 'NR==1{n=NF} NF!=n{bad=1} END{exit bad}' "$KD/samples.csv" && ok || bad "killed run left a partial row"
  expect_rc 0 "$KX" plot "$KD" --out "$TMP/kplots" --format svg
  if grep -q "torn" "$TMP/err"; then bad "a killed run's whole last row was called torn"; else ok; fi
else
  head -n "$((krows + 1))" "$KD/samples.csv" | awk -F, 'NR==1{n=NF} NF!=n{bad=1} END{exit bad}' && ok \
    || bad "killed run left a partial row before its last line"
  expect_rc 0 "$KX" plot "$KD" --out "$TMP/kplots" --format svg
  expect_err "samples.csv:$((krows + 2)): the last row is torn"
fi

# Two runs at once into the same folder never collide.
C="$TMP/conc"
"$KX" run --out "$C" --quiet >/dev/null 2>&1 & p1=$!
"$KX" run --out "$C" --quiet >/dev/null 2>&1 & p2=$!
wait $p1; r1=$?; wait $p2; r2=$?
[ "$r1" = 0 ] && [ "$r2" = 0 ] && ok || bad "concurrent runs failed ($r1, $r2)"
[ "$(runs_in "$C" | wc -l)" = 2 ] && ok || bad "concurrent runs share a directory"
for d in "$C"/*; do grep -q '"status":	"complete"' "$d/run.json" && ok || bad "$d not complete"; done

# A script the system fails to read (/proc/self/mem: a regular file whose
# read at offset 0 is EIO) is an I/O failure, exit 4, in every command that
# loads one; a missing one stays bad input, exit 2.
if cat /proc/self/mem 2>&1 | grep -q "Input/output error"; then
  expect_rc 4 "$KX" validate /proc/self/mem; expect_err "/proc/self/mem: read error: Input/output error"
  expect_rc 4 "$KX" validate "$EX/paper.yaml" /proc/self/mem "$TMP/none.yaml"
  expect_rc 4 "$KX" run /proc/self/mem --out "$TMP/eio" --quiet
  expect_rc 4 "$KX" run /proc/self/mem --set patient.height_m=1.8 --out "$TMP/eio" --quiet
  expect_rc 4 "$KX" live /proc/self/mem --headless --control /dev/null --out "$TMP/eio"
  expect_rc 4 "$KX" study /proc/self/mem --out "$TMP/eio"
  printf 'study: s\nbase: /proc/self/mem\nfactors:\n  - {key: patient.height_m, values: [1.7]}\n' > "$TMP/eio.yaml"
  expect_rc 4 "$KX" study "$TMP/eio.yaml" --out "$TMP/eio"
  expect_err "eio.yaml: the base session: /proc/self/mem: read error"
  printf 'session: g\ngait: /proc/self/mem\nphases:\n  - {cycles: 1, cycle_s: 2}\n' > "$TMP/eio_gait.yaml"
  expect_rc 4 "$KX" validate "$TMP/eio_gait.yaml"; expect_err "eio_gait.yaml:2:7: gait: /proc/self/mem"
  expect_rc 4 "$KX" run "$TMP/eio_gait.yaml" --out "$TMP/eio" --quiet
  [ ! -e "$TMP/eio" ] && ok || bad "an unreadable script left $TMP/eio behind"
else
  echo "note: /proc/self/mem reads without EIO here: the read-error cases are skipped"
fi
expect_rc 2 "$KX" validate "$TMP/none.yaml"

# An output folder that cannot be made (a path through a device): exit 4.
expect_rc 4 "$KX" run --out /dev/full/runs --quiet; expect_err "/dev/full"
# The MLCP falling back to PGS is counted and is a warning in run.json and in
# the summary.  What makes it fail: the closures inside one multibody (layout
# single in a copy of the model; the MLCP then diverges at once, a failed run,
# exit 1).  (cfm 0 did it while the closures had Bullet's redundant z rows; the
# planar closures solve without cfm.)
A="$TMP/assets-single"; cp -r assets "$A"
sed 's/^  layout: .*/  layout: single/' assets/kneexo-model.yaml > "$A/kneexo-model.yaml"
KNEEXO_ASSETS="$A" "$KX" run --out "$TMP/single" >"$TMP/out" 2>"$TMP/err"
[ $? = 1 ] && ok || bad "the diverging single-layout run did not exit 1"
FB="$TMP/single/$(runs_in "$TMP/single")"
grep -q '"mlcp_fallbacks":	[1-9]' "$FB/run.json" && ok || bad "fallbacks not counted in run.json"
grep -q 'fell back to PGS' "$FB/run.json" && ok || bad "no fallback warning in run.json"
"$KX" summary "$FB" >"$TMP/out" 2>"$TMP/err"
grep -q 'warning: the MLCP solver fell back' "$TMP/out" && ok || bad "no fallback warning in the summary"
# A full disk (a tiny tmpfs, when this machine lets us mount one): exit 4,
# a clear message, and the earlier run is untouched.
if small_tmpfs "$TMP/tiny" 400k; then
  # an earlier run on the same small disk, then one that does not fit
  expect_rc 0 "$KX" run --out "$TMP/tiny/runs" --quiet
  EARLY="$TMP/tiny/runs/$(runs_in "$TMP/tiny/runs")"
  cp "$EARLY/samples.csv" "$TMP/early.csv"
  expect_rc 4 "$KX" run "$EX/first_session.yaml" --out "$TMP/tiny/runs" --quiet
  expect_err "No space left"
  grep -q '"status":	"complete"' "$EARLY/run.json" && ok || bad "earlier run's status damaged"
  cmp -s "$EARLY/samples.csv" "$TMP/early.csv" && ok || bad "earlier run's samples damaged"
  umount "$TMP/tiny"
fi
done_tests
