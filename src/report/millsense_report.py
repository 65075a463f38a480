#!/usr/bin/env python3
"""millsense report DIR: publication figures of a run or sweep folder.

Run folder (summary.json, analysis/): paper Figs. 11, 12, 13, 15, 21, 24 and
the power/energy table. Sweep folder (summary.csv, cases/<name>/): Figs. 25a-f,
16a and 26. Experiment analysis (experiment.json, from analyze-experiment):
measured pulses and their average, Fig. 23 against the DEM. Writes
DIR/report/*.png (300 dpi), *.svg and index.html. With --compare first
(report_compare.py): runs or sweeps side by side.

A figure whose input is missing is skipped with a note on the index page;
exit status 0 when every figure could be drawn or was skipped for a missing
input, 3 when a figure failed unexpectedly (the rest of the report is still
written), 2 when DIR is neither a run nor a sweep folder or the Python
packages are missing. Usage: docs/report.md.
"""

import argparse
import html
import os
import sys
import traceback

PROG = "millsense report"


def fail(msg, code=2):
    print(f"{PROG}: error: {msg}", file=sys.stderr)
    sys.exit(code)


try:
    import numpy  # noqa: F401
    import matplotlib  # noqa: F401
except ImportError as e:
    fail(f"{e.name} is not installed for {sys.executable} (Debian: apt-get install python3-numpy "
         "python3-matplotlib; or point MILLSENSE_PYTHON at a Python 3 that has them)")

sys.dont_write_bytecode = True  # no __pycache__ in the source tree or next to the binary
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report_html  # noqa: E402
import report_io as rio  # noqa: E402
import report_style as st  # noqa: E402


def folder_kind(d):
    if os.path.isfile(os.path.join(d, "experiment.json")):
        return "experiment"
    if os.path.isfile(os.path.join(d, "summary.csv")) or os.path.isdir(os.path.join(d, "cases")):
        return "sweep"
    if os.path.isfile(os.path.join(d, "summary.json")):
        return "run"
    return None


class Outcome:
    """What happened to the figures: drawn, skipped (missing input), failed (a bug)."""

    def __init__(self):
        self.drawn, self.skipped, self.failed = [], [], []


def draw(page, outcome, name, title, caption, make, keep_earlier_in=None):
    """keep_earlier_in: the report folder, for a figure whose runs are gone (a collected study): the files
    an earlier report drew there from those runs stay, said so on the page; drawn anew without them."""
    earlier = [f"{name}.{ext}" for ext in ("png", "svg")
               if os.path.isfile(os.path.join(keep_earlier_in, f"{name}.{ext}"))] if keep_earlier_in else []
    if earlier:
        why = "the runs it is drawn from are not in this folder (a collected study keeps their tables)"
        page.figure(title, caption, earlier, kept=why)
        outcome.drawn.append((name, earlier))
        print(f"{PROG}: note: {name} kept from an earlier report: {why}", file=sys.stderr)
        return
    try:
        result = make()
    except rio.MissingInput as e:
        page.skipped(title, str(e))
        outcome.skipped.append((name, str(e)))
        print(f"{PROG}: note: {name} skipped: {e}", file=sys.stderr)
        return
    except Exception as e:  # a bug or unexpected data: keep going, say so loudly
        traceback.print_exc()
        page.skipped(title, f"failed: {type(e).__name__}: {e}")
        outcome.failed.append((name, f"{type(e).__name__}: {e}"))
        return
    files, notes = result if isinstance(result, tuple) else (result, [])
    page.figure(title, caption, files, notes)
    outcome.drawn.append((name, files))


