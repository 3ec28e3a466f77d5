#!/bin/sh
# Bad input through the real command, in two lists.
#
# Must refuse: every case exits 2 (never a crash, 128+signal; never a hang,
# each command runs under a hang guard, `timeout $KX_HANG_S`), names the location (FILE:LINE:COL
# for YAML, the path for other files) and leaves no run directory behind.
# Cases: the parser's corpus (tests/scripts/bad_*.yaml, every file of it,
# with the exact location for the kinds listed below), generated scripts
# (10,001 phases, a 129-character name), binary garbage (tests/badinput/
# garbage.bin) as a script, a gait CSV and a mesh, a directory as each of
# them, missing files, and a temporary copy of assets/ with a broken mesh
# or model file (KNEEXO_ASSETS) for `kneexo model`, `run` and `validate`
# (plus three mesh files that break assimp itself: known bugs, see below).
#
# Must accept: tests/badinput/accept_plain.yaml and the same script with a
# UTF-8 byte-order mark, with CRLF line ends, in flow style, with comments
# everywhere and with its keys in another order: each validates, and its
# run writes a samples.csv byte-identical to the plain script's.
. "$(dirname "$0")/lib.sh"
SC=tests/scripts
BI=tests/badinput
OUT="$TMP/runs"
mkdir -p "$OUT"

