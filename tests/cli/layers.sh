#!/bin/sh
# The layers (README, "Layout") depend one way only:
#   physics(0) <- io(1) <- sessions(2) <- render(3), report(3), studies(3) <- app(4)
# Every #include "kx_*.h" of a file in a layer names a header of the same
# layer or one below it (render, report and studies do not see each other), and every
# header included exists in exactly one layer.  One edge between layers of
# the same rank is allowed: report -> studies (the study page,
# report/kx_report_study.c, reads study.sqlite through studies/kx_studydb.h);
# studies includes nothing of report, so the edge stays one-way.
. "$(dirname "$0")/lib.sh"
rank() {
  case $1 in physics) echo 0;; io) echo 1;; sessions) echo 2;; render|report|studies) echo 3;; app) echo 4;; esac
}
where() {
  n=0; w=
  for l in physics io sessions render report studies app; do
    [ -f "$l/$1" ] && { n=$((n+1)); w=$l; }
  done
  [ "$n" = 1 ] && echo "$w"
}
for l in physics io sessions render report studies app; do
  r=$(rank $l)
  for f in $l/*.c $l/*.cpp $l/*.h; do
    [ -f "$f" ] || continue
    for h in $(sed -n 's/^#include "\(kx_[A-Za-z0-9_]*\.h\)".*/\1/p' "$f"); do
      w=$(where "$h")
      if [ -z "$w" ]; then bad "$f includes $h, which is in no layer (or in two)"; continue; fi
      rw=$(rank "$w")
      if [ "$rw" -gt "$r" ] || { [ "$rw" = "$r" ] && [ "$w" != "$l" ] && [ "$l:$w" != report:studies ]; }; then
        bad "$f ($l) includes $w/$h: against the layers"
      else ok; fi
    done
  done
done
done_tests
