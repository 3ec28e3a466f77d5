#!/bin/sh
# kneexo plot end to end: the figures of short_demo and safety_demo (PNG
# size from the header, SVG), the default folder, --format and --size, no
# temporary file left, and the refusals: a missing or malformed run
# directory (2), an unwritable --out (4), gnuplot missing or failing (1).
# (tests/test_plot.c checks the traces' colours in the pixels.)
. "$(dirname "$0")/lib.sh"
EX=sessions/examples
FIGS="b_force i_point actuator knee validation cycles"   # cycles: short_demo has full cycles
# png_size FILE: "W H" from the IHDR chunk (bytes 16-23, big-endian)
png_size() {
  od -An -tu1 -j16 -N8 "$1" | awk '{print $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8}'
}
is_png() { [ "$(od -An -tx1 -N8 "$1" | tr -d ' \n')" = 89504e470d0a1a0a ]; }

expect_rc 0 "$KX" run "$EX/short_demo.yaml" --out "$TMP/runs" --quiet
RUN="$TMP/runs/$(ls "$TMP/runs" | grep short_demo)"

# Defaults: RUN_DIR/plots, 1200x800, png and svg; the files on stdout.
expect_rc 0 "$KX" plot "$RUN"
expect_err "12 files"
for f in $FIGS; do
  p="$RUN/plots/$f.png"
  if is_png "$p"; then ok; else bad "$p is not a PNG"; continue; fi
  [ "$(png_size "$p")" = "1200 800" ] && ok || bad "$p is $(png_size "$p"), want 1200 800"
  grep -q '<svg' "$RUN/plots/$f.svg" && ok || bad "$f.svg has no <svg"
  grep -qx "$p" "$TMP/out" && ok || bad "stdout does not list $p"
done
[ "$(ls -A "$RUN/plots" | wc -l)" = 12 ] && ok || bad "plots/ holds $(ls -A "$RUN/plots" | tr '\n' ' ')"
# each figure's trace colours are in the SVG too
grep -q '#0072b2\|#0072B2\|rgb(  0, 114, 178)' "$RUN/plots/b_force.svg" && ok || bad "b_force.svg lacks the Bullet colour"

# --out, --size, --format png: only PNGs, at that size.
expect_rc 0 "$KX" plot "$RUN" --out "$TMP/p1/sub" --size 640x480 --format png --quiet
for f in $FIGS; do
  [ "$(png_size "$TMP/p1/sub/$f.png")" = "640 480" ] && ok || bad "$f.png not 640x480"
done
[ "$(ls "$TMP/p1/sub" | grep -c svg)" = 0 ] && ok || bad "--format png wrote SVGs"
expect_rc 0 "$KX" plot "$RUN" --out "$TMP/p2" --format svg --quiet
[ "$(ls "$TMP/p2" | grep -c png)" = 0 ] && [ "$(ls "$TMP/p2" | grep -c svg)" = 6 ] && ok || bad "--format svg"
# the figures are the user's files: 0666 less the umask (not a temporary's 0600)
for f in $FIGS; do
  m=$(stat -c %a "$RUN/plots/$f.png"); [ "$m" = "$(printf '%o' $((0666 & ~$(umask))))" ] && ok || bad "$f.png mode $m under umask $(umask)"
done
(umask 027; "$KX" plot "$RUN" --out "$TMP/pmode" --format svg --quiet)
m=$(stat -c %a "$TMP/pmode/b_force.svg"); [ "$m" = 640 ] && ok || bad "b_force.svg mode $m under umask 027, want 640"

# The safety stop.
expect_rc 3 "$KX" run "$EX/safety_demo.yaml" --out "$TMP/runs" --quiet
SD="$TMP/runs/$(ls "$TMP/runs" | grep safety_demo)"
expect_rc 0 "$KX" plot "$SD" --quiet
grep -q 'safety stop at 3.83 s' "$SD/plots/actuator.svg" && ok || bad "actuator.svg lacks the stop label"
grep -qi 'e41a1c\|rgb(228,  26,  28)' "$SD/plots/knee.svg" && ok || bad "knee.svg lacks the stop colour"

