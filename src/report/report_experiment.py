"""Figures of an `analyze-experiment` folder (paper §5): the measured pulses of
the instrumented lifters with their average and random part, and, when the
analysis had a DEM run (`--dem`), the measured average against the DEM's
average normal force on the same face, both normalised (paper Fig. 23).
Input files: docs/analysis.md, "Experiment CSV"."""

import math
import os

import numpy as np

import report_io as rio
import report_style as st

LIFTERS = (("FF", "LI-FF, front face"), ("BF", "LI-BF, back face"))


class ExperimentContext:
    def __init__(self, exp_dir):
        self.dir = exp_dir
        self.info = rio.read_json(os.path.join(exp_dir, "experiment.json"))

    def path(self, *rel):
        return os.path.join(self.dir, *rel)

    def unit(self, face):
        u = self.info.get(f"{face.lower()}_unit")
        return u if isinstance(u, str) and u else "calibrated unit"


def fig_pulses(ctx, out_dir):
    """Every used revolution's pulse (grey), their average (red) and the random part's rms around it."""
    avg = rio.Table(ctx.path("experiment_average.csv"))
    rms = rio.Table(ctx.path("experiment_random_rms.csv"))
    faces = [(f, name) for f, name in LIFTERS if os.path.isfile(ctx.path(f"experiment_pulses_{f}.csv"))]
    if not faces:
        raise rio.MissingInput(f"{ctx.path('experiment_pulses_FF.csv')}: neither lifter's pulses present")
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN if len(faces) > 1 else st.SINGLE_COLUMN_IN, 2.8, 1, len(faces))
    for ax, (face, name), letter in zip(axes[0], faces, "ab"):
        pulses = rio.Table(ctx.path(f"experiment_pulses_{face}.csv"))
        th = pulses["theta_deg"]
        cols = [c for c in pulses.names if c != "theta_deg"]
        for k, c in enumerate(cols):
            ax.plot(th, pulses[c], color="0.55", lw=0.5, label="each revolution" if k == 0 else None)
        a, r = avg[f"EXP_{face}"], rms[f"EXP_{face}"]
        ax.fill_between(avg["theta_deg"], a - r, a + r, color=st.RANDOM_COLOUR, alpha=0.35, lw=0,
                        label="average ± rms of the random part")
        ax.plot(avg["theta_deg"], a, color=st.AVERAGE_COLOUR, lw=1.1, label=f"average ({len(cols)} pulses)")
        ax.axhline(0, color="k", lw=0.4)
        st.angle_axis(ax, f"face position $\\theta_{{{face}}}$ (deg)")
        ax.set_ylabel(f"measured signal ({ctx.unit(face)})")
        ax.set_title(name)
        st.panel_label(ax, letter)
    axes[0, 0].legend(loc="upper left")
    return st.save_figure(fig, out_dir, "exp_pulses")


def fig_dem_overlay(ctx, out_dir):
    """Measured average vs the DEM's average normal force on the same face, each over its largest
    magnitude (strain and force differ in scale; paper Fig. 23)."""
    t = rio.Table(ctx.path("overlay_dem.csv"))
    faces = [(f, name) for f, name in LIFTERS if t.has(f"EXP_{f}_norm") and t.has(f"FN_{f}_norm")
             and np.isfinite(t[f"EXP_{f}_norm"]).any()]
    if not faces:
        raise rio.MissingInput(f"{t.path}: no normalised EXP_FF/EXP_BF columns")
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN if len(faces) > 1 else st.SINGLE_COLUMN_IN, 2.8, 1, len(faces))
    for ax, (face, name), letter in zip(axes[0], faces, "ab"):
        ax.plot(t["theta_deg"], t[f"EXP_{face}_norm"], color="k", lw=1.0, label="measured average")
        ax.plot(t["theta_deg"], t[f"FN_{face}_norm"], color=st.FACE_COLOURS[face], lw=1.0,
                label=f"DEM $F_{{N,{face}}}$")
        ax.axhline(0, color="k", lw=0.4)
        st.angle_axis(ax, f"face position $\\theta_{{{face}}}$ (deg)")
        ax.set_ylabel("normalised (by the largest magnitude)")
        ax.set_title(name)
        st.panel_label(ax, letter)
    axes[0, 0].legend(loc="upper left")
    return st.save_figure(fig, out_dir, "exp_dem_overlay")


def summary_rows(ctx):
    """(quantity, value, unit) rows of experiment.json; missing values are left out."""
    s = ctx.info
    rows = []

    def add(label, key, unit, scale=1.0, fmt="{:.4g}"):
        v = s.get(key)
        if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v):
            rows.append((label, fmt.format(v * scale), unit))

    add("mean shaft torque T_Exp", "t_exp_nm", "N m")
    add("drum speed ω (tachometer)", "omega_rad_s", "rad/s")
    add("P_Exp = T_Exp ω", "p_exp_w", "W")
    add("revolutions used", "n_revolutions", "", 1, "{:.0f}")
    add("LI-FF pulses averaged", "n_pulses_ff", "", 1, "{:.0f}")
    add("LI-BF pulses averaged", "n_pulses_bf", "", 1, "{:.0f}")
    add("P_DEM,Mill of the DEM run", "p_dem_mill_w", "W")
    add("diff_Exp,DEM (eq. 34)", "diff_exp_dem_pct", "%", 1, "{:.2f}")
    if isinstance(s.get("dem_run"), str):
        rows.append(("DEM run", s["dem_run"], ""))
    for w in s.get("warnings") or []:
        rows.append(("warning", str(w), ""))
    return rows


EXPERIMENT_FIGURES = [
    ("exp_pulses", "Measured pulses, their average and random part",
     "Each used revolution of the instrumented lifters (grey) against the face's angle from the "
     "tachometer, their average (red) and the average ± the rms of the random part (band), as §4 does "
     "for the virtual sensors.", fig_pulses),
    ("exp_dem_overlay", "Measured vs DEM average force (paper Fig. 23)",
     "The measured average and the DEM run's average normal force on the same face, each divided by its "
     "largest magnitude; needs analyze-experiment --dem.", fig_dem_overlay),
]
