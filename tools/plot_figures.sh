#!/usr/bin/env bash
# The paper's Figures 2, 5, 6, 7 and 8 as PNGs, from the diagrams run by wiresim (gnuplot).
#
# Regenerate the committed figures (from the repository root, after tools/demo.sh, which
# builds build/wiresim):
#
#   tools/plot_figures.sh                      # build/wiresim, PNGs into docs/figures/
#   tools/plot_figures.sh WIRESIM [OUTDIR]     # another binary ($WIRESIM works too) or dir
#
# The Scope CSVs of every run are kept in $RUNDIR (default out/figures/<figure>/). Needs bash,
# gnuplot (Debian: gnuplot-nox; the pngcairo terminal if present, else png) and nothing else.
# Takes a few seconds. Files written (docs/reproduction.md shows and discusses each):
#
#   fig2_open_loop.png     Figure 2: x and theta, open loop from theta0 = 0.05 rad, Va = 0:
#                          TWBMR block, Figure 1's elementary-block plant, linear model (3)
#   fig5_nominal.png       Figure 5: x, xdot, theta, thetadot (and Va), SMC against PID-LQR,
#                          1 m step of x_d at t = 0 (diagrams/fig5_nominal.yaml)
#   fig6_lyapunov.png      Figure 6: V_x = 0.5 s_x^2, V_theta = 0.5 s_theta^2 and
#                          V_S = 0.5 S^2, log scale (diagrams/fig6_lyapunov.yaml)
#   fig7_delay.png         Figure 7: feedback delay G_D(s) = (-s + 21.46)/(s + 21.46), 1 m
#                          step (diagrams/fig7_delay_smc.yaml, fig7_delay_pid.yaml)
#   fig7_delay_regulation.png  the same G_D without the step, from theta0 = 0.01 rad
#                          (--set x_step=0 --set theta0=0.01)
#   fig8_noise.png         Figure 8: uniform noise on [-0.5, 0.5] on the fed-back x and theta
#                          (diagrams/fig8_noise_smc.yaml, fig8_noise_pid.yaml)
#   fig8_noise_0.05.png    the same with the noise range cut to [-0.05, 0.05]
#
# Each closed-loop figure has one panel per state (x, xdot, theta, thetadot) plus Va, the
# SMC in blue, the PID-LQR in red, x_d dashed; a run that ends early ended at a fall
# (|theta| = pi/2) or at the SMC's singular-gain Stop, and the title says so.
set -euo pipefail
cd "$(dirname "$0")/.."
W=${1:-${WIRESIM:-build/wiresim}}
OUT=${2:-docs/figures}
RUNDIR=${RUNDIR:-out/figures}
mkdir -p "$OUT" "$RUNDIR"
command -v gnuplot >/dev/null || { echo "plot_figures.sh: gnuplot not found" >&2; exit 2; }
[[ -x $W ]] || { echo "plot_figures.sh: no wiresim at $W (build it: tools/demo.sh)" >&2; exit 2; }
if gnuplot -e 'set terminal' 2>&1 | grep -qw pngcairo; then
  TERM_LINE='set terminal pngcairo noenhanced size 1100,920 font "DejaVu Sans,11" linewidth 1.5'
else
  TERM_LINE='set terminal png size 1100,920 font "DejaVu Sans,11"'
fi
M=tools/sweeps/metrics.py

# sim NAME DIAGRAM [wiresim run args...]: run into $RUNDIR/NAME
sim() {
  local name=$1 diagram=$2; shift 2
  rm -rf "${RUNDIR:?}/$name"
  "$W" run "$diagram" -q -o "$RUNDIR/$name" "$@"
}
# last time in a CSV
tend() { tail -n 1 "$1" | cut -d, -f1; }
# "falls at T s" or "up to T s"
fate() { # CSV STOP
  awk -v t="$(tend "$1")" -v s="$2" 'BEGIN{ if (t >= s - 1e-9) printf "up for %g s", s;
    else printf "run ends at %.3g s", t }'
}

# numbers of one run for the text panel: CSV
numbers() {
  "$M" "$1" --stop 10 | tr ' ' '\n' | awk -F= '
    /^end=/ {e=$2} /^settle=/ {st=$2} /^overshoot=/ {o=$2} /^peak_theta=/ {pt=$2}
    /^peak_va=/ {pv=$2} /^peak_va_late=/ {pl=$2} /^upright=/ {u=$2}
    END { printf "%s, settling (2 %%) %s s,\\n    overshoot %s m, peak |theta| %s rad,\\n    peak |Va| %s V (%s V after 50 ms)",
          (u == 1 ? "up for 10 s" : "run ends at " e " s"), (st == "nan" ? "none" : st), o, pt, pv, pl }'
}

