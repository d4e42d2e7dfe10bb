"""A run's events and record, and sweeps, from Python against the command line's own files of
the same diagram: events.csv, run.yaml and summary.csv byte for byte, and their parsed values."""
import _thread
import csv
import math
import os
import pathlib
import re
import subprocess
import threading

import numpy as np
import pytest

import wiresim

SOURCE = pathlib.Path(os.environ.get("WIRESIM_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BINARY = os.environ.get("WIRESIM_BINARY", str(SOURCE / "build/wiresim"))
BALL = SOURCE / "diagrams/examples/bouncing_ball.yaml"


def cli(*args, cwd=None):
    return subprocess.run([BINARY, *map(str, args)], check=True, capture_output=True, text=True,
                          cwd=cwd)


def test_events_are_the_command_lines_events_csv(tmp_path):
    cli("run", BALL, "-o", tmp_path / "cli", "-q", "--events")
    r = wiresim.run(BALL, output_dir=tmp_path / "py")
    written = (tmp_path / "cli/events.csv").read_bytes()
    assert (tmp_path / "py/events.csv").read_bytes() == written
    rows = list(csv.reader(written.decode().splitlines()))
    assert rows[0] == list(wiresim.Events.columns)
    assert len(r.events) == len(rows) - 1
    for event, row in zip(r.events, rows[1:]):
        assert event == (float(row[0]), row[1], row[2], row[3])  # times bit for bit
    # The ball's impacts, against the closed form the diagram's description gives (ten impacts
    # within 1e-8 s at its rel_tol 1e-10): each is the velocity integrator's reset, at a located
    # falling crossing of the height (its reset input).
    impacts = r.events.where(block="velocity", event="reset")
    falls = [e for e in r.events.where(block="velocity", event="zero_crossing")
             if e.detail == "falling 1"]
    assert len(impacts) == len(falls) == 10
    assert [i.time for i in impacts] == [f.time for f in falls]
    t1, e = math.sqrt(2 * 10 / 9.81), 0.8
    for k, impact in enumerate(impacts, start=1):
        assert abs(impact.time - t1 * (1 + 2 * e * (1 - e ** (k - 1)) / (1 - e))) < 1e-8
        assert impact.detail.startswith("x = ")
    assert np.array_equal(r.events["time"], [float(row[0]) for row in rows[1:]])
    assert r.events["event"] == [row[2] for row in rows[1:]]
    assert r.stats["zero_crossings"] == len(r.events.where(event="zero_crossing"))


def test_the_run_record_is_the_command_lines_run_yaml(tmp_path):
    yaml = pytest.importorskip("yaml")

    class Yaml12Loader(yaml.SafeLoader):
        """PyYAML reads YAML 1.1, where 1e-08 (no dot) is text; run.yaml is YAML 1.2."""

    Yaml12Loader.add_implicit_resolver(
        "tag:yaml.org,2002:float", re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)[eE][-+]?\d+$"),
        list("-+0123456789."))
    diagram = SOURCE / "diagrams/fig5_nominal.yaml"
    cli("run", diagram, "-o", tmp_path / "cli", "-q", "--set", "x_step=0.5", "--stop-time", "3")
    r = wiresim.run(diagram, parameters={"x_step": 0.5}, output_dir=tmp_path / "py", stop_time=3)
    written = (tmp_path / "cli/run.yaml").read_text()
    assert r.record_yaml == written
    assert (tmp_path / "py/run.yaml").read_text() == written
    assert r.record == yaml.load(written, Loader=Yaml12Loader)
    assert r.record["set"] == ["x_step=0.5"] and r.record["parameters"]["x_step"] == 0.5
    assert r.record["simulation"]["stop_time"] == 3 and r.record["exit_status"] == 0
    assert r.record["statistics"]["steps"] == r.stats["steps"] > 0
    assert r.record["files"][0]["path"] == str(diagram)
    assert len(r.record["files"][0]["sha256"]) == 64


def test_a_failed_run_is_recorded_with_its_reason(tmp_path):
    path = tmp_path / "blowup.yaml"  # x' = x^2, x(0) = 1: x = 1/(1 - t) ends at t = 1
    path.write_text("wiresim: 1\nsimulation: {stop_time: 2}\nblocks:\n"
                    "  x: {type: Integrator, initial: 1}\n  sq: {type: Fcn, expr: u^2}\n"
                    "  scope: {type: Scope, inputs: [x]}\n"
                    "connections: [x -> sq, sq -> x, x -> scope.x]\n")
    r = wiresim.run(path)
    assert r.status == "failed" and r.record["exit_status"] == 1
    assert r.record["failure"] == r.message and r.message
    assert 0.99 < r.end_time <= 1.0


# y' = (k u - y) / tau, a unit step at 0: y = k (1 - exp(-t / tau)).
LAG = """wiresim: 1
parameters: {k: 1, tau: 1}
simulation: {stop_time: 3}
blocks:
  u: {type: Step, time: 0, before: 0, after: 1}
  g: {type: TransferFcn, num: [k], den: [tau, 1]}
  scope: {type: Scope, inputs: [y]}
connections:
  - u -> g
  - g -> scope.y
"""

# 2 x 3 grid points (one of them invalid: den [0, 0]) x 2 draws.
SWEEP = """wiresim_sweep: 1
diagram: lag.yaml
grid:
  k: [1, 2]
  g.den: [[1, 1], [0.5, 1], [0, 0]]
random:
  runs: 2
  seed: 3
  draw:
    u.time: {uniform: [0, 0.5]}
metrics:
  y_end: final(scope.y)
  half: crossing_time(scope.y, k / 2)
  area: integral(scope.y)
  never: crossing_time(scope.y, 10)
"""


@pytest.fixture
def lag_sweep(tmp_path):
    (tmp_path / "lag.yaml").write_text(LAG)
    (tmp_path / "sweep.yaml").write_text(SWEEP)
    return tmp_path / "sweep.yaml"


def test_a_sweep_is_the_command_lines_summary(lag_sweep, tmp_path):
    cli("sweep", lag_sweep, "-o", tmp_path / "cli", "-q", "--jobs", "1")
    summary_csv = (tmp_path / "cli/summary.csv").read_text()
    s = wiresim.sweep(lag_sweep, jobs=2, output_dir=tmp_path / "py")
    assert s.csv == summary_csv
    assert s.messages_csv == (tmp_path / "cli/messages.csv").read_text()
    for name in ("summary.csv", "messages.csv", "inputs.sha256"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()

    rows = list(csv.DictReader(summary_csv.splitlines()))
    assert len(s) == len(rows) == 12
    assert s.columns == ["run", "k", "g.den", "u.time", "status", "end_time", "steps", "y_end",
                         "half", "area", "never"]
    assert s["run"].dtype == np.int64 and list(s["run"]) == list(range(12))
    assert list(s["k"]) == [1] * 6 + [2] * 6
    assert list(s["g.den"]) == ["[1, 1]", "[1, 1]", "[0.5, 1]", "[0.5, 1]", "[0, 0]", "[0, 0]"] * 2
    assert list(s["status"]) == [row["status"] for row in rows]
    for name in ("u.time", "end_time", "y_end", "half", "area", "never"):
        expected = [float(row[name]) if row[name] else math.nan for row in rows]
        assert np.array_equal(s[name], expected, equal_nan=True), name

    # The values themselves: the closed form of each valid run, undefined cells as NaN.
    invalid = s["status"] == "invalid"
    assert list(np.flatnonzero(invalid)) == [4, 5, 10, 11]
    assert np.all(np.isnan(s["steps"][invalid])) and np.all(np.isnan(s["y_end"][invalid]))
    assert np.all(np.isnan(s["never"]))
    ok = ~invalid
    tau = np.where(s["g.den"] == "[1, 1]", 1.0, 0.5)[ok]
    k, delay = s["k"][ok], s["u.time"][ok]
    assert np.all(s["status"][ok] == "ok") and np.all(s["end_time"][ok] == 3)
    assert np.allclose(s["y_end"][ok], k * (1 - np.exp(-(3 - delay) / tau)), atol=1e-5)
    assert np.allclose(s["half"][ok], delay + tau * math.log(2), atol=2e-2)  # on the 10 ms grid
    assert [m.run for m in s.messages] == [4, 5, 10, 11]
    assert all(m.status == "invalid" and m.message for m in s.messages)


def test_a_sweep_gives_the_same_summary_whatever_the_jobs(lag_sweep):
    one = wiresim.sweep(lag_sweep, jobs=1)
    assert wiresim.sweep(lag_sweep, jobs=3).csv == one.csv
    frame = one.to_pandas() if _has_pandas() else None
    if frame is not None:
        assert list(frame.columns) == one.columns and len(frame) == 12


def _has_pandas():
    try:
        import pandas  # noqa: F401
        return True
    except ImportError:
        return False


def test_an_invalid_sweep_file_raises_a_located_error(tmp_path):
    (tmp_path / "lag.yaml").write_text(LAG)
    path = tmp_path / "unknown.yaml"
    path.write_text("wiresim_sweep: 1\ndiagram: lag.yaml\ngrid:\n  kk: [1, 2]\n")
    with pytest.raises(wiresim.DiagramError) as caught:
        wiresim.sweep(path)
    assert (caught.value.file, caught.value.line, caught.value.column) == (str(path), 4, 3)
    assert "'kk' names nothing" in caught.value.message
    with pytest.raises(ValueError, match="jobs"):
        wiresim.sweep(path, jobs=0)


def _long_sweep(tmp_path, runs):
    (tmp_path / "lag.yaml").write_text(LAG)
    path = tmp_path / "long.yaml"
    path.write_text("wiresim_sweep: 1\ndiagram: lag.yaml\nsimulation: {stop_time: 30}\n"
                    f"grid:\n  k: {{from: 1, to: 2, count: {runs}}}\n"
                    "metrics:\n  y_end: final(scope.y)\n")
    return path


def test_the_gil_is_released_while_a_sweep_runs(tmp_path, ticks_while):
    path = _long_sweep(tmp_path, 300)
    summary, ticks = ticks_while(lambda: wiresim.sweep(path, jobs=1))
    assert len(summary) == 300 and np.all(summary["status"] == "ok")
    assert ticks > 5, "the main thread was blocked during the sweep"


def test_ctrl_c_stops_a_sweep(tmp_path):
    path = _long_sweep(tmp_path, 100000)  # minutes of runs: the interrupt comes long before
    timer = threading.Timer(0.3, _thread.interrupt_main)  # as Ctrl-C does, in the main thread
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            wiresim.sweep(path, jobs=2, output_dir=tmp_path / "out")
    finally:
        timer.cancel()
    rows = (tmp_path / "out/summary.csv").read_text().splitlines()
    assert rows[0] == "run,k,status,end_time,steps,y_end" and 1 < len(rows) < 100001