def report_run(run_dir, out_dir):
    import report_frontview as fv
    import report_run as rr

    ctx = rr.RunContext(run_dir)
    s = ctx.summary or {}
    label = []
    if isinstance(s.get("speed_frac"), (int, float)):
        label.append(f"{100 * s['speed_frac']:g} % of critical speed")
    if isinstance(s.get("fill_frac"), (int, float)):
        label.append(f"{100 * s['fill_frac']:g} % fill")
    folder = os.path.basename(os.path.abspath(run_dir))
    page = report_html.IndexPage(f"millsense run report: {folder}",
                                 f"Run folder <code>{html.escape(folder)}</code> (the folder above this page)"
                                 + (f", {', '.join(label)}" if label else "")
                                 + ". Torques: positive when they resist the rotation; angles from +x, "
                                 "counter-clockwise (the direction of rotation).", run_dir)
    # every warning of the run, first: the simulation's (summary.json) and the analysis' (analysis.json)
    warns = [f"simulate: {w}" for w in (s.get("warnings") or []) if isinstance(w, str)]
    warns += [f"analyze: {w}" for w in ((ctx.analysis or {}).get("warnings") or []) if isinstance(w, str)]
    if warns:
        page.warnings(f"Warnings ({len(warns)})", warns)
    rows = rr.power_table(ctx)
    if rows:
        page.table("Power and energy", ["quantity", "value", "unit"], rows,
                   "From summary.json (DEM, over the steady-state window) and analysis/analysis.json "
                   "(virtual-sensor methodology).")
    else:
        page.skipped("Power and energy", "summary.json and analysis/analysis.json missing or unreadable")
    errors = rr.errors_row(ctx)
    if errors:
        rio.write_csv(os.path.join(out_dir, "summary_errors.csv"), [errors])
        page.links("Data", [("summary_errors.csv: powers and face torques with their standard errors",
                             "summary_errors.csv")])
    # the run's own files, where they are (the report is RUN_DIR/report/ unless --out says otherwise)
    run_files = [("case.resolved.toml: every value the run used", "case.resolved.toml"),
                 ("log.txt: the run's log", "log.txt"),
                 ("summary.json: the condition, powers and energy balance", "summary.json"),
                 ("signals.csv: the virtual sensors' signals", "signals.csv"),
                 ("analysis/analysis.json: the methodology's results", os.path.join("analysis", "analysis.json")),
                 ("vtk/particles.pvd: the balls in ParaView", os.path.join("vtk", "particles.pvd")),
                 ("vtk/drum.pvd: the turning drum (ring and covers) with its face forces in ParaView",
                  os.path.join("vtk", "drum.pvd")),
                 ("vtk/mill.pvsm: the ParaView state of both (paraview --state=...; written by "
                  "pvpython scripts/paraview-mill.py RUN_DIR)", os.path.join("vtk", "mill.pvsm"))]
    present = [(text, os.path.relpath(os.path.join(run_dir, rel), out_dir)) for text, rel in run_files
               if os.path.isfile(os.path.join(run_dir, rel))]
    if present:
        page.links("Run files", present)
    outcome = Outcome()
    draw(page, outcome, "anim_window_revolution", "The charge over one revolution",
         "The first revolution of the analysis window: the balls of each VTK frame seen along the drum axis "
         "from the front cover, coloured by speed, with the lifters at the drum angle of the frame. In "
         "In ParaView: pvpython scripts/paraview-mill.py RUN_DIR writes RUN_DIR/vtk/mill.pvsm, which "
         "paraview --state opens: vtk/particles.pvd and vtk/drum.pvd, the balls coloured by speed, the ring "
         "and the back cover by the mean force on each triangle (docs/paraview.md).", lambda: fv.window_animation(ctx, out_dir))
    for name, title, caption, fn in rr.RUN_FIGURES:
        draw(page, outcome, name, title, caption, lambda fn=fn: fn(ctx, out_dir))
    return page, outcome


def report_experiment(exp_dir, out_dir):
    import report_experiment as re_

    try:
        ctx = re_.ExperimentContext(exp_dir)
    except rio.MissingInput as e:
        fail(str(e))
    folder = os.path.basename(os.path.abspath(exp_dir))
    page = report_html.IndexPage(f"millsense experiment report: {folder}",
                                 f"Folder <code>{html.escape(folder)}</code> (the folder above this page) of "
                                 "<code>millsense analyze-experiment</code>: measured signals of the "
                                 "instrumented lifters, tachometer and shaft torque (paper §5).", exp_dir)
    page.table("Power and torque", ["quantity", "value", "unit"], re_.summary_rows(ctx),
               "From experiment.json. diff_Exp,DEM = |P_DEM,Mill − P_Exp| / P_Exp.")
    outcome = Outcome()
    for name, title, caption, fn in re_.EXPERIMENT_FIGURES:
        draw(page, outcome, name, title, caption, lambda fn=fn: fn(ctx, out_dir))
    return page, outcome


