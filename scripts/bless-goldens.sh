#!/bin/sh
# Re-blesses the golden logs: builds kneexo if needed, runs every session of
# tests/golden/sessions.list with the repository's assets and default
# settings, and rewrites tests/golden/NAME/{samples.csv,events.csv,run.json}.
#
#   sh scripts/bless-goldens.sh [NAME ...]     (default: all of them)
#
# Environment: KX_BUILD (build directory, default build), KNEEXO (a kneexo
# binary to use instead of building).  $KNEEXO_ASSETS is ignored: goldens
# always come from the repository's assets/.
#
# Then REVIEW THE DIFF before committing (tests/golden/README.md):
#   git diff --stat tests/golden
#   git diff tests/golden/*/run.json tests/golden/*/events.csv
set -eu
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD=${KX_BUILD:-build}
if [ -z "${KNEEXO:-}" ]; then
  [ -f "$BUILD/CMakeCache.txt" ] || cmake -S . -B "$BUILD" >/dev/null
  cmake --build "$BUILD" -j"$(nproc)" --target kneexo >/dev/null
  KNEEXO="$ROOT/$BUILD/kneexo"
fi
unset KNEEXO_ASSETS
LIST=tests/golden/sessions.list
TMP=$(mktemp -d "${TMPDIR:-/tmp}/kxbless.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
grep -v '^[[:space:]]*\(#\|$\)' "$LIST" | while read -r name script every; do
  if [ $# -gt 0 ]; then
    want=0; for a in "$@"; do [ "$a" = "$name" ] && want=1; done
    [ "$want" = 1 ] || continue
  fi
  rc=0
  "$KNEEXO" run "$script" --out "$TMP/$name" --quiet 2>"$TMP/$name.err" || rc=$?
  if [ "$rc" != 0 ] && [ "$rc" != 3 ]; then   # 3: a safety stop (safety_demo)
    echo "bless-goldens: $name: kneexo run exited $rc" >&2; cat "$TMP/$name.err" >&2; exit 1
  fi
  run="$TMP/$name/$(ls "$TMP/$name" | grep -vx latest)"   # the run, not its latest link
  "$KNEEXO" compare --write-golden "$run" "tests/golden/$name" --every "$every" >/dev/null
  printf '%-14s %-42s exit %s  %6s bytes\n' "$name" "$script" "$rc" \
    "$(cat tests/golden/$name/* | wc -c)"
done
echo "Goldens written.  Review before committing:"
echo "  git diff --stat tests/golden"
echo "  git diff tests/golden/*/run.json tests/golden/*/events.csv"
