#!/usr/bin/env python3
"""Writes the hostile inputs of docs/reliability.md into DIR, one diagram per class.

    tools/fuzz/hostile_inputs.py DIR      then tools/fuzz/measure_hostile.sh runs each one
The same inputs are built in C++ by tests/hardening_test.cc; this script is for measuring
time and peak memory of the real binary with /usr/bin/time -v.
"""
import os
import sys

HEAD = "wiresim: 1\n"


def scope_chain(n, reverse_edges):
    lines = [HEAD, "simulation: {stop_time: 0.01, output_interval: 0.01}\n", "blocks:\n",
             "  src: {type: Sine}\n"]
    lines += ["  g%d: {type: Gain, gain: 1}\n" % i for i in range(n)]
    lines.append("  scope: {type: Scope, inputs: 1}\n")
    edges = ["src -> g0"] + ["g%d -> g%d" % (i, i + 1) for i in range(n - 1)]
    edges.append("g%d -> scope.in1" % (n - 1))
    if reverse_edges:
        edges.reverse()  # the worst order for a pass-until-nothing-changes propagation
    lines.append("connections:\n")
    lines += ["  - %s\n" % e for e in edges]
    return "".join(lines)


def main():
    d = sys.argv[1]
    os.makedirs(d, exist_ok=True)

    def write(name, text):
        with open(os.path.join(d, name), "w") as f:
            f.write(text)

    # About 10 MB: a Constant whose value is a list of 1.2 million numbers.
    n = 1_500_000
    write("big_10mb.yaml", HEAD + "simulation: {stop_time: 0.01, output_interval: 0.01}\n"
          "blocks:\n  c: {type: Constant, value: [" + ", ".join("%d.5" % (i % 1000) for i in range(n)) +
          "]}\n  k: {type: Gain, gain: 2}\n  t: {type: Terminator}\nconnections:\n  - c -> k\n  - k -> t\n")
    # 10,000 nested flow sequences, and 10,000 nested block mappings.
    write("nest_seq_10k.yaml", HEAD + "blocks:\n  c: {type: Constant, value: " + "[" * 10000 +
          "1" + "]" * 10000 + "}\n")
    write("nest_map_10k.yaml", HEAD + "blocks:\n  c: " + "{a: " * 10000 + "1" + "}" * 10000 + "\n")
    # A YAML alias bomb: nine levels of ten aliases each would expand to 10^9 nodes.
    bomb = "parameters:\n  a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n"
    for i in range(1, 10):
        bomb += "  a%d: &a%d [%s]\n" % (i, i, ", ".join(["*a%d" % (i - 1)] * 10))
    write("alias_bomb.yaml", HEAD + bomb + "blocks:\n  t: {type: Terminator}\n")
    # 100,000 blocks in a chain, the wires listed in the reverse order.
    write("blocks_100k.yaml", scope_chain(100_000, reverse_edges=True))
    # 100,000 blocks on one algebraic loop (error policy: the cycle is described).
    n = 100_000
    loop = [HEAD, "simulation: {algebraic_loops: error}\n", "blocks:\n",
            "  s: {type: Sum, signs: '++'}\n", "  c: {type: Constant, value: 1}\n"]
    loop += ["  g%d: {type: Gain, gain: 0.5}\n" % i for i in range(n)]
    loop += ["connections:\n", "  - c -> s.in1\n", "  - s -> g0\n"]
    loop += ["  - g%d -> g%d\n" % (i, i + 1) for i in range(n - 1)]
    loop.append("  - g%d -> s.in2\n" % (n - 1))
    write("loop_100k.yaml", "".join(loop))
    # Subsystems nested 1,000 deep: sub0 includes sub1 ... sub999 is a Gain.
    sub = os.path.join(d, "nested")
    os.makedirs(sub, exist_ok=True)
    depth = 1000
    for i in range(depth):
        with open(os.path.join(sub, "sub%d.yaml" % i), "w") as f:
            inner = ("  k: {type: Subsystem, file: sub%d.yaml}\n" % (i + 1) if i + 1 < depth
                     else "  k: {type: Gain, gain: 2}\n")
            f.write(HEAD + "blocks:\n  in: {type: Inport}\n" + inner +
                    "  out: {type: Outport}\nconnections:\n  - in -> k\n  - k -> out\n")
    with open(os.path.join(sub, "top.yaml"), "w") as f:
        f.write(HEAD + "simulation: {stop_time: 1, output_interval: 0.5}\nblocks:\n"
                "  c: {type: Constant, value: 1}\n  s: {type: Subsystem, file: sub0.yaml}\n"
                "  scope: {type: Scope, inputs: 1}\nconnections:\n  - c -> s\n  - s -> scope.in1\n")
    # Expressions of a million characters: a parameter, and a Fcn.
    expr = "1" + "+1" * 499_999
    write("expr_1m_param.yaml", HEAD + "parameters:\n  k: '" + expr + "'\nblocks:\n"
          "  c: {type: Constant, value: k}\n  t: {type: Terminator}\nconnections:\n  - c -> t\n")
    write("expr_1m_fcn.yaml", HEAD + "blocks:\n  c: {type: Constant, value: 1}\n"
          "  f: {type: Fcn, expr: '" + "u" + "+u" * 499_999 + "'}\n  t: {type: Terminator}\n"
          "connections:\n  - c -> f\n  - f -> t\n")
    write("expr_deep_parens.yaml", HEAD + "parameters:\n  k: '" + "(" * 9000 + "1" + ")" * 9000 +
          "'\nblocks:\n  t: {type: Terminator}\n")
    # Widths and counts of 10^9.
    write("width_inport_1e9.yaml", HEAD + "blocks:\n  i: {type: Inport, width: 1e9}\n"
          "  t: {type: Terminator}\nconnections:\n  - i -> t\n")
    write("width_noise_1e9.yaml", HEAD + "blocks:\n  n: {type: UniformNoise, width: 1e9}\n"
          "  t: {type: Terminator}\nconnections:\n  - n -> t\n")
    write("count_scope_1e9.yaml", HEAD + "blocks:\n  s: {type: Scope, inputs: 1e9}\n")
    write("count_mux_1e9.yaml", HEAD + "blocks:\n  m: {type: Mux, inputs: 1e9}\n")
    write("count_fcn_1e9.yaml", HEAD + "blocks:\n  f: {type: Fcn, expr: u1, inputs: 1e9}\n")
    # A Mux of 30 Inports of width 1e8 each: a total width past 2^31.
    mux = [HEAD, "blocks:\n", "  m: {type: Mux, inputs: 30}\n  t: {type: Terminator}\n"]
    mux += ["  i%d: {type: Inport, width: 1e8}\n" % i for i in range(30)]
    mux += ["connections:\n", "  - m -> t\n"] + ["  - i%d -> m.in%d\n" % (i, i + 1) for i in range(30)]
    write("width_mux_3e9.yaml", "".join(mux))
    # Ten Inports of width 1e8 (8 GB of signals).
    many = [HEAD, "blocks:\n"] + ["  i%d: {type: Inport, width: 1e8}\n  t%d: {type: Terminator}\n" % (i, i)
                                 for i in range(10)]
    many += ["connections:\n"] + ["  - i%d -> t%d\n" % (i, i) for i in range(10)]
    write("width_total_1e9.yaml", "".join(many))
    # An Integrator of 100,000 states under BDF (a dense Jacobian of 10^10 numbers).
    write("states_100k_bdf.yaml", HEAD + "simulation: {stop_time: 1}\nblocks:\n"
          "  c: {type: Constant, value: 1}\n  x: {type: Integrator, initial: [" +
          ", ".join(["0"] * 100_000) + "]}\n  t: {type: Terminator}\n"
          "connections:\n  - c -> x\n  - x -> t\n")


if __name__ == "__main__":
    main()