def report_sweep(sweep_dir, out_dir):
    import report_sweep as rs

    sw = rs.SweepContext(sweep_dir)
    folder = os.path.basename(os.path.abspath(sweep_dir))
    page = report_html.IndexPage(f"millsense sweep report: {folder}",
                                 f"Sweep folder <code>{html.escape(folder)}</code> (the folder above this page): "
                                 "one row of summary.csv per operating condition. Torques: positive when they resist the "
                                 "rotation.", sweep_dir)
    outcome = Outcome()
    if sw.unreadable:
        page.note("Finished cases left out",
                  "These cases finished (DONE) but their summary.json could not be read, so no figure shows "
                  "them: " + "; ".join(f"{n}: {why}" for n, why in sw.unreadable))
        print(f"report: {len(sw.unreadable)} finished case(s) left out, their summary.json cannot be read: "
              + ", ".join(n for n, _ in sw.unreadable), file=sys.stderr)
    all_forces, all_forces_notes = None, []
    for name, title, caption, fn in rs.SWEEP_FIGURES:
        draw(page, outcome, name, title, caption, lambda fn=fn: fn(sw, out_dir),
             keep_earlier_in=out_dir if name in rs.KEPT_WHEN_RUNS_GONE and not sw.runs_at_target_fill() else None)
    if sw.rows:
        import report_findings as rf

        f = rf.findings(sw, earlier=os.path.join(out_dir, "findings.json"))
        rio.write_json(os.path.join(out_dir, "findings.json"), f)
        rs.write_errors_csv(sw, out_dir)
        all_forces, all_forces_notes = rs.write_average_forces_csv(sw, out_dir)
        fh_header, fh_rows = rf.table(f)
        page.table("Findings: power and torque vs speed (paper §6)", fh_header, fh_rows,
                   "Peaks from the parabola through the largest value and its neighbours; '(edge)': the largest "
                   "value is at the end of the speed range. Slopes of the torque magnitudes: least squares over "
                   "55-70 % and over 70 % and above. All numbers in findings.json, with the mean "
                   "F_N,BF over 135-250° per speed at the fill nearest 35 %.")
        arc, shape = f.get("back_face_arc"), f.get("load_shape")
        if arc and shape:
            fn_bf = {r["speed_pct"]: r for r in arc["by_speed"]}
            page.table(f"Where the cataract lands, {shape['fill_pct']:g} % fill",
                       ["speed (% crit.)", "toe θ_T (°)", "shoulder θ_S (°)", "impact φ_E (°)",
                        "impact above the toe (°)", "mean F_N,BF on 135-250° (N)"],
                       [[f"{r['speed_pct']:g}"] + ["–" if r[k] is None else f"{r[k]:.1f}" for k in
                                                   ("toe_deg", "shoulder_deg", "impact_deg", "impact_above_toe_deg")]
                        + ["–" if fn_bf.get(r["speed_pct"], {}).get("mean_fn_bf_n") is None
                           else f"{fn_bf[r['speed_pct']]['mean_fn_bf_n']:.2f}"] for r in shape["by_speed"]],
                       "As the impact point moves up the free shell ahead of the toe, the falling balls meet the "
                       "back faces of the rising lifters: F_N,BF on 135-250° (Fig. 25f) grows with it. "
                       "findings.json: load_shape, back_face_arc.")
        check = f.get("error_check")
        if check:
            page.table("Are the error bars honest?",
                       ["fill (%)", "quantity", "speeds", "χ²/dof", "95 % range", "median standard error (%)"],
                       [[f"{r['fill_pct']:g}", r["quantity"], str(r["speeds"]), f"{r['chi2_per_dof']:.2f}",
                         f"{r['range95_lo']:.2f}-{r['range95_hi']:.2f}", f"{100 * r['median_rel_stderr']:.2f}"]
                        for r in check["by_fill"]],
                       f"Each condition is its own simulation: a fill's values should scatter about a smooth "
                       f"curve in speed (here a weighted polynomial of degree {check['degree']}) as much as their "
                       "standard errors say, χ²/dof within the range about 1. Above it the errors are too small "
                       "(the load's slow fluctuations outlast the batch-means blocks), below it too large. "
                       "findings.json: error_check.")
    header, rows = sw.table_rows()
    if rows:
        page.table("Summary table", header, rows, sw.rows_note or "summary.csv, shown with fewer digits.")
    if sw.rows:
        data = [("summary.csv: one row per condition", os.path.join("..", "summary.csv"))] \
            if os.path.isfile(sw.source) else []
        data += [("summary_errors.csv: powers and torques with their standard errors", "summary_errors.csv"),
                 ("findings.json: the §6 findings with their standard errors", "findings.json")]
        if all_forces:
            data.append((f"average_forces_all.csv: every condition's average face forces vs angle "
                         f"({rs.ALL_FORCES_BIN_DEG:g}° bins)", "average_forces_all.csv"))
        page.links("Data", data)
        if all_forces_notes:
            page.note("Cases left out of average_forces_all.csv", "; ".join(all_forces_notes))
    if sw.case_links:
        page.links("Case folders", sw.case_links)
    return page, outcome


