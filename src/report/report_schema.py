"""The names of millsense's files: the lifter faces and their order, the
columns of signals.csv, groups.csv and a sweep's summary.csv. They are defined
once, in the C++ (src/common/file_schema.hpp); `millsense report` passes them
in MILLSENSE_SCHEMA_JSON (what `millsense schema` prints), so nothing here
repeats them. Run on its own, the module asks `millsense schema` ($MILLSENSE,
the executable beside the report folder, or on PATH)."""

import json
import os
import shutil
import subprocess


def _load():
    text = os.environ.get("MILLSENSE_SCHEMA_JSON")
    if text:
        return json.loads(text)
    here = os.path.dirname(os.path.abspath(__file__))
    for exe in (os.environ.get("MILLSENSE"), os.path.join(here, "..", "millsense"), shutil.which("millsense")):
        if exe and os.path.isfile(exe) and os.access(exe, os.X_OK):
            r = subprocess.run([exe, "schema"], capture_output=True, text=True, check=True)
            os.environ["MILLSENSE_SCHEMA_JSON"] = r.stdout
            return json.loads(r.stdout)
    raise RuntimeError("the file names come from `millsense schema`: run the report through `millsense report`, "
                       "or set MILLSENSE to the millsense executable")


SCHEMA = _load()
SHEET_ORDER = tuple(f["name"] for f in SCHEMA["faces"])  # FF, BF, TF, AL: wall groups and signals.csv
PAPER_FACE_ORDER = tuple(SCHEMA["faces_paper_order"])  # FF, AL, BF, TF: the paper's results
FACE_LONG_NAMES = {f["name"]: f["long_name"] for f in SCHEMA["faces"]}
SIGNALS_LEAD = tuple(SCHEMA["signals"]["lead"])
SIGNALS_TRAIL = tuple(SCHEMA["signals"]["trail"])
SUMMARY_COLUMNS = list(SCHEMA["sweep_summary"]["columns"])


def sheet_column(sensor, face, component):
    """signals.csv column of one sheet quantity: sheet_column("vs1", "FF", "fx_n") -> "vs1_FF_fx_n"."""
    return SCHEMA["signals"]["sheet_column"].format(sensor=sensor, face=face, component=component)
