#!/bin/sh
# kneexo live in its X11 window, under Xvfb: injected keys (faster, wider,
# pause, a refused change, stop, the close button) at simulated times
# ($KX_LIVE_SCRIPT_KEYS) and screenshots of the window as the X server holds
# it ($KX_LIVE_SCREENSHOT): exit 3 (q and the close button are a stop), the screenshot's size, the HUD, the strip
# chart and the key list in it, the refusal on screen, a complete run
# directory with the keys' control events, and a replay of the window's run.
# Without a display: exit 2 and no run directory.
. "$(dirname "$0")/lib.sh"
EX=sessions/examples
OUT="$TMP/runs"
mkdir -p "$OUT"

# No display: refused before anything is made.
env -u DISPLAY "$KX" live "$EX/short_demo.yaml" --out "$OUT/nodisplay" >"$TMP/out" 2>"$TMP/err"
[ $? = 2 ] && ok || bad "no display: exit is not 2"
expect_err "cannot open the X display"
expect_err "use --headless"
[ ! -e "$OUT/nodisplay" ] && ok || bad "no display: a run directory was made"
expect_rc 2 "$KX" live --size 1281x720 --headless --control /dev/null

if ! command -v Xvfb >/dev/null 2>&1; then
  echo "note: Xvfb not installed (package xvfb); window tests skipped"
  done_tests
  exit $?
fi
# One X server of our own for the whole test.  -displayfd: the server picks
# a free display number itself and writes it once it accepts connections,
# so two tests (or two suites) never race for a number the way `xvfb-run -a`
# does (it checks /tmp/.X*-lock, then starts the server: seen failing under
# concurrent suites), and nothing is guessed about when it is ready.
# Local connections need no cookie (the server has no -auth file).
mkfifo "$TMP/xfd"
Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 3>"$TMP/xfd" >"$TMP/xvfb.log" 2>&1 &
XPID=$!
trap 'kill "$XPID" 2>/dev/null; wait "$XPID" 2>/dev/null; rm -rf "$TMP"' EXIT
# the fifo's read returns at the server's write, or at its exit (EOF) if it
# could not start
XDISP=$(head -n 1 "$TMP/xfd")
case $XDISP in
  [0-9]*) ;;
  *) bad "Xvfb did not start: $(tail -c 400 "$TMP/xvfb.log")"; done_tests; exit 1;;
esac
XR() { DISPLAY=":$XDISP" "$@"; }
rundir() { echo "$1/$(ls "$1" | tail -1)"; }

# Pixels of colour R G B (each channel within TOL, default 0) in the
# rectangle [X0,X1) x [Y0,Y1) of a plain PPM (P3, one pixel a line, as the
# window writes it).
count() {  # FILE R G B X0 Y0 X1 Y1 [TOL]
  awk -v R="$2" -v G="$3" -v B="$4" -v X0="$5" -v Y0="$6" -v X1="$7" -v Y1="$8" -v T="${9:-0}" '
    function near(a, b) { return a - b <= T && b - a <= T }
    NR == 1 { if ($1 != "P3") exit 1; next }
    NR == 2 { W = $1; next }
    NR == 3 { next }
    { i = NR - 4; x = i % W; y = int(i / W)
      if (near($1, R) && near($2, G) && near($3, B) && x >= X0 && x < X1 && y >= Y0 && y < Y1) n++ }
    END { print n + 0 }' "$1"
}

# Run 1: a video from 1 to 2.5 s, faster at 3 s, wider at 5 s, 's' at 5.5 s,
# screenshots at 6 s, stop at 7 s.
KX_LIVE_SCRIPT_KEYS="1:v,2.5:v,3:+,5:],5.5:s,7:q" \
KX_LIVE_SCREENSHOT="6:$TMP/shot.png,6:$TMP/shot.ppm" \
  XR "$KX" live "$EX/short_demo.yaml" --out "$OUT/w1" --realtime 4 >"$TMP/out" 2>"$TMP/err"
