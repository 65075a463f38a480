"""millsense compare RUN_A RUN_B ... --out DIR: the same quantities of several
analysed runs side by side, for a liner design (two lifter profiles at one
operating condition) or any other change of a case.

Writes DIR/compare.csv (one row per run), DIR/compare.json (the rows, the
case keys that differ, every change against the first run with its
uncertainty), figures (PNG 300 dpi + SVG) and DIR/index.html. The first run
is the baseline. Usage and the meaning of every column: docs/compare.md.
"""

import hashlib
import html
import json
import math
import os
import tomllib

import numpy as np

from matplotlib.collections import LineCollection

import report_html
import report_io as rio
import report_style as st
from report_findings import LOADED_FRACTION
from report_stats import finite, power_stderrs, torque_stderrs

# Columns of compare.csv after `label, run_dir`, from summary.json (s) or analysis/analysis.json (a).
SCALARS = [
    ("speed_frac", "s"), ("fill_frac", "s"), ("omega_rad_s", "s"), ("ball_count", "s"), ("load_mass_kg", "s"),
    ("p_dem_ring_w", "s"), ("p_dem_covers_w", "s"), ("p_dem_mill_w", "s"), ("p_forces_w", "a"),
    ("p_forces_stderr_w", "a"), ("diff_forces_dem_pct", "a"), ("t_ff_nm", "a"), ("t_al_nm", "a"),
    ("t_bf_nm", "a"), ("t_tf_nm", "a"), ("toe_deg", "a"), ("shoulder_deg", "a"), ("impact_deg", "a"),
    ("energy_balance_rel_err", "s"),
]
# Quantities compared against the baseline (relative change), with the columns of their standard error
# in order of preference (the first finite one of both runs is used).
CHANGES = [("p_dem_ring_w", ("p_dem_ring_stderr_w",)), ("p_dem_covers_w", ("p_dem_covers_stderr_w",)),
           ("p_dem_mill_w", ("p_dem_mill_stderr_w",)),
           ("p_forces_w", ("p_forces_batch_stderr_w", "p_forces_stderr_w")),
           ("t_ff_nm", ("t_ff_stderr_nm",)), ("t_al_nm", ("t_al_stderr_nm",)), ("t_bf_nm", ("t_bf_stderr_nm",)),
           ("t_tf_nm", ("t_tf_stderr_nm",))]
# Keys of case.resolved.toml that say where output goes or how fast it runs, not what is simulated.
IGNORED_KEY_PREFIXES = ("output.", "simulation.threads")


class CompareError(Exception):
    """A run folder cannot take part (not analysed, unreadable); the message names the file."""


def flatten_case(obj, prefix=""):
    """Dotted keys of a resolved case: arrays of tables keyed by their name or material pair, when they
    have one (materials[steel].density_kg_m3, interactions[steel,technyl].restitution), else by index."""
    out = {}
    if isinstance(obj, dict):
        for k, v in obj.items():
            out.update(flatten_case(v, f"{prefix}{k}."))
    elif isinstance(obj, list) and obj and all(isinstance(x, dict) for x in obj):
        for i, x in enumerate(obj):
            tag = x.get("name") if isinstance(x.get("name"), str) else None
            if tag is None and isinstance(x.get("materials"), list):  # a pair is the same either way round
                tag = ",".join(sorted(str(m) for m in x["materials"]))
            out.update(flatten_case(x, f"{prefix[:-1]}[{tag if tag is not None else i}]."))
    else:
        out[prefix[:-1]] = obj
    return out


def geometry_digests(run_dir):
    """{"geometry/<file>.stl": sha1} of the run's drum as simulated: two CAD liners (mill.user_stl) whose
    files have the same names differ here even where every case key is the same."""
    out = {}
    gdir = os.path.join(run_dir, "geometry")
    if os.path.isdir(gdir):
        for name in sorted(os.listdir(gdir)):
            if name.lower().endswith(".stl"):
                with open(os.path.join(gdir, name), "rb") as f:
                    out[f"geometry/{name}"] = "sha1:" + hashlib.sha1(f.read()).hexdigest()[:12]
    return out


