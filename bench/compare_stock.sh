#!/usr/bin/env bash
# The engine on the CVODE it was built with (the optimized one of tools/build_sundials.sh)
# against the same loop written by hand on Debian's stock CVODE, in process: alternating
# processes of build/engine_overhead_bench, the hand-written side run with the stock shared
# libraries first on the library path (which overrides the binary's RUNPATH), the median of the
# per-pair ratios engine / stock hand. STOCK_SIDE=engine runs the engine on the stock library
# instead: the speed-up of the optimized CVODE alone.
#   [STOCK_SIDE=hand|engine] bench/compare_stock.sh [ROUNDS=10] [CASE=twbmr_pid] [BUILD=build]
set -euo pipefail
rounds="${1:-10}"
case="${2:-twbmr_pid}"
build="${3:-build}"
stock_side="${STOCK_SIDE:-hand}"
bench="$build/engine_overhead_bench"
stock_dir="$(dirname "$(sed -n 's/^WIRESIM_STOCK_CVODE:FILEPATH=//p' "$build/CMakeCache.txt")")"
[ -d "$stock_dir" ] || { echo "compare_stock: no stock CVODE found in $build" >&2; exit 1; }
ratios=() hands=() engines=()
for ((i = 0; i < rounds; i++)); do
  hand="$(LD_LIBRARY_PATH="$stock_dir" "$bench" --side="$stock_side" --case="$case" --pairs=5 |
    awk -v side="$stock_side" '{for (i = 1; i < NF; i++) if ($i == side) print $(i + 1)}')"
  engine="$("$bench" --side=engine --case="$case" --pairs=5 |
    awk '{for (i = 1; i < NF; i++) if ($i == "engine") print $(i + 1)}')"
  hands+=("$hand") engines+=("$engine")
  ratios+=("$(awk -v a="$engine" -v b="$hand" 'BEGIN {printf "%.4f", a / b}')")
done
median() { printf '%s\n' "$@" | sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
echo "$case: $stock_side on stock CVODE $(median "${hands[@]}") us, engine $(median "${engines[@]}") us;" \
  "engine / stock $stock_side median $(median "${ratios[@]}") (min $(printf '%s\n' "${ratios[@]}" | sort -g | head -n1), max $(printf '%s\n' "${ratios[@]}" | sort -g | tail -n1); $rounds rounds)"