rc=$?
[ $rc = 3 ] && ok || bad "window run (stopped by 'q'): exit $rc, not 3: $(head -c 400 "$TMP/err")"
expect_out "frames in"                     # the window's frame statistics
W1=$(rundir "$OUT/w1")
[ -s "$TMP/shot.png" ] && ok || bad "no PNG screenshot"
# PNG: width and height are the big-endian words at bytes 16..23 (IHDR)
wh=$(od -An -tu1 -j16 -N8 "$TMP/shot.png" 2>/dev/null |
     awk '{ for (i = 1; i <= NF; i++) b[n++] = $i }
          END { if (n == 8) print b[0]*16777216 + b[1]*65536 + b[2]*256 + b[3] "x" b[4]*16777216 + b[5]*65536 + b[6]*256 + b[7] }')
[ "$wh" = 1280x720 ] && ok || bad "screenshot is '$wh', not 1280x720"
[ "$(sed -n 2p "$TMP/shot.ppm")" = "1280 720" ] && ok || bad "PPM screenshot size"
# the HUD panel's rectangle, as the window reported it
set -- $(sed -n 's/.*shot\.ppm (1280x720, HUD panel \([0-9]*\) \([0-9]*\) \([0-9]*\) \([0-9]*\)).*/\1 \2 \3 \4/p' "$TMP/err")
if [ $# = 4 ]; then
  ok
  hud=$(count "$TMP/shot.ppm" 240 240 240 "$1" "$2" "$3" "$4")
  [ "$hud" -gt 300 ] && ok || bad "HUD text missing in the panel ($hud pixels of its colour)"
  outside=$(count "$TMP/shot.ppm" 240 240 240 "$3" 0 1280 720)
  [ "$outside" -lt "$hud" ] && ok || bad "HUD colour everywhere ($outside outside the panel)"
else
  bad "no screenshot line with the HUD panel on stderr: $(head -c 300 "$TMP/err")"
fi
# the strip chart (achieved knee, orange) along the bottom, the key list top right
knee=$(count "$TMP/shot.ppm" 255 160 40 0 500 640 720)
[ "$knee" -gt 200 ] && ok || bad "no knee trace in the strip chart ($knee pixels)"
force=$(count "$TMP/shot.ppm" 80 200 255 640 500 1280 720)
[ "$force" -gt 200 ] && ok || bad "no force trace in the strip chart ($force pixels)"
keys=$(count "$TMP/shot.ppm" 200 214 235 900 0 1280 260)
[ "$keys" -gt 200 ] && ok || bad "no key list ($keys pixels)"
# the run directory
for f in samples.csv events.csv run.json; do [ -s "$W1/$f" ] && ok || bad "window run: missing $f"; done
grep -q '"status":	"stopped"' "$W1/run.json" && ok || bad "window run (q) not stopped"
grep -q '"cause":	"operator"' "$W1/run.json" && ok || bad "window run (q): cause not operator"
rows=$(($(wc -l < "$W1/samples.csv") - 1))
[ "$rows" -ge 1540 ] && [ "$rows" -le 1560 ] && ok || bad "window run: $rows samples, want ~1551 (7.75 s)"
grep -q ',control,.*at 3 speed 1.05 |' "$W1/events.csv" && ok || bad "no speed event for '+'"
grep -q ',control,.*at 5 range 0 50 |' "$W1/events.csv" && ok || bad "no range event for ']'"
grep -q ',control,.*at 7 stop' "$W1/events.csv" && ok || bad "no stop event for 'q'"
# 's' and 'v': files in the run directory, logged as events
[ -s "$W1/screenshot-001.png" ] && ok || bad "'s' made no screenshot-001.png"
grep -q ',screenshot,.*screenshot-001.png' "$W1/events.csv" && ok || bad "no screenshot event"
grep -q '^1.0000,video,.*start video-001.mp4' "$W1/events.csv" && ok || bad "no video start event at 1 s"
grep -q '^2.5000,video,.*stop video-001.mp4 ([0-9]* frames)' "$W1/events.csv" && ok || bad "no video stop event at 2.5 s"
if command -v ffprobe >/dev/null 2>&1; then
  n=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames,width,height \
      -of csv=p=0 "$W1/video-001.mp4" 2>/dev/null)
  case "$n" in 1280,720,[0-9]*) [ "${n##*,}" -ge 2 ] && ok || bad "video has ${n##*,} frames";;
               *) bad "video-001.mp4 unreadable: '$n'";; esac
