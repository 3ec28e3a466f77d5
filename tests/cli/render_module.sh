#!/bin/sh
# Issue 11, item 5: the commands that do not draw never load Mesa, LLVM,
# FreeType or X11.  The kneexo binary does not link them (ldd); a validate
# and a run load no OSMesa (LD_DEBUG=libs); a snapshot does (the render
# module, kneexo-render.so beside the binary, opened with dlopen), which
# shows the check can see it; a binary without its module refuses to draw
# with exit 1 and says what is missing, and still validates.
. "$(dirname "$0")/lib.sh"
BUILD=$(cd "$(dirname "$KX")" && pwd)
ldd "$KX" >"$TMP/ldd" 2>&1 && ok || bad "ldd failed: $(head -c 200 "$TMP/ldd")"
grep -q 'libc\.so' "$TMP/ldd" && ok || bad "ldd lists no libc: $(head -c 200 "$TMP/ldd")"
grep -iE 'libOSMesa|libLLVM|libX11|libfreetype|libavcodec' "$TMP/ldd" >"$TMP/hit" \
  && bad "kneexo links drawing libraries: $(cat "$TMP/hit")" || ok
[ -f "$BUILD/kneexo-render.so" ] && ok || bad "no kneexo-render.so beside $KX"
# the module exports its entry point only
nm -D --defined-only "$BUILD/kneexo-render.so" | awk '{ print $3 }' >"$TMP/syms"
[ "$(cat "$TMP/syms")" = kx_render_module_v1 ] && ok || bad "module exports: $(head -5 "$TMP/syms" | tr '\n' ' ')"

LD_DEBUG=libs "$KX" validate sessions/examples/paper.yaml >"$TMP/out" 2>"$TMP/dbg"; rc=$?
[ "$rc" = 0 ] && ok || bad "validate exit $rc"
n=$(grep -c OSMesa "$TMP/dbg"); [ "$n" = 0 ] && ok || bad "validate loads OSMesa ($n lines)"
grep -qi 'llvm\|freetype\|libX11\|kneexo-render' "$TMP/dbg" && bad "validate loads a drawing library" || ok
LD_DEBUG=libs "$KX" run sessions/examples/paper.yaml --out "$TMP/runs" --quiet >"$TMP/out" 2>"$TMP/dbg"; rc=$?
[ "$rc" = 0 ] && ok || bad "run exit $rc"
n=$(grep -c 'OSMesa\|kneexo-render' "$TMP/dbg"); [ "$n" = 0 ] && ok || bad "run loads OSMesa or the module ($n lines)"
RUN="$TMP/runs/$(runs_in "$TMP/runs" | head -1)"
# a snapshot draws: the module and OSMesa are loaded
LD_DEBUG=libs "$KX" snapshot "$RUN" --t 1.0 --size 160x120 --out "$TMP/s.png" >"$TMP/out" 2>"$TMP/dbg"; rc=$?
[ "$rc" = 0 ] && [ -s "$TMP/s.png" ] && ok || bad "snapshot exit $rc: $(grep -v '^ *[0-9]*:' "$TMP/dbg" | head -c 300)"
grep -q 'kneexo-render\.so' "$TMP/dbg" && ok || bad "snapshot did not load the module"
grep -q OSMesa "$TMP/dbg" && ok || bad "snapshot did not load OSMesa"

# A copy of the binary alone (no module beside it, none in ../lib/kneexo):
# the commands that draw fail with exit 1 naming the module; the others work.
mkdir -p "$TMP/alone/bin"
cp "$KX" "$TMP/alone/bin/kneexo"
expect_rc 0 "$TMP/alone/bin/kneexo" validate sessions/examples/paper.yaml
expect_rc 1 "$TMP/alone/bin/kneexo" snapshot "$RUN" --t 1.0 --out "$TMP/s2.png"
expect_err "render module kneexo-render.so is missing"
expect_err "$TMP/alone/bin/kneexo-render.so"
[ ! -e "$TMP/s2.png" ] && ok || bad "a still was written without the module"
expect_rc 1 "$TMP/alone/bin/kneexo" render "$RUN" --size 160x120 --out "$TMP/v.mp4"
expect_err "render module"
expect_rc 1 "$TMP/alone/bin/kneexo" run sessions/examples/paper.yaml --out "$TMP/runs2" --quiet --video
expect_err "render module"
# a file that is not a module is refused with the loader's reason, exit 1
echo "not a module" >"$TMP/alone/bin/kneexo-render.so"
expect_rc 1 "$TMP/alone/bin/kneexo" snapshot "$RUN" --t 1.0 --out "$TMP/s2.png"
expect_err "cannot load the render module"
done_tests
