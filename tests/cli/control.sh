#!/bin/sh
# Control free (issue 13) end to end: the free-swing example runs (exit 0)
# with no actuator force and Bullet's knee within 0.05 deg of the forward
# reference (the knee_cmd columns in control free), swinging to about
# -2.5 deg and settling near 9 deg; released with a fast extension it trips
# the knee range (exit 3) and the drive holds its position; bad control keys
# are refused with their location (exit 2).
. "$(dirname "$0")/lib.sh"
EX=sessions/examples
OUT="$TMP/runs"

col() { awk -F, -v n="$1" 'NR==1{for(i=1;i<=NF;i++) if($i==n) print i}' "$2"; }

expect_rc 0 "$KX" validate "$EX/free_swing.yaml"
expect_rc 0 "$KX" run "$EX/free_swing.yaml" --out "$OUT" --quiet
S="$OUT/latest/samples.csv"
K=$(col knee_deg "$S"); C=$(col knee_cmd_deg "$S"); F=$(col actuator_force_N "$S")
awk -F, -v k="$K" -v c="$C" 'NR>1{d=$k-$c; if(d<0)d=-d; if(d>m)m=d} END{exit !(NR>2000 && m<0.05)}' "$S" \
  && ok || bad "Bullet's knee not within 0.05 deg of the forward reference"
awk -F, -v f="$F" 'NR>1 && $f+0!=0{x=1} END{exit x}' "$S" && ok || bad "an actuator force in control free"
awk -F, -v k="$K" 'NR==2{mn=$k} NR>1{if($k<mn)mn=$k; e=$k} END{exit !(mn<-2 && mn>-3 && e>8.5 && e<9.7)}' "$S" \
  && ok || bad "the swing does not reach about -2.5 deg and settle near 9 deg"
grep -q '"max_knee_tracking_error_deg":' "$OUT/latest/run.json" && ok || bad "run.json lacks the tracking"

# released towards extension: the knee range trips, the drive brakes to a hold
sed 's/knee_vel_deg_s: 0/knee_vel_deg_s: -250/' "$EX/free_swing.yaml" > "$TMP/fast.yaml"
expect_rc 3 "$KX" run "$TMP/fast.yaml" --out "$TMP/runs2" --quiet
S2="$TMP/runs2/latest/samples.csv"
grep -q ',safety_stop,"released","knee range' "$TMP/runs2/latest/events.csv" && ok || bad "no knee-range stop"
P=$(col s1_mm "$S2"); ST=$(col state "$S2")
awk -F, -v p="$P" -v s="$ST" 'NR>1 && $s==2{if(!h){h=$p}; d=$p-h; if(d<0)d=-d; if(d>m)m=d; n++} END{exit !(n>10 && m<0.01)}' "$S2" \
  && ok || bad "the stroke is not held after the stop"

# a free phase needs only its length (the free swing has no speed); a second
# free phase keeps the previous phase's speed; position still needs one
grep -q 'cycle_s\|speed_kmh' "$EX/free_swing.yaml" && bad "free_swing.yaml names a speed" || ok
printf 'session: x\npatient: {height_m: 1.70, mass_kg: 72, limb_load: true, passive: {model: riener1999, damping_Nm_s_rad: 2}}\ninitial: {knee_deg: 60, knee_vel_deg_s: 0}\ncontrol: free\nphases:\n  - {duration_s: 1}\n  - {duration_s: 1, speed_kmh: 2}\n  - {duration_s: 1}\n' > "$TMP/fl.yaml"
expect_rc 0 "$KX" validate "$TMP/fl.yaml"
expect_rc 0 "$KX" run "$TMP/fl.yaml" --out "$TMP/flr" --quiet
python3 - "$TMP/flr/latest/run.json" <<'PY' && ok || bad "free phases without a speed: not 2 s, then the previous phase's"
import json, sys
p = json.load(open(sys.argv[1]))["script"]["phases"]
sys.exit(not (p[0]["cycle_s"] == 2 and p[0]["speed_kmh"] is None and p[2]["speed_kmh"] == 2
              and p[2]["cycle_s"] == p[1]["cycle_s"]))
PY
printf 'session: x\ncontrol: free\nphases:\n  - {cycles: 3}\n' > "$TMP/fc.yaml"
expect_rc 2 "$KX" validate "$TMP/fc.yaml"; expect_err "fc.yaml:4:14: phases.0.\.cycles: a length in cycles needs a speed"
printf 'session: x\ncontrol: free\nphases:\n  - {duration_s: 2}\n  - {duration_s: 2, control: position}\n' > "$TMP/fp.yaml"
expect_rc 2 "$KX" validate "$TMP/fp.yaml"; expect_err "fp.yaml:5:5: phases.1.: missing the speed"
printf 'session: x\nphases:\n  - {duration_s: 2}\n' > "$TMP/ps.yaml"
expect_rc 2 "$KX" validate "$TMP/ps.yaml"; expect_err "ps.yaml:3:5: phases.0.: missing the speed"