class Run:
    def __init__(self, path, label):
        self.path = path
        self.label = label
        self.summary = self._json("summary.json", "not a run folder (simulate writes it)")
        self.analysis = self._json(os.path.join("analysis", "analysis.json"),
                                   f"the run is not analysed: run `millsense analyze {path}` first")
        try:
            cols = ["theta_deg"] + [f"F{c}_{f}" for f in st.FACES for c in "NP"]
            self.forces = rio.Table(os.path.join(path, "analysis", "average_forces.csv"), cols)
        except rio.MissingInput as e:
            raise CompareError(str(e)) from e
        self.case = geometry_digests(path)
        resolved = os.path.join(path, "case.resolved.toml")
        if os.path.isfile(resolved):
            try:
                with open(resolved, "rb") as f:
                    self.case.update(flatten_case(tomllib.load(f)))
            except (OSError, tomllib.TOMLDecodeError) as e:
                raise CompareError(f"{resolved}: not readable TOML ({e})") from e

    def _json(self, rel, hint):
        p = os.path.join(self.path, rel)
        if not os.path.isfile(p):
            raise CompareError(f"{p}: no such file; {hint}")
        try:
            return rio.read_json(p)
        except rio.MissingInput as e:
            raise CompareError(str(e)) from e

    def value(self, key, where):
        v = (self.summary if where == "s" else self.analysis).get(key)
        return float(v) if finite(v) else float("nan")

    def row(self):
        r = {"label": self.label, "run_dir": self.path}
        for key, where in SCALARS:
            r[key] = self.value(key, where)
        r.update(power_stderrs(self.path, self.summary))
        r.update(torque_stderrs(self.path, self.summary))
        r.update(face_metrics(self.forces))
        return r


def face_metrics(t):
    """Per face: peak of F_N and its angle, the loaded arc (every angle where F_N exceeds LOADED_FRACTION
    of the peak, in degrees of the 360; the findings' front_face_interval counts only the contiguous run
    around the peak) and the turn-mean of F_N (its integral over the turn is 360 times it)."""
    th = np.asarray(t["theta_deg"], dtype=float)
    step = float(np.median(np.diff(th))) if th.size > 1 else float("nan")
    out = {}
    for face in st.FACES:
        fn = np.asarray(t[f"FN_{face}"], dtype=float)
        ok = np.isfinite(fn)
        f = face.lower()
        keys = (f"fn_{f}_peak_n", f"fn_{f}_peak_deg", f"fn_{f}_loaded_arc_deg", f"fn_{f}_mean_n")
        if not ok.any():
            out.update(dict.fromkeys(keys, float("nan")))
            continue
        k = int(np.argmax(np.where(ok, fn, -np.inf)))
        peak = float(fn[k])
        loaded = ok & (fn > LOADED_FRACTION * peak) if peak > 0 else np.zeros_like(ok)
        out.update(zip(keys, (peak, float(th[k]), float(loaded.sum() * step), float(fn[ok].mean()))))
    return out


def case_differences(runs):
    """{key: [value per run]} for the resolved-case keys whose values are not all the same."""
    keys = sorted(set().union(*(r.case.keys() for r in runs)))
    diff = {}
    for k in keys:
        if k.startswith(IGNORED_KEY_PREFIXES):
            continue
        vals = [r.case.get(k) for r in runs]
        if any(v != vals[0] for v in vals[1:]):
            diff[k] = vals
    return diff


def changes(rows):
    """Every run against the first: absolute and relative change, and whether it exceeds twice the
    combined standard error (None where the change or a run's standard error is unknown)."""
    base = rows[0]
    out = []
    for r in rows[1:]:
        c = {"label": r["label"], "baseline": base["label"]}
        for key, se_keys in CHANGES:
            a, b = base[key], r[key]
            d = b - a
            se = next((math.hypot(base[k], r[k]) for k in se_keys
                       if finite(base.get(k)) and finite(r.get(k))), float("nan"))
            c[key] = {"baseline_value": a, "value": b, "change": d,
                      "change_pct": 100 * d / abs(a) if finite(a) and a != 0 else float("nan"),
                      "stderr": se, "significant": bool(abs(d) > 2 * se) if finite(d) and finite(se) else None}
        out.append(c)
    return out


def operating_notes(rows):
    notes = []
    for key, what, fmt in (("speed_frac", "speed", "{:.1%}"), ("fill_frac", "fill", "{:.1%}")):
        vals = [r[key] for r in rows if finite(r[key])]
        if vals and max(vals) - min(vals) > 1e-9:
            notes.append(f"the runs differ in {what} ({', '.join(fmt.format(v) for v in vals)}): the changes "
                         "below mix the operating condition with whatever else differs")
    return notes


