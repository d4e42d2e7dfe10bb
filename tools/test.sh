#!/usr/bin/env bash
# The whole test suite: install what is missing, build everything, run every test with ctest;
# then the thread tests built with ThreadSanitizer (build-tsan: only wiresim_thread_tests), the
# same suite built with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan), and a short
# run of the diagram fuzzer (tools/fuzz/run_fuzz.sh), which build-asan also holds.
#   WIRESIM_SKIP_TSAN=1 / WIRESIM_SKIP_ASAN=1 / WIRESIM_SKIP_FUZZ=1 leave those out;
#   WIRESIM_FUZZ_SECONDS (default 60, shared by the two fuzz targets); WIRESIM_BUILD_DIR
#   (default build);
#   WIRESIM_CONFIGURE_ONLY=1 stops after configuring the main build.
#
# Every option the suite depends on is given explicitly, never taken from a CMake cache: a
# build/ that tools/demo.sh configured with the tests off is turned back on here. And ctest runs
# with --no-tests=error: a configuration that builds no test fails, rather than passing empty.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${WIRESIM_BUILD_DIR:-build}
[ "${WIRESIM_CONFIGURE_ONLY:-0}" = 1 ] || tools/install_deps.sh --test
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DWIRESIM_BUILD_TESTS=ON \
  -DWIRESIM_BUILD_BENCH=ON -DWIRESIM_SANITIZE=OFF -DWIRESIM_TSAN=OFF -DWIRESIM_FUZZ=OFF >/dev/null
[ "${WIRESIM_CONFIGURE_ONLY:-0}" = 1 ] && exit 0
cmake --build "$build" -j"$(nproc)"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --no-tests=error
tools/check_demo_then_test.sh
# The sanitizer legs use clang-14 (its TSan and libFuzzer; GCC 12's TSan crashed in its own
# metadata, MetaMap::GetBlock, on the thread test) at -O1 with line tables only: the sanitizers
# need no more to report a line, and clang builds them about twice as fast as GCC at -O2 -g.
sanitizer_flags="-O1 -gline-tables-only -DNDEBUG"
need_clang() {
  if ! command -v clang++-14 >/dev/null || ! dpkg-query -W -f='${Status}' libclang-rt-14-dev \
      2>/dev/null | grep -q "install ok installed"; then
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
      clang-14 libclang-rt-14-dev >/dev/null
  fi
}
configure_clang() {  # BUILD_DIR CMAKE_OPTIONS...
  local dir=$1; shift
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="$sanitizer_flags" \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$sanitizer_flags" -DWIRESIM_BUILD_BENCH=OFF "$@" >/dev/null
}
if [ "${WIRESIM_SKIP_TSAN:-0}" != 1 ]; then
  # Only the thread tests, in their own small binary: the engine and blocks under TSan, no CLI.
  # halt_on_error: any race fails the leg; tools/tsan.supp holds the races inside uninstrumented
  # system libraries, each explained.
  need_clang
  configure_clang build-tsan -DWIRESIM_TSAN=ON -DWIRESIM_BUILD_TESTS=ON -DWIRESIM_SANITIZE=OFF \
    -DWIRESIM_FUZZ=OFF
  cmake --build build-tsan -j"$(nproc)" --target wiresim_thread_tests
  TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tools/tsan.supp" \
    build-tsan/wiresim_thread_tests
fi
if [ "${WIRESIM_SKIP_ASAN:-0}" != 1 ] || [ "${WIRESIM_SKIP_FUZZ:-0}" != 1 ]; then
  # One build for the ASan/UBSan suite and the fuzzer: every library is also instrumented for
  # libFuzzer's coverage (fuzzer-no-link), which costs the tests little and saves a third build.
  need_clang
  configure_clang build-asan -DWIRESIM_SANITIZE=ON -DWIRESIM_FUZZ=ON -DWIRESIM_BUILD_TESTS=ON \
    -DWIRESIM_TSAN=OFF
  cmake --build build-asan -j"$(nproc)"
fi
if [ "${WIRESIM_SKIP_ASAN:-0}" != 1 ]; then
  # halt_on_error: any finding fails its test; detect_leaks: leaks too.
  ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=0 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 900 --no-tests=error
fi
if [ "${WIRESIM_SKIP_FUZZ:-0}" != 1 ]; then
  # Half the time on loading and compiling, half on the run phase (compile, then run bounded).
  half=$(( ${WIRESIM_FUZZ_SECONDS:-60} / 2 ))
  WIRESIM_FUZZ_BUILD_DIR=build-asan tools/fuzz/run_fuzz.sh "$half" diagram_fuzzer
  WIRESIM_FUZZ_BUILD_DIR=build-asan tools/fuzz/run_fuzz.sh "$half" run_fuzzer
fi