# A live run's control changes: dotted orange lines at their times.
printf 'at 5 cycle 2.0\n' > "$TMP/ctl"
expect_rc 0 "$KX" live "$EX/short_demo.yaml" --headless --control "$TMP/ctl" --out "$TMP/live"
LV="$TMP/live/$(runs_in "$TMP/live")"
expect_rc 0 "$KX" plot "$LV" --format svg --quiet
grep -q "stroke='rgb(230, 119,   0)' stroke-dasharray" "$LV/plots/knee.svg" && ok || bad "knee.svg does not mark the control change"
# one min/max bucket a pixel column by default: at most ~2 points a column
expect_rc 0 "$KX" plot "$LV" --out "$TMP/p4" --format svg --size 600x400
grep -q 'at most [0-9]* points a trace' "$TMP/err" && ok || bad "plot printed no point count"
pts=$(sed -n 's/.*at most \([0-9]*\) points a trace.*/\1/p' "$TMP/err")
[ "$pts" -le 900 ] && [ "$pts" -ge 400 ] && ok || bad "600 px wide plot has $pts points a trace, want 2 a pixel column"

# Refusals.
expect_rc 2 "$KX" plot "$TMP/nosuch"; expect_err "nosuch"
expect_rc 2 "$KX" plot; expect_err "usage"
expect_rc 2 "$KX" plot "$RUN" --size 10x10; expect_err "size"
expect_rc 2 "$KX" plot "$RUN" --format gif; expect_err "format"
expect_rc 2 "$KX" plot "$RUN" --bogus; expect_err "bogus"
BAD="$TMP/badrun"; mkdir -p "$BAD"; cp "$RUN/events.csv" "$RUN/run.json" "$BAD/"
head -5 "$RUN/samples.csv" > "$BAD/samples.csv"; echo "1.0,0,zz" >> "$BAD/samples.csv"
expect_rc 2 "$KX" plot "$BAD"; expect_err "samples.csv:6:"
sed '1s/ref_b_fy_N/ref_b_fy_X/' "$RUN/samples.csv" > "$BAD/samples.csv"
expect_rc 2 "$KX" plot "$BAD"; expect_err "ref_b_fy_N"
expect_rc 4 "$KX" plot "$RUN" --out /dev/full/plots; expect_err "/dev/full"
# values gnuplot cannot draw (a hand-edited knee of 1e308, an infinity): exit 2
# naming the column, never gnuplot's own failure (exit 1); the run reader's
# range (|v| <= 1e12, sessions/kx_runread.c) refuses these before plot's own
KC=$(head -1 "$RUN/samples.csv" | tr ',' '\n' | grep -n '^knee_deg$' | cut -d: -f1)
awk -F, -v OFS=, -v c="$KC" 'NR==40{$c="1e308"} {print}' "$RUN/samples.csv" > "$BAD/samples.csv"
expect_rc 2 "$KX" plot "$BAD" --out "$TMP/pbad"; expect_err "samples.csv:40: column knee_deg: 1e308: expected nan or a number of magnitude"
awk -F, -v OFS=, -v c="$KC" 'NR==40{$c="-inf"} {print}' "$RUN/samples.csv" > "$BAD/samples.csv"
expect_rc 2 "$KX" plot "$BAD" --out "$TMP/pbad"; expect_err "column knee_deg: -inf"
# an --out with a newline: exit 2 with the flag (it reached gnuplot's script)
expect_rc 2 "$KX" plot "$RUN" --out "$TMP/new
line" --format png; expect_err "\-\-out: the folder name has a control character"
[ ! -e "$TMP/new" ] && [ ! -e "$TMP/new
line" ] && ok || bad "a refused --out left a folder"
# a relative --out named like an option (-p...): not taken by gnuplot as one
KXA=$(cd "$(dirname "$KX")" && pwd)/$(basename "$KX"); RUNA=$(cd "$RUN" && pwd)
(cd "$TMP" && "$KXA" plot "$RUNA" --out -persist --format png --quiet) >"$TMP/out" 2>"$TMP/err"; rc=$?
[ "$rc" = 0 ] && ok || bad "plot --out -persist exited $rc: $(head -c 300 "$TMP/err")"
[ -s "$TMP/-persist/knee.png" ] && ok || bad "plot --out -persist wrote no knee.png"
# gnuplot missing, then failing (a fake one that says why)
mkdir -p "$TMP/bin"
expect_rc 1 env PATH="$TMP/bin" "$KX" plot "$RUN" --out "$TMP/p3"; expect_err "gnuplot"
printf '#!/bin/sh\necho "line 3: unknown terminal type" >&2\nexit 1\n' > "$TMP/bin/gnuplot"
chmod +x "$TMP/bin/gnuplot"
expect_rc 1 env PATH="$TMP/bin" "$KX" plot "$RUN" --out "$TMP/p3"; expect_err "unknown terminal type"
[ "$(ls -A "$TMP/p3" | wc -l)" = 0 ] && ok || bad "a failed plot left $(ls -A "$TMP/p3")"
done_tests