def main_compare(argv):
    """millsense_report.py --compare DIR DIR ... --out OUT [--label NAME ...] (report_compare.py)."""
    import report_compare as rc

    global PROG
    PROG = "millsense compare"
    ap = argparse.ArgumentParser(prog=PROG, description=rc.__doc__.split("\n")[0])
    ap.add_argument("runs", metavar="DIR", nargs="+",
                    help="analysed run folders, or sweep folders; the first is the baseline")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--label", action="append", default=[], help="name of each run, in order (default: folder name)")
    args = ap.parse_args(argv)
    if len(args.runs) < 2:
        fail("compare needs at least two run folders")
    for d in args.runs:
        if not os.path.isdir(d):
            fail(f"{d}: no such folder")
    if args.label and len(args.label) != len(args.runs):
        fail(f"{len(args.label)} --label for {len(args.runs)} runs: give one per run, in order, or none")
    labels = args.label or [os.path.basename(os.path.normpath(d)) for d in args.runs]
    if len(set(labels)) != len(labels):
        fail(f"run labels must differ (got {', '.join(labels)}): name them with --label")
    out = os.path.abspath(args.out)
    if any(out == os.path.abspath(d) for d in args.runs):
        fail(f"--out {args.out} is one of the runs: give the comparison its own folder")
    if os.path.isdir(out) and os.listdir(out) and not os.path.isfile(os.path.join(out, "compare.json")):
        # Only an earlier comparison is replaced: a run, a sweep or anything else stays untouched.
        fail(f"--out {args.out} exists and holds something other than a comparison (no compare.json): "
             "choose an empty or new folder")
    kinds = {d: folder_kind(d) for d in args.runs}
    if any(k not in ("run", "sweep") for k in kinds.values()):
        fail("; ".join(f"{d}: neither a run folder (summary.json) nor a sweep folder (summary.csv or cases/)"
                       for d, k in kinds.items() if k not in ("run", "sweep")))
    if len(set(kinds.values())) > 1:
        fail("compare takes run folders or sweep folders, not both: "
             + ", ".join(f"{d} is a {k} folder" for d, k in kinds.items()))
    created = not os.path.exists(out)
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        fail(f"{args.out}: cannot create folder: {e.strerror}")
    st.apply_style()
    outcome = Outcome()
    try:
        if "sweep" in kinds.values():
            import report_compare_sweeps as rcs

            make = rcs.compare_sweeps
        else:
            make = rc.compare
        page = make(args.runs, labels, args.out,
                    lambda page, name, title, caption, fn: draw(page, outcome, name, title, caption, fn))
    except rc.CompareError as e:
        if created and not os.listdir(out):
            os.rmdir(out)  # a refused comparison leaves nothing behind
        fail(str(e))
    # Figures of an earlier comparison in the same folder that this one did not draw would mislead.
    drawn = {f for _, files in outcome.drawn for f in files}
    for f in os.listdir(out):
        if f.startswith("compare_") and f.endswith((".png", ".svg")) and f not in drawn:
            os.remove(os.path.join(out, f))
    index = os.path.join(args.out, "index.html")
    page.write(index)
    what = "sweeps" if "sweep" in kinds.values() else "runs"
    print(f"comparison of {len(labels)} {what}: {len(outcome.drawn)} figures, {len(outcome.skipped)} skipped, "
          f"{len(outcome.failed)} failed; wrote {os.path.join(args.out, 'compare.csv')} and {index}")
    return 3 if outcome.failed else 0


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "--compare":  # `millsense compare` (a folder named "compare" stays a report)
        return main_compare(argv[1:])
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("dir", metavar="DIR", help="run folder or sweep folder")
    ap.add_argument("--out", help="output folder (default DIR/report)")
    ap.add_argument("--kind", choices=["auto", "run", "sweep", "experiment"], default="auto")
    args = ap.parse_args(argv)
    d = args.dir
    if not os.path.isdir(d):
        fail(f"{d}: no such folder")
    found = folder_kind(d)
    kind = found if args.kind == "auto" else args.kind
    if kind is None:
        fail(f"{d}: neither a run folder (summary.json), a sweep folder (summary.csv or cases/) nor an "
             "experiment analysis (experiment.json)")
    if found is not None and kind != found:
        # a report of the wrong kind would draw nothing and look like success
        fail(f"{d}: --kind {kind}, but this is a {found} folder; use --kind {found} or --kind auto")
    out_dir = args.out or os.path.join(d, "report")
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as e:
        fail(f"{out_dir}: cannot create folder: {e.strerror}")
    st.apply_style()
    page, outcome = {"run": report_run, "sweep": report_sweep, "experiment": report_experiment}[kind](d, out_dir)
    index = os.path.join(out_dir, "index.html")
    page.write(index)
    print(f"{kind} report: {len(outcome.drawn)} figures, {len(outcome.skipped)} skipped, "
          f"{len(outcome.failed)} failed; wrote {index}")
    if outcome.failed:
        print(f"{PROG}: error: figure(s) failed: " + "; ".join(f"{n}: {m}" for n, m in outcome.failed),
              file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
