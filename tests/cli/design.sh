#!/bin/sh
# Device designs (issue 14) end to end: design: keys in a script and by
# --set, checked against their bounds; the shipped design bit for bit;
# a changed design's force and stroke moving the expected way and recorded
# in run.json; the four refusals (does not assemble, leaves the stroke, a
# transmission angle under 20 deg, interferes with itself) with exit 2 and
# the place; a small design study with -j 2 recording a refused design.
. "$(dirname "$0")/lib.sh"
P=sessions/examples/paper.yaml
q() { sqlite3 "$1/study.sqlite" "$2"; }

# --- bounds and keys, from the key table ---
expect_rc 2 "$KX" validate $P --set design.AB_mm=70
expect_err "\-\-set design.AB_mm=70: design.AB_mm: expected a number in \[20, 60\]"
expect_rc 2 "$KX" validate $P --set design.AC_mm=40
expect_err "design: unknown key 'AC_mm'"
printf 'session: d\ndesign:\n  GH_mm: 12\nphases:\n  - {cycles: 1, cycle_s: 2.8}\n' > "$TMP/b.yaml"
expect_rc 2 "$KX" validate "$TMP/b.yaml"
expect_err "$TMP/b.yaml:3:10: .*GH_mm"

# --- the shipped design, given explicitly, is the shipped run bit for bit ---
expect_rc 0 "$KX" run $P --out "$TMP/r0" --quiet
expect_rc 0 "$KX" run $P --set design.AB_mm=39.18 --set design.O_x_mm=6.62 --out "$TMP/r1" --quiet
cmp -s "$TMP/r0/$(runs_in "$TMP/r0")/samples.csv" "$TMP/r1/$(runs_in "$TMP/r1")/samples.csv" \
  && ok || bad "the shipped design given by --set changed samples.csv"
grep -q '"applied":	false' "$TMP/r1/$(runs_in "$TMP/r1")/run.json" && ok || bad "run.json: design not recorded as not applied"

# --- AB 5 mm shorter / longer: the force falls and the stroke grows with AB ---
for ab in 34.18 44.18; do
  expect_rc 0 "$KX" run $P --set design.AB_mm=$ab --set patient.limb_load=true \
    --out "$TMP/ab$ab" --quiet
done
J1="$TMP/ab34.18/$(runs_in "$TMP/ab34.18")/run.json"
J2="$TMP/ab44.18/$(runs_in "$TMP/ab44.18")/run.json"
jq_() { sqlite3 :memory: "select json_extract(readfile('$1'), '$2')"; }
f1=$(jq_ "$J1" '$.summary.total.peak_force_N'); f2=$(jq_ "$J2" '$.summary.total.peak_force_N')
s1=$(jq_ "$J1" '$.stroke_used_mm[1]'); s2=$(jq_ "$J2" '$.stroke_used_mm[1]')
span() { sqlite3 :memory: "select json_extract(readfile('$1'), '\$.stroke_used_mm[1]') - json_extract(readfile('$1'), '\$.stroke_used_mm[0]')"; }
p1=$(span "$J1"); p2=$(span "$J2")
[ "$(sqlite3 :memory: "select $f2 < 0.9 * $f1")" = 1 ] && ok || bad "AB 44.18 mm peak $f2 N not under AB 34.18 mm's $f1 N"
[ "$(sqlite3 :memory: "select $p2 > 1.2 * $p1")" = 1 ] && ok || bad "AB 44.18 mm stroke span $p2 mm not over AB 34.18 mm's $p1 mm"
[ -n "$s1" ] && [ -n "$s2" ] && ok || bad "run.json lacks stroke_used_mm"
[ "$(jq_ "$J2" '$.design.AB_mm')" = 44.18 ] && ok || bad "run.json: design.AB_mm"
[ "$(jq_ "$J2" '$.design.applied')" = 1 ] && ok || bad "run.json: design not applied"
[ "$(jq_ "$J2" '$.design.regenerated_meshes')" = '["rocker3"]' ] && ok || bad "run.json: regenerated meshes: $(jq_ "$J2" '$.design.regenerated_meshes')"
# the regenerated rocker 3 is heavier with the longer arm (mass follows length)
m1=$(jq_ "$J1" '$.model.element_mass_kg[3]'); m2=$(jq_ "$J2" '$.model.element_mass_kg[3]')
[ "$(sqlite3 :memory: "select $m2 > $m1")" = 1 ] && ok || bad "rocker 3 mass $m2 kg not over $m1 kg"
[ "$(jq_ "$J2" '$.model.geometry_mm.AB')" = 44.18 ] && ok || bad "model geometry AB not 44.18"
# O moved down: the same motion needs more stroke (the window moves)
expect_rc 0 "$KX" run $P --set design.O_y_mm=-267.91 --out "$TMP/oy" --quiet
lo0=$(jq_ "$TMP/r0/$(runs_in "$TMP/r0")/run.json" '$.stroke_used_mm[0]')
lo1=$(jq_ "$TMP/oy/$(runs_in "$TMP/oy")/run.json" '$.stroke_used_mm[0]')
[ "$(sqlite3 :memory: "select $lo1 > $lo0 + 8")" = 1 ] && ok || bad "O 10 mm lower: stroke min $lo1 mm not ~10 mm over $lo0 mm"

