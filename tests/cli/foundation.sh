#!/bin/sh
# kneexo model / kinematics / inverse: output shape, values, refusals.
. "$(dirname "$0")/lib.sh"

expect_rc 0 "$KX" model --json
for k in points_mm lengths_mm angles_deg device_limits patient elements \
         '"id"' '"mass_kg"' com_mm inertia_com_kg_m2 '"O"' '"H"'; do expect_out "$k"; done
expect_out '"alpha":	129.09'
expect_rc 0 "$KX" model --json --limb-load --height-m 1.85 --mass-kg 90
expect_out '"limb_load":	true'
expect_out '"femur_shift_mm":	36.75'

expect_rc 0 "$KX" kinematics --knee-deg 30 --json
expect_out '"s1_mm":	55.53'
for k in phi1_deg phi3_deg phi4_deg phi5_deg phi6_deg phi7_deg points_mm transmission_deg '"I"' '"G"'; do expect_out "$k"; done
expect_rc 0 "$KX" kinematics --knee-deg 65
expect_out 'S1 48.53'

expect_rc 0 "$KX" inverse
head -1 "$TMP/out" > "$TMP/hdr"
for c in t_s knee_deg knee_vel_deg_s knee_acc_deg_s2 s1_mm s1_vel_mm_s s1_acc_mm_s2 \
         actuator_force_N b_fx_N b_fy_N i_x_mm i_y_mm o_fx_N a_fy_N h_fy_N; do
  grep -q "\(^\|,\)$c\(,\|$\)" "$TMP/hdr" && ok || bad "inverse header lacks $c"
done
rows=$(($(wc -l < "$TMP/out") - 1))
[ "$rows" = 281 ] && ok || bad "inverse gave $rows rows, want 281"
tail -1 "$TMP/out" | grep -q '^2.800000,' && ok || bad "inverse does not end at 2.8 s"
expect_rc 0 "$KX" inverse --cycle-s 2.0 --knee-range-deg 0 60 --samples 11 --limb-load
rows=$(($(wc -l < "$TMP/out") - 1))
[ "$rows" = 11 ] && ok || bad "inverse --samples 11 gave $rows rows"
# the scaled range is reached and never left
awk -F, 'NR>1 { if ($2 < mn || NR==2) mn=$2; if ($2 > mx || NR==2) mx=$2 }
         END { exit !(mn >= -1e-6 && mx <= 60.000001) }' "$TMP/out" && ok || bad "scaled range left [0, 60]"

# refusals: one line, exit 2
expect_rc 2 "$KX" kinematics --knee-deg abc;        expect_err "knee-deg"
expect_rc 2 "$KX" kinematics --knee-deg 150;        expect_err "cannot\|transmission\|stroke"
expect_rc 2 "$KX" kinematics;                       expect_err "required"
expect_rc 2 "$KX" kinematics --knee-deg nan
expect_rc 2 "$KX" model --height-m 3;               expect_err "height-m"
expect_rc 2 "$KX" model --mass-kg 10;               expect_err "mass-kg"
expect_rc 2 "$KX" model --bogus;                    expect_err "unknown option"
expect_rc 2 "$KX" inverse --samples 1;              expect_err "samples"
expect_rc 2 "$KX" inverse --cycle-s inf;            expect_err "cycle-s"
# the stride-time bounds of a script (cycle_s: [0.8, 20] s), refused with
# simulate's words; inside them, a gait faster than the device's knee
# velocity limit is said
expect_rc 2 "$KX" inverse --cycle-s 0.5;            expect_err "cycle-s: expected a stride time in \[0.8, 20\] s, got 0.5"
expect_rc 2 "$KX" simulate --cycle-s 0.5;           expect_err "cycle-s: expected a stride time in \[0.8, 20\] s, got 0.5"
expect_rc 2 "$KX" inverse --cycle-s 30;             expect_err "got 30"
expect_rc 0 "$KX" inverse --cycle-s 0.8 --samples 11; expect_err "warning: the knee velocity reaches .* above the device's limit"
expect_rc 0 "$KX" inverse --cycle-s 2.8 --samples 11
[ -s "$TMP/err" ] && bad "inverse at 2.8 s warned: $(head -c 200 "$TMP/err")" || ok
expect_rc 2 "$KX" inverse --knee-range-deg 10 5;    expect_err "LO < HI"
expect_rc 2 "$KX" inverse --knee-range-deg -20 60;  expect_err "outside the device"
expect_rc 2 "$KX" inverse --gait nosuch;            expect_err "cgm23"
expect_rc 2 "$KX" nosuchcommand
expect_rc 2 "$KX"
# a broken asset directory is reported, not crashed on
mkdir -p "$TMP/assets"
KNEEXO_ASSETS="$TMP/assets" expect_rc 2 "$KX" model; expect_err "kneexo-model.yaml"
# output to a full device: I/O failure
if [ -w /dev/full ]; then
  "$KX" inverse --samples 100000 >/dev/full 2>"$TMP/err"; rc=$?
  [ "$rc" = 4 ] && ok || bad "inverse to /dev/full exited $rc, want 4"
  expect_err "writing the output failed"
fi

# simulate: the samples' columns plus every joint from Bullet and the reference
expect_rc 0 "$KX" simulate --cycles 1
head -1 "$TMP/out" > "$TMP/shdr"
for c in t_s knee_cmd_deg knee_deg s1_cmd_mm s1_mm actuator_force_N actuator_power_W b_fx_N b_fy_N \
         i_x_mm i_y_mm loop_err_mm ref_actuator_force_N ref_b_fx_N ref_i_y_mm joint_o_fx_N joint_h_fy_N \
         joint_b_fx_N ref_joint_o_fx_N ref_joint_h_fy_N; do
  grep -q "\(^\|,\)$c\(,\|$\)" "$TMP/shdr" && ok || bad "simulate header lacks $c"
done
# every column name once (b_fx_N was there twice, from the samples and the joints)
dups=$(tr ',' '\n' < "$TMP/shdr" | sort | uniq -d | tr '\n' ' ')
[ -z "$dups" ] && ok || bad "simulate header repeats: $dups"
# a safety stop reports its real time (was always 0.000 s): a force limit the
# swing trips, from the model file copy with a 25 N force limit (the paper case peaks at 40 N)
A="$TMP/assets_force"; cp -r assets "$A"
sed 's/^\(  *force_max_N: *\)[0-9.]*/\125/' assets/kneexo-model.yaml > "$A/kneexo-model.yaml"
if grep -q "force_max_N: *25" "$A/kneexo-model.yaml"; then ok; else bad "could not lower the force limit"; fi
KNEEXO_ASSETS="$A" "$KX" simulate --cycles 1 >"$TMP/out" 2>"$TMP/err"; rc=$?
[ "$rc" = 3 ] && ok || bad "simulate with a 25 N limit exited $rc, want 3: $(head -c 300 "$TMP/err")"
t=$(sed -n 's/.*safety stop at \([0-9.]*\) s.*/\1/p' "$TMP/err")
case "$t" in ""|0.000) bad "simulate's safety stop time is '$t': $(head -c 300 "$TMP/err")";; *) ok;; esac
last=$(tail -1 "$TMP/out" | cut -d, -f1)
awk -v a="$t" -v b="$last" 'BEGIN { exit !(a > 0 && a <= b) }' && ok || bad "stop at $t s is not inside the log (last row $last s)"
expect_err "Bullet vs reference"
expect_rc 2 "$KX" simulate --dt 0.003;   expect_err "log rate"
expect_rc 2 "$KX" simulate --cycles 0;   expect_err "cycles"
done_tests
