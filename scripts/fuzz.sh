#!/bin/sh
# Builds kneexo's libFuzzer targets (fuzz/, clang with
# -fsanitize=fuzzer,address,undefined, in build-fuzz) and runs each for a
# bounded time, starting from its seed corpus fuzz/corpus/TARGET/.  Fails if
# any target finds a crash, a leak, undefined behaviour, a timeout (one input
# over 25 s) or an out-of-memory; the input is left in
# BUILD/fuzz-artifacts/ and its log is printed.
#
#   KX_FUZZ_SECONDS   seconds per target (default 60)
#   KX_FUZZ_TARGETS   space-separated subset (default: all six)
#   KX_FUZZ_BUILD     build directory (default build-fuzz)
#   KX_FUZZ_JOBS      targets run at once (default: the number of cores)
#
# Inputs that reach new coverage go to BUILD/fuzz-corpus/TARGET/ (kept
# between runs of the same build directory, never into the repository).
# To reproduce a finding: BUILD/fuzz/TARGET BUILD/fuzz-artifacts/TARGET-crash-*
set -eu
cd "$(dirname "$0")/.."
SECS=${KX_FUZZ_SECONDS:-60}
BUILD=${KX_FUZZ_BUILD:-build-fuzz}
TARGETS=${KX_FUZZ_TARGETS:-"fuzz_script fuzz_model_file fuzz_mesh_load fuzz_mesh_check fuzz_gait_csv fuzz_study"}
JOBS=${KX_FUZZ_JOBS:-$(nproc)}
case $SECS in ''|*[!0-9]*) echo "fuzz.sh: KX_FUZZ_SECONDS must be a whole number of seconds" >&2; exit 2;; esac
for c in clang clang++; do
  command -v $c >/dev/null 2>&1 || { echo "fuzz.sh: $c not found (sh scripts/setup.sh installs it)" >&2; exit 2; }
done

t0=$(date +%s)
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
      -DCMAKE_CXX_COMPILER=clang++ -DKX_FUZZ=ON >/dev/null
cmake --build "$BUILD" --target kx_fuzz -j"$(nproc)" >"$BUILD/fuzz-build.log" 2>&1 || {
  cat "$BUILD/fuzz-build.log" >&2; echo "fuzz.sh: build failed" >&2; exit 1; }
echo "fuzz.sh: built in $(( $(date +%s) - t0 )) s; ${SECS} s per target, $JOBS at once"

mkdir -p "$BUILD/fuzz-artifacts" "$BUILD/fuzz-logs"
# run_one TARGET: fuzzes it for SECS seconds; exit status 0 when nothing was found
run_one() {
  t=$1
  mkdir -p "$BUILD/fuzz-corpus/$t"
  # the outer timeout only guards against a hang outside libFuzzer's own clock
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 \
  LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0" \
  timeout $((SECS + 300)) "$BUILD/fuzz/$t" -max_total_time="$SECS" -timeout=25 \
      -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$BUILD/fuzz-artifacts/$t-" \
      "$BUILD/fuzz-corpus/$t" "fuzz/corpus/$t" >"$BUILD/fuzz-logs/$t.log" 2>&1
}

fail=0
set -- $TARGETS
while [ $# -gt 0 ]; do
  pids=""; names=""
  i=0
  while [ $# -gt 0 ] && [ $i -lt "$JOBS" ]; do
    run_one "$1" & pids="$pids $!"; names="$names $1"
    shift; i=$((i + 1))
  done
  set -- $names "$@"
  for p in $pids; do
    t=$1; shift
    if wait "$p"; then
      runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$BUILD/fuzz-logs/$t.log")
      cov=$(grep -o 'cov: [0-9]*' "$BUILD/fuzz-logs/$t.log" | tail -1)
      echo "fuzz.sh: $t: ${runs:-?} inputs, $cov, nothing found"
    else
      rc=$?
      fail=1
      echo "fuzz.sh: $t: FOUND A PROBLEM (exit $rc); log $BUILD/fuzz-logs/$t.log:" >&2
      grep -v '^#[0-9]' "$BUILD/fuzz-logs/$t.log" | tail -n 60 >&2
      ls "$BUILD/fuzz-artifacts/$t-"* 2>/dev/null >&2 || true
    fi
  done
done
echo "fuzz.sh: done in $(( $(date +%s) - t0 )) s"
if [ "$fail" = 0 ]; then echo "fuzz: $(echo $TARGETS | wc -w) passed, 0 failed"; else
  echo "fuzz: $(( $(echo $TARGETS | wc -w) )) targets, some failed" >&2; fi
exit $fail
