"""wiresim from Python: load a block diagram, run it, get every Scope as numpy arrays.

    import wiresim
    d = wiresim.load("diagrams/fig5_nominal.yaml", parameters={"x_step": 0.5})
    r = d.run(stop_time=5)
    r.status                      # "ok", "stopped" (a Stop block) or "failed"
    t, x = r["compare"].time, r["compare"]["x_smc"]
    r["compare"].to_pandas()      # a DataFrame, when pandas is installed
    r.events["time"], r.events[0] # the rows of events.csv
    r.record["statistics"]        # the fields of run.yaml
    lin = d.linearize()           # lin.A, lin.B, lin.C, lin.D as numpy arrays
    s = wiresim.sweep("diagrams/sweeps/mass_pid.yaml", jobs=2)
    s["x_end"], s["status"]       # summary.csv's columns as numpy arrays

A diagram that is invalid raises wiresim.DiagramError, which carries file, line and column.
The run integrates with the GIL released, so other Python threads go on meanwhile.
docs/python.md has the whole guide.
"""
import math
import os

import numpy as np

from . import _wiresim
from ._results import Event, Events, Linearization, Result, Scope
from ._sweep import Message, Summary
from ._wiresim import DiagramError

__all__ = ["load", "run", "linearize", "sweep", "Diagram", "Result", "Scope", "Events", "Event",
           "Linearization", "Summary", "Message", "DiagramError"]


def _yaml(value):
    """A Python value as the YAML text that `--set NAME=VALUE` reads."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(float(value))
    if isinstance(value, np.ndarray):
        return _yaml(value.tolist())
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml(v) for v in value) + "]"
    if isinstance(value, str):
        return value  # an expression, or a text parameter, taken as written
    raise TypeError(f"cannot pass {type(value).__name__} {value!r} to a diagram")


def _sets(parameters):
    """{"Kp": 5, "pid.P": 2} -> ["Kp=5", "pid.P=2"]: workspace names or BLOCK.PARAM."""
    return [f"{name}={_yaml(value)}" for name, value in (parameters or {}).items()]


class Diagram:
    """A diagram file with its parameter overrides, compiled (and so checked) on creation."""

    def __init__(self, path, parameters=None):
        self.path = os.fspath(path)
        self.parameters = dict(parameters or {})
        info = _wiresim.check(self.path, _sets(self.parameters))
        self.name, self.blocks, self.states = info["name"], info["blocks"], info["states"]

    def run(self, output_dir=None, **settings):
        """Simulates; keyword arguments override simulation settings (stop_time=5,
        solver="rk4", rel_tol=1e-8, ...). With output_dir the files of
        `wiresim run -o DIR --events` are written there too: the CSVs, events.csv, run.yaml."""
        raw = _wiresim.run(self.path, _sets(self.parameters), settings,
                           os.fspath(output_dir) if output_dir else "")
        scopes = {name: Scope(name, columns, data) for name, (columns, data) in raw["scopes"].items()}
        return Result(raw["status"], raw["message"], raw["end_time"], raw["stats"], scopes,
                      Events(*raw["events"]), raw["record"], raw["record_yaml"])

    def linearize(self):
        """A, B, C, D about the initial state: top-level Inports in, top-level Outports out."""
        return Linearization(**_wiresim.linearize(self.path, _sets(self.parameters)))

    def __repr__(self):
        return f"<Diagram {self.name} ({self.path}): {len(self.blocks)} blocks>"


def load(path, parameters=None):
    """The diagram at `path` with `parameters` overriding workspace names or BLOCK.PARAM."""
    return Diagram(path, parameters)


def run(path, parameters=None, output_dir=None, **settings):
    """load(path, parameters).run(output_dir, **settings)."""
    return load(path, parameters).run(output_dir, **settings)


def linearize(path, parameters=None):
    """load(path, parameters).linearize()."""
    return load(path, parameters).linearize()


def sweep(path, jobs=None, output_dir=None):
    """Carries out every run of the sweep file at `path` (docs/sweeps.md) on `jobs` threads
    (default: one per core), with the GIL released, and returns its Summary: the columns of
    summary.csv as numpy arrays, byte for byte what `wiresim sweep` writes (whatever `jobs`).
    With output_dir the directory `wiresim sweep -o DIR` writes is written too. An invalid sweep
    file raises DiagramError before any run; a failing run is a row with status failed."""
    if jobs is not None and int(jobs) < 1:
        raise ValueError(f"jobs must be at least 1, not {jobs}")
    raw = _wiresim.sweep(os.fspath(path), int(jobs or 0),
                         os.fspath(output_dir) if output_dir else "")
    return Summary(raw["summary"], raw["messages"])