# validate says what applying the design found
expect_rc 0 "$KX" validate $P --set design.AB_mm=44.18
expect_out "^design: AB_mm 44.18; re-solved from the shipped design in 21 steps; meshes regenerated: rocker3; over the knee range: stroke 43.40-63.27 mm"

# --- refusals: exit 2, the reason, the place ---
expect_rc 2 "$KX" run $P --set design.BC_mm=40 --set design.CD_mm=350 --out "$TMP/x" --quiet
expect_err "\-\-set design.BC_mm=40: design (BC 40, CD 350 mm): the linkage does not assemble"
expect_rc 2 "$KX" validate $P --set design.O_y_mm=-210
expect_err "design (O_y -210 mm): the actuator leaves its stroke in the knee range \[-5, 90\] deg: knee 21.000 deg needs stroke"
expect_rc 2 "$KX" validate $P --set design.BC_mm=40 --set design.CD_mm=430
expect_err "a transmission angle drops under 20 deg .*transmission angle at A is 19.60 deg"
printf 'session: d\ndesign:\n  EF_mm: 55\n  GH_mm: 45\nphases:\n  - {cycles: 1, cycle_s: 2.8}\n' > "$TMP/i.yaml"
expect_rc 2 "$KX" validate "$TMP/i.yaml"
expect_err "$TMP/i.yaml:3:3: design (EF 55, GH 45 mm): the linkage interferes with itself: the outlines of rocker5 and tibia overlap"
# a knee range the design can serve is judged on that range only
expect_rc 0 "$KX" validate "$TMP/i.yaml" --set 'device.knee_range_deg=[-5, 80]'
[ -z "$(ls "$TMP/x" 2>/dev/null)" ] && ok || bad "a refused design left a run directory"

# --- a small design study, -j 2: a refused design recorded, force/stroke by AB ---
# a design refused alone is refused with the study, before any run
printf 'study: s\nbase: %s/tests/studies/tiny_base.yaml\nfactors:\n  - key: design.O_y_mm\n    values: [-257.91, -210]\n' "$PWD" > "$TMP/s.yaml"
expect_rc 2 "$KX" study "$TMP/s.yaml" --out "$TMP/s"
expect_err "factor 1 (design.O_y_mm), level 2: .*the actuator leaves its stroke"
O="$TMP/ds"
expect_rc 1 "$KX" study tests/studies/design_small.yaml --out "$O" -j 2
[ "$(q "$O" "select count(*) from runs where status = 'complete'")" = 2 ] && ok || bad "2 designs should complete"
[ "$(q "$O" "select count(*) from runs where variant_id = 3 and status = 'refused' and reason like '%design (BC 40, CD 350 mm): the linkage does not assemble%'")" = 1 ] \
  && ok || bad "the BC 40 / CD 350 design is not refused with its reason: $(q "$O" 'select status, reason from runs')"
q "$O" "select s.peak_force_N, s.stroke_span_mm from summary s join variants v using(variant_id) join runs r using(variant_id) where r.status = 'complete' order by v.\"design.AB_mm\"" > "$TMP/fs"
[ "$(sed -n 1p "$TMP/fs" | cut -d'|' -f1)" != "" ] && ok || bad "no summary rows"
fa=$(sed -n 1p "$TMP/fs" | cut -d'|' -f1); fb=$(sed -n 2p "$TMP/fs" | cut -d'|' -f1)
sa=$(sed -n 1p "$TMP/fs" | cut -d'|' -f2); sb=$(sed -n 2p "$TMP/fs" | cut -d'|' -f2)
[ "$(sqlite3 :memory: "select $fb < $fa and $sb > $sa")" = 1 ] && ok \
  || bad "study: AB 44.18 should need less force ($fb vs $fa N) and more stroke ($sb vs $sa mm)"
expect_rc 0 "$KX" study summary "$O"
expect_out "stroke_span_mm"
done_tests
