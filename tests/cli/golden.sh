#!/bin/sh
# Golden logs: every session of tests/golden/sessions.list is run and
# compared with its golden log (kneexo compare), then compare itself is
# checked: a perturbed value, a missing column, a missing time, changed
# events and status fail with the right MISMATCH lines (exit 1); bad input
# exits 2 naming the file and line; --tol overrides; other log rates align.
# Re-bless with scripts/bless-goldens.sh (see tests/golden/README.md).
. "$(dirname "$0")/lib.sh"
unset KNEEXO_ASSETS
LIST=tests/golden/sessions.list
# mismatches FILE: the names of the failing items, one per line
mismatches() { awk '/^MISMATCH /{print $2}' "$1"; }

# 1. Every golden session, run and compared.
grep -v '^[[:space:]]*\(#\|$\)' "$LIST" > "$TMP/list"
mkdir -p "$TMP/runs"
[ "$(wc -l < "$TMP/list")" -ge 5 ] && ok || bad "sessions.list has fewer than 5 sessions"
while read -r name script every; do
  [ -s "tests/golden/$name/samples.csv" ] && [ -s "tests/golden/$name/run.json" ] &&
    [ -s "tests/golden/$name/events.csv" ] && ok || bad "golden $name is incomplete"
  "$KX" run "$script" --out "$TMP/runs/$name" --quiet >/dev/null 2>"$TMP/err" </dev/null; rc=$?
  [ "$rc" = 0 ] || [ "$rc" = 3 ] && ok || bad "$name: kneexo run exited $rc: $(head -c 300 "$TMP/err")"
  run="$TMP/runs/$name/$(runs_in "$TMP/runs/$name" 2>/dev/null | head -1)"
  "$KX" compare "$run" "tests/golden/$name" > "$TMP/$name.cmp" 2>&1 </dev/null; rc=$?
  if [ "$rc" = 0 ]; then ok; else
    bad "$name differs from its golden (exit $rc); re-bless only if the change is intended:"
    grep -E '^(MISMATCH|kneexo)' "$TMP/$name.cmp" | head -20 >&2
  fi
  grep -q '^RESULT: PASS$' "$TMP/$name.cmp" && ok || bad "$name: no RESULT: PASS line"
done < "$TMP/list"
grep -q '"status":	"stopped"' tests/golden/safety_demo/run.json && ok || bad "safety_demo golden is not stopped"
grep -q '"cause":	"force limit' tests/golden/safety_demo/run.json && ok || bad "safety_demo golden lacks its cause"

# 2. compare itself, on the paper run and copies of its golden.
RUN="$TMP/runs/paper/$(runs_in "$TMP/runs/paper")"
G=tests/golden/paper
cp -r "$G" "$TMP/g"
hdr=$(head -1 "$G/samples.csv")
col() { echo "$hdr" | tr ',' '\n' | grep -n "^$1\$" | cut -d: -f1; }
F=$(col actuator_force_N)
# (a) one value off by 0.5 N at the 11th golden row: only that column fails,
# first at that row's time, with both values.
t11=$(awk -F, 'NR==12{print $1}' "$G/samples.csv")
awk -F, -v OFS=, -v c="$F" 'NR==12{$c=$c+0.5} {print}' "$G/samples.csv" > "$TMP/g/samples.csv"
expect_rc 1 "$KX" compare "$RUN" "$TMP/g"
[ "$(mismatches "$TMP/out" | tr '\n' ' ')" = "actuator_force_N " ] && ok ||
  bad "one perturbed value: mismatches '$(mismatches "$TMP/out" | tr '\n' ' ')'"
