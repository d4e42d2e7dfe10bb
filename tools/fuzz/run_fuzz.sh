#!/usr/bin/env bash
# Builds a fuzz target (clang-14, libFuzzer, ASan + UBSan) and runs it on the seed
# corpus of make_corpus.sh and the regression corpus tools/fuzz/corpus/ for a bounded time. Any
# crash, sanitizer finding, leak, timeout or unexpected exception fails the run; the reproducer
# is left in BUILD/artifacts/ (add it to tools/fuzz/corpus/ once fixed).
#
#   tools/fuzz/run_fuzz.sh [SECONDS] [TARGET]
#     SECONDS  default 60 (the test suite's short run)
#     TARGET   diagram_fuzzer (load and compile; the default) or run_fuzzer (compile and run
#              each input for a bounded amount of work: the run phase)
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
target=${2:-diagram_fuzzer}
case "$target" in diagram_fuzzer|run_fuzzer) ;; *) echo "unknown target '$target'" >&2; exit 2;; esac
if ! command -v clang++-14 >/dev/null || ! dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null |
    grep -q "install ok installed"; then
  echo "installing clang-14 and libclang-rt-14-dev for the fuzzer" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends clang-14 libclang-rt-14-dev >/dev/null
fi
# WIRESIM_FUZZ_BUILD_DIR: a build directory already configured with WIRESIM_FUZZ=ON (tools/test.sh
# passes its sanitizer build, which holds the fuzz targets too); by default build-fuzz, configured
# here.
build=${WIRESIM_FUZZ_BUILD_DIR:-build-fuzz}
if [ -z "${WIRESIM_FUZZ_BUILD_DIR:-}" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DWIRESIM_FUZZ=ON -DWIRESIM_BUILD_TESTS=OFF -DWIRESIM_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$build" -j"${WIRESIM_JOBS:-$(nproc)}" --target "$target"
corpus=$build/corpus
rm -rf "$corpus"
tools/fuzz/make_corpus.sh "$corpus"
cp tools/fuzz/corpus/*.yaml "$corpus/"
# Inputs the fuzzer finds interesting go to a scratch directory, not into the seeds.
work=$build/corpus-work
rm -rf "$work"; mkdir -p "$work" "$build/artifacts"
# -rss_limit_mb and -timeout make runaway memory or time a finding too; -max_len lets a
# mutated diagram grow to the size of the largest seed and a bit.
status=0
(cd "$build" && ./"$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -max_len=16384 -print_final_stats=1 -artifact_prefix=artifacts/ corpus-work corpus \
  2>"$target.log") || status=$?
log=$build/$target.log
grep -E "^(stat::|Done|#[0-9]+ +DONE)" "$log" || true
if [ "$status" -ne 0 ]; then
  tail -60 "$log" >&2
  echo "fuzz: FAILED (exit $status); reproducer in $build/artifacts/" >&2
  exit 1
fi
runs=$(grep -oE "stat::number_of_executed_units: [0-9]+" "$log" | grep -oE "[0-9]+$")
echo "fuzz ($target): ${runs:-?} inputs in ${seconds} s, no crash"
