#!/bin/sh
# Peak actuator force against patient height from a population study's
# database, with and without the limb load (studies/population.yaml).
# usage: sh studies/plot_population.sh STUDY_DIR OUT.png
set -eu
. "$(dirname "$0")/plot_lib.sh"
for ll in true false; do
  sqlite3 -separator ' ' "$D/study.sqlite" \
    "select v.\"patient.height_m\", s.peak_force_N, v.\"patient.mass_kg\", r.status = 'stopped'
     from variants v join summary s using(variant_id) join runs r using(variant_id)
     where v.\"patient.limb_load\" = '$ll' order by 1" > "$T/$ll.dat"
done
kx_plot <<GP
set title 'First session, 50 patients (MONICA BMI 27.9 ± 4.0): peak actuator force'
set xlabel 'patient height (m)'
set key top left horizontal
set yrange [0:$LIMIT * 1.22]
plot '$T/true.dat' using 1:2 with points pt 7 ps 1.1 lc rgb '#c0392b' title 'limb load', \
     '$T/false.dat' using 1:2 with points pt 5 ps 1.0 lc rgb '#2471a3' title 'no limb load', \
     $LIMIT_LINE 'device limit'
GP