grep -q "^MISMATCH actuator_force_N first t_s=$t11 " "$TMP/out" && ok || bad "first divergent time is not $t11"
grep -q "1/113 " "$TMP/out" && ok || bad "the table does not count 1 bad of 113"
grep -q '^RESULT: FAIL (1 mismatch)$' "$TMP/out" && ok || bad "no RESULT: FAIL line"
# ... and passes with a looser tolerance for that column, or the = form.
expect_rc 0 "$KX" compare "$RUN" "$TMP/g" --tol actuator_force_N=0.6,0
expect_rc 0 "$KX" compare "$RUN" "$TMP/g" --tol=actuator_force_N=0.6
expect_rc 1 "$KX" compare "$RUN" "$TMP/g" --tol actuator_force_N=0.4
# REL: the value scaled by 1.01 passes at 2 %, fails at 0.5 % (abs 0).
awk -F, -v OFS=, -v c="$F" 'NR==12{$c=$c*1.01} {print}' "$G/samples.csv" > "$TMP/g/samples.csv"
expect_rc 0 "$KX" compare "$RUN" "$TMP/g" --tol actuator_force_N=0,0.02
expect_rc 1 "$KX" compare "$RUN" "$TMP/g" --tol actuator_force_N=0,0.005
# (b) a column the run does not have.
awk -F, -v OFS=, '{print $0 "," (NR==1 ? "extra_mm" : "1.0")}' "$G/samples.csv" > "$TMP/g/samples.csv"
expect_rc 1 "$KX" compare "$RUN" "$TMP/g"; expect_out '^MISMATCH extra_mm column missing from the run'
# (c) a golden time the run does not have (halfway between two samples).
awk -F, -v OFS=, 'NR==3{print; $1=sprintf("%.4f", $1+0.0025)} {print}' "$G/samples.csv" > "$TMP/g/samples.csv"
expect_rc 1 "$KX" compare "$RUN" "$TMP/g"; expect_out '^MISMATCH t_s 1 of 114 golden times are not in the run'
[ "$(mismatches "$TMP/out" | tr '\n' ' ')" = "t_s " ] && ok || bad "missing time: $(mismatches "$TMP/out")"
cp "$G/samples.csv" "$TMP/g/samples.csv"
# (d) events: another kind, a shifted time.
sed 's/,end,/,stop,/' "$G/events.csv" > "$TMP/g/events.csv"
expect_rc 1 "$KX" compare "$RUN" "$TMP/g"; expect_out '^MISMATCH events 1 of 2 events differ'
sed 's/^2\.8000,end,/2.8100,end,/' "$G/events.csv" > "$TMP/g/events.csv"
expect_rc 1 "$KX" compare "$RUN" "$TMP/g"; expect_out '^MISMATCH events'
expect_rc 0 "$KX" compare "$RUN" "$TMP/g" --tol events=0.02
cp "$G/events.csv" "$TMP/g/events.csv"
# (e) status, safety stop, a summary value.
sed 's/"status":	"complete"/"status":	"stopped"/' "$G/run.json" > "$TMP/g/run.json"
expect_rc 1 "$KX" compare "$RUN" "$TMP/g"; expect_out '^MISMATCH status run .complete. golden .stopped.'
SD="$TMP/runs/safety_demo/$(runs_in "$TMP/runs/safety_demo")"
expect_rc 1 "$KX" compare "$SD" tests/golden/short_demo; expect_out '^MISMATCH safety_stop the run stopped (force limit'
expect_out '^MISMATCH status'
awk '/"peak_force_N"/ && !d {sub(/:[^,]*,/, ":\t123.0,"); d=1} {print}' "$G/run.json" > "$TMP/g/run.json"
expect_rc 1 "$KX" compare "$RUN" "$TMP/g"; expect_out '^MISMATCH summary.total.peak_force_N run'
expect_rc 0 "$KX" compare "$RUN" "$TMP/g" --tol summary.peak_force_N=200,0
cp "$G/run.json" "$TMP/g/run.json"
expect_rc 0 "$KX" compare "$RUN" "$TMP/g"
# non-finite values in a golden are refused (an inf made the tolerance
# infinite: a run 10x off passed), in samples.csv, events.csv and run.json
awk -F, -v OFS=, -v c="$F" 'NR==12{$c="inf"} {print}' "$G/samples.csv" > "$TMP/g/samples.csv"
# (an inf is out of the reader's range, sessions/kx_runread.c: refused there
# with the line; a nan passes it, "not computed", and compare refuses it)
expect_rc 2 "$KX" compare "$RUN" "$TMP/g"; expect_err "g/samples.csv:12: column actuator_force_N: inf: expected nan or a number"
awk -F, -v OFS=, -v c="$F" 'NR==12{$c="nan"} {print}' "$G/samples.csv" > "$TMP/g/samples.csv"
expect_rc 2 "$KX" compare "$RUN" "$TMP/g"; expect_err "column actuator_force_N: nan is not a finite number"
cp "$G/samples.csv" "$TMP/g/samples.csv"
awk '/"peak_force_N"/ && !d {sub(/:[^,]*,/, ":\t1e999,"); d=1} {print}' "$G/run.json" > "$TMP/g/run.json"
expect_rc 2 "$KX" compare "$RUN" "$TMP/g"; expect_err "g/run.json: summary.total.peak_force_N is not a finite number"
cp "$G/run.json" "$TMP/g/run.json"
awk -F, -v OFS=, 'NR==2{$1="inf"} {print}' "$G/events.csv" > "$TMP/g/events.csv"
expect_rc 2 "$KX" compare "$RUN" "$TMP/g"; expect_err "g/events.csv:2: t_s: 'inf': expected a time"
cp "$G/events.csv" "$TMP/g/events.csv"
expect_rc 0 "$KX" compare "$RUN" "$TMP/g"

