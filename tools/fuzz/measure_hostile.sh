#!/usr/bin/env bash
# Runs every hostile input of hostile_inputs.py through `wiresim run` under /usr/bin/time -v,
# with a 120 s time limit and a 16 GB address-space limit, and prints one line per input:
# name, exit status, wall seconds, peak RSS in MB, and the first line of stderr.
#
#   tools/fuzz/measure_hostile.sh [WIRESIM_BINARY]   (default build/wiresim)
set -uo pipefail
cd "$(dirname "$0")/../.."
bin=$(realpath "${1:-build/wiresim}")
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
python3 tools/fuzz/hostile_inputs.py "$dir"
printf "%-24s %4s %8s %8s  %s\n" input exit wall_s peak_MB message
for f in "$dir"/*.yaml "$dir"/nested/top.yaml; do
  name=$(basename "$f" .yaml); [ "$name" = top ] && name=subsystems_1000_deep
  ( ulimit -v 16000000; exec /usr/bin/time -v timeout 120 "$bin" run -q "$f" -o "$dir/out" ) \
    >"$dir/stdout" 2>"$dir/stderr"
  status=$?
  wall=$(grep "Elapsed (wall" "$dir/stderr" | awk '{print $NF}')
  rss=$(grep "Maximum resident" "$dir/stderr" | awk '{printf "%.0f", $NF/1024}')
  msg=$(grep -v -E "^\s|Command (exited|terminated)" "$dir/stderr" | head -1 | sed "s|$dir/||g" | cut -c1-150)
  printf "%-24s %4s %8s %8s  %s\n" "$name" "$status" "$wall" "$rss" "$msg"
done
