#!/usr/bin/env python3
"""Whole-process CPU time (user + system, from wait4, microsecond resolution) of two commands
run alternately, A B A B: the medians of each and the median of the per-pair ratios B / A.

  bench/whole_process.py [--runs 40] -- CMD_A... -- CMD_B...

For the TWBMR loop: the hand-written program on Debian's stock CVODE against `wiresim run`:
  bench/whole_process.py -- build/hand_twbmr_loop_stock out/hand -- \
      build/wiresim run -q bench/twbmr_pid_loop.yaml -o out/engine
"""
import os
import statistics
import subprocess
import sys

import two_commands


def cpu_seconds(cmd):
    with open(os.devnull, "wb") as null:
        proc = subprocess.Popen(cmd, stdout=null, stderr=null)
        _, status, usage = os.wait4(proc.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"whole_process: {' '.join(cmd)} failed")
    return usage.ru_utime + usage.ru_stime


def main():
    args, a, b = two_commands.parse(
        sys.argv[1:], __doc__, lambda p: p.add_argument("--runs", type=int, default=40))
    for cmd in (a, b):  # the output directories must exist; warm the page cache
        for word in cmd:
            if word.startswith("out/"):
                os.makedirs(word, exist_ok=True)
        cpu_seconds(cmd)
    ta, tb = [], []
    for _ in range(args.runs):
        ta.append(cpu_seconds(a))
        tb.append(cpu_seconds(b))
    ratios = [y / x for x, y in zip(ta, tb)]
    print(f"A {1e3 * statistics.median(ta):.2f} ms CPU: {' '.join(a)}")
    print(f"B {1e3 * statistics.median(tb):.2f} ms CPU: {' '.join(b)}")
    print(f"B / A median {statistics.median(ratios):.3f} "
          f"(min {min(ratios):.3f}, max {max(ratios):.3f}; {args.runs} pairs)")


if __name__ == "__main__":
    main()
