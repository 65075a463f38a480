"""millsense compare SWEEP_A SWEEP_B ... --out DIR: two or more sweeps (for
example one per liner design, each over the same operating conditions)
compared condition by condition. Every condition finished in all sweeps is
compared as `millsense compare` compares runs (report_compare.py); the
figures show the changes against the first sweep versus speed, one curve per
fill. Usage: docs/compare.md.
"""

import html
import os

import numpy as np

import report_compare as rc
import report_html
import report_io as rio
import report_style as st
import report_sweep as rs

# (quantity, axis label, shown relative to the baseline in %)
FIGURE_KEYS = [("p_dem_mill_w", "$\\Delta P_{DEM,Mill}$ (%)", True),
               ("p_dem_ring_w", "$\\Delta P_{DEM,Ring}$ (%)", True),
               ("t_ff_nm", "$\\Delta \\bar{T}_{FF}$ (N m)", False),
               ("t_bf_nm", "$\\Delta \\bar{T}_{BF}$ (N m)", False)]
TABLE_KEYS = ["p_dem_mill_w", "p_dem_ring_w", "p_forces_w", "t_ff_nm", "t_bf_nm", "t_tf_nm"]


def condition_name(speed, fill):
    return f"{100 * speed:g} % / {100 * fill:g} %"


class Condition:
    def __init__(self, speed, fill, runs):
        self.speed, self.fill, self.runs = speed, fill, runs
        # The case folder's name right after the label: the row of compare.csv says where it came from.
        self.rows = [{"label": r.label, "case": os.path.basename(os.path.normpath(r.path))} | r.row() for r in runs]
        self.changes = rc.changes(self.rows)


def read_conditions(sweep_dirs, labels):
    """Conditions finished (DONE) in every sweep, sorted by fill then speed; and notes on the others."""
    # Only the case folders: each Run reads its own files (a SweepContext would read every signals.csv
    # once more for the sweep figures' error bars).
    cases = [rs.finished_cases(d) for d in sweep_dirs]
    for d, found in zip(sweep_dirs, cases):
        if not found:
            raise rc.CompareError(f"{d}: no finished case (cases/<name>/DONE with summary.json)")
    keys = [set(found) for found in cases]
    common = sorted(set.intersection(*keys), key=lambda k: (k[1], k[0]))
    notes = []
    for lab, k in zip(labels, keys):
        extra = sorted(k - set(common), key=lambda k: (k[1], k[0]))
        if extra:
            notes.append(f"{lab}: {len(extra)} finished condition(s) not finished in every sweep, left out: "
                         + ", ".join(condition_name(*c) for c in extra))
    if not common:
        raise rc.CompareError("no operating condition is finished in every sweep: "
                              + "; ".join(f"{d}: {', '.join(condition_name(*c) for c in sorted(k))}"
                                          for d, k in zip(sweep_dirs, keys)))
    conditions = []
    for speed, fill in common:
        runs = []
        for found, lab in zip(cases, labels):
            runs.append(rc.Run(found[(speed, fill)].path, lab))
        conditions.append(Condition(speed, fill, runs))
    return conditions, notes


def case_differences(conditions):
    """Keys whose values differ between the sweeps at some condition (speed and fill are equal by
    construction), with the values at the first condition where they differ (a sweep's `set` is the
    same at every condition, so that is where they differ everywhere)."""
    diff = {}
    for c in conditions:
        for k, vals in rc.case_differences(c.runs).items():
            diff.setdefault(k, vals)
    return diff


def fig_changes(conditions, labels, out_dir):
    fills = sorted({rs.key(c.fill) for c in conditions})
    colours = st.sequence_colours(len(fills))
    markers = "os^vD<>"
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, 4.6, 2, 2, sharex=True)
    drawn = 0
    for ax, (key, ylabel, relative), letter in zip(axes.flat, FIGURE_KEYS, "abcd"):
        for j, lab in enumerate(labels[1:]):
            for fill, colour in zip(fills, colours):
                pts = []
                for c in conditions:
                    if rs.key(c.fill) != fill:
                        continue
                    e = c.changes[j][key]
                    base = e["baseline_value"]
                    if relative:  # in % of the baseline; none without a baseline to relate to
                        scale = 100 / abs(base) if rc.finite(base) and base != 0 else float("nan")
                    else:
                        scale = 1.0
                    err = 2 * e.get("stderr", float("nan")) * scale
                    pts.append((100 * c.speed, e["change"] * scale, err if rc.finite(err) else 0.0))
                if not pts:
                    continue
                pts.sort()
                x, y, err = (np.array(v) for v in zip(*pts))
                ok = np.isfinite(y)
                if not ok.any():
                    continue
                label = f"{100 * fill:g} %" + (f", {lab}" if len(labels) > 2 else "")
                ax.errorbar(x[ok], y[ok], yerr=err[ok], fmt=markers[j % len(markers)] + "-", color=colour,
                            capsize=1.5, elinewidth=0.6, label=label)
                drawn += 1
        ax.axhline(0, color="k", lw=0.5)
        ax.set_ylabel(ylabel)
        st.panel_label(ax, letter)
    for ax in axes[1]:
        ax.set_xlabel("speed (% of critical)")
    if not drawn:
        raise rio.MissingInput("no finite change to plot")
    axes[0, 1].legend(loc="center left", bbox_to_anchor=(1.0, 0.5), title="fill level")
    return st.save_figure(fig, out_dir, "compare_sweep_changes")


