#!/bin/sh
# kneexo live --headless: a control file against the equivalent session
# script, a controlled stop, malformed and unknown commands, changes beyond
# the device limits (refused, never clamped), --replay of a live run, and
# `kneexo render` of a live run directory.
. "$(dirname "$0")/lib.sh"
OUT="$TMP/runs"
mkdir -p "$OUT"

# The last run directory made under $1 (one run per folder here).
rundir() { echo "$1/$(ls "$1" | tail -1)"; }

# cmp_cols A.csv B.csv : the columns below agree within 1e-6 + 1e-6 relative
# (the phase column differs by design: a live run stays in its phase).
COLS=t_s,knee_cmd_deg,knee_deg,actuator_force_N,b_fx_N,i_x_mm
cmp_cols() {
  awk -v COLS="$COLS" -v ABS=1e-6 -v REL=1e-6 '
    BEGIN { FS = ","; n = split(COLS, want, ",") }
    FNR == 1 { for (i = 1; i <= NF; i++) idx[FILENAME == ARGV[1] ? "a" : "b", $i] = i; next }
    FILENAME == ARGV[1] { rowa[FNR] = $0; na = FNR; next }
    {
      nb = FNR
      if (!(FNR in rowa)) next
      split(rowa[FNR], fa, ",")
      for (k = 1; k <= n; k++) {
        c = want[k]; ia = idx["a", c]; ib = idx["b", c]
        if (!ia || !ib) { print "missing column " c; exit 1 }
        d = fa[ia] - $ib; if (d < 0) d = -d
        m = $ib; if (m < 0) m = -m
        if (d > ABS + REL * m) { if (!fails++) print "first difference: " c " at t = " fa[1] ": " fa[ia] " vs " $ib }
      }
    }
    END {
      if (na != nb) { printf "row counts differ: %d vs %d\n", na, nb; exit 1 }
      if (fails) { printf "%d values out of tolerance\n", fails; exit 1 }
    }' "$1" "$2" > "$TMP/cmp" 2>&1
}

cat > "$TMP/base.yaml" <<'EOF'
session: live test
phases:
  - {name: a, duration_s: 30, cycle_s: 2.8, knee_deg: [0, 50], ramp_s: 2}
EOF
cat > "$TMP/equiv.yaml" <<'EOF'
session: live test
phases:
  - {name: a, duration_s: 10, cycle_s: 2.8, knee_deg: [0, 50], ramp_s: 2}
  - {name: b, duration_s: 20, cycle_s: 2.4, knee_deg: [0, 60], ramp_s: 2}
EOF
printf 'at 10 cycle 2.4\nat 10 range 0 60\nat 28 end 2\n' > "$TMP/ctl.txt"

# (1) A control file gives the same motion as the equivalent script.
expect_rc 0 "$KX" live "$TMP/base.yaml" --headless --control "$TMP/ctl.txt" --out "$OUT/live" --quiet
LIVE=$(rundir "$OUT/live")
expect_rc 0 "$KX" run "$TMP/equiv.yaml" --out "$OUT/equiv" --quiet
EQUIV=$(rundir "$OUT/equiv")
cmp_cols "$LIVE/samples.csv" "$EQUIV/samples.csv" && ok || bad "live vs script: $(cat "$TMP/cmp")"
grep -q '"status":	"complete"' "$LIVE/run.json" && ok || bad "live run not complete"
for c in 'at 10 cycle 2.4' 'at 10 range 0 60' 'at 28 end 2'; do
  grep -q ",control,.*$c |" "$LIVE/events.csv" && ok || bad "no control event '$c'"
done
# ... and the comparison can fail: the script without the changes differs.
printf 'at 28 end 2\n' > "$TMP/end.txt"
expect_rc 0 "$KX" live "$TMP/base.yaml" --headless --control "$TMP/end.txt" --out "$OUT/plain" --quiet
if cmp_cols "$(rundir "$OUT/plain")/samples.csv" "$EQUIV/samples.csv"; then
  bad "the comparison does not see a missing change"
else ok; fi

