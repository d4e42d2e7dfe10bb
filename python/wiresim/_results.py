"""What a run gives back: Scopes as numpy arrays, the events, the run record."""
from collections import namedtuple
from dataclasses import dataclass, field

import numpy as np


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


Event = namedtuple("Event", ["time", "block", "event", "detail"])
Event.__doc__ = """One row of events.csv: when, which block, what (zero_crossing, mode, reset,
time_event, stop) and its detail ("rising 1", a Stop's message, or "")."""


class Events:
    """The events of a run, in the order the run met them: the rows of events.csv.

    events[0] is an Event (time, block, event, detail); events["time"] is a numpy array of the
    times, events["block"], events["event"] and events["detail"] are lists of texts."""

    columns = Event._fields

    def __init__(self, times, blocks, events, details):
        self.time = np.array(times, dtype=float)
        self.block, self.event, self.detail = list(blocks), list(events), list(details)

    def __len__(self):
        return len(self.block)

    def __getitem__(self, key):
        if isinstance(key, str):
            if key not in self.columns:
                raise KeyError(f"events have no column {key!r} (columns: {', '.join(self.columns)})")
            return getattr(self, key)
        if isinstance(key, slice):
            return list(self)[key]
        return Event(float(self.time[key]), self.block[key], self.event[key], self.detail[key])

    def __iter__(self):
        for i in range(len(self)):
            yield Event(float(self.time[i]), self.block[i], self.event[i], self.detail[i])

    def where(self, block=None, event=None):
        """The events of one block and/or of one kind, as a list of Event."""
        return [e for e in self if (block is None or e.block == block)
                and (event is None or e.event == event)]

    def to_pandas(self):
        """A pandas DataFrame with events.csv's columns (pandas must be installed)."""
        import pandas
        return pandas.DataFrame({"time": self.time, "block": self.block, "event": self.event,
                                 "detail": self.detail})

    def __repr__(self):
        return f"<Events: {len(self)}>"


@dataclass
class Result:
    """What a run gave: its status, statistics, every Scope's rows, its events and record."""
    status: str            # "ok", "stopped" (a Stop block ended it) or "failed"
    message: str           # why it stopped or failed ("" when ok)
    end_time: float        # the simulated time reached
    stats: dict            # steps, rhs_evaluations, events, zero_crossings, ... wall_seconds
    scopes: dict = field(default_factory=dict)  # name -> Scope
    events: Events = None  # the rows events.csv would hold
    record: dict = None    # the fields of run.yaml: wiresim, diagram, files, set, parameters,
    #                        simulation, statistics, exit_status (and failure)
    record_yaml: str = ""  # run.yaml's text, as `wiresim run` writes it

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
