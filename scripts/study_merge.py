#!/usr/bin/env python3
"""Adds a sweep's finished conditions to a collected study (scripts/collect-study.sh).

A collected study (docs/results/setupd100) is the state of a study that spans
sittings on machines that do not keep their run folders: summary.csv/json,
report/summary_errors.csv, report/average_forces_all.csv, findings.json,
conditions.md and progress.json. A later sweep over the conditions still
missing (or over some again) is added to it in a staging folder that the
report reads like a sweep folder: every summary row of both, the sweep's run
folders linked under cases/, the study's kept tables under report/ (what the
report takes for the rows without a run folder). A condition in both is the
sweep's.

  study_merge.py stage SWEEP DEST STAGE     the staging folder
  study_merge.py finish SWEEP DEST STAGE    progress.json and conditions.md of the union into DEST
"""

import csv
import json
import os
import shutil
import sys

# what the report of a collected study reads from its earlier report (report_sweep, report_findings)
KEPT_REPORT_FILES = ["summary_errors.csv", "average_forces_all.csv", "findings.json"]
KEPT_FIGURES = ["fig25ef_normal_forces", "fig26_front_views"]


def key(speed, fill):
    return round(float(speed), 4), round(float(fill), 4)


def read_csv(path):
    if not os.path.isfile(path):
        return [], []
    with open(path, encoding="utf-8", newline="") as f:
        r = csv.DictReader(line for line in f if not line.startswith("#"))
        return list(r.fieldnames or []), list(r)


def read_json(path, default=None):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return default


def write_text(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def write_json(path, obj):
    write_text(path, json.dumps(obj, indent=2) + "\n")


def union_rows(old, new):
    """Rows of old not in new, then new's; sorted by speed, then fill (Table 1's order)."""
    have = {key(r["speed_frac"], r["fill_frac"]) for r in new}
    rows = [r for r in old if key(r["speed_frac"], r["fill_frac"]) not in have] + list(new)
    return sorted(rows, key=lambda r: key(r["speed_frac"], r["fill_frac"]))


def finished_cases(sweep):
    """[(name, case folder)] of the sweep's finished cases (DONE markers)."""
    manifest = read_json(os.path.join(sweep, "sweep.json"), {}) or {}
    out = []
    for c in manifest.get("cases", []):
        d = os.path.join(sweep, "cases", c["name"])
        if os.path.isfile(os.path.join(d, "DONE")):
            out.append((c["name"], d))
    return out


def stage(sweep, dest, out):
    if os.path.exists(out):
        shutil.rmtree(out)
    os.makedirs(os.path.join(out, "report"))
    os.makedirs(os.path.join(out, "cases"))
    cols_new, new = read_csv(os.path.join(sweep, "summary.csv"))
    cols_old, old = read_csv(os.path.join(dest, "summary.csv"))
    if old and new and cols_old != cols_new:
        sys.exit(f"study_merge: {dest}/summary.csv and {sweep}/summary.csv have different columns; "
                 "analyse the study's conditions with one millsense (sweep --reanalyze)")
    cols = cols_new or cols_old
    rows = union_rows(old, new)
    with open(os.path.join(out, "summary.csv"), "w", encoding="utf-8", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)

    js_new = read_json(os.path.join(sweep, "summary.json"), {}) or {}
    js_old = read_json(os.path.join(dest, "summary.json"), {}) or {}
    merged = dict(js_old) | {k: v for k, v in js_new.items() if k not in ("cases_total", "base_case")}
    jrows = union_rows(js_old.get("rows", []), js_new.get("rows", []))
    for i, r in enumerate(jrows):
        r["index"] = i
    names = {r.get("name") for r in jrows}
    total = max(int(js_old.get("cases_total", 0) or 0), len(jrows))
    missing = sorted(set(js_old.get("missing", [])) - names)
    merged.update(rows=jrows, cases_done=len(jrows), cases_total=total, missing=missing,
                  complete=len(jrows) >= total and not missing,
                  failed=sorted((set(js_old.get("failed", [])) | set(js_new.get("failed", []))) - names))
    write_json(os.path.join(out, "summary.json"), merged)

    for f in KEPT_REPORT_FILES + [f"{n}.{e}" for n in KEPT_FIGURES for e in ("png", "svg")]:
        src = os.path.join(dest, "report", f)
        if os.path.isfile(src):
            shutil.copy2(src, os.path.join(out, "report", f))
    for name, d in finished_cases(sweep):
        os.symlink(os.path.abspath(d), os.path.join(out, "cases", name))
    print(f"study_merge: {len(old)} conditions in {dest}, {len(new)} in {sweep}: {len(rows)} in {out}")


def finish(sweep, dest, out):
    """progress.json and conditions.md of the union, into dest (conditions.md rows of the sweep's
    conditions were written by collect-study.sh into out/conditions.md)."""
    _, rows = read_csv(os.path.join(out, "summary.csv"))
    new_keys = {key(r["speed_frac"], r["fill_frac"]) for r in read_csv(os.path.join(sweep, "summary.csv"))[1]}
    old = read_json(os.path.join(dest, "progress.json"), {}) or {}
    now = read_json(os.path.join(out, "progress.json"), {}) or {}
    # summary.csv wall_s is each condition's simulate wall time over all its sittings
    sim = sum(float(r["wall_s"]) for r in rows if r.get("wall_s") not in (None, "", "nan"))
    done = sorted(set(old.get("done", [])) | set(now.get("done", [])))
    kept_old = [k for k in (key(r["speed_frac"], r["fill_frac"]) for r in rows) if k not in new_keys]
    progress = {
        "conditions_total": max(int(old.get("conditions_total", 0) or 0), int(now.get("conditions_total", 0) or 0),
                                len(rows)),
        "conditions_done": len(rows), "done": done, "simulate_wall_s_sum": round(sim, 1),
        # analyse times are kept per sitting, not per condition: the study's earlier sum while it
        # keeps conditions, plus this sweep's
        "analyze_wall_s_sum": round((old.get("analyze_wall_s_sum", 0.0) if kept_old else 0.0)
                                    + now.get("analyze_wall_s_sum", 0.0), 1),
        "note": "simulate wall times of every sitting of each condition (summary.csv wall_s), summed; "
                "conditions added by later sweeps: scripts/collect-study.sh",
        "machine": now.get("machine", old.get("machine"))}
    write_json(os.path.join(dest, "progress.json"), progress)

    def table(path):
        if not os.path.isfile(path):
            return "", {}
        lines = open(path, encoding="utf-8").read().splitlines()
        head = [ln for ln in lines if not ln.startswith("| ") or ln.startswith("| speed")]
        body = {}
        for ln in lines:
            cells = [c.strip() for c in ln.strip("|").split("|")]
            if ln.startswith("| ") and not ln.startswith("| speed") and len(cells) > 2:
                body[key(float(cells[0]) / 100, float(cells[1]) / 100)] = ln
        return "\n".join(head), body

    head_old, body_old = table(os.path.join(dest, "conditions.md"))
    head_new, body_new = table(os.path.join(out, "conditions.md"))
    body = body_old | body_new
    write_text(os.path.join(dest, "conditions.md"),
               (head_new or head_old) + "\n" + "\n".join(body[k] for k in sorted(body)) + "\n")
    print(f"study_merge: {len(rows)} conditions in {dest}/progress.json and conditions.md")


if __name__ == "__main__":
    if len(sys.argv) != 5 or sys.argv[1] not in ("stage", "finish"):
        sys.exit(__doc__)
    {"stage": stage, "finish": finish}[sys.argv[1]](*sys.argv[2:])
