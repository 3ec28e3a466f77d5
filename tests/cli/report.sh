#!/bin/sh
# kneexo report end to end (issue 15): every example session's page, a
# comparison, a patient's page and a study's page, written and then opened
# in headless Chromium
# (tests/browser/check_report.py: no console errors, run.json's summary
# numbers in the page, every figure drawn, a screenshot that is not blank);
# a page with an embedded video; what the page must not contain (anything
# fetched); refusals.
. "$(dirname "$0")/lib.sh"
EX=sessions/examples
OUT="$TMP/runs"; mkdir -p "$OUT"
PY=/usr/bin/python3
BATCH="$TMP/batch"; : > "$BATCH"
CHECK=tests/browser/check_report.py
command -v chromium >/dev/null && command -v chromedriver >/dev/null &&
  "$PY" -c 'import selenium' 2>/dev/null && ok ||
  bad "headless browser checks need chromium, chromium-driver and python3-selenium (scripts/setup.sh)"

# A page fetches nothing: no src/href to a URL, no external script or style.
# check_later PAGE [ARGS...]: the page is checked in the browser at the end.
check_later() { echo "$*" >> "$BATCH"; }
offline() {
  if grep -Eq '(src|href)="(https?:)?//|<script[^>]* src=|<link[^>]*stylesheet|@import|url\(https?:' "$1"
  then bad "$1 refers to something outside itself"; else ok; fi
}

# Every example session (the folder enumerated, so a new example is
# covered): run, page written, then all pages checked in one browser session
# (check_report.py --batch, at the end with the other pages: one browser
# start for them all).  A session longer than KX_REPORT_TEST_MAX_S
# simulated seconds (default 1800: about a minute of wall time on the shared
# machine) runs shortened, every phase cut to 60 s by --set (said below).
MAXS=${KX_REPORT_TEST_MAX_S:-1800}
n_ex=0
for y in "$EX"/*.yaml; do
  s=$(basename "$y" .yaml)
  val=$("$KX" validate "$y" 2>"$TMP/err" | grep -m1 " valid: ")
  len=$(printf '%s\n' "$val" | sed -n 's/.* phases\{0,1\}, \([0-9.]*\) s,.*/\1/p')
  np=$(printf '%s\n' "$val" | sed -n 's/.*, \([0-9]*\) phases\{0,1\}, .*/\1/p')
  [ -n "$len" ] && [ -n "$np" ] && ok || { bad "validate $s: $val $(cat "$TMP/err")"; continue; }
  set --
  if awk -v l="$len" -v m="$MAXS" 'BEGIN { exit !(l > m) }'; then
    i=0; while [ "$i" -lt "$np" ]; do set -- "$@" --set "phases[$i].duration_s=60"; i=$((i+1)); done
    echo "report.sh: $s simulates $len s (> $MAXS s): run shortened, every phase 60 s" >&2
  fi
  rc=0; "$KX" run "$y" "$@" --out "$OUT/$s" --quiet >/dev/null 2>"$TMP/err" || rc=$?
  # 3: a session that ends in a safety stop (its page shows it)
  { [ "$rc" = 0 ] || [ "$rc" = 3 ]; } && ok || { bad "run $s exited $rc: $(cat "$TMP/err")"; continue; }
  RUN="$OUT/$s/$(runs_in "$OUT/$s")"
  expect_rc 0 "$KX" report "$RUN" --out "$TMP/$s.html"
  expect_out "$TMP/$s.html"
  grep -q "report: .* MB" "$TMP/err" && ok || bad "report $s printed no sizes"
  offline "$TMP/$s.html"
  check_later "$TMP/$s.html" "$RUN"
  eval "RUN_$s=\$RUN"
  n_ex=$((n_ex+1))
done
[ "$n_ex" -ge 9 ] && ok || bad "only $n_ex example sessions reported"
[ "$(grep -c . "$BATCH")" = "$(ls "$EX"/*.yaml | wc -l)" ] && ok || bad "an example session has no page"

# The paper's steady cycle: one full cycle from 0 %; the safety stop in red at the top.
grep -q '<td>1 (1 full)</td>' "$TMP/paper.html" && ok || bad "paper page does not count its one cycle"
grep -q 'id="kx-stop">SAFETY STOP at <span data-key="safety_stop.t_s">3.8275</span> s: <span class="cause">force limit' \
  "$TMP/safety_demo.html" && ok || bad "safety demo page lacks the stop banner"
