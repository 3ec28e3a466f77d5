#!/bin/sh
# Long paths (issue 10, item 3): every path is built with a checked length.
# A run under a 1,200-byte --out lands in that folder (never a sibling named
# after a cut path), and summary, render, snapshot and plot read it back and
# name it in full; a --out whose run directory cannot fit in 4,095 bytes
# (PATH_MAX) is refused with exit 2 naming it, and nothing is written.
. "$(dirname "$0")/lib.sh"
EX=sessions/examples
seg=$(printf '%0200d' 0 | tr 0 d)
LONG="$TMP/$seg/$seg/$seg/$seg/$seg/$seg"        # > 1,200 bytes
mkdir -p "$LONG"
len=$(printf '%s' "$LONG" | wc -c)
[ "$len" -gt 1200 ] && ok || bad "the long path is only $len bytes"
expect_rc 0 "$KX" run "$EX/short_demo.yaml" --out "$LONG/runs"
n=$(runs_in "$LONG/runs" 2>/dev/null | wc -l)
[ "$n" = 1 ] && ok || bad "the run is not inside the long --out ($n entries)"
[ "$(ls "$TMP/$seg/$seg/$seg/$seg/$seg" | wc -l)" = 1 ] && ok || bad "a sibling folder next to the long --out"
RUN="$LONG/runs/$(runs_in "$LONG/runs")"
grep -qF "run directory: $RUN" "$TMP/out" && ok || bad "stdout does not name the run directory in full"
grep -qF "\"run_dir\":	\"$RUN\"" "$RUN/run.json" && ok || bad "run.json's run_dir is not the full path"
expect_rc 0 "$KX" summary "$RUN"; expect_out ": complete; "; expect_out TOTAL
expect_rc 0 "$KX" render "$RUN" --to 0.2 --size 160x120 --quiet
expect_out "$RUN/video.mp4"; [ -s "$RUN/video.mp4" ] && ok || bad "no video in the long run directory"
expect_rc 0 "$KX" snapshot "$RUN" --t 1 --size 160x120
[ -s "$RUN/snapshot_1.png" ] && ok || bad "no snapshot in the long run directory"
expect_rc 0 "$KX" plot "$RUN" --format svg --quiet
[ -s "$RUN/plots/knee.svg" ] && ok || bad "no plots in the long run directory"
grep -qF "$RUN/plots/knee.svg" "$TMP/out" && ok || bad "plot does not print the full path"
# a script under a long path: its path and its gait CSV resolved in full
cp "$EX/short_demo.yaml" "$LONG/s.yaml"
expect_rc 0 "$KX" validate "$LONG/s.yaml"; expect_out "$LONG/s.yaml: valid"
# a refusal under a long path names the whole path
expect_rc 2 "$KX" summary "$LONG/nosuch"; expect_err "$LONG/nosuch/run.json"

# ---- too long for PATH_MAX: exit 2, the path named, nothing written ----
L2="$TMP/$seg"; i=0
while [ "$(printf '%s' "$L2" | wc -c)" -lt 4060 ]; do L2="$L2/$seg"; i=$((i + 1)); done
expect_rc 2 "$KX" run "$EX/short_demo.yaml" --out "$L2" --quiet
expect_err "path too long"; expect_err "dddddddddd"
[ -e "$TMP/$seg/$seg/$seg/$seg/$seg/$seg/$seg" ] && bad "a refused --out made folders" || ok
expect_rc 2 "$KX" summary "$L2/$seg"; expect_err "path too long"
expect_rc 2 "$KX" render "$L2/$seg" --quiet; expect_err "path too long"
expect_rc 2 "$KX" plot "$RUN" --out "$L2"; expect_err "path too long"
expect_rc 2 "$KX" render "$RUN" --to 0.2 --size 160x120 --out "$L2/$seg.mp4" --quiet
expect_err "path too long"
done_tests