else
  [ -s "$W1/video-001.mp4" ] && ok || bad "no video-001.mp4"
fi
# the run the window made replays headless to the same samples
expect_rc 3 "$KX" live --headless --replay "$W1" --out "$OUT/r1" --quiet
cmp -s "$(rundir "$OUT/r1")/samples.csv" "$W1/samples.csv" && ok || bad "replay of the window's run differs"

# Run 2: pause and resume, ten ']' (the tenth asks for 95 deg: refused and
# shown), screenshot, then the close button (a stop).
K="1:space,2:space"
for i in 0 1 2 3 4 5 6 7 8 9; do K="$K,3.$i:]"; done
KX_LIVE_SCRIPT_KEYS="$K,4.6:close" KX_LIVE_SCREENSHOT="4.2:$TMP/ref.ppm" \
  XR "$KX" live "$EX/short_demo.yaml" --out "$OUT/w2" --realtime 4 --size 640x480 --quiet \
  >"$TMP/out" 2>"$TMP/err"
rc=$?
[ $rc = 3 ] && ok || bad "window run 2 (closed: a stop): exit $rc, not 3: $(head -c 400 "$TMP/err")"
W2=$(rundir "$OUT/w2")
[ "$(sed -n 2p "$TMP/ref.ppm")" = "640 480" ] && ok || bad "--size 640x480 not honoured"
grep -q ',control,.*at 1 pause |' "$W2/events.csv" && ok || bad "no pause event"
grep -q ',control,.*at 2 resume |' "$W2/events.csv" && ok || bad "no resume event"
grep -q ',control,.*at 3.8 range 0 90 | change' "$W2/events.csv" && ok || bad "range 0 90 not applied"
grep -q ',control,.*at 3.9 range 0 95 | refused' "$W2/events.csv" && ok || bad "range 0 95 not refused"
expect_err "window:.*range 0 95: refused"
# the message's red text (antialiased at this size: within 30 of the colour),
# and none of it in the frame of run 1, which had no refusal
red=$(count "$TMP/ref.ppm" 255 110 90 0 0 640 480 30)
[ "$red" -gt 50 ] && ok || bad "the refusal is not on screen ($red pixels)"
red1=$(count "$TMP/shot.ppm" 255 110 90 0 0 1280 720 30)
[ "$red1" -lt 10 ] && ok || bad "refusal colour in a frame without a refusal ($red1 pixels)"
grep -q ',control,.*at 4.6 stop' "$W2/events.csv" && ok || bad "closing the window did not stop"
grep -q '"status":	"stopped"' "$W2/run.json" && ok || bad "window run 2 not stopped"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
         $c["knee_cmd_deg"] > m { m = $c["knee_cmd_deg"] } END { exit !(m < 90.001) }' \
  "$W2/samples.csv" && ok || bad "the knee went above 90 deg"

# A bad test hook is refused, naming the variable.
KX_LIVE_SCRIPT_KEYS="3:x" XR "$KX" live "$EX/short_demo.yaml" --out "$OUT/w3" --quiet \
  >"$TMP/out" 2>"$TMP/err"
[ $? = 2 ] && ok || bad "unknown injected key: exit is not 2"
expect_err "KX_LIVE_SCRIPT_KEYS: unknown key 'x'"

done_tests
