#!/bin/sh
# The design study's trade (studies/design.yaml): peak actuator force against
# the stroke the session uses, one point per design, by rocker arm AB.
# usage: sh studies/plot_design.sh STUDY_DIR OUT.png
set -eu
. "$(dirname "$0")/plot_lib.sh"
sqlite3 "$D/study.sqlite" "select distinct \"design.AB_mm\" from variants order by 1" > "$T/ab"
PLOT=""; i=0
for ab in $(cat "$T/ab"); do
  i=$((i+1))
  sqlite3 -separator ' ' "$D/study.sqlite" \
    "select s.stroke_span_mm, s.peak_force_N
     from variants v join summary s using(variant_id)
     where v.\"design.AB_mm\" = $ab order by 1" > "$T/ab$i.dat"
  PLOT="$PLOT '$T/ab$i.dat' using 1:2 with points pt $((4 + i)) ps 1.4 title 'AB $ab mm',"
done
kx_plot <<GP
set title 'Design study: O moved ±10 mm in x and y, AB ±5 mm (1.70 m, 70 kg, limb load, 2 km/h)'
set xlabel 'stroke used in the session, max - min (mm)'
set key bottom left
set yrange [1800:$LIMIT * 1.06]
plot $PLOT $LIMIT_LINE 'device limit (a run there stopped)'
GP
