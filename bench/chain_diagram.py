#!/usr/bin/env python3
"""Writes a large diagram to stdout, for the compile and large-model benchmarks.

  bench/chain_diagram.py gain N     a Sine through N Gain blocks into a Scope (no states)
  bench/chain_diagram.py lag N      a Step through N first-order lags 1/(s + 1): N states, a
                                    bidiagonal Jacobian (band 2)
  bench/chain_diagram.py ring N     the same lags with the last fed back to the first through a
                                    Sum (u - y): a bidiagonal Jacobian plus one corner entry, so
                                    its band is all N states while it has 2N + 1 nonzeros
  bench/chain_diagram.py loops N    N/2 independent two-lag feedback loops, their blocks
                                    declared in a scrambled (seeded) order: 4 nonzeros per loop
                                    scattered over the whole matrix (no band)
  bench/chain_diagram.py selffed N  N/2 stages of a Sum and an Integrator, each Sum reading the
                                    stage before and its own Integrator back (x' = u - x): the
                                    feedback at every stage leaves strict width propagation
                                    stuck (the width solver's worst case, README "Compiling")

  options: [SOLVER [LINEAR_SOLVER]] positionally, or --solver, --linear-solver, --stop-time T
  (default 1), --step H (rk4/euler, default 0.01), --seed S (loops, default 1)

The gain chain measures compiling (bench/compile_bench.py) and the cost per block per
evaluation; lag, ring and loops have N states and sparse Jacobians of different shapes, for the
dense, band and sparse linear solvers against rk4 (README, "Large models").
"""
import argparse
import random
import sys


def settings(args):
    sim = [f"stop_time: {args.stop_time:g}", "output_interval: 0.1"]
    if args.solver:
        sim.append(f"solver: {args.solver}")
        if args.solver in ("rk4", "euler"):
            sim.append(f"step: {args.step:g}")
    if args.linear_solver:
        sim.append(f"linear_solver: {args.linear_solver}")
    return "simulation: {" + ", ".join(sim) + "}"


LAG = "{type: TransferFcn, num: [1], den: [1, 1]}"


def chain(kind, n):
    """Blocks and connections of the gain, lag and ring chains."""
    blocks, wires = [], []
    if kind == "gain":
        blocks.append("  src: {type: Sine, frequency: 1}")
        blocks += [f"  b{i}: {{type: Gain, gain: 1}}" for i in range(n)]
    else:
        blocks.append("  src: {type: Step, time: 0}")
        blocks += [f"  b{i}: {LAG}" for i in range(n)]
    if kind == "ring":
        blocks.append('  fb: {type: Sum, signs: "+-"}')
        wires += ["  - src -> fb.in1", "  - fb -> b0", f"  - b{n - 1} -> fb.in2, scope.in1"]
    else:
        wires += ["  - src -> b0", f"  - b{n - 1} -> scope.in1"]
    wires += [f"  - b{i} -> b{i + 1}" for i in range(n - 1)]
    return blocks, wires


def loops(n, seed):
    """N/2 loops e -> a -> b -> e (e = u - b), blocks in a scrambled order."""
    blocks, wires = ["  src: {type: Step, time: 0}"], []
    body = []
    for k in range(max(1, n // 2)):
        body += [f'  e{k}: {{type: Sum, signs: "+-"}}', f"  a{k}: {LAG}", f"  b{k}: {LAG}"]
        wires += [f"  - src -> e{k}.in1", f"  - e{k} -> a{k}", f"  - a{k} -> b{k}",
                  f"  - b{k} -> e{k}.in2" + (", scope.in1" if k == 0 else "")]
    random.Random(seed).shuffle(body)
    return blocks + body, wires


def selffed(n):
    """N/2 stages u -> e = u - x -> x' = e, each stage's x the next one's u."""
    blocks, wires = ["  src: {type: Step, time: 0}"], []
    stages = max(1, n // 2)
    wires.append("  - src -> e0.in1")
    for k in range(stages):
        blocks += [f'  e{k}: {{type: Sum, signs: "+-"}}', f"  x{k}: {{type: Integrator}}"]
        after = f"e{k + 1}.in1" if k + 1 < stages else "scope.in1"
        wires += [f"  - e{k} -> x{k}", f"  - x{k} -> e{k}.in2, {after}"]
    return blocks, wires


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("kind", choices=["gain", "lag", "ring", "loops", "selffed"])
    p.add_argument("n", type=int)
    p.add_argument("solver_pos", nargs="?", metavar="SOLVER")
    p.add_argument("linear_pos", nargs="?", metavar="LINEAR_SOLVER")
    p.add_argument("--solver")
    p.add_argument("--linear-solver")
    p.add_argument("--stop-time", type=float, default=1)
    p.add_argument("--step", type=float, default=0.01)
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args(argv[1:])
    if args.n < 1:
        p.error("N must be at least 1")
    args.solver = args.solver or args.solver_pos
    args.linear_solver = args.linear_solver or args.linear_pos
    if args.kind == "loops":
        blocks, wires = loops(args.n, args.seed)
    elif args.kind == "selffed":
        blocks, wires = selffed(args.n)
    else:
        blocks, wires = chain(args.kind, args.n)
    out = ["wiresim: 1", f"name: {args.kind}_{args.n}", settings(args), "blocks:"]
    out += blocks
    out.append("  scope: {type: Scope, inputs: 1}")
    out.append("connections:")
    out += wires
    sys.stdout.write("\n".join(out) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