# closed-loop figure: PNG TITLE SMC_CSV PID_CSV [XMAX] [VA_RANGE] [KEY_POSITION]
plot_loops() {
  local png=$1 title=$2 smc=$3 pid=$4 xmax=${5:-*} varange=${6:-*:*} keypos=${7:-top right}
  gnuplot <<EOF
$TERM_LINE
set output "$png"
set datafile separator ","
set key autotitle columnhead
set grid
set key $keypos box opaque
set xrange [0:$xmax]
set multiplot layout 3,2 title "$title" font ",13"
set style line 1 lc rgb "#1f4fb4" lw 1.5
set style line 2 lc rgb "#d62728" lw 1.5
set style line 3 lc rgb "#555555" lw 1 dt 2
set xlabel "time t (s)"
set title "position x"
set ylabel "x (m)"
plot "$smc" using 1:3 w l ls 1 title "SMC", "$pid" using 1:3 w l ls 2 title "PID-LQR", \
     "$smc" using 1:2 w l ls 3 title "x_d"
set title "velocity xdot"
set ylabel "xdot (m/s)"
plot "$smc" using 1:4 w l ls 1 title "SMC", "$pid" using 1:4 w l ls 2 title "PID-LQR"
set title "tilt theta (from upright)"
set ylabel "theta (rad)"
plot "$smc" using 1:5 w l ls 1 title "SMC", "$pid" using 1:5 w l ls 2 title "PID-LQR"
set title "tilt rate thetadot"
set ylabel "thetadot (rad/s)"
plot "$smc" using 1:6 w l ls 1 title "SMC", "$pid" using 1:6 w l ls 2 title "PID-LQR"
set title "motor voltage Va (on the 10 ms output grid; range [$varange])"
set ylabel "Va (V)"
set yrange [$varange]
plot "$smc" using 1:7 w l ls 1 title "SMC", "$pid" using 1:7 w l ls 2 title "PID-LQR"
unset title; unset border; unset tics; unset xlabel; unset ylabel; unset grid; unset key
set yrange [0:1]; set xrange [0:1]
set label 1 "measured (tools/sweeps/metrics.py):\n\nSMC: $(numbers "$smc")\n\nPID-LQR: $(numbers "$pid")" at graph 0.02,0.8 left font ",11"
plot NaN notitle
unset multiplot
EOF
}

# Figure 2 -----------------------------------------------------------------------------------
sim fig2 diagrams/fig2_open_loop.yaml
f=$RUNDIR/fig2/scope.csv
gnuplot <<EOF
$TERM_LINE
set terminal $(sed 's/^set terminal //; s/size [0-9]*,[0-9]*/size 1200,600/' <<<"$TERM_LINE")
set output "$OUT/fig2_open_loop.png"
set datafile separator ","
set grid
set key top left box opaque
set multiplot layout 1,2 title "Figure 2: open loop from theta(0) = 0.05 rad, Va = 0 (diagrams/fig2_open_loop.yaml)" font ",13"
set xlabel "time t (s)"
set title "position x"
set ylabel "x (m)"
plot "$f" using 1:2 w l lw 3 lc rgb "#1f4fb4" title "nonlinear (TWBMR block)", \
     "$f" using 1:4 w l lw 1.5 dt 2 lc rgb "#ff9900" title "nonlinear (Figure 1 blocks)", \
     "$f" using 1:6 w l lw 1.5 lc rgb "#2ca02c" title "linear model (3)"
set title "tilt theta (from upright); |theta| = pi/2 is lying flat"
set ylabel "theta (rad)"
set logscale y
set yrange [0.04:30]
set key top left
plot "$f" using 1:3 w l lw 3 lc rgb "#1f4fb4" title "nonlinear (TWBMR block)", \
     "$f" using 1:5 w l lw 1.5 dt 2 lc rgb "#ff9900" title "nonlinear (Figure 1 blocks)", \
     "$f" using 1:7 w l lw 1.5 lc rgb "#2ca02c" title "linear model (3)", \
     pi/2 w l lw 1 dt 3 lc rgb "#555555" title "pi/2"
unset multiplot
EOF

