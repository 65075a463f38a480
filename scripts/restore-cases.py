#!/usr/bin/env python3
"""Puts a study's committed conditions back into a sweep folder, so the sweep runs only the rest.

  scripts/restore-cases.py RESULTS_DIR SWEEP_DIR

A study that spans sittings on machines that do not keep their run folders
keeps, per finished condition, a folder RESULTS_DIR/<case name>/ with the run's
summary.json and the analysis' analysis.json (docs/results/industrial-ball-mill/
c65-j25/, ...), and may keep the analysis' average_forces.csv (the report's
average-force figures read it). This script writes them to SWEEP_DIR/cases/<name>/
as a finished sweep case (summary.json, analysis/analysis.json, analysis/
average_forces.csv when kept, log.txt and a DONE marker that
says where they came from). `millsense sweep` then skips those conditions,
`sweep-merge` and `report` count them, and every summary row keeps the commit of
the build that simulated and analysed it (their `millsense` records).

A case folder that exists in SWEEP_DIR already is left alone: a run there, finished or
not, is newer than the repository's copy.
"""

import json
import os
import shutil
import sys
import time

from study_case_files import CASE_FILES


def restore(results_dir, sweep_dir):
    restored, kept = [], []
    for name in sorted(os.listdir(results_dir)):
        src = os.path.join(results_dir, name)
        run_json = os.path.join(src, "summary.json")
        ana_json = os.path.join(src, "analysis.json")
        if not (os.path.isfile(run_json) and os.path.isfile(ana_json)):
            continue
        with open(run_json) as f:
            run = json.load(f)
        if run.get("status") != "completed":
            sys.exit(f"restore-cases: {run_json}: status is {run.get('status')!r}, not 'completed'")
        dest = os.path.join(sweep_dir, "cases", name)
        if os.path.exists(dest):
            kept.append(name)
            continue
        os.makedirs(os.path.join(dest, "analysis"))
        for rel, kept_name in CASE_FILES:
            if os.path.isfile(os.path.join(src, kept_name)):
                shutil.copy2(os.path.join(src, kept_name), os.path.join(dest, rel))
        done = {
            "name": name,
            "restored_from": os.path.abspath(src),
            "restored_unix_s": int(time.time()),
            "millsense": run.get("millsense"),
        }
        tmp = os.path.join(dest, "DONE.tmp")
        with open(tmp, "w") as f:
            json.dump(done, f, indent=2)
            f.write("\n")
        os.replace(tmp, os.path.join(dest, "DONE"))
        restored.append(name)
    return restored, kept


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    results_dir, sweep_dir = argv[1:]
    if not os.path.isdir(results_dir):
        sys.exit(f"restore-cases: {results_dir}: no such folder")
    restored, kept = restore(results_dir, sweep_dir)
    print(f"restore-cases: {len(restored)} condition(s) restored into {sweep_dir}: {' '.join(restored) or '-'}")
    if kept:
        print(f"restore-cases: left alone (already in {sweep_dir}): {' '.join(kept)}")


if __name__ == "__main__":
    main(sys.argv)
