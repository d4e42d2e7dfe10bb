#!/usr/bin/env bash
# The main job: install what is missing, build wiresim, run a paper diagram, write its CSV.
#   WIRESIM_BUILD_DIR (default build); WIRESIM_CONFIGURE_ONLY=1 stops after configuring (used by
#   tools/check_demo_then_test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${WIRESIM_BUILD_DIR:-build}
[ "${WIRESIM_CONFIGURE_ONLY:-0}" = 1 ] || tools/install_deps.sh
# Tests and benchmarks off, to build fast; tools/test.sh turns them back on in the same build/.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DWIRESIM_BUILD_TESTS=OFF -DWIRESIM_BUILD_BENCH=OFF >/dev/null
[ "${WIRESIM_CONFIGURE_ONLY:-0}" = 1 ] && exit 0
cmake --build "$build" -j"$(nproc)" --target wiresim
diagram=${1:-diagrams/fig5_nominal.yaml}
"$build"/wiresim run "$diagram" -o out
echo "CSV files written:"; ls -1 out/*.csv
