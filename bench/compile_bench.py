#!/usr/bin/env python3
"""Loading + compiling one large diagram, two builds run alternately (A B A B): the medians of
each and the medians of the per-pair ratios B / A.

  bench/compile_bench.py [--runs 11] [--kind gain] [--blocks 100000] [--file F] -- A -- B

A and B are commands that load and compile the file named after them and exit: two builds of
build/compile_bench (bench/compile_bench.cc), or `wiresim check` (which also prints). The
diagram is `bench/chain_diagram.py KIND BLOCKS` unless --file names one. Per run: the
in-process load + compile time (from compile_bench's first line; blank for other commands),
the whole process's user + system CPU time and its peak RSS (from wait4). For example:

  bench/compile_bench.py -- /tmp/compile_bench_before -- build/compile_bench
  bench/compile_bench.py --runs 5 -- build/compile_bench -- build/wiresim check
"""
import os
import re
import statistics
import subprocess
import sys
import tempfile

import two_commands

HERE = os.path.dirname(os.path.abspath(__file__))


def one(cmd, path):
    """(in-process load + compile s or None, process CPU s, max RSS MB)."""
    out = tempfile.TemporaryFile()
    pid = os.fork()
    if pid == 0:
        os.dup2(out.fileno(), 1)
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 2)
        try:
            os.execvp(cmd[0], cmd + [path])
        finally:
            os._exit(127)
    _, status, usage = os.wait4(pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"compile_bench: {' '.join(cmd + [path])} failed")
    out.seek(0)
    m = re.search(rb"load \+ compile ([0-9.]+) s", out.read(4096))
    inproc = float(m.group(1)) if m else None
    return inproc, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0


def summary(name, cmd, rows):
    inproc = [r[0] for r in rows if r[0] is not None]
    text = f"{name} "
    if inproc:
        text += f"load+compile {1e3 * statistics.median(inproc):.1f} ms, "
    text += (f"process CPU {1e3 * statistics.median(r[1] for r in rows):.1f} ms, "
             f"max RSS {statistics.median(r[2] for r in rows):.1f} MB: {' '.join(cmd)}")
    print(text)


def main():
    def options(p):
        p.add_argument("--runs", type=int, default=11)
        p.add_argument("--kind", default="gain")
        p.add_argument("--blocks", type=int, default=100000)
        p.add_argument("--file")

    args, a, b = two_commands.parse(sys.argv[1:], __doc__, options)
    with tempfile.TemporaryDirectory() as tmp:
        path = args.file
        if path is None:
            path = os.path.join(tmp, f"{args.kind}_{args.blocks}.yaml")
            with open(path, "w") as f:
                subprocess.run([sys.executable, os.path.join(HERE, "chain_diagram.py"), args.kind,
                                str(args.blocks)], stdout=f, check=True)
        one(a, path)  # warm the page cache and both binaries
        one(b, path)
        ra, rb = [], []
        for _ in range(args.runs):
            ra.append(one(a, path))
            rb.append(one(b, path))
    summary("A", a, ra)
    summary("B", b, rb)
    cpu = [y[1] / x[1] for x, y in zip(ra, rb)]
    rss = [y[2] / x[2] for x, y in zip(ra, rb)]
    text = f"B / A: process CPU {statistics.median(cpu):.3f} (min {min(cpu):.3f}, max {max(cpu):.3f})"
    if all(r[0] for r in ra + rb):
        inproc = [y[0] / x[0] for x, y in zip(ra, rb)]
        text += f", load+compile {statistics.median(inproc):.3f}"
    print(text + f", max RSS {statistics.median(rss):.3f}; {args.runs} pairs")


if __name__ == "__main__":
    main()
