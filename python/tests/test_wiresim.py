"""The Python bindings against closed forms, the command line's own CSV and located errors."""
import csv
import os
import pathlib
import subprocess
import threading

import numpy as np
import pytest

import wiresim

SOURCE = pathlib.Path(os.environ.get("WIRESIM_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BINARY = os.environ.get("WIRESIM_BINARY", str(SOURCE / "build/wiresim"))

DECAY = """wiresim: 1
parameters: {k: 1}
simulation: {stop_time: 2}
blocks:
  x: {type: Integrator, initial: 1}
  g: {type: Gain, gain: -k}
  scope: {type: Scope, inputs: [x]}
connections:
  - x -> g, scope.x
  - g -> x
"""


@pytest.fixture
def decay(tmp_path):
    path = tmp_path / "decay.yaml"
    path.write_text(DECAY)
    return path


def test_a_run_matches_the_closed_form_with_default_settings(decay):
    r = wiresim.run(decay)
    assert r.status == "ok" and r.ok and r.message == ""
    s = r["scope"]
    assert s.columns == ["time", "x"]
    assert len(s) == 201 and s.time[0] == 0 and s.time[-1] == 2
    assert np.max(np.abs(s["x"] - np.exp(-s.time))) < 1e-5  # rel_tol 1e-6 over two time constants
    assert r.end_time == 2 and r.stats["steps"] > 0 and r.stats["rhs_evaluations"] > 0


def test_parameters_and_settings_override_the_file(decay):
    r = wiresim.load(decay, parameters={"k": 3, "x.initial": 2.0}).run(stop_time=1)
    s = r["scope"]
    assert s.time[-1] == 1
    assert np.max(np.abs(s["x"] - 2 * np.exp(-3 * s.time))) < 1e-5


def test_scopes_are_the_command_lines_csv_exactly(tmp_path):
    diagram = SOURCE / "diagrams/fig5_nominal.yaml"
    out = tmp_path / "cli"
    subprocess.run([BINARY, "run", str(diagram), "-o", str(out), "-q"], check=True)
    r = wiresim.run(diagram)
    assert sorted(r.scopes) == sorted(p.stem for p in out.glob("*.csv"))
    for name, scope in r.scopes.items():
        with open(out / f"{name}.csv") as f:
            rows = list(csv.reader(f))
        assert scope.columns == rows[0]
        assert np.array_equal(scope.data, np.array(rows[1:], dtype=float))  # bit for bit


def test_output_dir_also_writes_the_csv(decay, tmp_path):
    r = wiresim.run(decay, output_dir=tmp_path / "out")
    assert (tmp_path / "out/scope.csv").read_text().startswith("time,x\n0,1\n")
    assert len(r["scope"]) == 201


def test_a_stop_block_ends_the_run_at_the_located_instant(tmp_path):
    path = tmp_path / "stop.yaml"
    path.write_text("wiresim: 1\nblocks:\n  c: {type: Clock}\n  f: {type: Fcn, expr: u - 0.505}\n"
                    "  stop: {type: Stop}\n  scope: {type: Scope, inputs: [t]}\n"
                    "connections: [c -> f, f -> stop, c -> scope.t]\n")
    r = wiresim.run(path)
    assert r.status == "stopped" and r.ok
    assert abs(r.end_time - 0.505) < 1e-9
    assert abs(r["scope"].time[-1] - 0.505) < 1e-9
    failing = wiresim.run(path, parameters={"stop.fail": True})
    assert failing.status == "failed" and not failing.ok and failing.message


def test_a_diagram_error_carries_file_line_and_column(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(DECAY.replace("gain: -k", "gain: -kk"))
    with pytest.raises(wiresim.DiagramError) as caught:
        wiresim.load(path)
    e = caught.value
    assert e.file == str(path) and e.line == 6 and e.column == 26  # at the name, in "-kk"
    assert "undefined name 'kk'" in str(e) and str(e).startswith(f"{path}:6:26: error:")
    assert isinstance(e, ValueError)
    with pytest.raises(wiresim.DiagramError, match="no_such"):
        wiresim.load(tmp_path / "bad.yaml", parameters={"no_such": 1})
    with pytest.raises(wiresim.DiagramError, match="unknown simulation setting"):
        wiresim.run(SOURCE / "diagrams/examples/spring.yaml", stop_tme=1)


def test_linearize_gives_the_robots_model_as_numpy():
    lin = wiresim.linearize(SOURCE / "tests/diagrams/twbmr_linearize.yaml")
    assert lin.A.shape == (4, 4) and lin.B.shape == (4, 1)
    # docs/twbmr-model.md: the model about upright with the Ooi parameter set.
    expected_A = np.array([[0, 1, 0, 0], [0, -0.00973125, 11.148054, 0], [0, 0, 0, 1],
                           [0, -0.02931862, 171.94055, 0]])
    expected_B = np.array([[0], [0.08153343], [0], [0.24564642]])
    assert np.allclose(lin.A, expected_A, rtol=1e-6, atol=1e-7)
    assert np.allclose(lin.B, expected_B, rtol=1e-6, atol=1e-9)
    assert len(lin.states) == 4 and lin.C.shape[1] == 4


def test_the_gil_is_released_while_a_run_integrates(ticks_while):
    diagram = SOURCE / "diagrams/fig5_nominal.yaml"
    # 200 s of simulated time: long enough (hundreds of ms) that a main thread locked out by a
    # held GIL would tick at most once or twice, however fast the machine.
    result, ticks = ticks_while(lambda: wiresim.run(diagram, stop_time=200))
    assert result.status == "ok"
    assert ticks > 5, "the main thread was blocked during the run"


def test_a_scope_as_a_pandas_dataframe(decay):
    pandas = pytest.importorskip("pandas")
    frame = wiresim.run(decay)["scope"].to_pandas()
    assert isinstance(frame, pandas.DataFrame) and list(frame.columns) == ["time", "x"]
    assert len(frame) == 201
    row = frame[np.isclose(frame.time, 0.6)]
    assert len(row) == 1 and abs(row.x.iloc[0] - np.exp(-0.6)) < 1e-5


def test_unknown_scope_and_column_name_what_there_is(decay):
    r = wiresim.run(decay)
    with pytest.raises(KeyError, match="scopes: scope"):
        r["nope"]
    with pytest.raises(KeyError, match="columns: time, x"):
        r["scope"]["y"]


def test_ctrl_c_stops_a_run_and_keeps_its_rows(tmp_path):
    import _thread
    diagram = SOURCE / "diagrams/fig5_nominal.yaml"
    timer = threading.Timer(0.3, _thread.interrupt_main)  # as Ctrl-C does, in the main thread
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            wiresim.run(diagram, stop_time=1e6, output_dir=tmp_path / "out")  # hours of work
    finally:
        timer.cancel()
    rows = (tmp_path / "out/compare.csv").read_text().splitlines()
    assert rows[0].startswith("time,") and 1 < len(rows) < 1e8
    last = rows[-1].split(",")
    # A whole row, short of the stop time (on a loaded machine the interrupt may come as early
    # as the first row).
    assert len(last) == len(rows[0].split(",")) and 0 <= float(last[0]) < 1e6
