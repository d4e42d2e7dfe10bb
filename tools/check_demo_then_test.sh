#!/usr/bin/env bash
# README's two commands in order, tools/demo.sh then tools/test.sh, must run the whole suite:
# demo.sh configures build/ with the tests off, and test.sh must turn them back on (a cached
# WIRESIM_BUILD_TESTS=OFF once made test.sh print "No tests were found!!!" and exit 0).
# Configures a scratch build directory with each script's own cmake line, in that order, and
# checks that the tests are on; tools/test.sh runs it after the suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
WIRESIM_BUILD_DIR="$scratch" WIRESIM_CONFIGURE_ONLY=1 tools/demo.sh
grep -q '^WIRESIM_BUILD_TESTS:BOOL=OFF$' "$scratch/CMakeCache.txt" ||
  { echo "check_demo_then_test: demo.sh no longer turns the tests off; update this check" >&2; exit 1; }
WIRESIM_BUILD_DIR="$scratch" WIRESIM_CONFIGURE_ONLY=1 tools/test.sh
if ! grep -q '^WIRESIM_BUILD_TESTS:BOOL=ON$' "$scratch/CMakeCache.txt"; then
  echo "check_demo_then_test: after demo.sh, test.sh leaves the tests off" >&2
  exit 1
fi
echo "check_demo_then_test: demo.sh then test.sh builds the tests"
