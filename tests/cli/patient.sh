#!/bin/sh
# The patient in the loop (issue 12) end to end: validate's effort forecast
# warns (FILE:LINE:COL of the phase, exit 0) for the safety demo and the
# spastic patient and not for the others; run repeats the warning before it
# starts and the spastic catch stops the run (exit 3); the new samples.csv
# columns and run.json summary keys.
. "$(dirname "$0")/lib.sh"
EX=sessions/examples
OUT="$TMP/runs"

expect_rc 0 "$KX" validate "$EX/safety_demo.yaml"
expect_err "safety_demo.yaml:20:5: warning: phase 'slow high range' is predicted to need"
expect_err "1200 N force limit"
expect_out "forecast (reference"
expect_rc 0 "$KX" validate "$EX/spastic_patient.yaml"
expect_err "spastic_patient.yaml:28:5: warning: phase 'faster'"
grep -q "phase 'slow'" "$TMP/err" && bad "the slow phase should not warn" || ok
for f in paper seated_extension gait_participating; do
  expect_rc 0 "$KX" validate "$EX/$f.yaml"
  [ -s "$TMP/err" ] && bad "$f: unexpected warning: $(head -c 200 "$TMP/err")" || ok
done

expect_rc 3 "$KX" run "$EX/spastic_patient.yaml" --out "$OUT" --quiet
expect_err "spastic_patient.yaml:28:5: warning: phase 'faster'"
RUN="$OUT/$(runs_in "$OUT")"
grep -q ',safety_stop,"faster","force limit' "$RUN/events.csv" && ok || bad "no force stop in the faster phase"
head -1 "$RUN/samples.csv" > "$TMP/hdr"
for c in hip_deg hip_vel_deg_s hip_acc_deg_s2 patient_torque_Nm passive_torque_Nm \
         spastic_torque_Nm voluntary_torque_Nm; do
  grep -q "\(^\|,\)$c\(,\|$\)" "$TMP/hdr" && ok || bad "samples.csv lacks $c"
done
awk -F, 'NR==1{n=NF} NF!=n{bad=1} END{exit bad}' "$RUN/samples.csv" && ok || bad "ragged samples.csv"
# the reflex is in the log: some |spastic torque| above 5 N m
awk -F, 'NR==1{for(i=1;i<=NF;i++) if($i=="spastic_torque_Nm") c=i} NR>1 && ($c>5||$c<-5){f=1} END{exit !f}' \
  "$RUN/samples.csv" && ok || bad "no spastic torque in samples.csv"
for k in peak_patient_torque_Nm patient_work_positive_J patient_work_negative_J \
         peak_reference_force gravity_inertia_N passive_N spastic_N voluntary_N; do
  grep -q "\"$k\"" "$RUN/run.json" && ok || bad "run.json lacks $k"
done

# a thigh curve needs a gait with a hip column
printf 'session: x\ngait: schwartz2008_free\nthigh: {motion: curve}\nphases:\n  - {duration_s: 5, cycle_s: 2}\n' > "$TMP/nohip.yaml"
expect_rc 2 "$KX" validate "$TMP/nohip.yaml"; expect_err "nohip.yaml:3:17: thigh motion curve: the gait 'schwartz2008_free' has no hip column"
done_tests