# (2) A stop halts the motion: logged, status stopped with the cause
# "operator" (exit 3, like a safety stop, told apart by the cause), the knee
# at rest for the last 0.4 s (it was moving before), the run over after the hold.
printf 'at 12 stop\n' > "$TMP/stop.txt"
expect_rc 3 "$KX" live "$TMP/base.yaml" --headless --control "$TMP/stop.txt" --out "$OUT/stop" --quiet
expect_err "stopped at 12.000 s by the operator (at 12 stop)"
STOP=$(rundir "$OUT/stop")
grep -q ',control,.*at 12 stop' "$STOP/events.csv" && ok || bad "no control event for the stop"
grep -q '"status":	"stopped"' "$STOP/run.json" && ok || bad "stopped run's status is not stopped"
grep -q '"cause":	"operator"' "$STOP/run.json" && ok || bad "stopped run's cause is not operator"
grep -q '"safety_stop"' "$STOP/run.json" && bad "an operator stop recorded as a safety stop" || ok
grep -q ',end,.*"stopped: operator"' "$STOP/events.csv" && ok || bad "end event does not say 'stopped: operator'"
! grep -q ',safety_stop,' "$STOP/events.csv" && ok || bad "a requested stop logged as a safety stop"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
         { t[NR] = $c["t_s"]; v[NR] = $c["knee_vel_deg_s"]; n = NR }
         END {
           last = t[n]; if (last > 12.8 || last < 12.7) { print "last sample at " last; exit 1 }
           for (i = 2; i <= n; i++) {
             a = v[i] < 0 ? -v[i] : v[i]
             if (t[i] >= last - 0.4 && a > 0.01) { print "knee moving at " t[i] ": " v[i]; exit 1 }
             if (t[i] >= 11 && t[i] < 12 && a > moving) moving = a
           }
           if (moving < 10) { print "knee not moving before the stop"; exit 1 }
         }' "$STOP/samples.csv" > "$TMP/cmp" && ok || bad "stop: $(cat "$TMP/cmp")"

# (3) Malformed and unknown commands.  A control FILE is checked in full
# before the session starts, like a script: every bad line refused with
# FILE:LINE, exit 2, no run directory.  From standard input the same lines
# are refused one by one as they come, logged, and change nothing (the run
# equals the one without them, byte for byte).
printf 'at 10 cycle 2.4\nbogus 3\n  speed\nat 10 range 0 60\nrange 10\nat 10x cycle 2\nat 20 speed fast\n# a comment\n\nat 28 end 2\n' > "$TMP/bad.txt"
expect_rc 2 "$KX" live "$TMP/base.yaml" --headless --control "$TMP/bad.txt" --out "$OUT/bad" --quiet
for n in 2 3 5 6 7; do expect_err "bad.txt:$n:"; done
for n in 1 4 8 9 10; do
  grep -q "bad.txt:$n:" "$TMP/err" && bad "good line $n reported" || ok
done
[ -e "$OUT/bad" ] && bad "a refused control file left a run directory" || ok
"$KX" live "$TMP/base.yaml" --headless --control - --out "$OUT/bad" --quiet < "$TMP/bad.txt" 2>"$TMP/err"
[ $? = 0 ] && ok || bad "bad lines from stdin: exit $?: $(head -c 300 "$TMP/err")"
BAD=$(rundir "$OUT/bad")
for n in 2 3 5 6 7; do expect_err "<stdin>:$n:"; done
[ "$(grep -c ',control,.*refused' "$BAD/events.csv")" = 5 ] && ok || bad "malformed lines not logged as refused"
cmp -s "$BAD/samples.csv" "$LIVE/samples.csv" && ok || bad "malformed lines changed the run"

# (4) Changes beyond the device limits: refused, logged, never clamped.
printf 'at 10 cycle 2.4\nat 10 range 0 60\nat 11 range 0 120\nat 12 cycle 0.8\nat 13 speed 9\nat 28 end 2\n' > "$TMP/lim.txt"
expect_rc 0 "$KX" live "$TMP/base.yaml" --headless --control "$TMP/lim.txt" --out "$OUT/lim" --quiet
LIM=$(rundir "$OUT/lim")
expect_err "lim.txt:3: at 11 range 0 120: refused"
expect_err "lim.txt:4: at 12 cycle 0.8: refused"
expect_err "lim.txt:5: at 13 speed 9: refused: the cycle time (2.8 s / 9): expected a stride time in \[0.8, 20\] s"
grep -q ',control,.*at 11 range 0 120 | refused' "$LIM/events.csv" && ok || bad "range refusal not logged"
grep -q ',control,.*at 12 cycle 0.8 | refused.*velocity' "$LIM/events.csv" && ok || bad "velocity refusal not logged"
cmp -s "$LIM/samples.csv" "$LIVE/samples.csv" && ok || bad "a refused change altered the run (clamped?)"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
         $c["knee_cmd_deg"] > m { m = $c["knee_cmd_deg"] } END { exit !(m < 60.001) }' \
  "$LIM/samples.csv" && ok || bad "the knee went above 60 deg"

