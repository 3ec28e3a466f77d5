#!/bin/sh
# The README's drive sizing table (issue 13, README *Drives*), not a test:
# every example session run on each real drive (`kneexo run ... --set
# device.drive=NAME`), one markdown row per run from its run.json
# (summary.total's force peak / RMS, summary.drive's figures; the result is
# run.json's status, and for a stop the safety_stop event's cause and time).
# long_session_drive_fast is left out (it is long_session_drive shortened,
# on the fast-heating drive: the point of it is its own drive).
#   usage: sh bench/drive_table.sh [build/kneexo] [DRIVE ...]
#   (default drives: ec22_ball ec22_small; run from the repository root)
set -eu
KX=$(realpath "${1:-build/kneexo}")
[ $# -gt 0 ] && shift
DRIVES=${*:-ec22_ball ec22_small}
W=$(mktemp -d "${TMPDIR:-/tmp}/kxdrive.XXXXXX")
trap 'rm -rf "$W"' EXIT
echo "| session | drive | force peak / RMS, N | slide speed peak, mm/s | thrust peak, N | current peak / RMS, A | voltage peak, V | winding peak, °C | I²t peak (1 = trip) | balance residual, % | result |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for f in sessions/examples/*.yaml; do
  s=$(basename "$f" .yaml)
  [ "$s" = long_session_drive_fast ] && continue
  for d in $DRIVES; do
    rc=0
    R=$("$KX" run "$f" --quiet --out "$W/$s-$d" --set device.drive="$d" 2>"$W/err") || rc=$?
    if [ $rc -ne 0 ] && [ $rc -ne 3 ]; then
      echo "drive_table: $s on $d: exit $rc" >&2; cat "$W/err" >&2; exit 1
    fi
    python3 - "$R/run.json" "$s" "$d" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
t, d = j["summary"]["total"], j["summary"]["drive"]
if j.get("safety_stop"):
    st = j["safety_stop"]
    res = "stopped (%s at %.3f s)" % (st["cause"].split(":")[0], st["t_s"])
else:
    res = "complete" if j["status"] == "complete" else j["status"]
print("| `%s` | `%s` | %.0f / %.0f | %.1f | %.0f | %.2f / %.2f | %.1f | %.1f | %.2f | %.1e | %s |" % (
    sys.argv[2], sys.argv[3], t["peak_force_N"], t["rms_force_N"], d["peak_slide_speed_mm_s"],
    d["peak_thrust_N"], d["peak_current_A"], d["rms_current_A"], d["peak_voltage_V"],
    d["peak_winding_temp_C"], d["peak_i2t_fraction"], d["balance_residual_pct"], res))
PY
  done
done
