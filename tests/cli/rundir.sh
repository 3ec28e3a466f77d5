#!/bin/sh
# Run directories read back (render, snapshot, plot, compare, summary, live
# --replay) after a hand edit or a fault: every number is range-checked
# (exit 2 with FILE:LINE and the column, never undefined behaviour: the
# sanitizer build has -fsanitize=float-cast-overflow), the frame count of a
# render is bounded, run.json's phases are read in linear time.
. "$(dirname "$0")/lib.sh"
EX=sessions/examples
expect_rc 0 "$KX" run "$EX/short_demo.yaml" --out "$TMP/runs" --quiet
RUN="$TMP/runs/$(ls "$TMP/runs" | head -1)"
[ -s "$RUN/samples.csv" ] && ok || bad "no run directory"

# copy_run NAME: a copy of the run in $TMP/NAME, printed
copy_run() { rm -rf "$TMP/$1"; cp -r "$RUN" "$TMP/$1"; echo "$TMP/$1"; }
# edit_col DIR COL VALUE: the last sample's column COL (1-based) set to VALUE
edit_col() {
  awk -F, -v OFS=, -v c="$2" -v v="$3" -v last="$(wc -l < "$1/samples.csv")" \
      'NR == last { $c = v } { print }' "$1/samples.csv" > "$1/s.tmp" && mv "$1/s.tmp" "$1/samples.csv"
}
# refuse_dir DIR TEXT: render and snapshot and plot exit 2 naming TEXT
refuse_dir() {
  expect_rc 2 timeout 60 "$KX" render "$1" --size 160x120 --out "$TMP/x.mp4" --quiet; expect_err "$2"
  expect_rc 2 timeout 60 "$KX" snapshot "$1" --t 1 --size 160x120 --out "$TMP/x.png"; expect_err "$2"
  expect_rc 2 timeout 60 "$KX" plot "$1" --out "$TMP/xplots"; expect_err "$2"
}

# ---- numbers out of range in samples.csv (issue 10, item 11) ----
n=$(wc -l < "$RUN/samples.csv")
D=$(copy_run phase1e30); edit_col "$D" 2 1e30
refuse_dir "$D" "samples.csv:$n: column phase: 1e30: expected a phase index"
D=$(copy_run state); edit_col "$D" 22 -2147483649
refuse_dir "$D" "samples.csv:$n: column state: -2147483649: expected 0"
D=$(copy_run t1e300); edit_col "$D" 1 1e300
refuse_dir "$D" "samples.csv:$n: column t_s: 1e300: expected a time"
D=$(copy_run force_inf); edit_col "$D" 10 inf
refuse_dir "$D" "samples.csv:$n: column actuator_force_N: inf"
D=$(copy_run evt); sed -i '2s/^[^,]*/1e300/' "$D/events.csv"
refuse_dir "$D" "events.csv:2: t_s"
# a last t_s of 1e7 s: refused at its line, not 3x10^8 frames
D=$(copy_run t1e7); edit_col "$D" 1 1e7
expect_rc 2 timeout 60 "$KX" render "$D" --size 160x120 --out "$TMP/x.mp4" --quiet
expect_err "column t_s: 1e7"
# a long run inside the bounds (the last sample at 50,000 s): the frame count
# is bounded by the request, refused before any frame
D=$(copy_run t5e4); edit_col "$D" 1 50000
expect_rc 2 timeout 60 "$KX" render "$D" --size 160x120 --out "$TMP/x.mp4" --quiet
expect_err "frames, at most 1000000"
[ -e "$TMP/x.mp4" ] && bad "refused render wrote a video" || ok
# ... and the requested part of it renders
expect_rc 0 timeout 60 "$KX" render "$D" --to 0.2 --size 160x120 --out "$TMP/y.mp4" --quiet

# ---- run.json: numbers range-checked, 200,000 phases refused quickly ----
D=$(copy_run force); sed -i 's/"max_force_N":	[0-9.e+]*/"max_force_N":	1e300/' "$D/run.json"
refuse_dir "$D" "run.json: device_limits.max_force_N: 1e+300 is out of"
D=$(copy_run many)
awk 'BEGIN { printf "{\"status\": \"complete\", \"script\": {\"phases\": [";
             for (i = 0; i < 200000; i++) printf "%s{\"name\": \"p%d\"}", i ? "," : "", i;
             print "]}}" }' > "$D/run.json"
expect_rc 2 timeout 20 "$KX" render "$D" --to 0.1 --size 160x120 --out "$TMP/x.mp4" --quiet
expect_err "script.phases: 200000 phases, at most 10000"
# 10,000 phase names (the scripts' bound) are read, in linear time
awk 'BEGIN { printf "{\"status\": \"complete\", \"script\": {\"phases\": [";
             for (i = 0; i < 10000; i++) printf "%s{\"name\": \"p%d\"}", i ? "," : "", i;
             print "]}}" }' > "$D/run.json"
expect_rc 0 timeout 20 "$KX" snapshot "$D" --t 1 --size 160x120 --out "$TMP/many.png"
done_tests