# ---------------------------------------------------------------- figures
def run_colours(n):
    # The baseline in black, the others along the sequence map: the eye reads "against the first".
    return ["k"] + st.sequence_colours(n - 1) if n > 1 else ["k"]


def fig_face_forces(runs, out_dir):
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, 4.4, 2, 2, sharex=True)
    colours = run_colours(len(runs))
    for ax, face, letter in zip(axes.flat, st.FACES, "abcd"):
        for r, c in zip(runs, colours):
            ax.plot(r.forces["theta_deg"], r.forces[f"FN_{face}"], color=c, lw=0.9, label=r.label)
            ax.plot(r.forces["theta_deg"], r.forces[f"FP_{face}"], color=c, lw=0.6, ls="--")
        ax.axhline(0, color="k", lw=0.4)
        ax.set_title(st.FACE_NAMES[face])
        ax.set_ylabel("average force (N)")
        st.angle_axis(ax, "face position $\\theta$ (deg)")
        st.panel_label(ax, letter)
    for ax in axes[0]:
        ax.set_xlabel("")
    axes[0, 1].legend(loc="center left", bbox_to_anchor=(1.0, 0.5), title="run (solid $F_N$,\ndashed $F_P$)")
    return st.save_figure(fig, out_dir, "compare_face_forces")


def grouped_bars(ax, runs, colours, keys, labels, errors=None):
    n = len(runs)
    width = 0.8 / n
    x = np.arange(len(keys))
    for i, (r, c) in enumerate(zip(runs, colours)):
        vals = [r[k] for k in keys]
        err = None
        if errors:  # two standard errors, as in every figure of the report
            err = [2 * r[e] if e and finite(r[e]) else 0.0 for e in errors]
        ax.bar(x + (i - (n - 1) / 2) * width, vals, width, color=c, yerr=err, capsize=1.5,
               error_kw={"elinewidth": 0.6, "capthick": 0.6}, label=r["label"])
    ax.set_xticks(x)
    ax.set_xticklabels(labels)
    ax.axhline(0, color="k", lw=0.4)
    ax.grid(axis="x", visible=False)


def fig_power_torque(rows, out_dir):
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, 2.7, 1, 2)
    colours = run_colours(len(rows))
    grouped_bars(axes[0, 0], rows, colours, ["p_dem_ring_w", "p_dem_covers_w", "p_dem_mill_w", "p_forces_w"],
                 ["$P_{DEM,Ring}$", "$P_{DEM,Covers}$", "$P_{DEM,Mill}$", "$P_{Forces}$"],
                 ["p_dem_ring_stderr_w", "p_dem_covers_stderr_w", "p_dem_mill_stderr_w", "p_forces_stderr_w"])
    axes[0, 0].set_ylabel("power (W)")
    st.panel_label(axes[0, 0], "a")
    grouped_bars(axes[0, 1], rows, colours, ["t_ff_nm", "t_al_nm", "t_bf_nm", "t_tf_nm"],
                 ["$\\bar{T}_{FF}$", "$\\bar{T}_{AL}$", "$\\bar{T}_{BF}$", "$\\bar{T}_{TF}$"],
                 ["t_ff_stderr_nm", "t_al_stderr_nm", "t_bf_stderr_nm", "t_tf_stderr_nm"])
    axes[0, 1].set_ylabel("mean torque, all lifters (N m)\npositive = resisting the rotation")
    st.panel_label(axes[0, 1], "b")
    axes[0, 1].legend(loc="center left", bbox_to_anchor=(1.0, 0.5), title="run")
    return st.save_figure(fig, out_dir, "compare_power_torque")


def fig_front_views(runs, out_dir):
    import report_frontview as fv

    n = len(runs)
    fig, axes = st.new_figure(min(st.DOUBLE_COLUMN_IN, 2.4 * n), 2.6, 1, n)
    radius = max(0.5 * float(r.summary.get("geometry", {}).get("diameter_m", 0.945)) for r in runs)
    omega = max(r.value("omega_rad_s", "s") for r in runs)
    vmax = 2.0 * radius * omega if finite(omega) else 1.0
    notes, mappable = [], None
    for ax, r, letter in zip(axes[0], runs, "abcdefghijklmnopqrstuvwxyz"):
        try:
            mappable, _ = fv.speed_map_panel(ax, r.path, radius, vmax)
            # the run's own lifters (at the drum angle of its last frame), so that two liners are seen apart
            try:
                section = fv.ring_section(r.path, fv.final_mill_angle_rad(r.path, r.summary))
            except rio.MissingInput:
                section = None
            if section is not None:
                ax.add_collection(LineCollection(section, colors="0.35", linewidths=0.4))
            fv.draw_load_angles(ax, radius, r.analysis)
            ax.set_title(f"({letter}) {r.label}")
            if ax.get_legend_handles_labels()[0]:
                ax.legend(loc="upper left", fontsize=5, handlelength=2.2, framealpha=0.8)
        except rio.MissingInput as e:
            notes.append(str(e))
            ax.set_axis_off()
    if mappable is None:
        raise rio.MissingInput("; ".join(notes) or "no front_view.csv")
    fig.colorbar(mappable, ax=axes[0, :].tolist(), shrink=0.85, label="speed $|v|$ (m/s)", extend="max")
    return st.save_figure(fig, out_dir, "compare_front_views"), notes


