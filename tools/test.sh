#!/usr/bin/env bash
# The whole test suite: install what is missing, build everything, run every test with ctest;
# then the same suite built with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan), and
# a short run of the diagram fuzzer (tools/fuzz/run_fuzz.sh, build-fuzz).
#   WIRESIM_SKIP_ASAN=1 / WIRESIM_SKIP_FUZZ=1 leave those out; WIRESIM_FUZZ_SECONDS (default 60).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh --test
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
if [ "${WIRESIM_SKIP_ASAN:-0}" != 1 ]; then
  # halt_on_error: any finding fails its test; detect_leaks: leaks too.
  export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=0
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWIRESIM_SANITIZE=ON \
    -DWIRESIM_BUILD_BENCH=OFF >/dev/null
  cmake --build build-asan -j"$(nproc)"
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 900
fi
if [ "${WIRESIM_SKIP_FUZZ:-0}" != 1 ]; then
  tools/fuzz/run_fuzz.sh "${WIRESIM_FUZZ_SECONDS:-60}"
fi