def fig_levels(conditions, labels, out_dir):
    """P_DEM,Mill and P_DEM,Ring vs speed: colour per fill, line style per sweep."""
    fills = sorted({rs.key(c.fill) for c in conditions})
    colours = st.sequence_colours(len(fills))
    styles = ["-", "--", ":", "-."]
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, 2.7, 1, 2)
    for ax, key, ylabel, letter in ((axes[0, 0], "p_dem_mill_w", "power $P_{DEM,Mill}$ (W)", "a"),
                                    (axes[0, 1], "p_dem_ring_w", "power $P_{DEM,Ring}$ (W)", "b")):
        for j, lab in enumerate(labels):
            for fill, colour in zip(fills, colours):
                pts = sorted((100 * c.speed, c.rows[j][key]) for c in conditions if rs.key(c.fill) == fill)
                if pts:
                    x, y = zip(*pts)
                    ax.plot(x, y, "o" + styles[j % len(styles)], color=colour, mfc="none" if j else colour,
                            label=f"{100 * fill:g} %" if j == 0 else None)
        ax.set_xlabel("speed (% of critical)")
        ax.set_ylabel(ylabel)
        st.panel_label(ax, letter)
    handles, names = axes[0, 1].get_legend_handles_labels()
    from matplotlib.lines import Line2D

    handles += [Line2D([], [], color="k", ls=styles[j % len(styles)], marker="o", mfc="none" if j else "k")
                for j in range(len(labels))]
    names += labels
    axes[0, 1].legend(handles, names, loc="center left", bbox_to_anchor=(1.0, 0.5), title="fill level / sweep")
    return st.save_figure(fig, out_dir, "compare_sweep_power")


def compare_sweeps(sweep_dirs, labels, out_dir, draw):
    conditions, notes = read_conditions(sweep_dirs, labels)
    diff = case_differences(conditions)
    rows = [row for c in conditions for row in c.rows]
    rio.write_csv(os.path.join(out_dir, "compare.csv"), rows)
    rio.write_json(os.path.join(out_dir, "compare.json"), {
        "baseline": labels[0], "kind": "sweeps", "sweeps": dict(zip(labels, sweep_dirs)),
        "case_differences": diff, "notes": notes,
        "conditions": [{"speed_frac": c.speed, "fill_frac": c.fill, "runs": c.rows,
                        "changes_vs_baseline": c.changes} for c in conditions]})
    page = report_html.IndexPage(
        "millsense comparison of sweeps: " + " vs ".join(labels),
        "Sweeps compared condition by condition (the first is the baseline): "
        + ", ".join(f"<code>{html.escape(lab)}</code>" for lab in labels)
        + f"; {len(conditions)} condition(s) finished in all of them. Numbers in compare.csv (one row per "
        "sweep and condition) and compare.json. Torques: positive when they resist the rotation.", out_dir)
    for n in notes:
        page.note("Note", n)
    rc.differences_table(page, diff, labels)
    header, trows = None, []
    for c in conditions:
        header, part = rc.change_table(c.changes, TABLE_KEYS, condition_name(c.speed, c.fill))
        trows += part
    page.table("Changes against the baseline, per condition", header, trows, rc.STDERR_NOTE)
    draw(page, "compare_sweep_changes", "Changes against the baseline vs speed",
         "Change of (a) P_DEM,Mill and (b) P_DEM,Ring in % of the baseline, and of the mean torques of (c) the "
         "front face and (d) the back face in N m, one curve per fill; error bars: two standard errors of the "
         "difference (inside them the change is not resolved by the runs' length).",
         lambda: fig_changes(conditions, labels, out_dir))
    draw(page, "compare_sweep_power", "Power vs speed, every sweep",
         "P_DEM,Mill (a) and P_DEM,Ring (b) against speed, colour per fill, line style per sweep (solid: "
         "baseline).", lambda: fig_levels(conditions, labels, out_dir))
    return page
