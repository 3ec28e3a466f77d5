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
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKX_WERROR=ON >/dev/null
cmake --build "$BUILD" -j"$(nproc)"
cd "$BUILD"
ctest --output-on-failure -j"$(nproc)" --timeout 1500

# ---- issue 6: the same suite under ASan+UBSan, then the fuzzers for a
# bounded time (KX_FUZZ_SECONDS per target, default 60).  KX_TEST_SANITIZE=0
# or KX_TEST_FUZZ=0 skips a stage for a quick local run; CI runs both.
cd "$KX_ROOT"; KX_T1=$(date +%s)
if [ "${KX_TEST_SANITIZE:-1}" != 0 ]; then sh scripts/sanitize.sh; fi
KX_T2=$(date +%s)
if [ "${KX_TEST_FUZZ:-1}" != 0 ]; then KX_FUZZ_SECONDS=${KX_FUZZ_SECONDS:-60} sh scripts/fuzz.sh; fi
KX_T3=$(date +%s)
echo "test.sh: build+ctest $((KX_T1 - KX_T0)) s, sanitize $((KX_T2 - KX_T1)) s, fuzz $((KX_T3 - KX_T2)) s, total $((KX_T3 - KX_T0)) s"
