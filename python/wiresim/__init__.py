"""wiresim from Python: load a block diagram, run it, get every Scope as numpy arrays.

    import wiresim
    d = wiresim.load("diagrams/fig5_nominal.yaml", parameters={"x_step": 0.5})
    r = d.run(stop_time=5)
    r.status                      # "ok", "stopped" (a Stop block) or "failed"
    t, x = r["compare"].time, r["compare"]["x_smc"]
    r["compare"].to_pandas()      # a DataFrame, when pandas is installed
    lin = d.linearize()           # lin.A, lin.B, lin.C, lin.D as numpy arrays

A diagram that is invalid raises wiresim.DiagramError, which carries file, line and column.
The run integrates with the GIL released, so other Python threads go on meanwhile.
docs/python.md has the whole guide.
"""
import math
import os
from dataclasses import dataclass, field

import numpy as np

from . import _wiresim
from ._wiresim import DiagramError

__all__ = ["load", "run", "linearize", "Diagram", "Result", "Scope", "Linearization",
           "DiagramError"]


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


class Scope:
    """One Scope's record: `time`, then one column per input, as in its CSV."""

    def __init__(self, name, columns, data):
        self.name, self.columns, self.data = name, list(columns), data

    @property
    def time(self):
        return self.data[:, 0]

    def __getitem__(self, column):
        try:
            return self.data[:, self.columns.index(column)]
        except ValueError:
            raise KeyError(f"scope {self.name!r} has no column {column!r} "
                           f"(columns: {', '.join(self.columns)})") from None

    def __len__(self):
        return self.data.shape[0]

    def to_pandas(self):
        """A pandas DataFrame with the CSV's columns (pandas must be installed)."""
        import pandas
        return pandas.DataFrame(self.data, columns=self.columns)

    def __repr__(self):
        return f"<Scope {self.name}: {len(self)} rows, columns {self.columns}>"


@dataclass
class Result:
    """What a run gave: its status, statistics and every Scope's rows."""
    status: str            # "ok", "stopped" (a Stop block ended it) or "failed"
    message: str           # why it stopped or failed ("" when ok)
    end_time: float        # the simulated time reached
    stats: dict            # steps, rhs_evaluations, events, zero_crossings, ... wall_seconds
    scopes: dict = field(default_factory=dict)  # name -> Scope

    @property
    def ok(self):
        """True unless the simulation failed (a Stop without `fail` is a normal end)."""
        return self.status != "failed"

    def __getitem__(self, scope):
        try:
            return self.scopes[scope]
        except KeyError:
            raise KeyError(f"no scope {scope!r} (scopes: {', '.join(self.scopes)})") from None


@dataclass
class Linearization:
    """x' = A x + B u, y = C x + D u about the initial state (wiresim linearize)."""
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: list
    inputs: list
    outputs: list


class Diagram:
    """A diagram file with its parameter overrides, compiled (and so checked) on creation."""

    def __init__(self, path, parameters=None):
        self.path = os.fspath(path)
        self.parameters = dict(parameters or {})
        info = _wiresim.check(self.path, _sets(self.parameters))
        self.name, self.blocks, self.states = info["name"], info["blocks"], info["states"]

    def run(self, output_dir=None, **settings):
        """Simulates; keyword arguments override simulation settings (stop_time=5,
        solver="rk4", rel_tol=1e-8, ...). With output_dir the CSVs are written there too."""
        raw = _wiresim.run(self.path, _sets(self.parameters), settings,
                           os.fspath(output_dir) if output_dir else "")
        scopes = {name: Scope(name, columns, data) for name, (columns, data) in raw["scopes"].items()}
        return Result(raw["status"], raw["message"], raw["end_time"], raw["stats"], scopes)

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
