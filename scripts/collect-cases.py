#!/usr/bin/env python3
"""Keeps a sweep's finished conditions in the repository, one folder each: the inverse of restore-cases.py.

  scripts/collect-cases.py SWEEP_DIR RESULTS_DIR [--replace]

For every case of SWEEP_DIR/cases/ that finished in a run of its own (a DONE
marker, summary.json with status "completed", analysis/analysis.json), this
script copies what a later sitting needs to RESULTS_DIR/<name>/: summary.json,
analysis.json, log.txt and average_forces.csv (the report's average-force
figures read it). scripts/restore-cases.py puts them back into a sweep folder
on a machine that lost its runs, so the sweep runs only the rest.

Cases that restore-cases.py put into the sweep folder are not collected again.
A condition RESULTS_DIR holds already is left alone when its summary is the
same; when it differs (the condition was run again) the script stops and names
it, unless --replace: committed results are not overwritten by accident.
"""

import filecmp
import json
import os
import shutil
import sys

from study_case_files import CASE_FILES


def finished_run(case_dir):
    """True for a case that finished here (not one restore-cases.py put back)."""
    done = os.path.join(case_dir, "DONE")
    if not (os.path.isfile(done) and os.path.isfile(os.path.join(case_dir, "analysis", "analysis.json"))):
        return False
    try:
        with open(done) as f:
            if "restored_from" in json.load(f):
                return False
        with open(os.path.join(case_dir, "summary.json")) as f:
            return json.load(f).get("status") == "completed"
    except (OSError, ValueError):
        return False


def collect(sweep_dir, results_dir, replace=False):
    collected, same = [], []
    root = os.path.join(sweep_dir, "cases")
    for name in sorted(os.listdir(root)):
        src = os.path.join(root, name)
        if not finished_run(src):
            continue
        dest = os.path.join(results_dir, name)
        kept = os.path.join(dest, "summary.json")
        if os.path.isfile(kept):
            if filecmp.cmp(kept, os.path.join(src, "summary.json"), shallow=False):
                same.append(name)
                continue
            if not replace:
                sys.exit(f"collect-cases: {kept} differs from {src}/summary.json (run again?); "
                         "--replace overwrites the collected condition")
        os.makedirs(dest, exist_ok=True)
        for rel, out in CASE_FILES:
            if os.path.isfile(os.path.join(src, rel)):
                shutil.copy2(os.path.join(src, rel), os.path.join(dest, out))
        collected.append(name)
    return collected, same


def main(argv):
    args = [a for a in argv[1:] if a != "--replace"]
    if len(args) != 2:
        sys.exit(__doc__)
    sweep_dir, results_dir = args
    if not os.path.isdir(os.path.join(sweep_dir, "cases")):
        sys.exit(f"collect-cases: {sweep_dir}: not a sweep folder (no cases/)")
    collected, same = collect(sweep_dir, results_dir, replace="--replace" in argv[1:])
    print(f"collect-cases: {len(collected)} condition(s) collected into {results_dir}: {' '.join(collected) or '-'}")
    if same:
        print(f"collect-cases: already collected: {' '.join(same)}")


if __name__ == "__main__":
    main(sys.argv)
