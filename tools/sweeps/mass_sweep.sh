#!/usr/bin/env bash
# Body mass off by -50 ... +80 % (docs/reproduction.md, "Mass sweep"; the brief asked +-20 %).
#
#   tools/sweeps/mass_sweep.sh [WIRESIM] [OUTDIR]      (from the repository root)
#
# WIRESIM defaults to $WIRESIM, else build/wiresim; OUTDIR (default out/sweeps) receives
# mass_sweep.md (the table of the report).
#
# Both controllers stay designed for the nominal Mp = 1.13 kg: only the plant's mass changes,
# through `--set robot.Mp=...` (the TWBMR block of diagrams/loop_smc.yaml and loop_pid.yaml;
# the SMC's equivalent control has its own Mp, smc.Mp, which stays 1.13, and the PID-LQR gains
# are numbers). Each run: the nominal 1 m step of x_d at t = 0, from rest upright, no delay, no
# noise, 20 s, rel_tol 1e-6, abs_tol 1e-8. Numbers from tools/sweeps/metrics.py: settling time
# (2 % band), overshoot and initial backing of x, peak |theta|, peak |Va| (on the 10 ms output
# grid; and from 50 ms after the step on, without the PID's derivative kick), x at 20 s, upright (reached 20 s, |theta| < pi/2 throughout).
set -euo pipefail
cd "$(dirname "$0")/../.."
W=${1:-${WIRESIM:-build/wiresim}}
OUT=${2:-out/sweeps}
mkdir -p "$OUT"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
{
  echo "| controller | plant Mp (kg) | change | settling (s) | overshoot (m) | backing (m) | peak tilt (rad) | peak Va (V) | peak Va after 50 ms (V) | x at 20 s (m) | upright |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
} > "$OUT/mass_sweep.md"
for ctrl in smc pid; do
  for pct in -50 -40 -20 -10 0 10 20 40 60 80; do
    mp=$(awk -v p="$pct" 'BEGIN{printf "%.4f", 1.13 * (1 + p / 100)}')
    rm -rf "$TMP/run"
    if "$W" run "diagrams/loop_$ctrl.yaml" -q -o "$TMP/run" --stop-time 20 --rel-tol 1e-6 \
         --abs-tol 1e-8 --set robot.Mp="$mp" >"$TMP/log" 2>&1; then
      m=$(tools/sweeps/metrics.py "$TMP/run/scope.csv" --stop 20)
      get() { sed "s/.* $1=\([^ ]*\).*/\1/" <<<" $m"; }
      if [[ $(get upright) == 1 ]]; then up=yes
      elif awk -v p="$(get peak_theta)" 'BEGIN{exit !(p >= 1.5707)}'; then up="no, falls at $(get end) s"
      else up="no, singular-gain Stop at $(get end) s (tilt $(get peak_theta))"; fi
      printf '| %s | %s | %+d %% | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$ctrl" "$mp" "$pct" \
        "$(get settle)" "$(get overshoot)" "$(get undershoot)" "$(get peak_theta)" \
        "$(get peak_va)" "$(get peak_va_late)" "$(get x_end)" "$up"
    else
      printf '| %s | %s | %+d %% | run failed (exit status %s) | | | | | | | |\n' "$ctrl" "$mp" "$pct" "$?"
    fi | tee -a "$OUT/mass_sweep.md"
  done
done
echo "wrote $OUT/mass_sweep.md"