! grep -q 'id="kx-stop"' "$TMP/short_demo.html" && ok || bad "a complete run shows a stop banner"
# the default output is RUN_DIR/report.html
expect_rc 0 "$KX" report "$RUN_short_demo" --quiet
[ -s "$RUN_short_demo/report.html" ] && ok || bad "no RUN_DIR/report.html by default"

# A run on a real drive (ec22_ball): the page shows the drive (its name in
# the session table, summary.drive with units), checked in the browser like
# every page (check_report.py: every number of summary.drive as run.json has
# it).  The impedance example shows its control per phase and the forward
# reference beside the Bullet-vs-reference table.
expect_rc 0 "$KX" run "$EX/short_demo.yaml" --set device.drive=ec22_ball --out "$OUT/ec22" --quiet
RUN_ec22="$OUT/ec22/$(runs_in "$OUT/ec22")"
expect_rc 0 "$KX" report "$RUN_ec22" --out "$TMP/ec22.html" --quiet
grep -q '<td id="kx-drive-name">ec22_ball</td>' "$TMP/ec22.html" && ok || bad "drive page: no drive name"
grep -q '<td data-key="drive.peak_current_A">[0-9.e-]*</td><td class="unit">A</td>' "$TMP/ec22.html" && ok ||
  bad "drive page: the peak current without its unit"
grep -q '<td data-key="drive.peak_winding_temp_C">[0-9.e-]*</td><td class="unit">°C</td>' "$TMP/ec22.html" && ok ||
  bad "drive page: the winding temperature without its unit"
! grep -q '<figcaption>[^<]*()' "$TMP/ec22.html" && ok || bad "drive page: a figure with an empty unit"
grep -q '<td id="kx-drive-name">ideal</td>' "$TMP/short_demo.html" && ok || bad "ideal drive not named"
! grep -q 'id="kx-drive"' "$TMP/short_demo.html" && ok || bad "an ideal drive's page has a drive table"
grep -q '<td id="kx-control-modes">impedance</td>' "$TMP/guidance_fade.html" && ok || bad "impedance page: control mode"
grep -q '<td data-key="phases\[1\].bullet_vs_forward_reference.max_force_diff_N">' "$TMP/guidance_fade.html" && ok ||
  bad "impedance page: no forward reference"
check_later "$TMP/ec22.html" "$RUN_ec22"
# A page without its drive table fails the browser check.
sed '/id="kx-drive"/,/<\/table>/d' "$TMP/ec22.html" > "$TMP/nodrive.html"
! grep -q 'data-key="drive.' "$TMP/nodrive.html" && ok || bad "nodrive.html still has the drive"
"$PY" "$CHECK" "$TMP/nodrive.html" "$RUN_ec22" >"$TMP/chk0" 2>&1 && bad "a page without the drive passes" ||
  { grep -q "no element data-key=drive.peak_current_A" "$TMP/chk0" && ok || bad "nodrive check: $(cat "$TMP/chk0")"; }

# A comparison: two runs of the same script (differences all zero, same
# script) and the paper's case (another script: noted), checked in the browser.
"$KX" run "$EX/short_demo.yaml" --out "$OUT/again" --quiet >/dev/null 2>&1
AGAIN="$OUT/again/$(runs_in "$OUT/again")"
expect_rc 0 "$KX" report "$RUN_short_demo" "$AGAIN" "$RUN_paper" --out "$TMP/cmp.html"
offline "$TMP/cmp.html"
grep -q 'class="differs">The script (SHA-256) differs: run 1 and run 3' "$TMP/cmp.html" && ok || bad "comparison does not note the other script"
grep -q '<li>Same software version in every run.</li>' "$TMP/cmp.html" && ok || bad "comparison: software note"
# run 2 - run 1 is zero for every figure (the same deterministic run)
awk -F'<td' '/data-key="run2.total.peak_force_N"/ { print }' "$TMP/cmp.html" | grep -q 'class="zero">±0</td>' \
  && ok || bad "identical runs do not differ by ±0"
