# Shared helpers for the command-line tests (sourced; $1 of the test is the
# kneexo binary).
KX="$1"
FAILS=0
CHECKS=0
TMP=$(mktemp -d "${TMPDIR:-/tmp}/kxcli.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
ok()   { CHECKS=$((CHECKS+1)); }
bad()  { CHECKS=$((CHECKS+1)); FAILS=$((FAILS+1)); echo "FAIL: $*" >&2; }
# expect_rc CODE CMD... : the command exits with CODE
expect_rc() {
  want=$1; shift
  "$@" >"$TMP/out" 2>"$TMP/err"; got=$?
  if [ "$got" = "$want" ]; then ok; else bad "exit $got (want $want): $* :: $(head -c 300 "$TMP/err")"; fi
}
# expect_err TEXT : the last command's stderr contains TEXT
expect_err() { if grep -q -- "$1" "$TMP/err"; then ok; else bad "stderr lacks '$1': $(head -c 300 "$TMP/err")"; fi; }
expect_out() { if grep -q -- "$1" "$TMP/out"; then ok; else bad "stdout lacks '$1'"; fi; }
# runs_in DIR : the run directories in a runs folder (its `latest` symlink
# to the newest one skipped, as every scan of a runs folder does)
runs_in() { ls "$1" | grep -vx latest; }
# A hang guard, not a speed test: a command that runs longer than this is
# taken as hung.  Generous, so that a busy machine or a sanitizer build
# never trips it; a working command finishes far sooner.
KX_HANG_S=${KX_HANG_S:-600}
# wait_for SECONDS CMD... : polls CMD (every 0.05 s) until it succeeds;
# returns 1 if SECONDS pass first.  Tests wait for a condition this way,
# never for a fixed time.
wait_for() {
  wf_end=$(( $(date +%s) + $1 )); shift
  until "$@"; do
    [ "$(date +%s)" -ge "$wf_end" ] && return 1
    sleep 0.05
  done
}
# small_tmpfs DIR SIZE : mounts a SIZE tmpfs (e.g. 16k) on DIR, a disk that
# fills up; returns 1 (with a note) where that cannot be done (not root, no
# mount).  The caller umounts DIR.
small_tmpfs() {
  if [ "$(id -u)" = 0 ] && mkdir -p "$1" && mount -t tmpfs -o size="$2" tmpfs "$1" 2>/dev/null; then
    return 0
  fi
  echo "note: cannot mount a tmpfs on $1 here; its full-disk case skipped"
  return 1
}
done_tests() { echo "$((CHECKS-FAILS)) passed, $FAILS failed"; [ "$FAILS" = 0 ]; }
