#!/bin/sh
# valgrind memcheck on one short session (`kneexo run` of the paper's case,
# 2.8 s) and on two refusals (a bad script, a broken mesh): no memory
# errors, no definite or indirect leaks.  Skipped with a note when valgrind
# is missing or the binary is built with AddressSanitizer (scripts/
# sanitize.sh runs this suite on such a build; ASan covers it there).
. "$(dirname "$0")/lib.sh"
if ! command -v valgrind >/dev/null 2>&1; then
  echo "note: valgrind not installed; valgrind.sh skipped"
  done_tests; exit $?
fi
if grep -qa '__asan_init' "$KX"; then
  echo "note: $KX is built with AddressSanitizer; valgrind.sh skipped"
  done_tests; exit $?
fi
# Debian's libhwy (Highway, loaded through ffmpeg's libavcodec -> libjxl)
# executes RDTSCP in a constructor (hwy::platform::TimerResolution) without
# asking CPUID; on a CPU (or VM) that does not advertise RDTSCP, valgrind
# 3.19 refuses the instruction and kneexo dies of SIGILL before main.  Then
# a one-function preload library stands in for that constructor's helper
# (nothing of kneexo's is replaced; libjxl is never used by `run`).
valgrind -q --log-file="$TMP/probe.vg" "$KX" version >/dev/null 2>&1 || {
  if grep -q 'TimerResolution' "$TMP/probe.vg" && grep -q 'SIGILL\|Illegal opcode\|nrecognised instruction' "$TMP/probe.vg"; then
    echo "note: valgrind cannot run libhwy's RDTSCP probe on this CPU; preloading a stand-in for hwy::platform::TimerResolution"
    printf 'unsigned long _ZN3hwy8platform15TimerResolutionEv(void) { return 1; }\n' > "$TMP/hwy_shim.c"
    if cc -shared -fPIC -O2 -o "$TMP/hwy_shim.so" "$TMP/hwy_shim.c"; then
      LD_PRELOAD="$TMP/hwy_shim.so${LD_PRELOAD:+:$LD_PRELOAD}"; export LD_PRELOAD
    else bad "cannot build the libhwy stand-in"; fi
  fi
  valgrind -q --log-file="$TMP/probe.vg" "$KX" version >/dev/null 2>&1 && ok ||
    { bad "valgrind cannot run $KX at all:"; head -n 30 "$TMP/probe.vg" >&2; }
}
VG="valgrind --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect --show-leak-kinds=definite,indirect --track-origins=yes --num-callers=30"

# vg_check NAME WANT_RC CMD...: runs CMD under memcheck; exit WANT_RC, a clean log
vg_check() {
  name=$1; want=$2; shift 2
  log="$TMP/$name.vg"
  $VG --log-file="$log" "$@" >"$TMP/out" 2>"$TMP/err"; rc=$?
  if [ "$rc" = 99 ]; then bad "$name: memcheck found errors or leaks:"; sed -n '/== [A-Z]/,$p' "$log" | head -n 80 >&2
  elif [ "$rc" != "$want" ]; then bad "$name: exit $rc (want $want): $(head -c 300 "$TMP/err")"
  else ok; fi
  grep -q 'ERROR SUMMARY: 0 errors' "$log" && ok || bad "$name: $(grep 'ERROR SUMMARY' "$log")"
  # absent when nothing leaked ("All heap blocks were freed")
  for kind in 'definitely lost' 'indirectly lost'; do
    if grep -q "$kind:" "$log"; then
      grep -q "$kind: 0 bytes" "$log" && ok || bad "$name: $(grep "$kind:" "$log")"
    else ok; fi
  done
}

vg_check run 0 "$KX" run sessions/examples/paper.yaml --out "$TMP/runs" --quiet
d="$TMP/runs/$(runs_in "$TMP/runs" 2>/dev/null | head -1)"
grep -q '"status":	"complete"' "$d/run.json" 2>/dev/null && ok || bad "valgrind run not complete"
rows=$(($(wc -l < "$d/samples.csv" 2>/dev/null || echo 1) - 1))
[ "$rows" = 561 ] && ok || bad "valgrind run has $rows samples, want 561"

# refusals free what they loaded
vg_check refuse_script 2 "$KX" validate tests/scripts/bad_duplicate_key.yaml
A="$TMP/assets"
cp -r assets "$A"
awk '/^f / && !done { done = 1; next } { print }' assets/meshes/rod.obj > "$A/meshes/rod.obj"
export KNEEXO_ASSETS="$A"
vg_check refuse_mesh 2 "$KX" run --out "$TMP/runs2" --quiet
expect_err "rod.obj: mesh is not closed"
unset KNEEXO_ASSETS
done_tests