# check_rc CMD... : runs CMD under a hang guard into $TMP/out, $TMP/err; sets
# $rc and reports a hang or a crash as such.
check_rc() {
  timeout "$KX_HANG_S" "$@" >"$TMP/out" 2>"$TMP/err"; rc=$?
  if [ "$rc" = 124 ]; then bad "hang (killed after $KX_HANG_S s): $*"
  elif [ "$rc" -gt 128 ]; then bad "crash (signal $((rc-128))): $* :: $(head -c 300 "$TMP/err")"
  elif [ "$rc" != 2 ]; then bad "exit $rc (want 2): $* :: $(head -c 300 "$TMP/err")"
  else ok; fi
}
# no_run_dir WHAT: a refused run left nothing in $OUT
no_run_dir() {
  if [ -z "$(ls -A "$OUT")" ]; then ok; else
    if grep -ql '"status":	"complete"' "$OUT"/*/run.json 2>/dev/null; then
      bad "refused run marked complete: $1"
    else bad "refused run left a run directory: $1"; fi
    rm -rf "$OUT"; mkdir -p "$OUT"
  fi
}
# refuse_script FILE TEXT: validate and run both exit 2 with TEXT in stderr
refuse_script() {
  check_rc "$KX" validate "$1"; expect_err "$2"
  check_rc "$KX" run "$1" --out "$OUT" --quiet; expect_err "$2"
  no_run_dir "$1"
}

# ---- must refuse: the parser's corpus, with exact locations ----
: > "$TMP/listed"
while read -r f loc; do
  [ -n "$f" ] || continue
  refuse_script "$SC/$f" "$SC/$f:$loc: "
  echo "$SC/$f" >> "$TMP/listed"
done <<'EOF'
bad_truncated.yaml 5:1
bad_tab.yaml 4:1
bad_height_type.yaml 3:21
bad_limb_load_type.yaml 4:14
bad_session_type.yaml 2:10
bad_video_type.yaml 4:10
bad_steady_type.yaml 3:9
bad_cycles_quoted.yaml 4:13
bad_knee_word.yaml 6:15
bad_phases_mapping.yaml 4:3
bad_phase_not_mapping.yaml 4:5
bad_top_sequence.yaml 2:1
bad_nan.yaml 4:26
bad_inf.yaml 4:18
bad_1e400.yaml 4:14
bad_negative_duration.yaml 4:17
bad_negative_ramp.yaml 6:13
bad_negative_rest.yaml 6:13
bad_phases_empty.yaml 3:9
bad_name_long.yaml 2:10
bad_phase_name_long.yaml 4:11
bad_unknown_top.yaml 3:1
bad_unknown_patient_key.yaml 4:3
bad_unknown_device_key.yaml 4:3
bad_unknown_output_key.yaml 4:3
bad_unknown_phase_key.yaml 5:5
bad_duplicate_key.yaml 6:5
bad_duplicate_top.yaml 5:1
bad_anchor.yaml 4:5
bad_alias.yaml 3:10
bad_tag.yaml 4:14
bad_two_docs.yaml 5:1
bad_gait_missing.yaml 2:7
bad_gait_directory.yaml 2:7
bad_ramp_tiny.yaml 6:13
bad_ramp_1e-300.yaml 6:13
bad_duration_denormal.yaml 4:17
bad_cycles_tiny.yaml 4:13
bad_session_empty.yaml 2:10
bad_session_blank.yaml 2:10
bad_phase_name_empty.yaml 4:11
bad_decimal_comma.yaml 5:14
bad_key_case.yaml 4:3
EOF
# ... and every other file of the corpus: exit 2 and some FILE:LINE:COL.
for f in "$SC"/bad_*.yaml; do
  grep -qxF "$f" "$TMP/listed" && continue
  check_rc "$KX" validate "$f"
  grep -q "$f:[0-9][0-9]*:[0-9][0-9]*: " "$TMP/err" && ok || bad "no FILE:LINE:COL for $f: $(head -c 300 "$TMP/err")"
done

# ---- must refuse: generated scripts ----
phases() { # N FILE: a script with N one-cycle phases
  { printf 'session: many\nphases:\n'
    awk -v n="$1" 'BEGIN { for (i = 0; i < n; i++) print "  - {cycles: 1, cycle_s: 1, knee_deg: [0, 30]}" }'
  } > "$2"
}
phases 10001 "$TMP/p10001.yaml"
refuse_script "$TMP/p10001.yaml" "p10001.yaml:3:3: phases: expected 1 to 10000 items, got 10001"
long=$(awk 'BEGIN { for (i = 0; i < 129; i++) printf "n" }')
printf 'session: %s\nphases:\n  - {cycles: 1, cycle_s: 2}\n' "$long" > "$TMP/name129.yaml"
refuse_script "$TMP/name129.yaml" "name129.yaml:1:10: session: string too long (129 bytes"
printf 'session: x\nphases:\n  - {name: %s, cycles: 1, cycle_s: 2}\n' "$long" > "$TMP/pname129.yaml"
refuse_script "$TMP/pname129.yaml" "pname129.yaml:3:12: phases\[0\].name: string too long"
printf 'session: x\nphases:\n  - {cycles: 1, cycle_s: 1e400}\n' > "$TMP/huge.yaml"
refuse_script "$TMP/huge.yaml" "huge.yaml:3:26: phases\[0\].cycle_s"
printf 'session: x\nphases:\n  - {cycles: 1, cycle_s: 2, rest_s: -1}\n' > "$TMP/negrest.yaml"
refuse_script "$TMP/negrest.yaml" "negrest.yaml:3:37: phases\[0\].rest_s"
printf 'session: x\nphases:\n  - {cycles: 1, cycle_s: 2}\n  - {cycles: 1, cycle_s: 2, knee_deg: [0, 3\n' > "$TMP/trunc.yaml"
refuse_script "$TMP/trunc.yaml" "trunc.yaml:5:1: syntax error"
printf 'session: x\nphases:\n  - {cycles: 1, cycle_s: 2}\n\0\n' > "$TMP/nul.yaml"
refuse_script "$TMP/nul.yaml" "nul.yaml:4:1: "

# A phase too short for its default ramps (0.25 s each, the safety stop's
# deceleration): refused at the phase, by validate and run alike.
printf 'session: x\nphases:\n  - {cycles: 1, cycle_s: 2}\n  - {duration_s: 0.3, cycle_s: 1}\n' > "$TMP/shortramp.yaml"
refuse_script "$TMP/shortramp.yaml" "shortramp.yaml:4:5: phase 2 'phase 2': the walking time is too short"
printf 'session: x\nphases:\n  - {duration_s: 0.2, cycle_s: 1}\n' > "$TMP/shortramp1.yaml"
refuse_script "$TMP/shortramp1.yaml" "shortramp1.yaml:3:5: phase 1 'phase 1': the walking time is too short"
# ... and a ramp of exactly 0.25 s is accepted
printf 'session: x\nphases:\n  - {duration_s: 1, cycle_s: 1, ramp_s: 0.25}\n' > "$TMP/ramp025.yaml"
expect_rc 0 timeout 20 "$KX" validate "$TMP/ramp025.yaml"

# validate: several files, every error of a script (one per section and
# phase), the first line the same as run's one error.
printf 'session: ""\npatient: {height_m: 3}\nphases:\n  - {cycles: 1, cyle_s: 2}\n  - cycles: 1\n    cycle_s: 2,5\n  - {cycles: 1, cycle_s: 2, ramp_s: 0.1}\n' > "$TMP/many.yaml"
check_rc "$KX" validate "$TMP/many.yaml" sessions/examples/paper.yaml "$BI/accept_plain.yaml"
n=$(grep -c "many.yaml:[0-9]*:[0-9]*: " "$TMP/err")
[ "$n" = 5 ] && ok || bad "validate reported $n errors of many.yaml, want 5: $(head -c 600 "$TMP/err")"
head -1 "$TMP/err" | grep -q "many.yaml:1:10: session: expected a string that is not empty" && ok || bad "first error is not the session's: $(head -1 "$TMP/err")"
for t in "2:21: patient.height_m" "4:17: phases\[0\]: unknown key 'cyle_s': did you mean 'cycle_s'" \
         "6:14: phases\[1\].cycle_s: .*decimal separator is a point (write 2.5)" "7:37: phases\[2\].ramp_s"; do
  expect_err "many.yaml:$t"
done
expect_out "paper.yaml: valid"; expect_out "accept_plain.yaml: valid"
"$KX" run "$TMP/many.yaml" --out "$OUT" --quiet 2>&1 | sed 's/^kneexo run: //' > "$TMP/err1"
head -1 "$TMP/err" | sed 's/^kneexo validate: //' > "$TMP/first"
cmp -s "$TMP/err1" "$TMP/first" && ok || bad "run's error differs from validate's first: $(cat "$TMP/err1")"
no_run_dir many.yaml
# the bound: 30 bad phases give 20 lines and a count of the rest
{ printf 'session: x\nphases:\n'; i=0; while [ $i -lt 30 ]; do printf '  - {cycles: 1, cycle_s: 99}\n'; i=$((i+1)); done; } > "$TMP/bound.yaml"
check_rc "$KX" validate "$TMP/bound.yaml"
n=$(grep -c "bound.yaml:[0-9]*:[0-9]*: " "$TMP/err")
[ "$n" = 20 ] && ok || bad "validate printed $n errors, want the bound of 20"
expect_err "and 10 more errors"

# Warnings: knee_deg that looks like radians (the script still validates).
printf 'session: x\nphases:\n  - {cycles: 2, cycle_s: 2, knee_deg: [0, 1.2]}\n' > "$TMP/rad.yaml"
expect_rc 0 timeout 20 "$KX" validate "$TMP/rad.yaml"
expect_err "rad.yaml:3:39: phases\[0\].knee_deg: warning: .*were these radians (\[0.0, 68.8\] deg)?"
printf 'session: x\nphases:\n  - {cycles: 2, cycle_s: 2, knee_deg: [0, 40]}\n' > "$TMP/deg.yaml"
expect_rc 0 timeout 20 "$KX" validate "$TMP/deg.yaml"
grep -q warning "$TMP/err" && bad "a degree range warned: $(cat "$TMP/err")" || ok

# The bounds themselves are accepted: 10,000 phases, a 128-character name.
phases 10000 "$TMP/p10000.yaml"
expect_rc 0 timeout "$KX_HANG_S" "$KX" validate "$TMP/p10000.yaml"; expect_out "10000 phases"
n128=$(printf '%s' "$long" | cut -c2-)
printf 'session: %s\nphases:\n  - {name: %s, cycles: 1, cycle_s: 2}\n' "$n128" "$n128" > "$TMP/name128.yaml"
expect_rc 0 timeout "$KX_HANG_S" "$KX" validate "$TMP/name128.yaml"

# ---- must refuse: missing files, directories, binary garbage ----
refuse_script "$TMP/nosuch.yaml" "$TMP/nosuch.yaml"
refuse_script "$TMP" "$TMP: is a directory"
refuse_script "$BI/garbage.bin" "$BI/garbage.bin:1:1: "
# garbage and a directory as the gait CSV
cp "$BI/garbage.bin" "$TMP/garbage.csv"
printf 'session: g\ngait: garbage.csv\nphases:\n  - {cycles: 1, cycle_s: 2}\n' > "$TMP/gait_garbage.yaml"
refuse_script "$TMP/gait_garbage.yaml" "$TMP/garbage.csv:1: binary data"
mkdir -p "$TMP/adir.csv"
printf 'session: g\ngait: adir.csv\nphases:\n  - {cycles: 1, cycle_s: 2}\n' > "$TMP/gait_dir.yaml"
refuse_script "$TMP/gait_dir.yaml" "gait_dir.yaml:2:7: gait: .*is a directory"
printf 'session: g\ngait: nosuch.csv\nphases:\n  - {cycles: 1, cycle_s: 2}\n' > "$TMP/gait_none.yaml"
refuse_script "$TMP/gait_none.yaml" "gait_none.yaml:2:7: gait: .*nosuch.csv"
# a FIFO (no writer) as the script, the gait CSV and a run's run.json: refused
# at once, never a blocked open (issue 10, item 7)
mkfifo "$TMP/fifo.yaml" "$TMP/fifo.csv"
refuse_script "$TMP/fifo.yaml" "$TMP/fifo.yaml: is a FIFO"
printf 'session: g\ngait: fifo.csv\nphases:\n  - {cycles: 1, cycle_s: 2}\n' > "$TMP/gait_fifo.yaml"
refuse_script "$TMP/gait_fifo.yaml" "gait_fifo.yaml:2:7: gait: .*fifo.csv.* regular file"
mkdir -p "$TMP/fiforun"; mkfifo "$TMP/fiforun/run.json"
check_rc "$KX" summary "$TMP/fiforun"; expect_err "run.json: is a FIFO"
rm -f "$TMP/fifo.yaml" "$TMP/fifo.csv" "$TMP/fiforun/run.json"

# ---- must refuse: broken assets (KNEEXO_ASSETS at a temporary copy) ----
# refuse_assets NAME TEXT: `kneexo model` and `kneexo run` exit 2 naming TEXT
refuse_assets() {
  A="$TMP/assets_$1"
  check_rc env KNEEXO_ASSETS="$A" "$KX" model; expect_err "$2"
  check_rc env KNEEXO_ASSETS="$A" "$KX" run --out "$OUT" --quiet; expect_err "$2"
  check_rc env KNEEXO_ASSETS="$A" "$KX" validate sessions/examples/paper.yaml; expect_err "$2"
  no_run_dir "assets $1"
}
copy_assets() { rm -rf "$TMP/assets_$1"; cp -r assets "$TMP/assets_$1"; echo "$TMP/assets_$1"; }
# not closed: the first face of the rod removed
A=$(copy_assets open)
awk '/^f / && !done { done = 1; next } { print }' assets/meshes/rod.obj > "$A/meshes/rod.obj"
refuse_assets open "$A/meshes/rod.obj: mesh is not closed"
# not a mesh at all: text
A=$(copy_assets text)
printf 'this is a note, not a mesh\n' > "$A/meshes/rod.obj"
refuse_assets text "$A/meshes/rod.obj: not a mesh"
# binary garbage
A=$(copy_assets garbage)
cp "$BI/garbage.bin" "$A/meshes/coupler.obj"
refuse_assets garbage "$A/meshes/coupler.obj: "
# a directory where the mesh should be
A=$(copy_assets dir)
rm "$A/meshes/tibia.obj"; mkdir "$A/meshes/tibia.obj"
refuse_assets dir "$A/meshes/tibia.obj: is a directory"
# missing
A=$(copy_assets missing)
rm "$A/meshes/link6.obj"
refuse_assets missing "$A/meshes/link6.obj: "
# an empty mesh file
A=$(copy_assets empty)
: > "$A/meshes/rocker3.obj"
refuse_assets empty "$A/meshes/rocker3.obj: "
# the model file: a NaN density, an unknown key, garbage
A=$(copy_assets modelnan)
sed 's/mesh: rod.obj,         density_kg_m3: 2700/mesh: rod.obj, density_kg_m3: .nan/' \
  assets/kneexo-model.yaml > "$A/kneexo-model.yaml"
ln=$(grep -n 'mesh: rod.obj, density_kg_m3: .nan' "$A/kneexo-model.yaml" | cut -d: -f1)
[ -n "$ln" ] && ok || bad "could not break the model file"
refuse_assets modelnan "$A/kneexo-model.yaml:$ln:[0-9]*: elements\[2\].density_kg_m3"
A=$(copy_assets modelgarbage)
cp "$BI/garbage.bin" "$A/kneexo-model.yaml"
refuse_assets modelgarbage "$A/kneexo-model.yaml:1:1: "

# Mesh files that crash or hang assimp 5.2 itself (found by fuzz_mesh_load):
# an OFF file that trips an internal assertion (abort), an OFF file read out
# of bounds (SIGSEGV), a PLY header that never finishes parsing (hang).
# kneexo must refuse them with exit 2 too: io/kx_mesh_load.c accepts only
# .obj and .stl (KX_BADINPUT_STRICT=0 turns a failure here into a note).
for f in assimp_assert.off assimp_segv.off assimp_hang.ply; do
  A=$(copy_assets "$f")
  cp "$BI/$f" "$A/meshes/$f"
  sed "s/mesh: rod.obj,/mesh: $f,/" assets/kneexo-model.yaml > "$A/kneexo-model.yaml"
  timeout "$KX_HANG_S" env KNEEXO_ASSETS="$A" "$KX" model >"$TMP/out" 2>"$TMP/err"; rc=$?
  if [ "$rc" = 2 ] && grep -q "$A/meshes/$f" "$TMP/err"; then ok
  elif [ "${KX_BADINPUT_STRICT:-1}" = 1 ]; then bad "assimp case $f: exit $rc"
  else
    case $rc in 124) what="hangs (killed after $KX_HANG_S s)";; 13[0-9]|1[4-9][0-9]) what="crashes (signal $((rc-128)))";; *) what="exits $rc";; esac
    echo "KNOWN BUG (reported): kneexo model $what on tests/badinput/$f (inside assimp)"
  fi
done

# ---- must accept: one script in six spellings, identical samples ----
P="$TMP/plain"
mkdir -p "$P"
cp "$BI/accept_plain.yaml" "$P/plain.yaml"
printf '\357\273\277' > "$P/bom.yaml"; cat "$BI/accept_plain.yaml" >> "$P/bom.yaml"
sed 's/$/\r/' "$BI/accept_plain.yaml" > "$P/crlf.yaml"
printf '\357\273\277' > "$P/bom_crlf.yaml"; cat "$P/crlf.yaml" >> "$P/bom_crlf.yaml"
cp "$BI/accept_flow.yaml" "$BI/accept_comments.yaml" "$BI/accept_reordered.yaml" "$P/"
# the spellings really differ from the plain file
[ "$(head -c3 "$P/bom.yaml" | od -An -tx1 | tr -d ' ')" = efbbbf ] && ok || bad "no BOM written"
grep -q "$(printf '\r')" "$P/crlf.yaml" && ok || bad "no CR written"
for f in bom crlf bom_crlf accept_flow accept_comments accept_reordered; do
  cmp -s "$P/plain.yaml" "$P/$f.yaml" && bad "$f.yaml equals the plain script" || ok
done
run_one() { # NAME: validates and runs $P/NAME.yaml into $P/NAME.out
  expect_rc 0 timeout "$KX_HANG_S" "$KX" validate "$P/$1.yaml"
  expect_out "valid: session 'accept', 2 phases, 6.7 s, patient 1.76 m 80.0 kg"
  expect_rc 0 timeout "$KX_HANG_S" "$KX" run "$P/$1.yaml" --out "$P/$1.out" --quiet
  d=$(runs_in "$P/$1.out" 2>/dev/null | head -1)
  if [ -n "$d" ] && [ -s "$P/$1.out/$d/samples.csv" ]; then
    cp "$P/$1.out/$d/samples.csv" "$P/$1.samples.csv"
    cp "$P/$1.out/$d/events.csv" "$P/$1.events.csv"
    grep -q '"status":	"complete"' "$P/$1.out/$d/run.json" && ok || bad "$1: run not complete"
    ok
  else bad "$1: no samples.csv"; fi
}
run_one plain
# the plain run is the script's (6.7 s at 100 Hz: 671 samples), not a default
rows=$(($(wc -l < "$P/plain.samples.csv") - 1))
[ "$rows" = 671 ] && ok || bad "plain run has $rows samples, want 671"
grep -q '^3.7000,phase_start,"brisk"' "$P/plain.events.csv" && ok || bad "plain run lacks its second phase"
for f in bom crlf bom_crlf accept_flow accept_comments accept_reordered; do
  run_one "$f"
  cmp "$P/plain.samples.csv" "$P/$f.samples.csv" >/dev/null 2>&1 && ok || bad "$f: samples.csv differs from the plain script's"
  cmp "$P/plain.events.csv" "$P/$f.events.csv" >/dev/null 2>&1 && ok || bad "$f: events.csv differs from the plain script's"
done
# the parser's own accepted corpus validates as well
for f in "$SC"/good_*.yaml; do expect_rc 0 timeout "$KX_HANG_S" "$KX" validate "$f"; done
done_tests