# (5) --replay of a live run reproduces its samples (changes, and a stop).
expect_rc 0 "$KX" live --headless --replay "$LIVE" --out "$OUT/replay" --quiet
cmp -s "$(rundir "$OUT/replay")/samples.csv" "$LIVE/samples.csv" && ok || bad "replay of the live run differs"
printf 'at 6 speed 1.1\nat 8 range 0 55\nat 12 stop\n' > "$TMP/stop2.txt"
expect_rc 3 "$KX" live "$TMP/base.yaml" --headless --control "$TMP/stop2.txt" --out "$OUT/stop2" --quiet
STOP2=$(rundir "$OUT/stop2")
expect_rc 3 "$KX" live --headless --replay "$STOP2" --out "$OUT/replay2" --quiet
cmp -s "$(rundir "$OUT/replay2")/samples.csv" "$STOP2/samples.csv" && ok \
  || bad "replay of a stopped live run differs ($(wc -l < "$(rundir "$OUT/replay2")/samples.csv") rows, want $(wc -l < "$STOP2/samples.csv"))"
expect_rc 2 "$KX" live --headless --replay "$TMP/nosuch" --out "$OUT/replay3" --quiet

# (6) kneexo render of a live run directory (when the command exists).
if "$KX" render 2>&1 | grep -q '^usage: kneexo render'; then
  expect_rc 0 "$KX" render "$STOP" --out "$TMP/stop.mp4" --size 320x240 --fps 10 --from 11 --to 12.7 --quiet
  [ -s "$TMP/stop.mp4" ] && ok || bad "render of a live run made no video"
else
  echo "note: no render command in this build; (6) skipped"
fi

# (7) Commands without `at` apply at once, from the start of the session
# (not refused during the pre-roll), and a control file that ends without
# `end` or `stop` keeps the script's length (short_demo: 20 s).
printf 'speed 1.1\nrange 0 50\n' > "$TMP/noat.ctl"
expect_rc 0 "$KX" live --headless --control "$TMP/noat.ctl" --out "$OUT/noat" --quiet sessions/examples/short_demo.yaml
NA=$(rundir "$OUT/noat")
grep -q ',control,.*at 0 speed 1.1 | change' "$NA/events.csv" && ok || bad "a command without at was not applied at t = 0"
grep -q 'refused' "$NA/events.csv" && bad "a command without at was refused" || ok
tail -1 "$NA/samples.csv" | grep -q '^20.0000,' && ok || bad "a session changed live did not keep its 20 s ($(tail -1 "$NA/samples.csv" | cut -d, -f1))"
printf 'at 2 speed 1.1\n' > "$TMP/at2.ctl"
expect_rc 0 "$KX" live --headless --control "$TMP/at2.ctl" --out "$OUT/at2" --quiet sessions/examples/short_demo.yaml
tail -1 "$(rundir "$OUT/at2")/samples.csv" | grep -q '^20.0000,' && ok || bad "at 2 speed 1.1 cut the session short"
# (7b) A command at a time the simulation already stands on (to rounding:
# step 1520 of 2.5 ms is t = 3.8000000000000003) applies and is logged at
# its own time.  The first command takes the run to 3.8; the second finds
# it there.  (Seen in the window under load, where a frame can stop the
# run just short of a key's time: "at 3.8000000000000003 range 0 90".)
printf 'at 3.8 speed 1.05\nat 3.8 range 0 50\n' > "$TMP/same_t.ctl"
expect_rc 0 "$KX" live --headless --control "$TMP/same_t.ctl" --out "$OUT/same_t" --quiet sessions/examples/short_demo.yaml
ST=$(rundir "$OUT/same_t")
grep -q '^3.8000,control,.*"at 3.8 range 0 50 | change' "$ST/events.csv" && ok ||
  bad "a command at the present was not logged at its own time: $(grep 'range 0 50' "$ST/events.csv")"
