"""Readers for the files of a millsense run or sweep folder.

Only the Python standard library and numpy. Every reader raises MissingInput
(file absent, column absent, unreadable) with a message naming the file, so a
figure that needs it is skipped with that message instead of crashing the
report.
"""

import csv
import json
import math
import os
import re
import xml.etree.ElementTree as ET

import sys

import numpy as np

# The tables are read by the millsense Python package (python/millsense, copied beside these scripts
# into build/report/ and share/millsense/report/): one reader of millsense's CSV for notebooks and
# for the report. From the source tree, the package is found at ../../python.
try:
    from millsense import readers as _readers
except ImportError:  # running from src/report
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir, "python"))
    from millsense import readers as _readers


class MissingInput(Exception):
    """An input a figure needs is absent or unusable; the figure is skipped."""


def need_file(path):
    if not os.path.isfile(path):
        raise MissingInput(f"{path}: no such file")
    if os.path.getsize(path) == 0:
        raise MissingInput(f"{path}: empty file")
    return path


def read_json(path):
    need_file(path)
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise MissingInput(f"{path}: not readable JSON ({e})") from e


def json_number(obj, key, source):
    """obj[key] as a finite float, MissingInput otherwise (null, absent, text)."""
    v = obj.get(key)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v):
        raise MissingInput(f"{source}: key '{key}' missing or not a number")
    return float(v)


def json_ready(o):
    """o with every non-finite number (NaN, inf) as None, recursively, for json.dump (which would write
    NaN, not JSON); bools stay bools."""
    if isinstance(o, dict):
        return {k: json_ready(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [json_ready(v) for v in o]
    if isinstance(o, float) and not np.isfinite(o):
        return None
    return o


def write_csv(path, rows):
    """rows (dicts with the same keys, in column order) as CSV, atomically (temp file, rename); non-finite
    floats as nan, floats with 10 significant digits."""
    tmp = path + ".tmp"
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: ("nan" if isinstance(v, float) and not math.isfinite(v) else
                            (f"{v:.10g}" if isinstance(v, float) else v)) for k, v in r.items()})
    os.replace(tmp, path)


def write_json(path, obj):
    """obj as indented JSON (NaN and inf as null, json_ready), atomically."""
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(json_ready(obj), f, indent=2)
        f.write("\n")
    os.replace(tmp, path)


class Table:
    """Numeric CSV with a header row after optional '#' comment lines (millsense.read_csv), with the
    report's errors: MissingInput naming the file."""

    def __init__(self, path, columns=None):
        need_file(path)
        self.path = path
        try:
            if columns is None:
                t = _readers.read_csv(path)
                text = [c for c in t.columns if t[c].dtype.kind not in "fiu"]
                if text:
                    raise MissingInput(f"{path}: not a numeric table (column {text[0]} holds text)")
            else:
                t = _readers.read_csv(path, list(columns))
        except KeyError as e:
            raise MissingInput(str(e).strip("'\"")) from None
        except ValueError as e:
            raise MissingInput(str(e)) from None
        self.names = list(t.columns) if columns is None else _readers.read_csv_header(path)
        if len(t) == 0:
            raise MissingInput(f"{path}: no data rows")
        self.cols = {c: np.asarray(t[c], dtype=float) for c in t.columns}

    @classmethod
    def from_columns(cls, path, cols):
        """A table of columns already read ({name: array}, in order); path names their source in messages."""
        t = cls.__new__(cls)
        t.path, t.names, t.cols = path, list(cols), dict(cols)
        return t

    def __getitem__(self, name):
        if name not in self.cols:
            raise MissingInput(f"{self.path}: missing column {name}")
        return self.cols[name]

    def has(self, name):
        return name in self.cols

    def columns_matching(self, pattern):
        rx = re.compile(pattern)
        return [c for c in self.names if rx.fullmatch(c)]


def read_text_table(path):
    """CSV as a list of dicts of strings (for summary.csv, which may carry text columns)."""
    need_file(path)
    with open(path, encoding="utf-8", newline="") as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    if not rows:
        raise MissingInput(f"{path}: no data rows")
    return rows


