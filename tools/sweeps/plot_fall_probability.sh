#!/usr/bin/env bash
# The noise Monte Carlo's fall probability against the noise amplitude, from the summaries of
# diagrams/sweeps/noise_pid.yaml and noise_smc.yaml (docs/reproduction.md, "the noise claim").
#
#   wiresim sweep diagrams/sweeps/noise_pid.yaml -o out/noise_pid
#   wiresim sweep diagrams/sweeps/noise_smc.yaml -o out/noise_smc
#   tools/sweeps/plot_fall_probability.sh out/noise_pid/summary.csv out/noise_smc/summary.csv \
#       [docs/figures/noise_fall_probability.png]
#
# The fall probability at an amplitude is the share of its runs whose status is `stopped`
# (ended by a Stop: a fall, or the SMC's singular-gain Stop). Prints the table (markdown) on
# stdout and writes the PNG (default docs/figures/noise_fall_probability.png) through gnuplot.
set -euo pipefail
[[ $# -ge 2 ]] || { sed -n '2,12p' "$0" >&2; exit 2; }
PID=$1 SMC=$2
OUT=${3:-docs/figures/noise_fall_probability.png}
command -v gnuplot >/dev/null || { echo "plot_fall_probability.sh: gnuplot not found" >&2; exit 2; }
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

# shares SUMMARY -> "amplitude stopped runs" lines, in the summary's order of amplitudes
shares() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i
                     if (!("noise" in col) || !("status" in col)) {
                       print FILENAME ": no noise or status column" > "/dev/stderr"; exit 2 }
                     next }
           { a = $col["noise"]; if (!(a in runs)) order[++n] = a
             ++runs[a]; if ($col["status"] == "stopped") ++fell[a] }
           END { for (k = 1; k <= n; ++k) printf "%s %d %d\n", order[k], fell[order[k]] + 0, runs[order[k]] }' "$1"
}
shares "$PID" > "$TMP/pid"
shares "$SMC" > "$TMP/smc"

row() { awk -v name="$1" '{ cells = cells sprintf(" %d/%d |", $2, $3) } END { print "| " name " |" cells }' "$2"; }
awk '{ head = head sprintf(" %.2f |", $1); rule = rule "---|" } END { print "| a |" head; print "|---|" rule }' "$TMP/pid"
row PID-LQR "$TMP/pid"
row SMC "$TMP/smc"

if gnuplot -e 'set terminal' 2>&1 | grep -qw pngcairo; then
  TERM_LINE='set terminal pngcairo noenhanced size 800,500 font "DejaVu Sans,11" linewidth 1.5'
else
  TERM_LINE='set terminal png size 800,500 font "DejaVu Sans,11"'
fi
gnuplot <<EOF
$TERM_LINE
set output "$OUT"
set title "Fall probability against measurement-noise amplitude (100 seed pairs each, 20 s, 1 m step)"
set xlabel "noise amplitude a (uniform on [-a, a], sample time 0.1 s)"
set ylabel "share of runs ended by a Stop (fall or singular gain)"
set grid
set yrange [-0.05:1.05]
set key bottom right
plot "$TMP/pid" using 1:(\$2/\$3) w lp title "PID-LQR", "$TMP/smc" using 1:(\$2/\$3) w lp title "SMC"
EOF
echo "wrote $OUT" >&2
