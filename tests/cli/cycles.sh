#!/bin/sh
# No cycle between files (README, "Layout"): take each kx_*.c/.cpp with its
# .h as one module and each #include "kx_*.h" as an edge to the module that
# header belongs to; the graph has no cycle.  (tests/cli/layers.sh checks the
# folders' direction; this checks the files inside and across them.)
. "$(dirname "$0")/lib.sh"
for l in physics io sessions render report studies app; do
  for f in $l/kx_*.c $l/kx_*.cpp $l/kx_*.h; do
    [ -f "$f" ] || continue
    m=${f%.*}
    for h in $(sed -n 's/^#include "\(kx_[A-Za-z0-9_]*\.h\)".*/\1/p' "$f"); do
      for l2 in physics io sessions render report studies app; do
        [ -f "$l2/$h" ] && [ "$l2/${h%.h}" != "$m" ] && echo "$m $l2/${h%.h}"
      done
    done
  done
done | sort -u > "$TMP/edges"
[ "$(wc -l < "$TMP/edges")" -gt 100 ] && ok || bad "only $(wc -l < "$TMP/edges") include edges found"
# depth-first search with an explicit stack; a gray node met again is a cycle
awk '
{ n[$1]++; adj[$1, n[$1]] = $2; node[$1] = 1; node[$2] = 1 }
END {
  for (s in node) {
    if (color[s]) continue
    sp = 1; stk[1] = s; it[1] = 0; color[s] = 1
    while (sp > 0) {
      v = stk[sp]; it[sp]++
      if (it[sp] <= n[v]) {
        w = adj[v, it[sp]]
        if (color[w] == 1) {
          path = w; for (k = sp; k >= 1 && stk[k] != w; k--) path = stk[k] " -> " path
          print "cycle: " w " -> " path; bad = 1
        } else if (!color[w]) { sp++; stk[sp] = w; it[sp] = 0; color[w] = 1 }
      } else { color[v] = 2; sp-- }
    }
  }
  exit bad
}' "$TMP/edges" > "$TMP/cycles" && ok || bad "include cycles between modules: $(head -5 "$TMP/cycles")"
# the check finds a cycle when there is one: one made up on top of the real edges
{ cat "$TMP/edges"; echo "physics/kx_base sessions/kx_script"; } > "$TMP/edges2"
awk '{ n[$1]++; adj[$1, n[$1]] = $2; node[$1] = 1; node[$2] = 1 }
END { for (s in node) { if (color[s]) continue; sp = 1; stk[1] = s; it[1] = 0; color[s] = 1
  while (sp > 0) { v = stk[sp]; it[sp]++
    if (it[sp] <= n[v]) { w = adj[v, it[sp]]
      if (color[w] == 1) found = 1
      else if (!color[w]) { sp++; stk[sp] = w; it[sp] = 0; color[w] = 1 } }
    else { color[v] = 2; sp-- } } }
  exit found ? 0 : 1 }' "$TMP/edges2" && ok || bad "the cycle check misses a made-up cycle"
done_tests
