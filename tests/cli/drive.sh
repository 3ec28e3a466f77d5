#!/bin/sh
# The drive (issue 13) end to end: a free swing on the back-drivable ball
# screw (its rotor, 256 kg at the slide, and its friction in Bullet) stays
# within 0.05 deg of the forward reference and swings differently from the
# ideal drive; a self-locking screw holds in `free`; a real session's energy
# balance closes within 0.1 % of sum |P_el| dt; the drive's columns and
# summary appear only with a non-ideal drive; over-current (I^2 t) and
# winding over-temperature stop the run (exit 3, cause logged); an unknown
# drive is refused with its location (exit 2).
. "$(dirname "$0")/lib.sh"
EX=sessions/examples
col() { awk -F, -v n="$1" 'NR==1{for(i=1;i<=NF;i++) if($i==n) print i}' "$2"; }
jnum() { sed -n "s/.*\"$1\":[[:space:]]*\([-0-9.e+]*\).*/\1/p" "$2" | head -1; }

# free swing, ball screw
expect_rc 0 "$KX" run "$EX/free_swing.yaml" --set device.drive=ec22_ball --out "$TMP/fb" --quiet
S="$TMP/fb/latest/samples.csv"
K=$(col knee_deg "$S"); C=$(col knee_cmd_deg "$S")
awk -F, -v k="$K" -v c="$C" 'NR>1{d=$k-$c; if(d<0)d=-d; if(d>m)m=d} END{exit !(NR>2000 && m<0.05)}' "$S" \
  && ok || bad "free swing on ec22_ball: Bullet's knee not within 0.05 deg of the forward reference"
expect_rc 0 "$KX" run "$EX/free_swing.yaml" --out "$TMP/fi" --quiet
SI="$TMP/fi/latest/samples.csv"
mb=$(awk -F, -v k="$K" 'NR==2{m=$k} NR>1&&$k<m{m=$k} END{print m}' "$S")
mi=$(awk -F, -v k="$K" 'NR==2{m=$k} NR>1&&$k<m{m=$k} END{print m}' "$SI")
awk -v a="$mb" -v b="$mi" 'BEGIN{d=a-b; if(d<0)d=-d; exit !(d>0.1)}' && ok \
  || bad "the rotor does not change the swing (min knee $mb vs ideal $mi deg)"
[ -z "$(col motor_current_A "$SI")" ] && ok || bad "drive columns with the ideal drive"
grep -q '"drive"' "$TMP/fi/latest/run.json" && bad "a drive summary with the ideal drive" || ok
# self-locking: free holds
expect_rc 0 "$KX" run "$EX/free_swing.yaml" --set device.drive=ec22_acme --out "$TMP/fa" --quiet
SA="$TMP/fa/latest/samples.csv"
awk -F, -v k="$K" 'NR>1{d=$k-60; if(d<0)d=-d; if(d>m)m=d} END{exit !(NR>2000 && m<0.1)}' "$SA" \
  && ok || bad "the self-locking screw does not hold in free"

# energy balance on a real session (limb load, 20 s of walking)
printf 'session: balance\npatient: {height_m: 1.70, mass_kg: 72, limb_load: true}\ndevice: {drive: ec22_ball}\nphases:\n  - {name: walk, duration_s: 20, speed_kmh: 1.5, knee_deg: [0, 55], ramp_s: 2}\n' > "$TMP/bal.yaml"
expect_rc 0 "$KX" run "$TMP/bal.yaml" --out "$TMP/bal" --quiet
J="$TMP/bal/latest/run.json"
eabs=$(jnum abs_electrical_energy_J "$J"); res=$(jnum balance_residual_J "$J"); cu=$(jnum copper_loss_J "$J")
awk -v e="$eabs" -v r="$res" -v c="$cu" 'BEGIN{if(r<0)r=-r; exit !(e>10 && c>1 && r<0.001*e)}' && ok \
  || bad "energy balance: residual $res J against sum|P_el|dt $eabs J (copper $cu J)"
