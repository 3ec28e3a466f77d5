#!/bin/sh
# SIGINT and SIGTERM (issue 10, item 9): a run stops at the next step with
# run.json "interrupted" and the partial summary (which `kneexo summary`
# prints), exit 130 / 143; render leaves no video and no temporary; plot
# kills and reaps gnuplot and leaves no temporary and no figure.  Every wait
# polls its condition with a deadline (no fixed sleeps).
. "$(dirname "$0")/lib.sh"
EX=sessions/examples
# wait_for CMD...: polls CMD (every 0.05 s, at most 120 s); 1 if it never held
wait_for() {
  i=0
  while ! "$@" 2>/dev/null; do
    i=$((i + 1)); [ "$i" -gt 2400 ] && return 1
    sleep 0.05
  done
  return 0
}
has_rows() { d=$(ls "$1" 2>/dev/null | head -1); [ -n "$d" ] && [ "$(wc -l < "$1/$d/samples.csv")" -gt 1 ]; }

# ---- run: SIGINT, then SIGTERM ----
for sig in INT TERM; do
  O="$TMP/run_$sig"
  "$KX" run "$EX/first_session.yaml" --out "$O" >"$TMP/out" 2>"$TMP/err" & pid=$!
  wait_for has_rows "$O" || bad "run never logged a row"
  kill -"$sig" "$pid"; wait "$pid"; rc=$?
  want=130; [ "$sig" = TERM ] && want=143
  [ "$rc" = "$want" ] && ok || bad "SIG$sig: run exited $rc, want $want"
  expect_err "interrupted (SIG$sig)"
  D="$O/$(runs_in "$O")"
  grep -q '"status":	"interrupted"' "$D/run.json" && ok || bad "SIG$sig: run.json not interrupted"
  grep -q '"summary":' "$D/run.json" && ok || bad "SIG$sig: no partial summary in run.json"
  tail -1 "$D/events.csv" | grep -q ',end,.*"interrupted"' && ok || bad "SIG$sig: no end event"
  awk -F, 'NR==1{n=NF} NF!=n{bad=1} END{exit bad}' "$D/samples.csv" && ok || bad "SIG$sig: a partial row"
  ls -A "$D" | grep -q '^\.run\.json\.' && bad "SIG$sig: a run.json temporary left" || ok
  expect_rc 0 "$KX" summary "$D"
  expect_out "interrupted; [0-9.]* s simulated"; expect_out TOTAL; expect_out "warm-up"
  grep -q nan "$TMP/out" && bad "SIG$sig: the summary prints nan" || ok
  # and the partial run is a run: it renders and plots
  expect_rc 0 "$KX" snapshot "$D" --t 0.5 --size 160x120 --out "$TMP/int_$sig.png"
done

# ---- render: no video, no temporary ----
expect_rc 0 "$KX" run "$EX/first_session.yaml" --out "$TMP/runs" --quiet
RUN="$TMP/runs/$(runs_in "$TMP/runs")"
mkdir -p "$TMP/vid"
part() { [ -n "$(ls -A "$TMP/vid")" ]; }   # its temporary (a hidden name beside the target)
"$KX" render "$RUN" --fps 120 --size 64x48 --out "$TMP/vid/v.mp4" --quiet >/dev/null 2>"$TMP/err" & pid=$!
wait_for part || bad "render never opened its temporary"
kill -TERM "$pid"; wait "$pid"; rc=$?
[ "$rc" = 143 ] && ok || bad "SIGTERM: render exited $rc, want 143"
expect_err "interrupted"
[ -z "$(ls -A "$TMP/vid")" ] && ok || bad "interrupted render left $(ls -A "$TMP/vid")"

# ---- plot: gnuplot (a fake that waits) killed and reaped, nothing left ----
mkdir -p "$TMP/bin"
printf '#!/bin/sh\necho $$ > "%s/gp.pid"\nexec sleep 600\n' "$TMP" > "$TMP/bin/gnuplot"
chmod +x "$TMP/bin/gnuplot"
mkdir -p "$TMP/plots"
env PATH="$TMP/bin:$PATH" "$KX" plot "$RUN" --out "$TMP/plots" >/dev/null 2>"$TMP/err" & pid=$!
wait_for test -s "$TMP/gp.pid" || bad "plot never started gnuplot"
kill -INT "$pid"; wait "$pid"; rc=$?
[ "$rc" = 130 ] && ok || bad "SIGINT: plot exited $rc, want 130"
expect_err "interrupted"
gp=$(cat "$TMP/gp.pid" 2>/dev/null)
if [ -n "$gp" ] && kill -0 "$gp" 2>/dev/null; then bad "plot left gnuplot running"; kill "$gp"; else ok; fi
[ -z "$(ls -A "$TMP/plots")" ] && ok || bad "interrupted plot left $(ls -A "$TMP/plots")"
done_tests
