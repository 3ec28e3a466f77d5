#!/bin/sh
# --set overrides and kneexo study end to end: a small study with -j 2 into
# study.sqlite, a second start that runs nothing, a refused variant recorded
# while the others run, an interrupted study resumed, studies refused before
# any run (a factor value out of bounds, too many variants), two studies
# never sharing a folder.
. "$(dirname "$0")/lib.sh"
S=tests/studies
B=$S/tiny_base.yaml
q() { sqlite3 "$1/study.sqlite" "$2"; }
# wait_for SECONDS CMD...: polls CMD until it succeeds or the deadline passes
wait_for() {
  t=$(( $(date +%s) + $1 )); shift
  while ! "$@" >/dev/null 2>&1; do [ "$(date +%s)" -lt "$t" ] || return 1; sleep 0.1; done
}

# --- --set ---
expect_rc 0 "$KX" validate $B --set patient.mass_kg=90 --set 'phases[0].knee_deg=[0, 45]'
expect_out "patient 1.70 m 90.0 kg"
expect_rc 2 "$KX" validate $B --set 'phases[1].speed_kmh=9.5'
expect_err "\-\-set phases\[1\].speed_kmh=9.5: phases\[1\].speed_kmh: expected a number in \[0.5, 9\]"
expect_rc 2 "$KX" validate $B --set patient.mas_kg=90
expect_err "\-\-set patient.mas_kg=90: patient: unknown key 'mas_kg'"
expect_rc 2 "$KX" validate $B --set 'phases[2].cycle_s=2'
expect_err "phases has 2 items"
expect_rc 2 "$KX" validate $B --set patient.mass_kg
expect_err "expected KEY=VALUE"
# an error elsewhere in the file keeps the file's location
printf 'session: x\nphases:\n  - {duration_s: 3, cycle_s: 2.5, knee_deg: [0, 40], ramp_s: 9}\n' > "$TMP/bad.yaml"
expect_rc 2 "$KX" validate "$TMP/bad.yaml" --set patient.mass_kg=80
expect_err "$TMP/bad.yaml:3:"
# speed_kmh replaces cycle_s; run.json records the overrides and both SHA-256s
expect_rc 0 "$KX" run $B --set 'phases[0].speed_kmh=1.2' --set device.max_force_N=1800 --out "$TMP/r" --quiet
J="$TMP/r/$(runs_in "$TMP/r")/run.json"
grep -q '"phases\[0\].speed_kmh=1.2"' "$J" && ok || bad "run.json lacks the override"
grep -q '"max_force_N":	1800' "$J" && ok || bad "device.max_force_N=1800 not in effect"
fsha=$(sha256sum $B | cut -c1-64)
grep -q "\"sha256\":	\"$fsha\"" "$J" && ok || bad "script.sha256 is not the file's"
grep -q '"effective_sha256":	"[0-9a-f]\{64\}"' "$J" && ok || bad "no effective_sha256"
grep -q '"cycle_s":	2.68' "$J" && ok || bad "speed_kmh 1.2 did not replace cycle_s 2.5"