SB="$TMP/bal/latest/samples.csv"
for c in motor_current_A motor_voltage_V electrical_power_W winding_temp_C housing_temp_C friction_force_N motor_thrust_N; do
  [ -n "$(col $c "$SB")" ] && ok || bad "samples.csv lacks $c"
done
# the net force on the linkage is the ideal drive's (position mode): the same command
printf 'session: balance\npatient: {height_m: 1.70, mass_kg: 72, limb_load: true}\nphases:\n  - {name: walk, duration_s: 20, speed_kmh: 1.5, knee_deg: [0, 55], ramp_s: 2}\n' > "$TMP/bali.yaml"
expect_rc 0 "$KX" run "$TMP/bali.yaml" --out "$TMP/bali" --quiet
F=$(col actuator_force_N "$SB"); T=$(col motor_thrust_N "$SB")
paste -d, "$SB" "$TMP/bali/latest/samples.csv" | awk -F, -v f="$F" -v t="$T" -v n="$(head -1 "$SB" | awk -F, '{print NF}')" \
  'NR>1{d=$f-$(n+f); if(d<0)d=-d; if(d>m)m=d; e=$t-$f; if(e<0)e=-e; if(e>x)x=e} END{exit !(m<1 && x>50)}' \
  && ok || bad "net force differs from the ideal drive's, or the thrust does not include rotor and friction"

# over-current: I^2 t
expect_rc 3 "$KX" run tests/sessions/drive_overcurrent.yaml --out "$TMP/oc" --quiet
grep -q ',safety_stop,"extension","over-current: drive ec22_small, I^2 t' "$TMP/oc/latest/events.csv" \
  && ok || bad "no over-current stop: $(cat "$TMP/oc/latest/events.csv")"
# a force mode at the drive's limit: capped for the thrust's own sign; the
# current stays within the peak, also in the brake after the stop (its thrust
# reverses: the position servo's limit is the smaller direction's)
expect_rc 3 "$KX" run tests/sessions/drive_impedance_cap.yaml --out "$TMP/cap" --quiet
grep -q ',safety_stop,"fast","force limit: drive ec22_small thrust reached its current limit' \
  "$TMP/cap/latest/events.csv" && ok || bad "no current-limit stop: $(cat "$TMP/cap/latest/events.csv")"
imax=$(awk -F, 'NR==1{for(i=1;i<=NF;i++) if($i=="motor_current_A") c=i; next}
  {v=$c<0?-$c:$c; if(v>m) m=v} END{printf "%.6f", m}' "$TMP/cap/latest/samples.csv")
awk -v m="$imax" 'BEGIN{exit !(m > 14.0 && m <= 15.000001)}' && ok \
  || bad "peak |motor_current_A| $imax A: want at the 15 A peak, never past it"
# winding over-temperature: the compressed 45-minute session
expect_rc 3 "$KX" run "$EX/long_session_drive_fast.yaml" --out "$TMP/ot" --quiet
grep -q ',safety_stop,"training","winding over-temperature: drive ec22_small_fast' "$TMP/ot/latest/events.csv" \
  && ok || bad "no over-temperature stop: $(cat "$TMP/ot/latest/events.csv")"
expect_rc 0 "$KX" run "$EX/long_session_drive_fast.yaml" --set device.drive=ec22_ball --out "$TMP/otb" --quiet

# an unknown drive
printf 'session: x\ndevice: {drive: ec99}\nphases:\n  - {duration_s: 5, cycle_s: 2}\n' > "$TMP/unk.yaml"
expect_rc 2 "$KX" validate "$TMP/unk.yaml"
expect_err "unk.yaml:2:17: device.drive: unknown drive 'ec99' (the model file's: ideal, ec22_ball, ec22_small, ec22_small_fast, ec22_acme)"
done_tests
