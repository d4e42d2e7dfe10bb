#!/usr/bin/env bash
# Builds the seed corpus of the diagram fuzzer in DIR (default build-fuzz/corpus): every
# diagrams/*.yaml and tests/diagrams/*.yaml, the diagrams written inline in tests/*_test.cc
# (each R"(...)" raw string that starts with "wiresim: 1"), and a few seeds with "#set" lines.
set -euo pipefail
cd "$(dirname "$0")/../.."
dir=${1:-build-fuzz/corpus}
mkdir -p "$dir"
for f in diagrams/*.yaml tests/diagrams/*.yaml; do
  cp "$f" "$dir/$(echo "$f" | tr / _)"
done
# Inline diagrams of the test suites.
for t in tests/*_test.cc; do
  awk -v out="$dir/$(basename "$t" .cc)" '
    { line = $0 }
    !inside && index(line, "R\"(wiresim: 1") {
      inside = 1; n++; file = sprintf("%s_%03d.yaml", out, n)
      line = substr(line, index(line, "R\"(wiresim: 1") + 3)
    }
    inside {
      end = index(line, ")\"")
      if (end) { printf "%s\n", substr(line, 1, end - 1) > file; close(file); inside = 0 }
      else print line > file
    }' "$t"
done
cat > "$dir/set_seed_1.yaml" <<'YAML'
#set k=3
#set gain.gain=[1, 2]
#set src.value=k*2
wiresim: 1
parameters: {k: 1}
simulation: {stop_time: 1}
blocks:
  src: {type: Constant, value: k}
  gain: {type: Gain, gain: 2}
  scope: {type: Scope, inputs: 1}
connections:
  - src -> gain
  - gain -> scope.in1
YAML
cat > "$dir/subsystem_seed_1.yaml" <<'YAML'
#set pid.Kp=2
wiresim: 1
blocks:
  pid: {type: Subsystem, file: pid_lqr_controller.yaml}
  loop: {type: Subsystem, file: input.yaml}
YAML
echo "corpus: $(ls "$dir" | wc -l) files in $dir" >&2