# --- a small study, -j 2 ---
O="$TMP/small"
expect_rc 0 "$KX" study $S/small.yaml --out "$O" -j 2
expect_err "6 variants"
[ "$(q "$O" 'select count(*) from variants')" = 6 ] && ok || bad "variants rows"
[ "$(q "$O" "select count(*) from runs where status = 'complete'")" = 6 ] && ok || bad "runs not all complete"
[ "$(q "$O" 'select count(*) from phases')" = 12 ] && ok || bad "phases rows (2 per variant)"
[ "$(q "$O" 'select version from schema_version')" = 3 ] && ok || bad "schema_version"
# the factor values reached the runs: phase b's stride time follows its speed
[ "$(q "$O" "select count(*) from variants v join phases p using(variant_id) where p.phase = 1 and abs(p.cycle_s - (0.52 + 0.72 / (v.\"phases[1].speed_kmh\" / 3.6))) < 1e-9")" = 6 ] \
  && ok || bad "phase cycle_s does not follow the speed factor"
# the taller patient needs more force at the same speed (the model scales)
q "$O" "select s.peak_force_N from summary s join variants v using(variant_id) where v.\"phases[1].speed_kmh\" = 2 order by v.\"patient.height_m\"" > "$TMP/pk"
sort -n "$TMP/pk" | cmp -s - "$TMP/pk" && ok || bad "peak force not increasing with height: $(cat "$TMP/pk")"
# runs.run_dir names the run directory itself, not the variant's latest link
[ "$(q "$O" "select count(*) from runs where run_dir like '%/latest'")" = 0 ] && ok \
  || bad "run_dir recorded through the latest link: $(q "$O" 'select run_dir from runs limit 1')"
# each variant's effective SHA-256 is that of its run.json
v3=$(q "$O" "select effective_sha256 from runs where variant_id = 3")
grep -q "\"effective_sha256\":	\"$v3\"" "$O/$(q "$O" 'select run_dir from runs where variant_id = 3')/run.json" \
  && ok || bad "runs.effective_sha256 differs from run.json"
expect_rc 0 "$KX" study summary "$O"
expect_out "patient.height_m"; expect_out "worst_peak_N"
# again: nothing to run
before=$(ls "$O/v000001")
expect_rc 0 "$KX" study $S/small.yaml --out "$O" -j 2
expect_err "6 variants already complete, 0 to run"
[ "$(ls "$O/v000001")" = "$before" ] && ok || bad "a complete variant ran again"

# --- a study on a drive: the drive figures of run.json in the summary table ---
O="$TMP/drive"
expect_rc 0 "$KX" study $S/drive_small.yaml --out "$O" -j 2
# jfig RUN_JSON KEY: the number after "KEY": in run.json (the first, i.e. summary.total's or the drive's)
jfig() { grep -m1 "\"$2\":" "$1" | sed 's/.*:[[:space:]]*//; s/,$//'; }
for v in 1 2; do
  J="$O/$(q "$O" "select run_dir from runs where variant_id = $v")/run.json"
  for c in peak_winding_temp_C electrical_energy_J copper_loss_J peak_current_A peak_patient_torque_Nm; do
    a=$(q "$O" "select $c from summary where variant_id = $v"); b=$(jfig "$J" $c)
    [ -n "$a" ] && awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-9 * (1 + (b < 0 ? -b : b))) }' \
      && ok || bad "variant $v: summary.$c = '$a', run.json says '$b'"
  done
  dn=$(q "$O" "select drive_name from summary where variant_id = $v")
  [ "$dn" = "$(q "$O" "select \"device.drive\" from variants where variant_id = $v")" ] \
    && grep -q "\"name\":	\"$dn\"" "$J" && ok || bad "variant $v: drive_name '$dn'"
done
# the small drive warms more than the sized one on the same session
[ "$(q "$O" "select count(*) from summary a, summary b where a.drive_name = 'ec22_small' and b.drive_name = 'ec22_ball' and a.peak_winding_temp_C > b.peak_winding_temp_C")" = 1 ] \
  && ok || bad "ec22_small not warmer than ec22_ball"
# without a drive (the small study above) the drive columns are NULL
[ "$(q "$TMP/small" 'select count(*) from summary where peak_winding_temp_C is null and drive_name is null')" = 6 ] \
  && ok || bad "drive columns not NULL for runs without a drive"
expect_rc 0 "$KX" study summary "$O"
expect_out "peak_winding_temp_C"; expect_out "ec22_small"
# a schema-2 database (no drive columns) is migrated when the study is opened again
q "$O" "alter table summary drop column peak_winding_temp_C; update schema_version set version = 2"
expect_rc 0 "$KX" study $S/drive_small.yaml --out "$O" -j 2
[ "$(q "$O" 'select version from schema_version')" = 3 ] && ok || bad "schema_version not migrated to 3"
q "$O" "select peak_winding_temp_C from summary" >/dev/null 2>&1 && ok || bad "peak_winding_temp_C not added back"
expect_rc 2 "$KX" study summary "$TMP/nonesuch"

# --- a refused variant is recorded, the others run ---
O="$TMP/fail"
expect_rc 1 "$KX" study $S/one_refused.yaml --out "$O" -j 2
[ "$(q "$O" "select status from runs where variant_id = 2")" = refused ] && ok || bad "variant 2 not refused"
q "$O" "select reason from runs where variant_id = 2" | grep -q "ramp_s" && ok || bad "no reason recorded"
[ "$(q "$O" "select count(*) from runs where status = 'complete'")" = 2 ] && ok || bad "others did not run"
[ -z "$(ls -d "$O"/v000002/*/ 2>/dev/null)" ] && ok || bad "a refused variant left a run directory"

# --- refused before any run ---
printf 'study: x\nbase: %s/tiny_base.yaml\nfactors:\n  - key: patient.height_m\n    values: [1.7, 2.9]\n' "$(pwd)/$S" > "$TMP/bad_value.yaml"
expect_rc 2 "$KX" study "$TMP/bad_value.yaml" --out "$TMP/bv"
expect_err "patient.height_m"; expect_err "level 2"
[ ! -e "$TMP/bv" ] && ok || bad "a refused study created its folder"
# every level is checked, not only the extremes: 70 Hz (between 50 and 100) does not divide the physics rate
printf 'study: x\nbase: %s/tiny_base.yaml\nfactors:\n  - key: output.log_rate_hz\n    values: [50, 70, 100]\n' "$(pwd)/$S" > "$TMP/bad_mid.yaml"
expect_rc 2 "$KX" study "$TMP/bad_mid.yaml" --out "$TMP/bm"
expect_err "level 2: --set output.log_rate_hz=70: output.log_rate_hz: expected a rate that divides"
[ ! -e "$TMP/bm" ] && ok || bad "a study refused for a middle level created its folder"
printf 'study: x\nbase: tiny_base.yaml\nfactors:\n  - key: patient.height_m\n    range: {from: 1.5, to: 1.9, steps: 1001}\n  - key: patient.mass_kg\n    range: {from: 50, to: 90, steps: 1000}\n' > "$TMP/big.yaml"
expect_rc 2 "$KX" study "$TMP/big.yaml" --out "$TMP/big"
expect_err "1001000 variants, more than the 1000000"

# --- a study.sqlite that is no study database is bad input (exit 2, from
# SQLite's result code), not an I/O failure; a full disk is I/O (exit 4) ---
mkdir -p "$TMP/notdb"
printf 'this is not an SQLite file, but it is long enough to be read as one: %0200d\n' 0 > "$TMP/notdb/study.sqlite"
expect_rc 2 "$KX" study $S/small.yaml --out "$TMP/notdb"
expect_err "study.sqlite: file is not a database"
expect_rc 2 "$KX" study summary "$TMP/notdb"
expect_err "study.sqlite: file is not a database"
# a 64 kB tmpfs, 60 kB of it filled: the database's first pages do not fit
if small_tmpfs "$TMP/full" 64k; then
  dd if=/dev/zero of="$TMP/full/fill" bs=4k count=15 2>/dev/null
  expect_rc 4 "$KX" study $S/small.yaml --out "$TMP/full/s"
  umount "$TMP/full"
fi

# --- two studies never share a folder ---
expect_rc 2 "$KX" study $S/one_refused.yaml --out "$TMP/small"
expect_err "holds study 'small' with other variants"
if command -v flock >/dev/null; then
  expect_rc 2 flock "$TMP/small/study.lock" "$KX" study $S/small.yaml --out "$TMP/small"
  expect_err "another study process"
fi

# --- interrupted, then resumed ---
O="$TMP/intr"
"$KX" study $S/resume.yaml --out "$O" -j 2 > "$TMP/intr.out" 2>&1 &
pid=$!
# interrupt once a variant is done and two more are running
wait_for 120 grep -qx 0 "$O/v000001/exit_code" && ok || bad "first variant never finished"
wait_for 60 test -d "$O/v000003" && ok || bad "third variant never started"
kill -INT $pid
wait $pid; rc=$?
[ "$rc" = 130 ] && ok || bad "interrupted study exit $rc, want 130: $(tail -3 "$TMP/intr.out")"
grep -q "interrupted" "$TMP/intr.out" && ok || bad "no interrupted message"
# every child reaped: each started variant has its exit status
for d in "$O"/v*; do [ -f "$d/exit_code" ] && ok || bad "$d: child not reaped"; done
ndone=$(q "$O" "select count(*) from runs where status = 'complete'")
[ "$ndone" -ge 1 ] && [ "$ndone" -lt 6 ] && ok || bad "after the interrupt $ndone complete"
keep=$(ls "$O/v000001")
expect_rc 0 "$KX" study $S/resume.yaml --out "$O" -j 2
expect_err "$ndone variant.* already complete, $((6 - ndone)) to run"
[ "$(q "$O" "select count(*) from runs where status = 'complete'")" = 6 ] && ok || bad "resume did not complete"
[ "$(ls "$O/v000001")" = "$keep" ] && ok || bad "resume ran a complete variant again"

# --- a killed worker: its variant failed with the signal as reason, a rerun runs only it ---
O="$TMP/kill"
"$KX" study $S/kill.yaml --out "$O" -j 2 > "$TMP/kill.out" 2>&1 &
pid=$!
# the second variant's `kneexo run` (a child of the study), once its run directory exists
child2() { ps -o pid=,args= --ppid $pid | awk '/\/v000002 / || /\/v000002$/ { print $1 }'; }
has_run2() { [ -n "$(ls -d "$O"/v000002/*/ 2>/dev/null)" ] && [ -n "$(child2)" ]; }
wait_for 120 has_run2 && ok || bad "variant 2 never started its run"
c=$(child2)
if [ -n "$c" ]; then kill -9 $c; else bad "variant 2's run ended before it could be killed"; fi
wait $pid; rc=$?
[ "$rc" = 1 ] && ok || bad "study with a killed worker exit $rc, want 1: $(tail -3 "$TMP/kill.out")"
[ "$(q "$O" "select status || ' ' || exit_code from runs where variant_id = 2")" = "failed 137" ] \
  && ok || bad "killed variant: $(q "$O" "select status, exit_code from runs where variant_id = 2")"
[ "$(q "$O" "select reason from runs where variant_id = 2")" = "killed by signal 9 (SIGKILL)" ] \
  && ok || bad "killed variant's reason: '$(q "$O" "select reason from runs where variant_id = 2")'"
[ "$(q "$O" "select count(*) from runs where status = 'complete'")" = 5 ] && ok || bad "the others did not complete"
keep=$(ls "$O/v000001")
expect_rc 0 "$KX" study $S/kill.yaml --out "$O" -j 2
expect_err "5 variants already complete, 1 to run"
[ "$(q "$O" "select count(*) from runs where status = 'complete'")" = 6 ] && ok || bad "rerun did not complete variant 2"
[ "$(ls "$O/v000001")" = "$keep" ] && ok || bad "rerun ran a complete variant again"
done_tests