FIGURES = [
    ("compare_face_forces", "Average forces on the four faces vs angle",
     "Normal (solid) and parallel (dashed) average force on each lifter face against the face's angle, one "
     "colour per run; the first run (black) is the baseline.", lambda runs, rows, d: fig_face_forces(runs, d)),
    ("compare_power_torque", "Power and mean face torques",
     "(a) Powers from the wall forces (summary.json) and P_Forces from the lifter faces (eq. 32). (b) Mean "
     "torque of each face summed over all lifters. Error bars: two standard errors (wall powers and face "
     "torques by batch means of signals.csv and analysis/torques.csv, P_Forces from the pulse scatter).",
     lambda runs, rows, d: fig_power_torque(rows, d)),
    ("compare_front_views", "Front view: time-averaged speed",
     "Time-averaged speed of the load seen along the drum axis (front_view.csv), toe, shoulder and impact "
     "angles from the analysis (legend), each run's own lifters at the drum angle of its last frame (grey); "
     "one colour scale for all runs.", lambda runs, rows, d: fig_front_views(runs, d)),
]


def fmt(v, spec="{:.4g}"):
    return spec.format(v) if finite(v) else "–"


# What a compare.csv column is, for the page: (name, unit, format). The paper's symbols where it has them.
QUANTITY_NAMES = {
    "omega_rad_s": ("drum speed ω", "rad/s", "{:.4f}"), "ball_count": ("balls", "", "{:.0f}"),
    "load_mass_kg": ("load mass", "kg", "{:.2f}"), "p_dem_ring_w": ("P_DEM,Ring", "W", "{:.2f}"),
    "p_dem_covers_w": ("P_DEM,Covers", "W", "{:.2f}"), "p_dem_mill_w": ("P_DEM,Mill", "W", "{:.2f}"),
    "p_forces_w": ("P_Forces (eq. 32)", "W", "{:.2f}"), "diff_forces_dem_pct": ("diff_Forces,DEM (eq. 33)", "%", "{:.2f}"),
    "toe_deg": ("toe θ_T", "deg", "{:.1f}"), "shoulder_deg": ("shoulder θ_S", "deg", "{:.1f}"),
    "impact_deg": ("impact φ_E", "deg", "{:.1f}"), "energy_balance_rel_err": ("energy balance error", "%", "{:.2f}"),
}
UNIT_FORMATS = {"_w": ("W", "{:.2f}"), "_nm": ("N m", "{:.2f}"), "_n": ("N", "{:.2f}"), "_deg": ("deg", "{:.1f}"),
                "_pct": ("%", "{:.2f}"), "_kg": ("kg", "{:.2f}")}


FN_PARTS = {"peak_n": "peak", "peak_deg": "angle of the peak", "loaded_arc_deg": "loaded arc", "mean_n": "mean"}


def quantity_name(key):
    """The page's name of a compare.csv column: p_dem_ring_stderr_w -> standard error of P_DEM,Ring."""
    if key in QUANTITY_NAMES:
        return QUANTITY_NAMES[key][0]
    if "_stderr" in key:
        base = key.replace("_batch_stderr", "").replace("_stderr", "")
        return f"standard error of {quantity_name(base)}" + (" (batch means)" if "_batch_" in key else "")
    parts = key.split("_")
    if parts[0] == "t" and len(parts) == 3:  # t_ff_nm
        return f"T_{parts[1].upper()}"
    if parts[0] == "fn" and len(parts) >= 3:  # fn_ff_peak_n
        return f"F_N,{parts[1].upper()} {FN_PARTS.get('_'.join(parts[2:]), ' '.join(parts[2:]))}"
    return key


