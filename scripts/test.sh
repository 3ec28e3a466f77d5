#!/bin/sh
# Runs kneexo's whole test suite: a clean configure with warnings as
# errors, the build, and every ctest.  Installs missing Debian packages first
# (through scripts/setup.sh) when run as root on a machine that lacks them.
set -eu
cd "$(dirname "$0")/.."
KX_ROOT=$(pwd); KX_T0=$(date +%s)   # issue 6: stage timings (see the end)
if ! sh scripts/setup.sh --check >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ]; then sh scripts/setup.sh; else
    echo "test.sh: missing packages; run 'sh scripts/setup.sh' as root" >&2; exit 2; fi
fi
BUILD=${KX_TEST_BUILD:-build-test}
# The sanitizer suite and bounded fuzzing run as ctests (sanitizer_suite,
# fuzz_bounded); KX_TEST_SANITIZE=0 or KX_TEST_FUZZ=0 leaves one out for a
# quick local run.  CI runs both, KX_FUZZ_SECONDS (default 60) per target.
SAN=ON; FUZ=ON
[ "${KX_TEST_SANITIZE:-1}" = 0 ] && SAN=OFF
[ "${KX_TEST_FUZZ:-1}" = 0 ] && FUZ=OFF
export KX_FUZZ_SECONDS=${KX_FUZZ_SECONDS:-60}
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKX_WERROR=ON \
      -DKX_CI_SANITIZE=$SAN -DKX_CI_FUZZ=$FUZ >/dev/null
cmake --build "$BUILD" -j"$(nproc)"
cd "$BUILD"
rc=0
ctest --output-on-failure -j"$(nproc)" --timeout 1500 || rc=$?
[ "$rc" = 0 ] || sh "$KX_ROOT/scripts/ctest-failures.sh" .
echo "test.sh: done in $(( $(date +%s) - KX_T0 )) s"
exit $rc
