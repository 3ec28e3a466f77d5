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
done_tests() { echo "$((CHECKS-FAILS)) passed, $FAILS failed"; [ "$FAILS" = 0 ]; }