# Figure 5 -----------------------------------------------------------------------------------
sim fig5 diagrams/fig5_nominal.yaml
plot_loops "$OUT/fig5_nominal.png" \
  "Figure 5: nominal closed loop, 1 m step of x_d at t = 0 (diagrams/fig5_nominal.yaml)" \
  "$RUNDIR/fig5/smc.scope.csv" "$RUNDIR/fig5/pid.scope.csv" "*" "-700:700"

# Figure 6 -----------------------------------------------------------------------------------
sim fig6 diagrams/fig6_lyapunov.yaml
f=$RUNDIR/fig6/lyapunov.csv
gnuplot <<EOF
$TERM_LINE
set terminal $(sed 's/^set terminal //; s/size [0-9]*,[0-9]*/size 1200,650/' <<<"$TERM_LINE")
set output "$OUT/fig6_lyapunov.png"
set datafile separator ","
set grid
set key top right box opaque
set logscale y
set format y "1e%L"
set yrange [1e-12:1e3]
set xlabel "time t (s)"
set ylabel "V = 0.5 s^2 (surface units (m/s)^2, (rad/s)^2)"
set title "Figure 6: Lyapunov functions of the SMC, nominal run of Figure 5 (diagrams/fig6_lyapunov.yaml)\nS = s_theta - s_x is the surface the law drives to zero; once S = 0 (t = 1.25 s), s_x = s_theta: V_x and V_theta coincide, neither monotone" font ",12"
plot "$f" using 1:2 w l lw 3 lc rgb "#1f4fb4" title "V_x = 0.5 s_x^2, paper's (11)", \
     "$f" using 1:3 w l lw 1.5 dt 2 lc rgb "#d62728" title "V_theta = 0.5 s_theta^2, paper's (27)", \
     "$f" using 1:4 w l lw 2 lc rgb "#2ca02c" title "V_S = 0.5 S^2 (aggregated surface)"
EOF

# Figure 7 -----------------------------------------------------------------------------------
sim fig7_smc diagrams/fig7_delay_smc.yaml
sim fig7_pid diagrams/fig7_delay_pid.yaml
s=$RUNDIR/fig7_smc/smc.scope.csv; p=$RUNDIR/fig7_pid/pid.scope.csv
plot_loops "$OUT/fig7_delay.png" \
  "Figure 7: delay G_D = (-s+21.46)/(s+21.46) (0.0932 s) on fed-back x, theta; 1 m step\nSMC: $(fate "$s" 10) (falls); PID-LQR: $(fate "$p" 10) (falls)" "$s" "$p" 0.7 "-3000:3000" "top left"
sim fig7r_smc diagrams/fig7_delay_smc.yaml --set x_step=0 --set theta0=0.01
sim fig7r_pid diagrams/fig7_delay_pid.yaml --set x_step=0 --set theta0=0.01
s=$RUNDIR/fig7r_smc/smc.scope.csv; p=$RUNDIR/fig7r_pid/pid.scope.csv
plot_loops "$OUT/fig7_delay_regulation.png" \
  "Figure 7 without the step: G_D on the feedback, x_d = 0, theta(0) = 0.01 rad\nSMC: $(fate "$s" 10); PID-LQR: $(fate "$p" 10) (falls)" "$s" "$p"

# Figure 8 -----------------------------------------------------------------------------------
sim fig8_smc diagrams/fig8_noise_smc.yaml
sim fig8_pid diagrams/fig8_noise_pid.yaml
s=$RUNDIR/fig8_smc/smc.scope.csv; p=$RUNDIR/fig8_pid/pid.scope.csv
plot_loops "$OUT/fig8_noise.png" \
  "Figure 8: uniform noise on [-0.5, 0.5] (sample time 0.1 s) on fed-back x, theta; 1 m step\nSMC: $(fate "$s" 10) (singular-gain Stop); PID-LQR: $(fate "$p" 10) (falls)" "$s" "$p" 0.2 "-10000:10000" "top left"
small=()
for c in smc pid; do
  small=()
  for ch in noise_x noise_theta; do
    small+=(--set "$c.feedback.$ch.minimum=-0.05" --set "$c.feedback.$ch.maximum=0.05")
  done
  sim "fig8s_$c" "diagrams/fig8_noise_$c.yaml" "${small[@]}"
done
s=$RUNDIR/fig8s_smc/smc.scope.csv; p=$RUNDIR/fig8s_pid/pid.scope.csv
plot_loops "$OUT/fig8_noise_0.05.png" \
  "Figure 8 with the noise cut to [-0.05, 0.05] on fed-back x, theta; 1 m step\nSMC: $(fate "$s" 10); PID-LQR: $(fate "$p" 10)" "$s" "$p"

ls -l "$OUT"/*.png
