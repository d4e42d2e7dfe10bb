#!/usr/bin/env python3
"""`wiresim report` in a real browser: Debian's chromium, headless, loads the page of a Figure 5
run offline; the page must log no console error, draw every series of every Scope (the page
counts what uPlot drew on <body>), show the run facts and the events, and its screenshot must
not be blank. Run by ctest as
    report_test.py WIRESIM SOURCE_DIR
Exits 77 (ctest's skip) when chromium, or python3-pil for the screenshot, is missing."""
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

WIRESIM, SOURCE = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
failures = []

# Written beside the CSVs as a run writes them, to check that the page shows them.
EVENTS = 'time,block,event,detail\n0.5,smc.smc.sgn,zero crossing,"rising, 1"\n1,pid.ref,step,\n'
RUN_YAML = "wiresim: 0.1.0\ndiagram: fig5_nominal.yaml\nstatistics: {steps: 1234, events: 2}\n"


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


def main():
    with tempfile.TemporaryDirectory() as name:
        tmp = pathlib.Path(name)
        out = tmp / "fig5"
        run = subprocess.run([WIRESIM, "run", SOURCE / "diagrams/fig5_nominal.yaml", "-o", out,
                              "-q"], capture_output=True, text=True)
        check(run.returncode == 0, f"run: {run.stderr}")
        (out / "events.csv").write_text(EVENTS)
        if not (out / "run.yaml").exists():
            (out / "run.yaml").write_text(RUN_YAML)
        report = subprocess.run([WIRESIM, "report", out, "--diagram",
                                 SOURCE / "diagrams/fig5_nominal.yaml"],
                                capture_output=True, text=True)
        check(report.returncode == 0, f"report: {report.stderr}")
        page = out / "report.html"
        html = page.read_text()
        external = re.findall(r"""(?:src|href)\s*=\s*["'](?:https?:)?//""", html)
        check(not external, f"the page loads something from the network: {external}")
        signals = sum(len(p.open().readline().split(",")) - 1 for p in out.glob("*.csv")
                      if p.name != "events.csv")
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
        check("<svg" in dom and "compare" in dom, "no diagram SVG")
        check("rising, 1" in dom and "pid.ref" in dom, "the events table is missing")
        check("statistics.steps" in dom, "the run.yaml facts are missing")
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