check_later "$TMP/cmp.html" "$RUN_short_demo" "$AGAIN" "$RUN_paper"

# A run with a video: embedded as a data: URL, and the browser can play it.
expect_rc 0 "$KX" render "$RUN_safety_demo" --out "$RUN_safety_demo/video.mp4" --from 3 --to 4 --size 320x240 --fps 10
expect_rc 0 "$KX" report "$RUN_safety_demo" --out "$TMP/video.html"
grep -q '<video id="kx-video" controls preload="metadata" src="data:video/mp4;base64,AAAA' "$TMP/video.html" && ok ||
  bad "the run's video is not embedded"
check_later "$TMP/video.html" "$RUN_safety_demo"
# Stills: the snapshot_T.png a run directory holds, in time order.
expect_rc 0 "$KX" snapshot "$RUN_short_demo" --t 12.5 --size 320x240
expect_rc 0 "$KX" snapshot "$RUN_short_demo" --t 3 --size 320x240
expect_rc 0 "$KX" report "$RUN_short_demo" --out "$TMP/stills.html" --quiet
[ "$(grep -o 'figcaption>t = [0-9.]* s' "$TMP/stills.html" | tr '\n' ' ')" = "figcaption>t = 3 s figcaption>t = 12.5 s " ] &&
  ok || bad "the stills are not embedded in time order"
grep -q '<img class="kx-still" alt="snapshot_3.png" src="data:image/png;base64,iVBORw0KGgo' "$TMP/stills.html" && ok ||
  bad "a still is not a PNG data: URL"
check_later "$TMP/stills.html" "$RUN_short_demo"

# One patient's sessions: the runs with patient.id P-007 in the order they
# started (run.json started_utc, set here to three different days), not
# another patient's; a name as id is refused at its location.
mkdir -p "$TMP/pat"
for k in 40 50 45; do
  printf 'session: week\npatient: {id: P-007, height_m: 1.75}\nphases:\n  - {name: walk, duration_s: 5, cycle_s: 2.0, knee_deg: [0, %s], ramp_s: 1}\n' $k > "$TMP/p$k.yaml"
  expect_rc 0 "$KX" run "$TMP/p$k.yaml" --out "$TMP/pat/$k" --quiet
done
sed 's/P-007/Q-1/' "$TMP/p40.yaml" > "$TMP/q.yaml"
expect_rc 0 "$KX" run "$TMP/q.yaml" --out "$TMP/pat/q" --quiet
mkdir -p "$TMP/patruns"
for k in 40 50 45 q; do d="$TMP/pat/$k/$(runs_in "$TMP/pat/$k")"; mv "$d" "$TMP/patruns/run-$k"; done
grep -q '"started_utc":	"20[0-9-]*T[0-9:]*Z"' "$TMP/patruns/run-40/run.json" && ok || bad "run.json has no started_utc"
grep -q '"id":	"P-007"' "$TMP/patruns/run-40/run.json" && ok || bad "run.json has no patient.id"
sed -i 's/"started_utc":	"[^"]*"/"started_utc":	"2026-03-03T09:00:00Z"/' "$TMP/patruns/run-40/run.json"
sed -i 's/"started_utc":	"[^"]*"/"started_utc":	"2026-03-01T09:00:00Z"/' "$TMP/patruns/run-50/run.json"
sed -i 's/"started_utc":	"[^"]*"/"started_utc":	"2026-03-02T09:00:00Z"/' "$TMP/patruns/run-45/run.json"
expect_rc 0 "$KX" report --patient P-007 --runs "$TMP/patruns" --out "$TMP/patient.html"
grep -o 'patruns/run-[0-9q]*' "$TMP/patient.html" | tr '\n' ' ' > "$TMP/order"
[ "$(cat "$TMP/order")" = "patruns/run-50 patruns/run-45 patruns/run-40 " ] && ok ||
  bad "patient runs out of order: $(cat "$TMP/order")"
