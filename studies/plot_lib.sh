# The common part of the study plots (plot_design.sh, plot_population.sh),
# sourced by them after `set -eu`, with their arguments STUDY_DIR OUT.png.
# Sets D (the study folder), OUT (the PNG), T (a temporary folder, removed
# on exit), LIMIT (the device's force limit, N: the largest max_force_N of
# the study's summary), LIMIT_LINE (the gnuplot plot item of that limit,
# a title to follow), and kx_plot, which runs gnuplot with the shared
# preamble (terminal, output, force axis, grid) and then the lines on its
# standard input.
if [ $# -ne 2 ]; then
  echo "usage: sh $0 STUDY_DIR OUT.png" >&2
  exit 2
fi
D=$1; OUT=$2
T=$(mktemp -d "${TMPDIR:-/tmp}/kxplot.XXXXXX")
trap 'rm -rf "$T"' EXIT
LIMIT=$(sqlite3 "$D/study.sqlite" "select max(max_force_N) from summary")
LIMIT_LINE="$LIMIT with lines lw 2 dt 2 lc rgb '#555555' title"
kx_plot() {
  {
    echo "set term pngcairo size 900,560 enhanced font 'DejaVu Sans,11'"
    echo "set output '$OUT'"
    echo "set ylabel 'peak |actuator force| (N)'"
    echo "set grid"
    cat
  } | gnuplot
}
