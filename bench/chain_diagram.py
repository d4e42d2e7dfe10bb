#!/usr/bin/env python3
"""Writes a large chain diagram to stdout, for the compile and large-model benchmarks.

  bench/chain_diagram.py gain N         a Sine through N Gain blocks into a Scope (no states)
  bench/chain_diagram.py lag N          a Step through N first-order lags 1/(s + 1), N states
  bench/chain_diagram.py lag N SOLVER [LINEAR_SOLVER]   the same, with simulation settings

The gain chain measures compiling (bench/compile_bench.sh) and the cost per block per
evaluation; the lag chain is stiff-free but has N states and a bidiagonal Jacobian, for the
band and sparse linear solvers against rk4.
"""
import sys


def main(argv):
    if len(argv) < 3 or argv[1] not in ("gain", "lag"):
        sys.stderr.write(__doc__)
        return 2
    kind, n = argv[1], int(argv[2])
    solver = argv[3] if len(argv) > 3 else None
    linear = argv[4] if len(argv) > 4 else None
    out = ["wiresim: 1", f"name: {kind}_chain_{n}"]
    sim = ["stop_time: 1", "output_interval: 0.1"]
    if solver:
        sim.append(f"solver: {solver}")
        if solver in ("rk4", "euler"):
            sim.append("step: 0.01")
    if linear:
        sim.append(f"linear_solver: {linear}")
    out.append("simulation: {" + ", ".join(sim) + "}")
    out.append("blocks:")
    if kind == "gain":
        out.append("  src: {type: Sine, frequency: 1}")
        out += [f"  b{i}: {{type: Gain, gain: 1}}" for i in range(n)]
    else:
        out.append("  src: {type: Step, time: 0}")
        out += [f"  b{i}: {{type: TransferFcn, num: [1], den: [1, 1]}}" for i in range(n)]
    out.append("  scope: {type: Scope, inputs: 1}")
    out.append("connections:")
    out.append("  - src -> b0")
    out += [f"  - b{i} -> b{i + 1}" for i in range(n - 1)]
    out.append(f"  - b{n - 1} -> scope.in1")
    sys.stdout.write("\n".join(out) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
