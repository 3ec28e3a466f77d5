#!/bin/sh
# Issue 10, item 14: a patient size whose linkage interferes with itself is
# refused with exit 2 and the reason (the elements, the knee angle, the
# overlap), by every command that builds the model; no run directory is
# made.  The supported heights (1.34 .. 2.20 m, README: patient scaling) run.
. "$(dirname "$0")/lib.sh"
OUT="$TMP/runs"
printf 'session: small\npatient: {height_m: 1.20, mass_kg: 30}\nphases:\n  - {cycles: 2, cycle_s: 2}\n' > "$TMP/small.yaml"
for cmd in validate run; do
  if [ $cmd = run ]; then expect_rc 2 "$KX" run "$TMP/small.yaml" --out "$OUT"
  else expect_rc 2 "$KX" validate "$TMP/small.yaml"; fi
  expect_err "small.yaml:2:10: patient: patient height 1.2 m: the linkage interferes with itself"
  expect_err "cylinder and link6 overlap by 15.53 mm at knee -5.0 deg"
done
[ -d "$OUT" ] && [ -n "$(runs_in "$OUT")" ] && bad "a refused run left a run directory" || ok
expect_rc 2 "$KX" model --height-m 1.2
expect_err "cylinder and link6 overlap by"
expect_rc 2 "$KX" model --height-m 1.33
expect_err "cylinder and rocker5 overlap by"
# the lowest supported height and the tallest build and validate
expect_rc 0 "$KX" model --height-m 1.34
expect_rc 0 "$KX" model --height-m 2.2
printf 'session: small\npatient: {height_m: 1.34, mass_kg: 30}\nphases:\n  - {cycles: 2, cycle_s: 2}\n' > "$TMP/ok.yaml"
expect_rc 0 "$KX" validate "$TMP/ok.yaml"
done_tests
