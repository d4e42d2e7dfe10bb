"""A sweep's summary as columns: summary.csv as `wiresim sweep` writes it, read into numpy."""
import csv
import io
from collections import namedtuple

import numpy as np

Message = namedtuple("Message", ["run", "status", "message"])
Message.__doc__ = "One row of messages.csv: why run `run` is failed or invalid."


def _numbers(cells, integer):
    """Numeric cells as int64 (when `integer` and none is empty) or float64, an empty cell (a
    metric that is undefined, an invalid run's steps) as NaN."""
    if integer and "" not in cells:
        return np.array([int(c) for c in cells], dtype=np.int64)
    return np.array([float(c) if c != "" else np.nan for c in cells], dtype=float)


def _values(cells):
    """A grid or drawn name's values: bool for true/false, numbers as _numbers, else an object
    array of the texts (a file name, a vector as its flow list "[1, 2]")."""
    if cells and all(c in ("true", "false") for c in cells):
        return np.array([c == "true" for c in cells])
    for integer in (True, False):
        try:
            return _numbers(cells, integer)
        except ValueError:
            pass
    return np.array(cells, dtype=object)


def _columns(header, rows):
    """summary.csv's columns by name: run, the grid and drawn names, status, end_time, steps,
    then the metrics (always float)."""
    cells = [list(c) for c in zip(*rows)] if rows else [[] for _ in header]
    status = header.index("status", 1)
    data = {}
    for i, (name, column) in enumerate(zip(header, cells)):
        if i == 0 or name == "steps" and i == status + 2:
            data[name] = _numbers(column, integer=True)
        elif i < status:
            data[name] = _values(column)
        elif i == status:
            data[name] = np.array(column, dtype=object)
        else:
            data[name] = _numbers(column, integer=False)
    return data


class Summary:
    """The summary of a sweep: one row per run, in run order, with the columns of summary.csv
    (run, the grid names, the drawn names, status, end_time, steps, the metrics).

    summary["theta_peak"] is a column as a numpy array; summary.columns names them;
    summary.csv and summary.messages_csv are the files' exact text; summary.messages lists the
    failed and invalid runs' messages."""

    def __init__(self, summary_csv, messages_csv):
        self.csv, self.messages_csv = summary_csv, messages_csv
        rows = list(csv.reader(io.StringIO(summary_csv)))
        self.columns = rows[0]
        self._data = _columns(self.columns, rows[1:])
        self.messages = [Message(int(r[0]), r[1], r[2])
                         for r in list(csv.reader(io.StringIO(messages_csv)))[1:]]

    def __getitem__(self, column):
        try:
            return self._data[column]
        except KeyError:
            raise KeyError(f"the summary has no column {column!r} "
                           f"(columns: {', '.join(self.columns)})") from None

    def __len__(self):
        return len(self._data["run"])

    def __iter__(self):
        return iter(self.columns)

    def to_pandas(self):
        """A pandas DataFrame of the summary (pandas must be installed)."""
        import pandas
        return pandas.DataFrame({name: self._data[name] for name in self.columns})

    def __repr__(self):
        return f"<Summary: {len(self)} runs, columns {self.columns}>"
