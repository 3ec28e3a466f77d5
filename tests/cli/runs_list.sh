#!/bin/sh
# A runs folder is listed once per run (sessions/kx_runs): the latest link
# (DIR/latest, the newest run a second time) and hidden entries are skipped
# by every command that lists the runs of a folder.
. "$(dirname "$0")/lib.sh"
for k in 40 50; do
  printf 'session: week\npatient: {id: P-9, height_m: 1.75}\nphases:\n  - {name: walk, duration_s: 2, cycle_s: 2.0, knee_deg: [0, %s], ramp_s: 0.5}\n' $k > "$TMP/p$k.yaml"
  expect_rc 0 "$KX" run "$TMP/p$k.yaml" --out "$TMP/runs" --quiet
done
[ -L "$TMP/runs/latest" ] && ok || bad "no latest link in the runs folder"
[ "$(runs_in "$TMP/runs" | wc -l)" = 2 ] && ok || bad "expected two run directories: $(ls "$TMP/runs")"
# a run directory being made (hidden) is not a run either
mkdir "$TMP/runs/.run-partial" && cp "$TMP/runs/latest/run.json" "$TMP/runs/.run-partial/"
expect_rc 0 "$KX" report --patient P-9 --runs "$TMP/runs" --out "$TMP/patient.html"
grep -q '<p>2 runs in the order they started.</p>' "$TMP/patient.html" && ok ||
  bad "the patient page does not count 2 runs: $(grep -o '<p>[0-9]* runs[^<]*' "$TMP/patient.html")"
grep -q 'runs/latest' "$TMP/patient.html" && bad "the patient page lists the latest link" || ok
grep -q 'run-partial' "$TMP/patient.html" && bad "the patient page lists a hidden entry" || ok
for d in $(runs_in "$TMP/runs"); do
  grep -q "runs/$d" "$TMP/patient.html" && ok || bad "the patient page lacks run $d"
done
done_tests