def to_float(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return float("nan")
    return v


# ---------------------------------------------------------------- VTK XML
_VTK_TYPES = {
    "Int8": "i1", "UInt8": "u1", "Int16": "i2", "UInt16": "u2", "Int32": "i4", "UInt32": "u4",
    "Int64": "i8", "UInt64": "u8", "Float32": "f4", "Float64": "f8",
}


def read_pvd(path):
    """[(time, file path), ...] of a .pvd series, in time order (file paths joined to its folder)."""
    need_file(path)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise MissingInput(f"{path}: unreadable ({e})") from e
    out = []
    for ds in root.iter("DataSet"):
        try:
            out.append((float(ds.get("timestep")), os.path.join(os.path.dirname(path), ds.get("file"))))
        except (TypeError, ValueError):
            raise MissingInput(f"{path}: a DataSet without timestep or file") from None
    return sorted(out)


def read_vtp(path):
    """Point coordinates and point arrays of a .vtp with raw appended data.

    Layout written by src/io/vtk_writer.cpp: XML header, then
    '<AppendedData encoding="raw">', whitespace, '_', then for every array a
    byte count (header_type, UInt64 there) followed by the bytes; each
    DataArray's offset counts from the byte after '_'.
    Returns {"points": (n, 3) array, "<name>": (n,) or (n, k) array, ...}.
    """
    need_file(path)
    with open(path, "rb") as f:
        raw = f.read()
    tag = raw.find(b"<AppendedData")
    if tag < 0:
        raise MissingInput(f"{path}: no <AppendedData> block (only raw appended VTK files are read)")
    head_end = raw.find(b">", tag)
    marker = raw.find(b"_", head_end)
    if head_end < 0 or marker < 0:
        raise MissingInput(f"{path}: malformed <AppendedData> block")
    appended_tag = raw[tag:head_end + 1].decode("ascii", "replace")
    if 'encoding="raw"' not in appended_tag:
        raise MissingInput(f"{path}: appended data is not raw (base64 is not read)")
    data_start = marker + 1
    try:
        root = ET.fromstring(raw[:tag].decode("utf-8") + "</VTKFile>")
    except (ET.ParseError, UnicodeDecodeError) as e:
        raise MissingInput(f"{path}: unreadable XML header ({e})") from e
    if root.get("compressor"):
        raise MissingInput(f"{path}: compressed VTK data is not read")
    endian = ">" if root.get("byte_order") == "BigEndian" else "<"
    size_type = np.dtype(endian + ("u4" if root.get("header_type") == "UInt32" else "u8"))
    piece = root.find("./PolyData/Piece")
    if piece is None:
        raise MissingInput(f"{path}: no PolyData Piece")
    n_points = int(piece.get("NumberOfPoints", "0"))

    def decode(array_el, what):
        if array_el.get("format") != "appended":
            raise MissingInput(f"{path}: array {what} is not in appended format")
        vtk_type = array_el.get("type")
        if vtk_type not in _VTK_TYPES:
            raise MissingInput(f"{path}: array {what} has unsupported type {vtk_type}")
        start = data_start + int(array_el.get("offset", "0"))
        if start + size_type.itemsize > len(raw):
            raise MissingInput(f"{path}: array {what} offset past the end of the file")
        nbytes = int(np.frombuffer(raw, size_type, 1, start)[0])
        start += size_type.itemsize
        if start + nbytes > len(raw):
            raise MissingInput(f"{path}: array {what} truncated")
        values = np.frombuffer(raw, np.dtype(endian + _VTK_TYPES[vtk_type]), nbytes // np.dtype(
            _VTK_TYPES[vtk_type]).itemsize, start)
        k = int(array_el.get("NumberOfComponents", "1"))
        if values.size != n_points * k:
            raise MissingInput(f"{path}: array {what} has {values.size} values, expected {n_points} x {k}")
        return values.reshape(n_points, k) if k > 1 else values

    out = {}
    pts = piece.find("./Points/DataArray")
    if pts is None:
        raise MissingInput(f"{path}: no Points array")
    out["points"] = decode(pts, "Points")
    for el in piece.findall("./PointData/DataArray"):
        out[el.get("Name")] = decode(el, el.get("Name"))
    return out


# ---------------------------------------------------------------- STL
def read_stl_triangles(path):
    """(n, 3, 3) float array of triangle vertices from a binary or ASCII STL."""
    need_file(path)
    with open(path, "rb") as f:
        raw = f.read()
    if len(raw) >= 84:
        n = int(np.frombuffer(raw, "<u4", 1, 80)[0])
        if 84 + 50 * n == len(raw):
            rec = np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
            return np.frombuffer(raw, rec, n, 84)["v"].astype(float)
    text = raw.decode("ascii", "replace")
    verts = re.findall(r"vertex\s+(\S+)\s+(\S+)\s+(\S+)", text)
    if not verts or len(verts) % 3:
        raise MissingInput(f"{path}: neither a binary nor an ASCII STL")
    return np.array(verts, dtype=float).reshape(-1, 3, 3)


def section_segments(triangles, tol=1e-9):
    """Edges lying in the lowest z plane: the cross-section of an extruded ring, (m, 2, 2)."""
    z = triangles[:, :, 2]
    z0 = z.min()
    segs = []
    for a, b in ((0, 1), (1, 2), (2, 0)):
        on = (np.abs(z[:, a] - z0) < tol + 1e-6 * abs(z0)) & (np.abs(z[:, b] - z0) < tol + 1e-6 * abs(z0))
        segs.append(np.stack([triangles[on, a, :2], triangles[on, b, :2]], axis=1))
    return np.concatenate(segs) if segs else np.zeros((0, 2, 2))


# ---------------------------------------------------------------- front view
def read_front_view(path):
    """front_view.csv as 2-D grids: dict x, y (cell centres, 1-D) and occupancy, speed, vx, vy (ny, nx)."""
    t = Table(path, ["x_m", "y_m", "occupancy", "vx_m_s", "vy_m_s", "speed_m_s"])
    xs, ys = np.unique(t["x_m"]), np.unique(t["y_m"])
    ix = np.searchsorted(xs, t["x_m"])
    iy = np.searchsorted(ys, t["y_m"])
    grids = {"x": xs, "y": ys}
    for name, col in (("occupancy", "occupancy"), ("speed", "speed_m_s"), ("vx", "vx_m_s"), ("vy", "vy_m_s")):
        g = np.full((ys.size, xs.size), np.nan)
        g[iy, ix] = t[col]
        grids[name] = g
    return grids