def quantity_row(key, rows):
    """[name, unit, value per run] of one compare.csv column, in its unit at one precision."""
    scale = 100.0 if key == "energy_balance_rel_err" else 1.0
    if key in QUANTITY_NAMES:
        _, unit, spec = QUANTITY_NAMES[key]
    else:
        unit, spec = next((u for suffix, u in UNIT_FORMATS.items() if key.endswith(suffix)), ("", "{:.4g}"))
    return [quantity_name(key), unit] + [fmt(scale * r[key] if finite(r.get(key)) else r.get(key), spec)
                                         for r in rows]


def change_table(chg, keys=None, condition=None):
    """Rows of the change table: (condition,) run, quantity, baseline -> run, change, significance."""
    header = (["condition"] if condition else []) + ["run", "quantity", "baseline → run", "change",
                                                     "significant (> 2 standard errors)"]
    rows = []
    for c in chg:
        for key in keys or [k for k, _ in CHANGES]:
            e = c[key]
            sig = e.get("significant")
            rows.append(([condition] if condition else []) + [
                c["label"], quantity_name(key), f"{fmt(e['baseline_value'])} → {fmt(e['value'])}",
                f"{fmt(e['change'], '{:+.4g}')} ({fmt(e['change_pct'], '{:+.1f}')} %)",
                "–" if sig is None else ("yes" if sig else f"no (±{fmt(2 * e['stderr'], '{:.3g}')})")])
    return header, rows


STDERR_NOTE = ("Standard errors: the wall powers (signals.csv) and face torques (the direct torques of "
               "analysis/torques.csv, all lifters recorded) by batch means over blocks of up to half a "
               "revolution, P_Forces from the pulse scatter (docs/compare.md); '–' where a run lacks them. "
               "Changes in % are relative to the baseline's magnitude: a negative torque growing more "
               "negative shows as a negative change.")


def differences_table(page, diff, labels):
    title = "What differs between the cases (case.resolved.toml)"
    if diff:
        page.table(title, ["key"] + labels,
                   [[k] + [json.dumps(v) if v is not None else "(absent)" for v in vals] for k, vals in diff.items()])
    else:
        page.table(title, [], [["nothing: the resolved cases are the same (or absent)"]])


def compare(run_dirs, labels, out_dir, draw):
    """Reads the runs, writes compare.csv, compare.json; draws figures with draw(page, name, title,
    caption, make). Returns the index page."""
    runs = [Run(p, lab) for p, lab in zip(run_dirs, labels)]
    rows = [r.row() for r in runs]
    diff = case_differences(runs)
    chg = changes(rows)
    notes = operating_notes(rows)
    rio.write_csv(os.path.join(out_dir, "compare.csv"), rows)
    rio.write_json(os.path.join(out_dir, "compare.json"),
               {"baseline": labels[0], "runs": rows, "case_differences": diff, "changes_vs_baseline": chg,
                "notes": notes})
    page = report_html.IndexPage(
        "millsense comparison: " + " vs ".join(labels),
        "Runs compared (the first is the baseline): "
        + ", ".join(f"<code>{html.escape(lab)}</code>" for lab in labels)
        + ". Numbers in compare.csv and compare.json. Torques: positive when they resist the rotation.",
        out_dir)
    for n in notes:
        page.note("Note", n)
    differences_table(page, diff, labels)
    quantities = [k for k, _ in SCALARS if k not in ("speed_frac", "fill_frac")]
    quantities += [k for k in rows[0] if k.endswith(("_stderr_w", "_stderr_nm")) and k not in quantities]
    quantities += [k for k in rows[0] if k.startswith("fn_")]
    page.table("Quantities", ["quantity", "unit"] + labels, [quantity_row(k, rows) for k in quantities],
               "Speed and fill: " + "; ".join(f"{r['label']}: {fmt(100 * r['speed_frac'], '{:.1f}')} % / "
                                              f"{fmt(100 * r['fill_frac'], '{:.1f}')} %" for r in rows)
               + f". F_N,<face> loaded: the degrees of the turn where F_N exceeds {LOADED_FRACTION:.0%} of "
               "its peak. Every value, at full precision, in compare.csv (column names as in summary.json).")
    if chg:
        header, trows = change_table(chg)
        page.table("Changes against the baseline", header, trows, STDERR_NOTE)
    for name, title, caption, make in FIGURES:
        draw(page, name, title, caption, lambda make=make: make(runs, rows, out_dir))
    return page
