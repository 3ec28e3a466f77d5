#!/bin/sh
# The command line a user expects: --help (and -h) on every command (usage
# on stdout, exit 0, never taken as an argument), "did you mean" for an
# unknown flag or command, --quiet printing the run directory (and only
# it) on stdout, and DIR/latest, a symlink to the newest run.
. "$(dirname "$0")/lib.sh"

for c in model kinematics inverse simulate run validate summary compare render snapshot plot live keys; do
  for h in --help -h; do
    "$KX" $c $h >"$TMP/out" 2>"$TMP/err"; rc=$?
    [ $rc = 0 ] && ok || bad "$c $h: exit $rc: $(head -c 200 "$TMP/err")"
    head -1 "$TMP/out" | grep -q "^usage: kneexo $c" && ok || bad "$c $h: no usage on stdout: $(head -c 200 "$TMP/out")"
    [ -s "$TMP/err" ] && bad "$c $h: wrote to stderr: $(head -c 200 "$TMP/err")" || ok
  done
done
# --help after other arguments too, and validate does not take it as a file
expect_rc 0 "$KX" validate sessions/examples/paper.yaml --help; expect_out "^usage: kneexo validate"
expect_rc 0 "$KX" validate --help
grep -q "help" "$TMP/err" && bad "validate --help taken as a file: $(cat "$TMP/err")" || ok
expect_rc 0 "$KX" --help; expect_out "kneexo COMMAND --help"
# every command of the overview has its --help, and the overview lists them all
for c in $("$KX" --help | sed -n 's/^  \([a-z][a-z]*\)  .*/\1/p'); do
  [ "$c" = version ] && continue
  "$KX" $c --help >/dev/null 2>&1 && ok || bad "listed command $c has no --help"
done

# "did you mean": the nearest of the command's own flags (edit distance)
dym() {  # CMD TYPO FLAG
  "$KX" $1 $2 >"$TMP/out" 2>"$TMP/err"; rc=$?
  [ $rc = 2 ] && ok || bad "$1 $2: exit $rc, want 2"
  grep -q -- "unknown option '$2' (did you mean '$3'?)" "$TMP/err" && ok \
    || bad "$1 $2: no 'did you mean $3': $(head -c 300 "$TMP/err")"
}
dym model --jsn --json
dym kinematics --knee-dg --knee-deg
dym inverse --cycle-sec --cycle-s
dym simulate --cylces --cycles
dym run --ouut --out
dym run --qiuet --quiet
dym compare --tool --tol
dym render --fsp --fps
dym snapshot --camra --camera
dym plot --formt --format
dym live --contrl --control
dym live --headles --headless
dym model --hieght-m --height-m
# nothing near: no suggestion, still the refusal
expect_rc 2 "$KX" run --zzzzzzzz; expect_err "unknown option '--zzzzzzzz'"
grep -q "did you mean" "$TMP/err" && bad "a suggestion for --zzzzzzzz: $(cat "$TMP/err")" || ok
expect_rc 2 "$KX" rnu; expect_err "unknown command 'rnu' (did you mean 'run'?)"

# --quiet: the run directory is all stdout holds
OUT="$TMP/runs"
R=$("$KX" run --quiet --out "$OUT" 2>"$TMP/err"); rc=$?
[ $rc = 0 ] && ok || bad "run --quiet: exit $rc"
[ -d "$R" ] && [ -f "$R/run.json" ] && ok || bad "run --quiet printed '$R', not the run directory"
[ "$(printf '%s\n' "$R" | wc -l)" = 1 ] && ok || bad "run --quiet printed more than one line"
case "$R" in "$OUT"/*) ok;; *) bad "run --quiet: '$R' is not under $OUT";; esac
# a stopped run prints its directory too (exit 3)
R3=$("$KX" run sessions/examples/safety_demo.yaml --quiet --out "$OUT" 2>/dev/null); rc=$?
[ $rc = 3 ] && [ -f "$R3/run.json" ] && ok || bad "stopped run --quiet: exit $rc, printed '$R3'"
printf 'at 1 stop\n' > "$TMP/stop.ctl"
RL=$("$KX" live sessions/examples/short_demo.yaml --headless --control "$TMP/stop.ctl" --out "$OUT" --quiet 2>/dev/null); rc=$?
[ $rc = 3 ] && [ -f "$RL/run.json" ] && ok || bad "live --quiet: exit $rc, printed '$RL'"

# DIR/latest: a symlink to the newest run (its name, relative), replaced
# on every run, no temporary left
[ -L "$OUT/latest" ] && ok || bad "no $OUT/latest symlink"
[ "$(readlink "$OUT/latest")" = "$(basename "$RL")" ] && ok || bad "latest -> $(readlink "$OUT/latest"), want $(basename "$RL")"
R4=$("$KX" run --quiet --out "$OUT" 2>/dev/null)
[ "$(readlink "$OUT/latest")" = "$(basename "$R4")" ] && ok || bad "latest not replaced by the newest run"
expect_rc 0 "$KX" summary "$OUT/latest"; expect_out "session paper: complete"
[ "$(ls -A "$OUT" | grep -c '^\.latest')" = 0 ] && ok || bad "a temporary latest link left: $(ls -A "$OUT")"
# ... skipped by scans of the runs folder: four runs, four run directories
[ "$(runs_in "$OUT" | wc -l)" = 4 ] && ok || bad "runs_in: $(runs_in "$OUT" | tr '\n' ' ')"
# ... and two runs at once leave it pointing at one of them
C="$TMP/conc"
"$KX" run --out "$C" --quiet >"$TMP/c1" 2>/dev/null & p1=$!
"$KX" run --out "$C" --quiet >"$TMP/c2" 2>/dev/null & p2=$!
wait $p1; wait $p2
t=$(readlink "$C/latest")
[ "$t" = "$(basename "$(cat "$TMP/c1")")" ] || [ "$t" = "$(basename "$(cat "$TMP/c2")")" ] && ok \
  || bad "latest after two concurrent runs -> '$t'"
[ "$(ls -A "$C" | grep -c '^\.latest')" = 0 ] && ok || bad "concurrent runs left a temporary link"
# a `latest` that is not a symlink is left alone (a warning, the run goes on)
P="$TMP/planted"; mkdir -p "$P"; echo keep > "$P/latest"
"$KX" run --out "$P" --quiet >"$TMP/out" 2>"$TMP/err"; rc=$?
[ $rc = 0 ] && ok || bad "run beside a planted latest: exit $rc"
expect_err "latest exists and is not a symlink; left alone"
[ "$(cat "$P/latest")" = keep ] && ok || bad "a planted latest file was replaced"

done_tests
