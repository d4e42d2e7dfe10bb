#!/usr/bin/env bash
# The main job: install what is missing, build wiresim, run a paper diagram, write its CSV.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DWIRESIM_BUILD_TESTS=OFF -DWIRESIM_BUILD_BENCH=OFF >/dev/null
cmake --build build -j"$(nproc)" --target wiresim
diagram=${1:-diagrams/fig5_nominal.yaml}
build/wiresim run "$diagram" -o out
echo "CSV files written:"; ls -1 out/*.csv