# ... but never before a command already applied: one without `at` lands on
# the present (3.8000000000000003), and the next `at 3.8` applies after it,
# not refused as going back
printf 'at 3.8 speed 1.05\nspeed 1.1\nat 3.8 range 0 50\n' > "$TMP/same_t2.ctl"
expect_rc 0 "$KX" live --headless --control "$TMP/same_t2.ctl" --out "$OUT/same_t2" --quiet sessions/examples/short_demo.yaml
ST2=$(rundir "$OUT/same_t2")
grep -q 'refused' "$ST2/events.csv" && bad "a command at the present after one without at was refused: $(grep refused "$ST2/events.csv")" || ok
[ "$(grep -c ',control,.*| change' "$ST2/events.csv")" = 3 ] && ok || bad "not all three commands applied: $(grep control "$ST2/events.csv")"
# (8) A directory as the control file: exit 2 and no run directory.
expect_rc 2 "$KX" live --headless --control "$TMP" --out "$OUT/ctldir" --quiet; expect_err "is a directory"
[ -d "$OUT/ctldir" ] && bad "a refused control file left a run directory" || ok

# (11) Live bounds are a script's: `cycle 30` (cycle_s: [0.8, 20] s) is
# refused with its line, as the script key is.
SD=sessions/examples/short_demo.yaml
printf 'at 2 cycle 30\n' > "$TMP/c30.ctl"
expect_rc 2 "$KX" live $SD --headless --control "$TMP/c30.ctl" --out "$OUT/c30" --quiet
expect_err "c30.ctl:1: cycle: expected a stride time in \[0.8, 20\] s, got 30"
printf 'session: x\nphases:\n  - {name: a, duration_s: 30, cycle_s: 30, knee_deg: [0, 50]}\n' > "$TMP/c30.yaml"
expect_rc 2 "$KX" validate "$TMP/c30.yaml"; expect_err "0.8, 20"

