#!/usr/bin/env python3
"""Throughput of `wiresim sweep --jobs 2` against `--jobs 1`, for an idle machine.

    tools/sweeps/jobs_scaling.py [--wiresim build/wiresim] [--pairs 3]
                                 [--sweep diagrams/sweeps/monte_carlo_pid.yaml]

Runs, alternating, N times each: `--jobs 1`; `--jobs 2`; and, as the control, two independent
processes at once, `--jobs 1 --shard 0/2` and `--shard 1/2` (nothing shared between them but
the machine). Prints each run's wall and CPU time (user + system, from wait4) and the CPU per
run, then the medians of the pairs' ratios jobs1 / jobs2 and jobs1 / two-processes. When the
control scales no better than --jobs 2, what slows two workers down is the machine (two vCPUs
that share a core or a cache), not the sweep's threads. Also checks that the --jobs 1 and
--jobs 2 summaries are byte-identical.
"""
import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def run_all(commands):
    """Starts every command at once; returns (wall seconds, CPU seconds of all of them)."""
    start = time.monotonic()
    procs = [subprocess.Popen(c, stdout=subprocess.DEVNULL) for c in commands]
    cpu = 0.0
    for p in procs:
        _, status, usage = os.wait4(p.pid, 0)
        p.returncode = os.waitstatus_to_exitcode(status)
        if p.returncode != 0:
            sys.exit(f"failed ({p.returncode}): {' '.join(p.args)}")
        cpu += usage.ru_utime + usage.ru_stime
    return time.monotonic() - start, cpu


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--wiresim", default="build/wiresim")
    ap.add_argument("--sweep", default="diagrams/sweeps/monte_carlo_pid.yaml")
    ap.add_argument("--pairs", type=int, default=3)
    a = ap.parse_args()
    out = tempfile.mkdtemp(prefix="jobs_scaling.")
    base = [a.wiresim, "sweep", a.sweep, "-q"]
    cases = {
        "jobs1": lambda d: [base + ["-o", d, "--jobs", "1"]],
        "jobs2": lambda d: [base + ["-o", d, "--jobs", "2"]],
        "two processes": lambda d: [base + ["-o", d + ".0", "--jobs", "1", "--shard", "0/2"],
                                    base + ["-o", d + ".1", "--jobs", "1", "--shard", "1/2"]],
    }
    walls = {k: [] for k in cases}
    runs = None
    for p in range(a.pairs):
        for name, make in cases.items():
            d = os.path.join(out, f"{name.replace(' ', '_')}.{p}")
            wall, cpu = run_all(make(d))
            walls[name].append(wall)
            if runs is None:
                with open(os.path.join(d, "summary.csv")) as f:
                    runs = sum(1 for _ in f) - 1
            print(f"pair {p} {name:>13}: wall {wall:6.2f} s, CPU {cpu:6.2f} s, "
                  f"{1e6 * cpu / runs:6.0f} us CPU a run", flush=True)
        one = open(os.path.join(out, f"jobs1.{p}", "summary.csv"), "rb").read()
        two = open(os.path.join(out, f"jobs2.{p}", "summary.csv"), "rb").read()
        if one != two:
            sys.exit(f"pair {p}: the --jobs 1 and --jobs 2 summaries differ ({out})")
    for name in ("jobs2", "two processes"):
        ratios = [w1 / w for w1, w in zip(walls["jobs1"], walls[name])]
        print(f"jobs1 / {name}: pair ratios " + ", ".join(f"{r:.2f}" for r in ratios) +
              f"; median {statistics.median(ratios):.2f}")
    print(f"load average at the end: {os.getloadavg()[0]:.2f}")
    shutil.rmtree(out)


if __name__ == "__main__":
    main()
