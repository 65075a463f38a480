#!/usr/bin/env python3
"""Keeps a sweep's finished conditions in the repository, one folder each: the inverse of restore-cases.py.

  scripts/collect-cases.py SWEEP_DIR RESULTS_DIR [--replace]

For every case of SWEEP_DIR/cases/ that finished in a run of its own (a DONE
marker, summary.json with status "completed", analysis/analysis.json), this
script copies what a later sitting needs to RESULTS_DIR/<name>/: summary.json,
analysis.json, log.txt and average_forces.csv (the report's average-force
figures read it). scripts/restore-cases.py puts them back into a sweep folder
on a machine that lost its runs, so the sweep runs only the rest.

The conditions that the sweep report's front views (Fig. 26) show — at the
planned fill nearest 35 %, the paper's speeds or up to four others — keep a lean
copy of their last particle snapshot as well (front_particles.csv.gz, about
90 KB for SetupD100, and front_ring_section.csv), so a study assembled from
several machines still draws that figure. A condition collected before one of
these files was kept gets it on the next pass while its run folder is there.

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
from types import SimpleNamespace

from study_case_files import CASE_FILES

HERE = os.path.dirname(os.path.abspath(__file__))


def report_modules():
    """The report's own modules (which conditions Fig. 26 shows, the lean snapshot it draws from), or None
    with a warning: they ask `millsense schema` for the file names ($MILLSENSE, else this tree's build),
    and without an executable the conditions are still collected, without their front views."""
    build = os.path.join(HERE, os.pardir, "build", "millsense")
    if "MILLSENSE" not in os.environ and os.access(build, os.X_OK):
        os.environ["MILLSENSE"] = build
    sys.path.insert(0, os.path.join(HERE, os.pardir, "src", "report"))
    try:
        import report_frontview
        import report_io
        import report_sweep
    except (ImportError, RuntimeError, OSError) as e:
        print(f"collect-cases: front views not kept ({e})", file=sys.stderr)
        return None
    return SimpleNamespace(fv=report_frontview, rio=report_io, rs=report_sweep)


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


def front_view_conditions(sweep_dir, rs):
    """Names of the planned conditions (sweep.json) that Fig. 26 shows: at the fill nearest
    rs.TARGET_FILL, the paper's speeds when all planned, else up to four (report_sweep.fig26_front_views)."""
    try:
        with open(os.path.join(sweep_dir, "sweep.json")) as f:
            planned = [SimpleNamespace(name=c["name"], speed=float(c["speed_frac"]), fill=float(c["fill_frac"]))
                       for c in json.load(f)["cases"]]
    except (OSError, ValueError, KeyError, TypeError):
        return set()  # not a sweep millsense wrote: no front views to keep
    if not planned:
        return set()
    fill = min(sorted({c.fill for c in planned}), key=lambda x: abs(x - rs.TARGET_FILL))
    at_fill = sorted((c for c in planned if rs.key(c.fill) == rs.key(fill)), key=lambda c: c.speed)
    return {c.name for c in rs.pick_speeds(at_fill, rs.PAPER_FRONT_VIEW_SPEEDS, 4)}


def keep_front_view(src, dest, m):
    """The lean snapshot of a Fig. 26 condition, unless kept already or the run has no snapshot."""
    fv = m.fv
    if os.path.isfile(os.path.join(dest, fv.LEAN_PARTICLES_FILE)) or not fv.has_final_particles(src):
        return False
    try:
        with open(os.path.join(src, "summary.json")) as f:
            fv.write_lean_snapshot(src, json.load(f), dest)
    except (OSError, ValueError, m.rio.MissingInput) as e:
        print(f"collect-cases: {src}: no front view kept ({e})", file=sys.stderr)
        return False
    return True


def collect(sweep_dir, results_dir, replace=False):
    collected, same = [], []
    m = report_modules()
    shown = front_view_conditions(sweep_dir, m.rs) if m else set()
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
                # a condition collected before this script kept a file gets it while its run is here
                added = []
                for rel, out in CASE_FILES:
                    if os.path.isfile(os.path.join(src, rel)) and not os.path.isfile(os.path.join(dest, out)):
                        shutil.copy2(os.path.join(src, rel), os.path.join(dest, out))
                        added.append(out)
                if name in shown and keep_front_view(src, dest, m):
                    added.append(m.fv.LEAN_PARTICLES_FILE)
                if added:
                    print(f"collect-cases: {name}: added {' '.join(added)}")
                continue
            if not replace:
                sys.exit(f"collect-cases: {kept} differs from {src}/summary.json (run again?); "
                         "--replace overwrites the collected condition")
        os.makedirs(dest, exist_ok=True)
        for rel, out in CASE_FILES:
            if os.path.isfile(os.path.join(src, rel)):
                shutil.copy2(os.path.join(src, rel), os.path.join(dest, out))
            elif replace and os.path.isfile(os.path.join(dest, out)):
                os.remove(os.path.join(dest, out))  # an earlier run's file does not stay beside this run's
        if name in shown:
            keep_front_view(src, dest, m)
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
