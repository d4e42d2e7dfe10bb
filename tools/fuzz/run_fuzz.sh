#!/usr/bin/env bash
# Builds the diagram fuzzer (clang-14, libFuzzer, ASan + UBSan) in build-fuzz and runs it on the
# seed corpus of make_corpus.sh for a bounded time. Any crash, sanitizer finding, leak, timeout
# or exception other than DiagramError fails the run; the reproducer is left in build-fuzz.
#
#   tools/fuzz/run_fuzz.sh [SECONDS]   (default 60; the test suite's short run)
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
if ! command -v clang++-14 >/dev/null || ! dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null |
    grep -q "install ok installed"; then
  echo "installing clang-14 and libclang-rt-14-dev for the fuzzer" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends clang-14 libclang-rt-14-dev >/dev/null
fi
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DWIRESIM_FUZZ=ON -DWIRESIM_BUILD_TESTS=OFF -DWIRESIM_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j"${WIRESIM_JOBS:-$(nproc)}" --target diagram_fuzzer
corpus=build-fuzz/corpus
rm -rf "$corpus"
tools/fuzz/make_corpus.sh "$corpus"
# Inputs the fuzzer finds interesting go to a scratch directory, not into the seeds.
work=build-fuzz/corpus-work
rm -rf "$work"; mkdir -p "$work" build-fuzz/artifacts
# -rss_limit_mb and -timeout make runaway memory or time a finding too; -max_len lets a
# mutated diagram grow to the size of the largest seed and a bit.
status=0
(cd build-fuzz && ./diagram_fuzzer -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -max_len=16384 -print_final_stats=1 -artifact_prefix=artifacts/ corpus-work corpus \
  2>fuzz.log) || status=$?
grep -E "^(stat::|Done|#[0-9]+ +DONE)" build-fuzz/fuzz.log || true
if [ "$status" -ne 0 ]; then
  tail -60 build-fuzz/fuzz.log >&2
  echo "fuzz: FAILED (exit $status); reproducer in build-fuzz/artifacts/" >&2
  exit 1
fi
runs=$(grep -oE "stat::number_of_executed_units: [0-9]+" build-fuzz/fuzz.log | grep -oE "[0-9]+$")
echo "fuzz: ${runs:-?} inputs in ${seconds} s, no crash"