printf 'session: x\ncontrol: impedant\nphases:\n  - {duration_s: 5, cycle_s: 2}\n' > "$TMP/imp.yaml"
expect_rc 2 "$KX" validate "$TMP/imp.yaml"; expect_err "imp.yaml:2:10: control: 'impedant': expected position, free, transparent, impedance"
printf 'session: x\ninitial: {knee_deg: 30}\nphases:\n  - {duration_s: 5, cycle_s: 2}\n' > "$TMP/ini.yaml"
expect_rc 2 "$KX" validate "$TMP/ini.yaml"; expect_err "ini.yaml:2:10: initial: needs a first phase that is not position-controlled"
printf 'session: x\ncontrol: {impedance: {guidance: 1.5}}\nphases:\n  - {duration_s: 5, cycle_s: 2}\n' > "$TMP/g.yaml"
expect_rc 2 "$KX" validate "$TMP/g.yaml"; expect_err "g.yaml:2:33: control.impedance.guidance: expected"
printf 'session: x\ncontrol: {impedance: {stiffness_Nm_rad: 1e6}}\nphases:\n  - {duration_s: 5, cycle_s: 2}\n' > "$TMP/k.yaml"
expect_rc 2 "$KX" validate "$TMP/k.yaml"; expect_err "k.yaml:2:41: control.impedance.stiffness_Nm_rad: expected"
printf 'session: x\ncontrol: {impedance: {stifness_Nm_rad: 100}}\nphases:\n  - {duration_s: 5, cycle_s: 2}\n' > "$TMP/u.yaml"
expect_rc 2 "$KX" validate "$TMP/u.yaml"; expect_err "u.yaml:2:23: control.impedance: unknown key 'stifness_Nm_rad'"
printf 'session: x\nphases:\n  - {duration_s: 5, cycle_s: 2}\n  - {duration_s: 5, cycle_s: 2, control: floppy}\n' > "$TMP/p.yaml"
expect_rc 2 "$KX" validate "$TMP/p.yaml"; expect_err "p.yaml:4:42: phases"; expect_err "control: 'floppy': expected position, free"
printf 'session: x\ncontrol: free\ninitial: {knee_deg: 120}\nphases:\n  - {duration_s: 5, cycle_s: 2}\n' > "$TMP/far.yaml"
expect_rc 2 "$KX" validate "$TMP/far.yaml"; expect_err "far.yaml:3:21: initial.knee_deg: 120 deg is outside the device's knee range"

# impedance (issue 13): the guidance-fade example runs and stays on the forward
# reference; its force falls with the guidance; live `guidance` is applied
# (ramped, logged) in impedance and refused in position control
expect_rc 0 "$KX" run "$EX/guidance_fade.yaml" --out "$OUT/gf" --quiet
J="$OUT/gf/latest/run.json"
python3 - "$J" <<'PY' && ok || bad "guidance_fade: not on the forward reference or the force does not fall"
import json, sys
d = json.load(open(sys.argv[1]))["summary"]
f = d["total"]["bullet_vs_forward_reference"] if "total" in d else d["bullet_vs_forward_reference"]
ph = [p["rms_force_N"] for p in d["phases"]]
sys.exit(not (f["max_knee_diff_deg"] < 0.05 and ph[0] > ph[1] > ph[2] > ph[3]))
PY
printf 'at 20 guidance 0\n' > "$TMP/g.txt"
expect_rc 0 "$KX" live "$EX/guidance_fade.yaml" --headless --control "$TMP/g.txt" --out "$OUT/gl" --quiet
grep -q '^20.0000,control,"guidance 0.7","at 20 guidance 0 | guidance 0, ramped over 1 s"' "$OUT/gl/latest/events.csv" \
  && ok || bad "live guidance not logged"
python3 - "$J" "$OUT/gl/latest/run.json" <<'PY' && ok || bad "live guidance 0 did not lower the second phase's force"
import json, sys
a, b = (json.load(open(f))["summary"]["phases"][1]["rms_force_N"] for f in sys.argv[1:3])
sys.exit(not (b < 0.85 * a))
PY
# a control FILE is checked in full before the session: a guidance line in
# position control is refused with FILE:LINE, exit 2, no run directory;
# from a stream it is refused as it comes (logged, exit 0)
printf 'at 0.5 speed 1.1\nat 1 guidance 0.5\n' > "$TMP/gp.txt"
expect_rc 2 "$KX" live "$EX/paper.yaml" --headless --control "$TMP/gp.txt" --out "$OUT/gp" --quiet
expect_err "gp.txt:2: at 1 guidance 0.5: refused: guidance: the phase '1' is in position control"
[ -e "$OUT/gp" ] && bad "a run directory for a refused control file" || ok
printf 'at 1 guidance 0.5\n' | "$KX" live "$EX/paper.yaml" --headless --control - --out "$OUT/gs" --quiet \
  >"$TMP/out" 2>"$TMP/err" && ok || bad "a refused guidance from a stream ended the run"
expect_err "refused: guidance: the phase '1' is in position control"
grep -q ',control,"paper cycle","at 1 guidance 0.5 | refused: guidance' "$OUT/gs/latest/events.csv" && ok || bad "the stream's refused guidance is not logged"
printf 'guidance 2\n' > "$TMP/gb.txt"
expect_rc 2 "$KX" live "$EX/paper.yaml" --headless --control "$TMP/gb.txt" --out "$OUT/gb" --quiet
expect_err "gb.txt:1: guidance: expected a guidance in"
# a self-locking screw cannot be back-driven: impedance and transparent are refused
printf 'session: x\ndevice: {drive: ec22_acme}\ncontrol: transparent\nphases:\n  - {duration_s: 2, cycle_s: 2}\n' > "$TMP/acme.yaml"
expect_rc 2 "$KX" run "$TMP/acme.yaml" --out "$OUT/acme" --quiet
expect_err "acme.yaml:5:5: control transparent needs a back-drivable drive"
done_tests
