#!/usr/bin/env python3
"""`wiresim plot` on the paper's Figure 5, with no script: a PNG and an SVG per Scope, valid,
of the expected size (a panel per signal) and not blank. Run by ctest as
    plot_test.py WIRESIM SOURCE_DIR
Exits 77 (ctest's skip) when gnuplot or python3-pil is missing."""
import pathlib
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

try:
    from PIL import Image
except ImportError:
    print("skipped: python3-pil is not installed")
    sys.exit(77)
if shutil.which("gnuplot") is None:
    print("skipped: gnuplot is not installed")
    sys.exit(77)

WIRESIM, SOURCE = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def wiresim(*args):
    return subprocess.run([str(WIRESIM), *map(str, args)], capture_output=True, text=True)


def check_png(path, panels):
    check(path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", f"{path.name}: no PNG signature")
    with Image.open(path) as image:
        image.verify()  # chunk CRCs and structure
    with Image.open(path) as image:
        width, height = image.size
        check(width == 1000 and height == 110 + 170 * panels,
              f"{path.name}: {width}x{height}, expected 1000 wide and a panel per signal")
        colours = image.convert("RGB").getcolors(1 << 16) or [(0, None)] * (1 << 16)
    background = max(colours)[0]
    drawn = 1 - background / (width * height)
    check(len(colours) > 8 and 0.01 < drawn < 0.6,
          f"{path.name}: looks blank ({len(colours)} colours, {drawn:.1%} drawn)")


def check_svg(path, columns):
    root = ET.parse(path).getroot()
    paths = [e for e in root.iter() if e.tag.endswith("path")]
    check(len(paths) >= len(columns) - 1, f"{path.name}: {len(paths)} paths")
    text = " ".join("".join(e.itertext()) for e in root.iter() if e.tag.endswith("text"))
    for name in columns[1:] + ["time [s]"]:
        check(name in text, f"{path.name}: no axis label '{name}'")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "fig5"
        run = wiresim("run", SOURCE / "diagrams/fig5_nominal.yaml", "-o", out, "-q")
        check(run.returncode == 0, f"run failed: {run.stderr}")
        plot = wiresim("plot", out)
        check(plot.returncode == 0, f"plot failed: {plot.stderr}")
        check("Warning" not in plot.stderr + plot.stdout, f"gnuplot warned: {plot.stdout}")
        scopes = sorted(p.stem for p in out.glob("*.csv"))
        check(scopes == ["compare", "pid.scope", "smc.scope"], f"scopes {scopes}")
        for scope in scopes:
            columns = (out / f"{scope}.csv").open().readline().strip().split(",")
            check_png(out / f"{scope}.png", len(columns) - 1)
            check_svg(out / f"{scope}.svg", columns)
        empty = pathlib.Path(tmp) / "empty"
        empty.mkdir()
        nothing = wiresim("plot", empty)
        check(nothing.returncode == 2 and "no Scope CSV" in nothing.stderr,
              f"plot of an empty directory: {nothing.returncode} {nothing.stderr}")
        one = pathlib.Path(tmp) / "one.yaml"
        one.write_text("wiresim: 1\nsimulation: {stop_time: 1}\nblocks:\n"
                       "  c: {type: Constant, value: 2}\n  s: {type: Scope, inputs: [c]}\n"
                       "connections: [c -> s.c]\n")
        flat = wiresim("run", one, "-o", pathlib.Path(tmp) / "one", "-q", "--plot")
        check(flat.returncode == 0 and (pathlib.Path(tmp) / "one/s.png").exists(),
              f"run --plot: {flat.returncode} {flat.stderr}")
        check("Warning" not in flat.stdout + flat.stderr, "a constant signal made gnuplot warn")
    for f in failures:
        print(f)
    print(f"{len(failures)} failed" if failures else "plot: all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