offline "$TMP/patient.html"
check_later --patient "$TMP/patient.html" "$TMP/patruns/run-50" "$TMP/patruns/run-45" "$TMP/patruns/run-40"
expect_rc 2 "$KX" report --patient NOBODY --runs "$TMP/patruns"; expect_err "no run of patient 'NOBODY'"
expect_rc 2 "$KX" report --patient "Jane Doe" --runs "$TMP/patruns"; expect_err "only letters"
sed 's/P-007/Jane Doe/' "$TMP/p40.yaml" > "$TMP/name.yaml"
expect_rc 2 "$KX" validate "$TMP/name.yaml"; expect_err "name.yaml:2:15: patient.id: 'Jane Doe'"
printf 'session: x\npatient: {id: %s}\nphases:\n  - {name: w, duration_s: 5, cycle_s: 2.0, knee_deg: [0, 40], ramp_s: 1}\n' \
  ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456 > "$TMP/long.yaml"
expect_rc 2 "$KX" validate "$TMP/long.yaml"; expect_err "patient.id"

# A study's page: a small study (6 variants as rows of 6 s sessions, -j 2:
# three complete, two stopped by a 60 N limit, one refused), checked in the
# browser against study.sqlite; the highest peak force's run has a report,
# and the page links to it.
ST="$TMP/st"
expect_rc 1 "$KX" study tests/studies/report.yaml --out "$ST" -j 2 --quiet
v5=$(sqlite3 "$ST/study.sqlite" "select run_dir from runs where variant_id = 5")
expect_rc 0 "$KX" report "$ST/$v5" --quiet
expect_rc 0 "$KX" report "$ST"
expect_out "$ST/report.html"
expect_err "a study of 6 variants"
offline "$ST/report.html"
grep -q '<td data-key="count.refused">1</td><td>phases\[0\].ramp_s: the ramp (1)</td>' "$ST/report.html" && ok ||
  bad "study page: the refused variant and its reason"
grep -q '<td data-key="count.stopped">2</td><td>force limit: |F| reached (2)</td>' "$ST/report.html" && ok ||
  bad "study page: the stops and their cause"
grep -q "<a href=\"$v5/report.html\">" "$ST/report.html" && ok || bad "study page: no link to variant 5's report"
grep -q '<tr data-variant="5"[^>]*><td>1</td>' "$ST/report.html" && ok || bad "study page: variant 5 is not the worst peak"
expect_rc 0 "$KX" report "$ST" --out "$TMP/study.html" --quiet    # links from elsewhere
grep -q "<a href=\"st/$v5/report.html\">" "$TMP/study.html" && ok || bad "study page elsewhere: its links"
check_later --study "$ST/report.html" "$ST"
check_later --study "$TMP/study.html" "$ST"

# Refusals.
expect_rc 2 "$KX" report; expect_err "expected RUN_DIR"
expect_rc 2 "$KX" report "$TMP/nosuch"; expect_err "nosuch"
expect_rc 2 "$KX" report "$RUN_paper" --out "$TMP/x.txt"; expect_err "must end in .html"
mkdir -p "$TMP/study2"; : > "$TMP/study2/study.sqlite"
expect_rc 2 "$KX" report "$TMP/study2"; expect_err "study.sqlite holds no complete study definition"
expect_rc 4 "$KX" report "$RUN_paper" --out "$TMP/nodir/r.html"; expect_err "nodir"
mkdir -p "$TMP/old"; cp "$RUN_paper/events.csv" "$RUN_paper/run.json" "$TMP/old/"
cut -d, -f1-22 "$RUN_paper/samples.csv" > "$TMP/old/samples.csv"
expect_rc 2 "$KX" report "$TMP/old"; expect_err "no gait_pct column"
# The browser checks of every page above, in one browser session: each page
# reported with no failure.
"$PY" "$CHECK" --batch "$BATCH" >"$TMP/chk" 2>&1 && ok || bad "browser checks: $(cat "$TMP/chk")"
grep "screenshot:" "$TMP/chk" >&2     # each page's screenshot figures, for the log
while read -r line; do
  pg=$(printf '%s\n' "$line" | tr ' ' '\n' | grep -m1 '\.html$')
  grep -q "^$pg: [0-9]* figures checked, 0 failures" "$TMP/chk" && ok || bad "browser check of $pg: $(grep "$pg" "$TMP/chk")"
done < "$BATCH"
[ "$(grep -c . "$BATCH")" -ge "$((n_ex + 6))" ] && ok || bad "pages to check: $(cat "$BATCH")"
done_tests
