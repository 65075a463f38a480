"""The readers behind `millsense.read_run`, `read_sweep` and `read_compare`.

Every reader raises FileNotFoundError naming the file when it is absent, and
ValueError naming the file and the line when a table is malformed, so a
notebook says what is wrong with the folder rather than with the code.
"""

import csv
import gzip
import json
import math
import os

import numpy as np

# The face order of signals.csv and the wall groups (src/common/file_schema.hpp)
SHEET_ORDER = ("FF", "BF", "TF", "AL")


class Table:
    """Columns of a CSV as numpy arrays: table["t_s"], table.columns, len(table), table.comments."""

    def __init__(self, path, columns, data, comments=()):
        self.path = path
        self.columns = list(columns)
        self._data = data
        self.comments = list(comments)

    def __getitem__(self, column):
        try:
            return self._data[column]
        except KeyError:
            raise KeyError(f"{self.path}: no column '{column}' (columns: {', '.join(self.columns)})") from None

    def __contains__(self, column):
        return column in self._data

    def __len__(self):
        return len(self._data[self.columns[0]]) if self.columns else 0

    def to_pandas(self):
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("Table.to_pandas needs pandas (Debian: apt-get install python3-pandas)") from None
        return pd.DataFrame({c: self._data[c] for c in self.columns})

    def __repr__(self):
        return f"Table({os.path.basename(self.path)}: {len(self)} rows, {len(self.columns)} columns)"


def _number(text):
    t = text.strip()
    if t == "" or t.lower() in ("nan", "null"):
        return math.nan
    return float(t)


def _open_text(path):
    """A CSV, or a gzipped one (name ending in .gz: a collected condition's particle snapshot)."""
    if path.endswith(".gz"):
        return gzip.open(path, "rt", newline="", encoding="utf-8")
    return open(path, newline="", encoding="utf-8")


def read_csv(path, columns=None):
    """A CSV millsense wrote: '#' comment lines, a header, then rows. Numeric columns become float
    arrays (empty fields NaN), others arrays of str. A last line without its newline (a run killed
    while writing) is not a row. columns: read only these, all numeric (the fast path for a wide
    signals.csv: hundreds of columns, of which a figure needs a few); KeyError names a missing one.
    A name ending in .gz is read through gzip."""
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path}: no such file")
    with _open_text(path) as f:
        text = f.read()
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    elif lines:
        lines.pop()  # a partial last line
    comments, first = [], 0
    while first < len(lines) and lines[first].startswith("#"):
        comments.append(lines[first][1:].strip())
        first += 1
    if first >= len(lines):
        raise ValueError(f"{path}: no header line")
    if columns is not None:
        header = next(csv.reader([lines[first]]))
        missing = [c for c in columns if c not in header]
        if missing:
            raise KeyError(f"{path}: no column(s) {', '.join(missing)} (columns: {', '.join(header)})")
        idx = [header.index(c) for c in columns]
        try:
            data = np.loadtxt(lines[first + 1:], delimiter=",", usecols=idx, ndmin=2, dtype=float)
        except ValueError as e:
            raise ValueError(f"{path}: not a numeric table in columns {', '.join(columns)} ({e})") from None
        return Table(path, list(columns), {c: data[:, k] for k, c in enumerate(columns)}, comments)
    rows = list(csv.reader(lines[first:]))
    header, body = rows[0], rows[1:]
    cols = {c: [] for c in header}
    for k, row in enumerate(body, start=first + 2):
        if len(row) != len(header):
            raise ValueError(f"{path}:{k}: {len(row)} fields, the header has {len(header)}")
        for c, v in zip(header, row):
            cols[c].append(v)
    data = {}
    for c, values in cols.items():
        try:
            data[c] = np.array([_number(v) for v in values], dtype=float)
        except ValueError:
            data[c] = np.array(values, dtype=str)
    return Table(path, header, data, comments)


def read_csv_header(path):
    """The column names of a CSV millsense wrote (the first line after the '#' comments)."""
    with _open_text(path) as f:
        for line in f:
            if not line.startswith("#"):
                return next(csv.reader([line.rstrip("\r\n")]))
    raise ValueError(f"{path}: no header line")


