#!/bin/sh
# The key table, declared once (sessions/kx_keys.c): `kneexo keys --markdown`
# is what sessions/README.md carries between its keys markers, and the parser
# works from the same table (an unknown key lists exactly the table's keys).
. "$(dirname "$0")/lib.sh"
expect_rc 0 "$KX" keys --markdown
cp "$TMP/out" "$TMP/keys.md"
sed -n '/^<!-- keys:begin -->$/,/^<!-- keys:end -->$/p' sessions/README.md | sed '1d;$d' > "$TMP/readme.md"
[ -s "$TMP/readme.md" ] && ok || bad "sessions/README.md has no keys block"
if diff -u "$TMP/readme.md" "$TMP/keys.md" > "$TMP/diff"; then ok
else bad "sessions/README.md's key table differs from 'kneexo keys --markdown' (rerun it): $(head -c 600 "$TMP/diff")"; fi
# every key of the table appears in its section's table rows
for k in session height_m mass_kg limb_load max_force_N stroke_mm knee_range_deg \
         max_knee_velocity_deg_s video fps size camera log_rate_hz name cycles duration_s \
         cycle_s speed_kmh knee_deg ramp_s rest_s design O_x_mm O_y_mm AB_mm BC_mm CD_mm ED_mm \
         EF_mm GH_mm model scale damping_Nm_s_rad ankle_deg gain_Nm_s_rad threshold_deg_s \
         delay_s effort resistance_Nm motion hip_deg; do
  grep -q "^| \`$k\` |" "$TMP/keys.md" && ok || bad "key $k missing from the table"
done
# the parser's allowed list is the table's: an unknown phase key lists the phase rows
printf 'session: x\nphases:\n  - {cycles: 1, cycle_s: 2, bogus_key: 1}\n' > "$TMP/u.yaml"
expect_rc 2 "$KX" validate "$TMP/u.yaml"
expect_err "expected one of: name, cycles, duration_s, cycle_s, speed_kmh, knee_deg, ramp_s, rest_s, patient, control)"
expect_rc 0 "$KX" keys
expect_out "^phases.cycle_s	s	"
# a design key's bounds are the table's, in the Markdown too
grep -q '^| `AB_mm` | mm | number | 39.18 (the model.s) | \[20, 60\]' "$TMP/keys.md" && ok \
  || bad "design.AB_mm's bounds are not in the key table's Markdown"
# the patient's and the thigh's sub-keys: bounds and allowed keys from their rows
printf 'session: x\npatient: {limb_load: true, passive: {model: riener1999, scale: 6}}\nphases:\n  - {cycles: 1, cycle_s: 2}\n' > "$TMP/p1.yaml"
expect_rc 2 "$KX" validate "$TMP/p1.yaml"; expect_err "p1.yaml:2:64: patient.passive.scale: expected a number in \[0, 5\], got 6"
grep -q '^| `scale` | — | number | 1 | \[0, 5\]' "$TMP/keys.md" && ok || bad "passive.scale's bounds are not in the key table's Markdown"
printf 'session: x\nthigh: {motion: fixed, hip_deg: 121}\nphases:\n  - {cycles: 1, cycle_s: 2}\n' > "$TMP/p2.yaml"
expect_rc 2 "$KX" validate "$TMP/p2.yaml"; expect_err "thigh.hip_deg: expected a number in \[-30, 120\], got 121"
printf 'session: x\npatient: {spasticity: {gain_Nm_s_rad: 10, delay: 0.1}}\nphases:\n  - {cycles: 1, cycle_s: 2}\n' > "$TMP/p3.yaml"
expect_rc 2 "$KX" validate "$TMP/p3.yaml"; expect_err "(expected one of: gain_Nm_s_rad, threshold_deg_s, delay_s)"
expect_rc 2 "$KX" keys --bogus
# the model file's key table (io/kx_model_file.c): README.md carries its Markdown
expect_rc 0 "$KX" keys --model --markdown
cp "$TMP/out" "$TMP/mkeys.md"
sed -n '/^<!-- model-keys:begin -->$/,/^<!-- model-keys:end -->$/p' README.md | sed '1d;$d' > "$TMP/mreadme.md"
[ -s "$TMP/mreadme.md" ] && ok || bad "README.md has no model-keys block"
if diff -u "$TMP/mreadme.md" "$TMP/mkeys.md" > "$TMP/diff"; then ok
else bad "README.md's model-file key table differs from 'kneexo keys --model --markdown' (rerun it): $(head -c 600 "$TMP/diff")"; fi
for k in O_mm L2_mm beta_deg ref_height_m gravity_m_s2 knee_deg force_max_N dt_s solver \
         layout height_m mesh density_kg_m3 mass_override_kg torque_constant_mNm_A \
         winding_max_C thigh_split_y_mm; do
  grep -q "^| \`$k\` |" "$TMP/mkeys.md" && ok || bad "model key $k missing from the table"
done
grep -q '^| `lead_mm` | mm | number | — | (0, 100) |' "$TMP/mkeys.md" && ok \
  || bad "drive.lead_mm's bounds are not in the model key table's Markdown"
expect_rc 0 "$KX" keys --model
expect_out "^geometry.AB_mm	mm	"
done_tests
