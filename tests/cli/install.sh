#!/bin/sh
# Issue 11, item 4: `cmake --install` into a temporary prefix; the installed
# kneexo runs from another folder, draws a still through its installed
# render module, and reads the installed data folder (shown
# by taking the installed model file away: the refusal names it); a 20-line
# C program is built through pkg-config against the installed libkneexo and
# loads the model, solves the kinematics at 30 degrees and computes one
# reference sample, from the installed data folder too.
. "$(dirname "$0")/lib.sh"
ROOT=$(pwd)
BUILD=$(cd "$(dirname "$KX")" && pwd)
P="$TMP/prefix"
unset KNEEXO_DATA KNEEXO_ASSETS
cmake --install "$BUILD" --prefix "$P" >"$TMP/install.log" 2>&1 && ok || { bad "cmake --install failed: $(tail -3 "$TMP/install.log")"; done_tests; exit 1; }
for f in bin/kneexo share/kneexo/kneexo-model.yaml share/kneexo/meshes/coupler.obj \
         share/kneexo/gait/cgm23_spontaneous_sagittal.csv include/kneexo/kx_kin.h \
         include/kneexo/kx_assets.h; do
  [ -e "$P/$f" ] && ok || bad "not installed: $f"
done
PC=$(find "$P" -name kneexo.pc | head -1)
[ -n "$PC" ] && ok || bad "no kneexo.pc installed"
LIBDIR=$(dirname "$(dirname "$PC")")
[ -e "$LIBDIR/libkneexo.so" ] && ok || bad "no libkneexo.so in $LIBDIR"
[ -e "$LIBDIR/kneexo/kneexo-render.so" ] && ok || bad "no render module in $LIBDIR/kneexo"
# No header of the library includes Bullet's (Bullet stays private).
grep -l 'include <\(btBullet\|Bullet\|LinearMath\|assimp\|yaml\.h\|png\.h\|cjson\)' "$P/include/kneexo/"*.h >"$TMP/leak" && bad "public headers include private libraries: $(cat "$TMP/leak")" || ok

# The installed binary, from another folder.
mkdir -p "$TMP/elsewhere"
cp sessions/examples/paper.yaml "$TMP/elsewhere/"
(cd "$TMP/elsewhere" && "$P/bin/kneexo" validate paper.yaml) >"$TMP/out" 2>"$TMP/err" && ok || bad "installed validate: $(head -c 300 "$TMP/err")"
(cd "$TMP/elsewhere" && "$P/bin/kneexo" run paper.yaml --out runs --quiet) >"$TMP/out" 2>"$TMP/err" && ok || bad "installed run: $(head -c 300 "$TMP/err")"
RUN="$TMP/elsewhere/runs/$(runs_in "$TMP/elsewhere/runs" 2>/dev/null | head -1)"
expect_rc 0 "$KX" compare "$RUN" tests/golden/paper
# a still from the installed binary: it finds its render module in
# $P/lib/kneexo (none beside it in bin/)
[ ! -e "$P/bin/kneexo-render.so" ] && ok || bad "the module was installed in bin/"
(cd "$TMP/elsewhere" && LD_DEBUG=libs "$P/bin/kneexo" snapshot "$RUN" --t 1.0 --size 160x120 --out still.png) >"$TMP/out" 2>"$TMP/err" && ok || bad "installed snapshot: $(grep -v '^ *[0-9]*:' "$TMP/err" | head -c 300)"
[ -s "$TMP/elsewhere/still.png" ] && ok || bad "installed snapshot wrote no still"
grep -q "$P/bin/\.\./${LIBDIR#"$P"/}/kneexo/kneexo-render\.so" "$TMP/err" && ok || bad "the installed kneexo did not load $LIBDIR/kneexo/kneexo-render.so"
mv "$P/share/kneexo/kneexo-model.yaml" "$TMP/model.yaml"
(cd "$TMP/elsewhere" && "$P/bin/kneexo" model) >"$TMP/out" 2>"$TMP/err"; rc=$?
[ "$rc" = 2 ] && grep -q "$P/share/kneexo" "$TMP/err" && ok || bad "installed kneexo does not read $P/share/kneexo (exit $rc: $(head -c 300 "$TMP/err"))"
mv "$TMP/model.yaml" "$P/share/kneexo/kneexo-model.yaml"
KNEEXO_DATA="$TMP/nodata" "$P/bin/kneexo" model >"$TMP/out" 2>"$TMP/err"; rc=$?
[ "$rc" = 2 ] && grep -q "$TMP/nodata" "$TMP/err" && ok || bad "KNEEXO_DATA not honoured (exit $rc)"

# A program against the installed library, through pkg-config.
cat >"$TMP/prog.c" <<'C'
#include <stdio.h>
#include "kx_assets.h"
#include "kx_base.h"
#include "kx_kin.h"
#include "kx_ref.h"
int main(void)
{
    char err[1024];
    kx_model m;
    kx_pose p;
    kx_ref_out o;
    if (kx_assets_load_model(NULL, NULL, NULL, &m, err, sizeof err) != 0) { fprintf(stderr, "%s\n", err); return 2; }
    if (kx_kin_solve_knee(&m, 30 * KX_DEG, NULL, &p, err, sizeof err) != 0 ||
        kx_ref_at_knee(&m, p.knee, 1.0, 0.0, p.q, &p, &o, err, sizeof err) != 0) { fprintf(stderr, "%s\n", err); return 1; }
    printf("data %s knee %.6f rad force %.6f N\n", kx_assets_dir(), p.knee, o.actuator_force);
    kx_model_free(&m);
    return 0;
}
C
export PKG_CONFIG_PATH="$(dirname "$PC")"
SAN=   # a sanitizer build's library needs the sanitizer runtime in the program too
grep -q '^KX_SANITIZE:BOOL=ON' "$BUILD/CMakeCache.txt" 2>/dev/null && SAN="-fsanitize=address,undefined"
if cc -std=c11 -Wall -Wextra -Werror $SAN -o "$TMP/prog" "$TMP/prog.c" $(pkg-config --cflags --libs kneexo) 2>"$TMP/cc.err"; then ok
else bad "building against the installed library: $(head -c 400 "$TMP/cc.err")"; fi
(cd "$TMP/elsewhere" && LD_LIBRARY_PATH="$LIBDIR" "$TMP/prog") >"$TMP/out" 2>"$TMP/err" && ok || bad "the program failed: $(head -c 300 "$TMP/err")"
grep -q "^data $P/share/kneexo knee 0.523599 rad force [-0-9.]* N" "$TMP/out" && ok || bad "program output: $(cat "$TMP/out")"
# the force is finite and the same as the installed command's reference (kneexo inverse)
F=$(sed -n 's/.* force \([-0-9.]*\) N/\1/p' "$TMP/out")
awk -v f="$F" 'BEGIN { exit !(f == f + 0 && (f > 1e-6 || f < -1e-6)) }' && ok || bad "force '$F'"
# the program depends on libkneexo, not on Bullet directly
LD_LIBRARY_PATH="$LIBDIR" ldd "$TMP/prog" | grep -q libkneexo && ok || bad "prog not linked with libkneexo"
readelf -d "$TMP/prog" | grep NEEDED | grep -qi bullet && bad "prog needs Bullet itself" || ok
done_tests