def _json(path, required=True):
    if not os.path.isfile(path):
        if required:
            raise FileNotFoundError(f"{path}: no such file")
        return None
    with open(path, encoding="utf-8") as f:
        try:
            return json.load(f)
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}:{e.lineno}: not valid JSON ({e.msg})") from None


class _Folder:
    def __init__(self, folder):
        if not os.path.isdir(folder):
            raise FileNotFoundError(f"{folder}: no such folder")
        self.dir = folder
        self._tables = {}

    def path(self, *rel):
        return os.path.join(self.dir, *rel)

    def table(self, *rel):
        """A CSV of the folder, read once."""
        key = os.path.join(*rel)
        if key not in self._tables:
            self._tables[key] = read_csv(self.path(*rel))
        return self._tables[key]


class Run(_Folder):
    """One run folder (`millsense simulate`, then `millsense analyze`)."""

    def __init__(self, folder):
        super().__init__(folder)
        self.summary = _json(self.path("summary.json"))
        self.analysis = _json(self.path("analysis", "analysis.json"), required=False)

    @property
    def signals(self):
        """signals.csv: the virtual sensors' samples (N, N m, global frame)."""
        return self.table("signals.csv")

    @property
    def groups(self):
        """groups.csv of a generic scene: per wall group fx, fy, fz, torque about the axis."""
        return self.table("groups.csv")

    @property
    def average_forces(self):
        """analysis/average_forces.csv: FN_<face>, FP_<face> against theta_deg (Fig. 21)."""
        return self.table("analysis", "average_forces.csv")

    @property
    def average_torques(self):
        return self.table("analysis", "average_torques.csv")

    @property
    def torques(self):
        """analysis/torques.csv: the per-face torques of all lifters against time (Fig. 15)."""
        return self.table("analysis", "torques.csv")

    @property
    def front_view(self):
        return self.table("front_view.csv")

    @property
    def sensors(self):
        """The recorded lifters: [{"name", "lifter", "theta0_deg"}, ...]."""
        return list(self.summary.get("sensors") or [])

    def sheet(self, sensor, face):
        """(fx, fy, fz, tz) of one sheet of one virtual sensor from signals.csv, e.g. sheet("vs1", "FF")."""
        if face not in SHEET_ORDER:
            raise ValueError(f"face '{face}': one of {', '.join(SHEET_ORDER)}")
        s = self.signals
        return tuple(s[f"{sensor}_{face}_{c}"] for c in ("fx_n", "fy_n", "fz_n", "tz_nm"))

    @property
    def warnings(self):
        """Every warning of the run: the simulation's, then the analysis'."""
        return list(self.summary.get("warnings") or []) + list((self.analysis or {}).get("warnings") or [])

    def __repr__(self):
        s = self.summary
        return (f"Run({self.dir}: speed {s.get('speed_frac')}, fill {s.get('fill_frac')}, "
                f"P_DEM,Mill {s.get('p_dem_mill_w')} W)")


class Sweep(_Folder):
    """A sweep folder (`millsense sweep`): summary.csv, its cases, and the report's standard errors."""

    def __init__(self, folder):
        super().__init__(folder)
        self.summary = self.table("summary.csv")
        self.info = _json(self.path("summary.json"), required=False)

    @property
    def errors(self):
        """report/summary_errors.csv (written by `millsense report DIR`): every condition's powers and
        face torques with their batch-means standard errors; None before the report is made."""
        p = self.path("report", "summary_errors.csv")
        return read_csv(p) if os.path.isfile(p) else None

    @property
    def cases(self):
        """The finished cases' folder names (cases/<name>), in the order of summary.csv."""
        return [r.get("name") for r in (self.info or {}).get("rows", [])]

    def run(self, case):
        """One condition's run folder."""
        return Run(self.path("cases", case))

    def __repr__(self):
        return f"Sweep({self.dir}: {len(self.summary)} conditions)"


class Compare(_Folder):
    """A comparison folder (`millsense compare`): compare.json and compare.csv."""

    def __init__(self, folder):
        super().__init__(folder)
        self.result = _json(self.path("compare.json"))

    @property
    def runs(self):
        """compare.csv (run comparison: one row per run) as a Table."""
        return self.table("compare.csv")

    def __repr__(self):
        return f"Compare({self.dir})"


def read_run(folder):
    return Run(folder)


def read_sweep(folder):
    return Sweep(folder)


def read_compare(folder):
    return Compare(folder)