# 3. Bad input: exit 2 with the file and line.
expect_rc 2 "$KX" compare "$TMP/nosuch" "$G"; expect_err "nosuch"
expect_rc 2 "$KX" compare "$RUN" "$TMP/nosuch"
expect_rc 2 "$KX" compare "$RUN"
expect_rc 2 "$KX" compare "$RUN" "$G" extra
expect_rc 2 "$KX" compare "$RUN" "$G" --bogus
awk -F, -v OFS=, 'NR==5{$3="abc"} {print}' "$G/samples.csv" > "$TMP/g/samples.csv"
expect_rc 2 "$KX" compare "$RUN" "$TMP/g"; expect_err "samples.csv:5: column knee_cmd_deg"
awk -F, -v OFS=, 'NR==7{NF=4} {print}' "$G/samples.csv" > "$TMP/g/samples.csv"
expect_rc 2 "$KX" compare "$RUN" "$TMP/g"; expect_err "samples.csv:7: 4 fields"
cp "$G/samples.csv" "$TMP/g/samples.csv"
printf '{\n  "status": "complete",\n  "summary": {\n  oops\n}\n' > "$TMP/g/run.json"
expect_rc 2 "$KX" compare "$RUN" "$TMP/g"; expect_err "run.json:4: not valid JSON"
rm "$TMP/g/run.json"
expect_rc 2 "$KX" compare "$RUN" "$TMP/g"; expect_err "run.json: missing"
echo '{"summary": {}}' > "$TMP/g/run.json"
expect_rc 2 "$KX" compare "$RUN" "$TMP/g"; expect_err 'no "status"'
mkdir "$TMP/g/run.json.d"; rm "$TMP/g/run.json"; mv "$TMP/g/run.json.d" "$TMP/g/run.json"
expect_rc 2 "$KX" compare "$RUN" "$TMP/g"
head -c 3000 /dev/urandom > "$TMP/g/events.csv" 2>/dev/null
expect_rc 2 "$KX" compare "$RUN" "$TMP/g"
expect_rc 2 "$KX" compare "$RUN" "$G" --tol no_such_col=1,0; expect_err "no_such_col: no such column"
expect_rc 2 "$KX" compare "$RUN" "$G" --tol summary.no_such_key=1,0; expect_err "no such summary key"
expect_rc 2 "$KX" compare "$RUN" "$G" --tol t_s=1,0; expect_err "aligned by t_s"
for spec in knee_deg knee_deg= =1,0 knee_deg=abc knee_deg=-1,0 knee_deg=1,-1 knee_deg=1,2,3 \
            knee_deg=nan knee_deg=inf knee_deg=1e400 "knee_deg=1, 0"; do
  expect_rc 2 "$KX" compare "$RUN" "$G" --tol "$spec"
