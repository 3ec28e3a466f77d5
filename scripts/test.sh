#!/bin/sh
# Runs kneexo's whole test suite: a clean configure with warnings as
# errors, the build, and every ctest.  Installs missing Debian packages first
# (through scripts/setup.sh) when run as root on a machine that lacks them.
set -eu
cd "$(dirname "$0")/.."
if ! sh scripts/setup.sh --check >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ]; then sh scripts/setup.sh; else
    echo "test.sh: missing packages; run 'sh scripts/setup.sh' as root" >&2; exit 2; fi
fi
BUILD=${KX_TEST_BUILD:-build-test}
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKX_WERROR=ON >/dev/null
cmake --build "$BUILD" -j"$(nproc)"
cd "$BUILD"
ctest --output-on-failure -j"$(nproc)" --timeout 1500
