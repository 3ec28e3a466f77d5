#!/bin/sh
# Runs kneexo's whole ctest suite on an AddressSanitizer + UBSan build
# (-DKX_SANITIZE=ON: -fsanitize=address,undefined,float-cast-overflow --
# gcc's "undefined" leaves out casts of out-of-range doubles to integers --
# warnings as errors) in
# build-asan: every unit test and every tests/cli/*.sh against the
# sanitized kneexo.  Any memory error, leak or undefined behaviour stops the
# process that has it (halt_on_error), so its test fails.
#
#   KX_ASAN_BUILD   build directory (default build-asan)
set -eu
cd "$(dirname "$0")/.."
KX_ROOT=$(pwd)
BUILD=${KX_ASAN_BUILD:-build-asan}
t0=$(date +%s)
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKX_SANITIZE=ON -DKX_WERROR=ON >/dev/null
cmake --build "$BUILD" -j"$(nproc)"
t1=$(date +%s)
echo "sanitize.sh: built in $((t1 - t0)) s"
# detect_leaks: LeakSanitizer at exit; abort_on_error=0: exit with an error
# code (not SIGABRT) so ctest reports the test as failed, with the report.
# Leaks inside Mesa itself are not kneexo's: OSMesa 22.3 keeps the
# framebuffer that OSMesaMakeCurrent allocates after OSMesaDestroyContext
# (480 bytes per process that renders; the render tests hit it every time).
# Mesa is built without frame pointers, so LeakSanitizer's stacks for these
# stop inside libOSMesa; the suppression names the library.  kneexo's own
# allocations keep full stacks and stay checked.
cat > "$BUILD/lsan.supp" <<'SUPP'
leak:libOSMesa.so
SUPP
LSAN_OPTIONS="suppressions=$PWD/$BUILD/lsan.supp:print_suppressions=0"
case $BUILD in /*) LSAN_OPTIONS="suppressions=$BUILD/lsan.supp:print_suppressions=0";; esac
export LSAN_OPTIONS
ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export ASAN_OPTIONS UBSAN_OPTIONS
cd "$BUILD"
rc=0
ctest --output-on-failure -j"$(nproc)" --timeout 3000 || rc=$?
[ "$rc" = 0 ] || sh "$KX_ROOT/scripts/ctest-failures.sh" .
echo "sanitize.sh: tests ran in $(( $(date +%s) - t1 )) s"
exit $rc
