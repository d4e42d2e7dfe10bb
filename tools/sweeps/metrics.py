#!/usr/bin/env python3
"""Step-response numbers of one closed-loop run, read from a wiresim Scope CSV.

Usage:
  tools/sweeps/metrics.py CSV [--x COL] [--theta COL] [--va COL] [--xd COL | --step M]
                              [--step-time S] [--stop S] [--tail S] [--x-tol M]
                              [--theta-tol RAD] [--format kv|md|header]

Columns default to the loop scopes' names (x, theta, Va, x_d); for fig5's compare.csv pass
e.g. --x x_pid --theta theta_pid --va Va_pid --step 1. Printed (kv format, one line):

  end       time of the last row (s); a fall or a controller Stop ends the run early
  upright   1 if the run reached --stop (default: the last row's time, i.e. no check)
            and |theta| < pi/2 throughout, else 0
  settle    2 % settling time of x about the final x_d, measured from --step-time (s):
            the last time |x - x_d| > 0.02*|step|, "nan" if x is outside the band at the
            end or the run fell; for a zero step the band is 2 cm absolute
  overshoot max(x) - x_d,final (m), >= 0; undershoot: -min(x) (m, the initial backing)
  peak_theta max |theta| (rad);  peak_va  max |Va| (V) on the CSV's grid
  peak_va_late  max |Va| from --kick seconds (0.05) after --step-time on: without the
            PID's derivative kick at the step
  x_end theta_end  the last row
  tail_x tail_theta  max |x - x_d| and max |theta| over the last --tail seconds (2 s)
  ok        the "tolerates" criterion of docs/reproduction.md: upright, the run reached
            --stop, tail_x < --x-tol (0.05 m) and tail_theta < --theta-tol (0.05 rad)

python3 without numpy; the CSV is read once.
"""
import argparse
import csv
import math
import sys


def main():
    p = argparse.ArgumentParser()
    p.add_argument("csv")
    p.add_argument("--x", default="x")
    p.add_argument("--theta", default="theta")
    p.add_argument("--va", default="Va")
    p.add_argument("--xd", default="x_d")
    p.add_argument("--step", type=float, default=None,
                   help="x_d after the step, when the CSV has no x_d column")
    p.add_argument("--step-time", type=float, default=0.0)
    p.add_argument("--stop", type=float, default=None)
    p.add_argument("--tail", type=float, default=2.0)
    p.add_argument("--kick", type=float, default=0.05)
    p.add_argument("--x-tol", type=float, default=0.05)
    p.add_argument("--theta-tol", type=float, default=0.05)
    p.add_argument("--format", choices=["kv", "md", "header"], default="kv")
    a = p.parse_args()

    keys = ["end", "upright", "settle", "overshoot", "undershoot", "peak_theta", "peak_va", "peak_va_late",
            "x_end", "theta_end", "tail_x", "tail_theta", "ok"]
    if a.format == "header":
        print("| " + " | ".join(keys) + " |")
        print("|" + "---|" * len(keys))
        return 0

    t, x, th, va, xd = [], [], [], [], []
    with open(a.csv, newline="") as f:
        rows = csv.DictReader(f)
        for row in rows:
            t.append(float(row["time"]))
            x.append(float(row[a.x]))
            th.append(float(row[a.theta]))
            va.append(float(row[a.va]) if a.va in row else float("nan"))
            if a.step is not None:
                xd.append(a.step if t[-1] >= a.step_time else 0.0)
            else:
                xd.append(float(row[a.xd]))
    if not t:
        print("metrics.py: no rows in " + a.csv, file=sys.stderr)
        return 1

    end = t[-1]
    stop = a.stop if a.stop is not None else end
    reached = end >= stop - 1e-9
    upright = int(reached and max(abs(v) for v in th) < math.pi / 2)
    xd_final = xd[-1]
    step = xd_final - xd[0] if abs(xd_final - xd[0]) > 0 else 0.0
    band = 0.02 * abs(step) if step != 0 else 0.02
    settle = float("nan")
    if upright and abs(x[-1] - xd_final) <= band:
        last_out = None
        for ti, xi in zip(t, x):
            if ti >= a.step_time and abs(xi - xd_final) > band:
                last_out = ti
        settle = 0.0 if last_out is None else last_out - a.step_time
    sgn = 1.0 if step >= 0 else -1.0
    overshoot = max(0.0, max(sgn * (xi - xd_final) for xi in x))
    undershoot = max(0.0, -min(sgn * xi for xi in x))
    tail = [(abs(xi - di), abs(hi)) for ti, xi, hi, di in zip(t, x, th, xd) if ti >= end - a.tail]
    tail_x = max(v[0] for v in tail)
    tail_theta = max(v[1] for v in tail)
    ok = int(upright and reached and tail_x < a.x_tol and tail_theta < a.theta_tol)
    vals = {
        "end": "%.3f" % end, "upright": str(upright),
        "settle": "nan" if math.isnan(settle) else "%.2f" % settle,
        "overshoot": "%.4f" % overshoot, "undershoot": "%.4f" % undershoot,
        "peak_theta": "%.4f" % max(abs(v) for v in th),
        "peak_va": "%.1f" % max((abs(v) for v in va), default=float("nan")),
        "peak_va_late": "%.1f" % max((abs(v) for ti, v in zip(t, va)
                                      if ti >= a.step_time + a.kick), default=float("nan")),
        "x_end": "%.4f" % x[-1], "theta_end": "%.2e" % th[-1],
        "tail_x": "%.3g" % tail_x, "tail_theta": "%.3g" % tail_theta, "ok": str(ok),
    }
    if a.format == "md":
        print("| " + " | ".join(vals[k] for k in keys) + " |")
    else:
        print(" ".join("%s=%s" % (k, vals[k]) for k in keys))
    return 0


if __name__ == "__main__":
    sys.exit(main())
