#!/usr/bin/env bash
# The largest feedback delay each controller tolerates (docs/reproduction.md, "Delay sweep").
#
#   tools/sweeps/delay_sweep.sh [WIRESIM] [OUTDIR]      (from the repository root)
#
# WIRESIM defaults to $WIRESIM, else build/wiresim; OUTDIR (default out/sweeps) receives
# delay_scan.csv (every run of the scan) and delay_limits.md (the table of the report).
#
# For each controller (diagrams/loop_smc.yaml, diagrams/loop_pid.yaml), each delay model on
# the fed-back x and theta (Pade: PadeDelay order 1, diagrams/feedback_path.yaml, as the
# paper's G_D; transport: TransportDelay, diagrams/feedback_path_transport.yaml through
# `--set feedback.file=...`) and each scenario (step: the nominal 1 m step of x_d at t = 0
# from rest upright; regulation: x_d = 0, from a tilt theta0 = 0.01 rad), a run of 20 s with
# `--set fb_delay=D` "tolerates" D when
#   - the run reaches t = 20 s (no fall |theta| = pi/2, no singular-gain Stop of the SMC), and
#   - over the last 2 s, |x - x_d| < 0.05 m and |theta| < 0.05 rad
# (tools/sweeps/metrics.py, ok=1). The script scans D = 0, 5, ..., 150 ms, takes the first
# failure D_hi and the scan point below it D_lo, and bisects [D_lo, D_hi] down to 1 ms. The
# limit printed is the largest tolerated delay found; the next column is the smallest failing
# one (the bracket, < 1 ms wide). The same is done for "stays upright" alone (the run reaches
# 20 s), since the PID-LQR's slow integral pole can leave x more than 5 cm short at 20 s
# without any instability. A tolerated (or upright) scan point above the first failure is
# listed as non-monotone. About 3 minutes on one core.
set -euo pipefail
cd "$(dirname "$0")/../.."
W=${1:-${WIRESIM:-build/wiresim}}
OUT=${2:-out/sweeps}
mkdir -p "$OUT"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
M=tools/sweeps/metrics.py
SCAN="$OUT/delay_scan.csv"
echo "controller,delay_model,scenario,delay_s,ok,upright,end,peak_theta,peak_va,tail_x,tail_theta" > "$SCAN"

# run CTRL KIND SCEN D -> prints "ok upright" (each 0/1); appends the run to the scan CSV
run() {
  local ctrl=$1 kind=$2 scen=$3 d=$4 args=()
  [[ $kind == transport ]] && args+=(--set feedback.file=feedback_path_transport.yaml)
  if [[ $scen == step ]]; then args+=(--set x_step=1 --set theta0=0)
  else args+=(--set x_step=0 --set theta0=0.01); fi
  local dir="$TMP/run"
  rm -rf "$dir"
  if ! "$W" run "diagrams/loop_$ctrl.yaml" -q -o "$dir" --stop-time 20 --rel-tol 1e-6 \
       --abs-tol 1e-8 --set fb_delay="$d" "${args[@]}" >"$TMP/log" 2>&1; then
    echo "$ctrl,$kind,$scen,$d,0,0,failed,,,," >> "$SCAN"; echo "0 0"; return
  fi
  local m; m=$("$M" "$dir/scope.csv" --stop 20)
  local ok up end pt pv tx tt
  ok=$(sed 's/.* ok=\([0-9]\).*/\1/' <<<"$m")
  up=$(sed 's/.* upright=\([0-9]\).*/\1/' <<<"$m")
  end=$(sed 's/^end=\([^ ]*\).*/\1/' <<<"$m")
  pt=$(sed 's/.* peak_theta=\([^ ]*\).*/\1/' <<<"$m")
  pv=$(sed 's/.* peak_va=\([^ ]*\).*/\1/' <<<"$m")
  tx=$(sed 's/.* tail_x=\([^ ]*\).*/\1/' <<<"$m")
  tt=$(sed 's/.* tail_theta=\([^ ]*\).*/\1/' <<<"$m")
  echo "$ctrl,$kind,$scen,$d,$ok,$up,$end,$pt,$pv,$tx,$tt" >> "$SCAN"
  echo "$ok $up"
}

{
  echo "| controller | delay model | scenario | tolerates (ok) up to | first not ok | stays upright up to | first fall | non-monotone (scan) |"
  echo "|---|---|---|---|---|---|---|---|"
} > "$OUT/delay_limits.md"

# bisect CTRL KIND SCEN FIELD LO HI: FIELD 1 = ok, 2 = upright; prints "lo hi" (< 1 ms apart)
bisect() {
  local lo=$5 hi=$6 mid r
  while awk -v a="$lo" -v b="$hi" 'BEGIN{exit !(b - a > 0.001)}'; do
    mid=$(awk -v a="$lo" -v b="$hi" 'BEGIN{printf "%.5f", (a + b) / 2}')
    r=$(run "$1" "$2" "$3" "$mid")
    if [[ $(cut -d' ' -f"$4" <<<"$r") == 1 ]]; then lo=$mid; else hi=$mid; fi
  done
  echo "$lo $hi"
}
ms_of() { awk -v a="$1" 'BEGIN{printf "%.1f ms", a*1000}'; }

for ctrl in smc pid; do
  for kind in pade transport; do
    for scen in step regulation; do
      lo1=""; hi1=""; lo2=""; hi2=""; again=""
      for ms in $(seq 0 5 150); do
        d=$(awk -v m="$ms" 'BEGIN{printf "%.4f", m/1000}')
        r=$(run "$ctrl" "$kind" "$scen" "$d")
        ok=${r% *}; up=${r#* }
        if [[ -z $hi1 ]]; then if [[ $ok == 1 ]]; then lo1=$d; else hi1=$d; fi
        elif [[ $ok == 1 ]]; then again="${again:+$again }ok@${ms}ms"; fi
        if [[ -z $hi2 ]]; then if [[ $up == 1 ]]; then lo2=$d; else hi2=$d; fi
        elif [[ $up == 1 ]]; then again="${again:+$again }up@${ms}ms"; fi
      done
      cols=()
      for pair in "$lo1:$hi1:1" "$lo2:$hi2:2"; do
        IFS=: read -r lo hi f <<<"$pair"
        if [[ -z $lo ]]; then cols+=("none" "0 ms")
        elif [[ -z $hi ]]; then cols+=(">= 150 ms" "none to 150 ms")
        else read -r lo hi < <(bisect "$ctrl" "$kind" "$scen" "$f" "$lo" "$hi")
             cols+=("$(ms_of "$lo")" "$(ms_of "$hi")"); fi
      done
      echo "| $ctrl | $kind | $scen | ${cols[0]} | ${cols[1]} | ${cols[2]} | ${cols[3]} | ${again:-none} |" \
        | tee -a "$OUT/delay_limits.md"
    done
  done
done
echo "wrote $OUT/delay_limits.md and $SCAN"
