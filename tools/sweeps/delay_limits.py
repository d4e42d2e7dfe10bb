#!/usr/bin/env python3
"""The largest tolerated feedback delay, read from the summary.csv of a delay sweep
(diagrams/sweeps/delay_*.yaml; docs/sweeps.md, "The largest tolerated delay").

Usage:
  tools/sweeps/delay_limits.py SUMMARY.csv [SUMMARY.csv ...] [--stop S] [--tail S]

A run tolerates its delay when its status is ok (it reached the stop time: no fall, no Stop)
and its x_settled and theta_settled (settling_time into the 5 cm and 0.05 rad bands) are at
most STOP - TAIL (20 - 2 s by default): over the last 2 s x and theta stayed in their bands.
It stays upright when its status is ok. For each summary and each value of every grid name
other than fb_delay (feedback.file: the Pade or the transport delay), in the order of the
summary, one line of a markdown table: the largest tolerated delay (the last grid delay
tolerated before the first that is not) and that first one, the same for upright, and the
grid delays above the first failure that are tolerated or upright again (non-monotone).

python3 without numpy.
"""
import argparse
import csv
import sys


def ms(seconds):
    return "%.1f ms" % (1000 * seconds)


def bracket(rows, good):
    """(last good delay before the first bad one, first bad delay, good ones after it)."""
    last, first, again = None, None, []
    for delay, row in rows:
        if first is None:
            if good(row):
                last = delay
            else:
                first = delay
        elif good(row):
            again.append(delay)
    return last, first, again


def cells(rows, good, label):
    last, first, again = bracket(rows, good)
    if last is None:
        lo = "none"
    elif first is None:
        lo = ">= " + ms(last)
    else:
        lo = ms(last)
    hi = "none" if first is None else ms(first)
    return [lo, hi], [label + "@" + ms(d) for d in again]


def table(path, limit):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = list(reader)
    col = {name: k for k, name in enumerate(header)}
    for name in ("fb_delay", "status", "x_settled", "theta_settled"):
        if name not in col:
            raise SystemExit(f"delay_limits.py: {path} has no column {name!r}")
    keys = header[1:col["status"]]
    keys.remove("fb_delay")
    groups = {}
    for row in rows:
        groups.setdefault(tuple(row[col[k]] for k in keys), []).append(
            (float(row[col["fb_delay"]]), row))

    def settled(row, name):
        return row[col[name]] != "" and float(row[col[name]]) <= limit

    def upright(row):
        return row[col["status"]] == "ok"

    def tolerates(row):
        return upright(row) and settled(row, "x_settled") and settled(row, "theta_settled")

    lines = []
    for key, group in groups.items():
        group.sort(key=lambda p: p[0])
        ok, ok_again = cells(group, tolerates, "ok")
        up, up_again = cells(group, upright, "up")
        what = ", ".join(f"{k}={v}" for k, v in zip(keys, key)) or "-"
        lines.append(" | ".join([path, what] + ok + up + [" ".join(ok_again + up_again) or
                                                          "none"]))
    return lines


def main():
    p = argparse.ArgumentParser()
    p.add_argument("summaries", nargs="+")
    p.add_argument("--stop", type=float, default=20.0)
    p.add_argument("--tail", type=float, default=2.0)
    a = p.parse_args()
    print("| summary | grid point | tolerated up to | first not tolerated | stays upright up to"
          " | first fall | non-monotone |")
    print("|---|---|---|---|---|---|---|")
    for path in a.summaries:
        for line in table(path, a.stop - a.tail):
            print("| " + line + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
