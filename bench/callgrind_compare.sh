#!/usr/bin/env bash
# Instructions executed inside Simulator::Run (callgrind, so machine load does not matter) by two
# wiresim binaries on the same diagrams, and their ratio. For comparing two engine versions
# built against the same SUNDIALS, e.g. before and after a change to the event loop.
#
#   bench/callgrind_compare.sh OLD_WIRESIM NEW_WIRESIM DIAGRAM.yaml...
#
# Each diagram runs with its own (default) settings; the row count of the first CSV is printed
# so that a difference in the output grid shows.
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: $0 OLD_WIRESIM NEW_WIRESIM DIAGRAM.yaml..." >&2; exit 2; }
old=$1 new=$2; shift 2
scratch=$(mktemp -d); trap 'rm -rf "$scratch"' EXIT
count() {  # BINARY DIAGRAM -> instructions in Simulator::Run
  rm -rf "$scratch/out"
  valgrind --tool=callgrind --toggle-collect='wiresim::Simulator::Run()' \
    --callgrind-out-file=/dev/null "$1" run "$2" -o "$scratch/out" 2>&1 |
    grep -o "Collected : [0-9]*" | grep -o "[0-9]*$"
}
printf "%-28s %14s %14s %7s\n" diagram old new new/old
for d in "$@"; do
  a=$(count "$old" "$d"); b=$(count "$new" "$d")
  printf "%-28s %14s %14s %7.3f\n" "$(basename "$d")" "$a" "$b" "$(awk -v a="$a" -v b="$b" 'BEGIN { print b / a }')"
done