done
expect_rc 2 "$KX" compare "$RUN" "$G" --tol

# 4. Other log rates: the golden's 40 Hz times are all in a 200, 100 or 40 Hz
# run (aligned by t_s); a 20 Hz run lacks half of them.
"$KX" run sessions/examples/paper.yaml --rate 40 --out "$TMP/r40" --quiet >/dev/null 2>&1
expect_rc 0 "$KX" compare "$TMP/r40/$(runs_in "$TMP/r40")" "$G"; expect_out "summary not compared"
"$KX" run sessions/examples/paper.yaml --rate 20 --out "$TMP/r20" --quiet >/dev/null 2>&1
expect_rc 1 "$KX" compare "$TMP/r20/$(runs_in "$TMP/r20")" "$G"; expect_out '^MISMATCH t_s 56 of 113 golden times'

# 5. --write-golden: every 9th row and the last, events verbatim, no paths.
expect_rc 0 "$KX" compare --write-golden "$RUN" "$TMP/w" --every 9
rows=$(($(wc -l < "$TMP/w/samples.csv") - 1))
[ "$rows" = 64 ] && ok || bad "every 9th of 561 rows plus the last: got $rows, want 64"
tail -1 "$TMP/w/samples.csv" | grep -q '^2\.8000,' && ok || bad "the last row is not kept"
cmp -s "$RUN/events.csv" "$TMP/w/events.csv" && ok || bad "events.csv not copied verbatim"
grep -q 'run_dir\|wall_time\|written_utc\|"text"' "$TMP/w/run.json" && bad "golden run.json keeps paths or times" || ok
expect_rc 0 "$KX" compare "$RUN" "$TMP/w"
expect_rc 2 "$KX" compare --write-golden "$RUN" "$TMP/w2" --every 0
expect_rc 2 "$KX" compare --write-golden "$TMP/nosuch" "$TMP/w3"
[ -e "$TMP/w3" ] && bad "a refused --write-golden left a directory" || ok
# a disk that refuses the write is an I/O failure (exit 4), not bad input:
# a 16 kB tmpfs (the paper's samples, every row, are ~60 kB); the golden
# folder is left without a partial file
if small_tmpfs "$TMP/full" 16k; then
  expect_rc 4 "$KX" compare --write-golden "$RUN" "$TMP/full/g" --every 1
  expect_err "full/g/samples.csv"
  [ -z "$(ls -A "$TMP/full/g" 2>/dev/null)" ] && ok || bad "a failed --write-golden left files: $(ls -A "$TMP/full/g")"
  umount "$TMP/full"
fi
# A golden folder that cannot be inspected (a user who may not read it) is
# I/O, exit 4, not bad input; it needs root (to become another user) and a
# binary that user may run.
if [ "$(id -u)" = 0 ] && command -v setpriv >/dev/null &&
   setpriv --reuid=65534 --regid=65534 --clear-groups "$KX" --version >/dev/null 2>&1; then
  chmod 0711 "$TMP"
  mkdir -m 0311 "$TMP/unreadable"
  setpriv --reuid=65534 --regid=65534 --clear-groups \
    "$KX" compare --write-golden "$RUN" "$TMP/unreadable" --every 1 >/dev/null 2>"$TMP/err"; rc=$?
  [ "$rc" = 4 ] && ok || bad "an unreadable golden folder: exit $rc, expected 4: $(head -c 300 "$TMP/err")"
  expect_err "reading $TMP/unreadable: Permission denied"
  chmod 0700 "$TMP"
else
  echo "note: not root, or user 65534 cannot run $KX: the unreadable-folder case is skipped"
fi
done_tests