# (10) Control input is read as lines whatever their length, and checked:
# a line over 511 bytes is refused whole (its tail never runs: `range 0 80`
# after 1100 bytes), a NUL byte in a line is refused (not cut off: `at 2
# stop\0junk`), binary input (/dev/zero, as a file, on stdin or through a
# pipe) is refused without spinning, `at` times that go back are refused
# with their line (not re-timed), and an `at` more than 600 s past the
# script's end (short_demo: 20 s) is refused with its line.
SD=sessions/examples/short_demo.yaml
{ printf 'at 2 speed 1.1 '; head -c 1100 /dev/zero | tr '\0' x; printf ' range 0 80\n'; } > "$TMP/long.ctl"
printf 'at 2 stop\000junk\n' > "$TMP/nul.ctl"
printf 'at 3 speed 1.5\nat 2 speed 0.8\n' > "$TMP/order.ctl"
printf 'at 2 speed 1.1\nat 86400 end\n' > "$TMP/far.ctl"
expect_rc 2 "$KX" live $SD --headless --control "$TMP/long.ctl" --out "$OUT/c-long" --quiet
expect_err "long.ctl:1: line too long (1126 bytes, at most 511); refused whole"
expect_rc 2 "$KX" live $SD --headless --control "$TMP/nul.ctl" --out "$OUT/c-nul" --quiet
expect_err "nul.ctl:1: binary input (a NUL byte"
expect_rc 2 "$KX" live $SD --headless --control "$TMP/order.ctl" --out "$OUT/c-order" --quiet
expect_err "order.ctl:2: at 2: before the previous command's time (at 3)"
expect_rc 2 "$KX" live $SD --headless --control "$TMP/far.ctl" --out "$OUT/c-far" --quiet
expect_err "far.ctl:2: at 86400: more than 600 s past the script's end (20 s)"
grep -q "far.ctl:1:" "$TMP/err" && bad "a good line of far.ctl reported" || ok
for d in c-long c-nul c-order c-far; do [ -e "$OUT/$d" ] && bad "$d: a refused control file left a run directory" || ok; done
# ... within 600 s past the end an `at` extends the session
printf 'at 2 speed 1.1\nat 25 end 1\n' > "$TMP/ext.ctl"
expect_rc 0 "$KX" live $SD --headless --control "$TMP/ext.ctl" --out "$OUT/c-ext" --quiet
[ "$(tail -1 "$(rundir "$OUT/c-ext")/samples.csv" | cut -d, -f1)" = 26.0000 ] && ok || bad "at 25 end 1 did not extend the session to 26 s"
expect_rc 2 "$KX" live $SD --headless --control /dev/zero --out "$OUT/c-zero" --quiet
expect_err "/dev/zero: not a regular file"
# (/dev/null is an empty input, not a device refused: the script as written)
expect_rc 0 "$KX" live $SD --headless --control /dev/null --out "$OUT/c-null" --quiet
"$KX" live $SD --headless --control - --out "$OUT/c-zero" --quiet < /dev/zero 2>"$TMP/err"
[ $? = 2 ] && ok || bad "/dev/zero on stdin: exit not 2"
[ -e "$OUT/c-zero" ] && bad "/dev/zero: a run directory was made" || ok
# through a pipe: refused at the first NUL, the session ends as at the end of input
head -c 10000000 /dev/zero | "$KX" live $SD --headless --control - --out "$OUT/c-zpipe" --quiet 2>"$TMP/err"
[ $? = 2 ] && ok || bad "/dev/zero through a pipe: exit not 2"
expect_err "<stdin>:1: binary input"
# stdin: the same rules, line by line; the refused lines change nothing
cat "$TMP/long.ctl" "$TMP/order.ctl" | "$KX" live $SD --headless --control - --out "$OUT/c-stdin" --quiet 2>"$TMP/err"
[ $? = 0 ] && ok || bad "refused lines on stdin: exit not 0"
expect_err "<stdin>:1: line too long (1126 bytes"
expect_err "<stdin>:3: at 2: before the previous command's time"
CS=$(rundir "$OUT/c-stdin")
grep -q 'range 0 80 |' "$CS/events.csv" && bad "the tail of a long line ran as a command" || ok
grep -q 'at 3 speed 0.8' "$CS/events.csv" && bad "an out-of-order at was re-timed" || ok
grep -q ',control,.*at 3 speed 1.5 | change' "$CS/events.csv" && ok || bad "at 3 speed 1.5 not applied"
printf 'at 2 stop\000junk\n' | "$KX" live $SD --headless --control - --out "$OUT/c-nulpipe" --quiet 2>"$TMP/err"
[ $? = 2 ] && ok || bad "a NUL byte on stdin: exit not 2"
grep -q 'at 2 stop' "$(rundir "$OUT/c-nulpipe")/events.csv" && bad "at 2 stop\\0junk ran as at 2 stop" || ok

# (9) A stop is honoured at once, also in the pre-roll and after a pause:
# `stop`, `at 0 stop`, `pause` then `stop` end the run 0.75 s into it
# (0.25 s to rest, 0.5 s held), status stopped, cause operator, exit 3.
i=0
for c in 'stop' 'at 0 stop' 'pause\nstop' 'speed 1.1\nstop'; do
  i=$((i+1))
  printf "$c\n" > "$TMP/early$i.ctl"
  expect_rc 3 "$KX" live sessions/examples/short_demo.yaml --headless --control "$TMP/early$i.ctl" --out "$OUT/early$i" --quiet
  expect_err "stopped at 0.000 s by the operator"
  grep -q 'refused' "$TMP/err" && bad "early stop '$c' refused: $(head -c 300 "$TMP/err")" || ok
  E=$(rundir "$OUT/early$i")
  grep -q '"status":	"stopped"' "$E/run.json" && ok || bad "early stop '$c': status not stopped"
  grep -q '"cause":	"operator"' "$E/run.json" && ok || bad "early stop '$c': cause not operator"
  last=$(tail -1 "$E/samples.csv" | cut -d, -f1)
  [ "$last" = 0.7500 ] && ok || bad "early stop '$c': the run went on to $last s"
done
# the same stop from standard input
printf 'pause\nstop\n' | "$KX" live sessions/examples/short_demo.yaml --headless --control - --out "$OUT/early-stdin" --quiet 2>"$TMP/err"
[ $? = 3 ] && ok || bad "stop from stdin: exit not 3: $(head -c 300 "$TMP/err")"
[ "$(tail -1 "$(rundir "$OUT/early-stdin")/samples.csv" | cut -d, -f1)" = 0.7500 ] && ok || bad "stop from stdin not honoured at once"

done_tests
