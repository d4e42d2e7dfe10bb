#!/usr/bin/env python3
"""`wiresim report` in a real browser: Debian's chromium, headless, loads offline the page of a
real run, `wiresim run --events` of the bouncing ball (diagrams/examples/bouncing_ball.yaml:
ten impacts, each a located crossing and a reset). The page must log no console error, draw
every series of every Scope (the page counts what uPlot drew on <body>), draw the diagram that
run.yaml names, show every field of run.yaml with its value and every row of events.csv, and
its screenshot must not be blank. Run by ctest as
    report_test.py WIRESIM SOURCE_DIR
Exits 77 (ctest's skip) when chromium, or python3-pil for the screenshot, is missing."""
import csv
import html
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
if CHROMIUM is None:
    print("skipped: chromium is not installed (tools/install_deps.sh installs it for the tests)")
    sys.exit(77)
try:
    from PIL import Image
except ImportError:
    print("skipped: python3-pil is not installed")
    sys.exit(77)

WIRESIM, SOURCE = pathlib.Path(sys.argv[1]).resolve(), pathlib.Path(sys.argv[2]).resolve()
failures = []

def check(condition, message):
    if not condition:
        failures.append(message)


def browse(page, tmp):
    """Loads `page` once: its DOM after the scripts ran, the console log, a screenshot."""
    shot = tmp / "screenshot.png"
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
             "--disable-component-update", "--disable-sync", "--no-first-run",
             f"--user-data-dir={tmp / 'profile'}", "--enable-logging=stderr", "--v=0",
             "--virtual-time-budget=5000", "--window-size=1200,1600", f"--screenshot={shot}",
             "--dump-dom", page.as_uri()]
    done = subprocess.run([CHROMIUM, *flags], capture_output=True, text=True, timeout=120)
    return done.stdout, done.stderr, shot


def tables(dom):
    """The page's tables after the scripts ran: {id or the h2 before it: [[cell texts]]}."""
    found = {}
    for m in re.finditer(r"<h2>([^<]*)</h2>|<table(?: id=\"([^\"]*)\")?>(.*?)</table>", dom, re.S):
        if m.group(1) is not None:
            section = m.group(1)
            continue
        rows = re.findall(r"<tr>(.*?)</tr>", m.group(3), re.S)
        found[m.group(2) or section] = [
            [html.unescape(c) for c in re.findall(r"<t[hd]>(.*?)</t[hd]>", r, re.S)] for r in rows]
    return found


def scalar_fields(yaml_text):
    """run.yaml's scalar fields as the page names them (KEY, or MAPPING.KEY) with their text."""
    fields, parent = {}, None
    for line in yaml_text.splitlines():
        m = re.match(r"^( *)([A-Za-z_][A-Za-z0-9_.]*): *(.*)$", line)
        if not m:
            continue
        indent, key, value = m.groups()
        if indent == "":
            parent = key
            if value:
                fields[key] = value
        elif len(indent) == 2 and parent in ("parameters", "simulation", "statistics"):
            fields[parent + "." + key] = value
    return fields


def check_run_facts(facts, run_yaml):
    shown = dict(row for row in facts if len(row) == 2)
    fields = scalar_fields(run_yaml)
    check(len(fields) > 20, f"only {len(fields)} fields in run.yaml")
    for key, value in fields.items():
        check(shown.get(key) == value, f"run.yaml's {key} is {value}, the page shows "
                                       f"{shown.get(key)}")
    digest = re.search(r"sha256: ([0-9a-f]{64})", run_yaml).group(1)
    check(digest in shown.get("files", ""), "the diagram's SHA-256 is not on the page")
    check(shown.get("files", "").startswith("[{path: "),
          f"the files are not one flow list: {shown.get('files')!r}")
    check(shown.get("simulation.rel_tol") == "1e-10" and "statistics.steps" in shown,
          "the run's settings and statistics are not on the page")


def check_events(table, events_csv):
    with open(events_csv, newline="") as f:
        rows = list(csv.reader(f))
    check(len(rows) > 20, f"the run logged only {len(rows) - 1} events")
    check(table == rows, f"the events table ({len(table) - 1} rows) is not events.csv "
                         f"({len(rows) - 1} rows)")


def main():
    with tempfile.TemporaryDirectory() as name:
        tmp = pathlib.Path(name)
        out = tmp / "ball"
        run = subprocess.run([WIRESIM, "run", SOURCE / "diagrams/examples/bouncing_ball.yaml",
                              "-o", out, "-q", "--events"], capture_output=True, text=True)
        check(run.returncode == 0, f"run: {run.stderr}")
        # No --diagram: the page finds the diagram through run.yaml.
        report = subprocess.run([WIRESIM, "report", out], capture_output=True, text=True)
        check(report.returncode == 0, f"report: {report.stderr}")
        page = out / "report.html"
        text = page.read_text()
        external = re.findall(r"""(?:src|href)\s*=\s*["'](?:https?:)?//""", text)
        check(not external, f"the page loads something from the network: {external}")
        signals = sum(len(p.open().readline().split(",")) - 1 for p in out.glob("*.csv")
                      if p.name != "events.csv")
        check(signals == 2, f"{signals} signals (height, velocity expected)")
        dom, log, shot = browse(page, tmp)
        body = re.search(r"<body([^>]*)>", dom)
        attributes = dict(re.findall(r'data-([a-z-]+)="([^"]*)"', body.group(1) if body else ""))
        check(attributes.get("series-expected") == str(signals),
              f"the page meant to draw {attributes.get('series-expected')} series, not {signals}")
        check(attributes.get("series-drawn") == str(signals),
              f"uPlot drew {attributes.get('series-drawn')} of {signals} series")
        check(attributes.get("errors") == "0", f"script errors: {attributes.get('errors')}")
        console = [line for line in log.splitlines() if "CONSOLE" in line]
        check(not console, f"console messages: {console}")
        check("<svg" in dom and "restitution" in dom, "no diagram SVG")
        found = tables(dom)
        check_run_facts(found.get("Run", []), (out / "run.yaml").read_text())
        check_events(found.get("events", []), out / "events.csv")
        with Image.open(shot) as image:
            colours = image.convert("RGB").getcolors(1 << 16) or [(0, None)] * (1 << 16)
            background = max(colours)[0] / (image.size[0] * image.size[1])
        check(len(colours) > 20 and background < 0.97,
              f"the screenshot looks blank ({len(colours)} colours, {background:.1%} background)")
    for f in failures:
        print(f)
    print(f"{len(failures)} failed" if failures else "report: all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
