"""Figures of a sweep folder (paper Figs. 25a-f, 16a, 26) from summary.csv
and the run folders cases/<name>/ (matched to rows by their summary.json
speed_frac and fill_frac, so the case naming scheme does not matter).

A collected study (scripts/collect-study.sh) keeps no run folders: for a row
without one, the standard errors come from the folder's earlier
report/summary_errors.csv and the average face forces from its
report/average_forces_all.csv, so the study can be reported again, and
extended by later sweeps, on a machine that never held its runs."""

import math
import os

import numpy as np
from matplotlib.lines import Line2D

import report_frontview as fv
import report_io as rio
import report_schema as rschema
import report_stats as rstats
import report_style as st

SUMMARY_COLUMNS = rschema.SUMMARY_COLUMNS  # summary.csv's columns (src/common/file_schema.hpp)
PAPER_PROFILE_SPEEDS = (0.55, 0.65, 0.75, 0.85, 0.95)  # Fig. 25e-f
PAPER_FRONT_VIEW_SPEEDS = (0.65, 0.75, 0.85, 0.95)  # Fig. 26
TARGET_FILL = 0.35


def key(v):
    return round(float(v), 4)


class Case:
    def __init__(self, name, path, summary):
        self.name, self.path, self.summary = name, path, summary
        self.speed = float(summary["speed_frac"])
        self.fill = float(summary["fill_frac"])
        self.analysis = None
        try:
            self.analysis = rio.read_json(os.path.join(path, "analysis", "analysis.json"))
        except rio.MissingInput:
            pass

    def average_forces(self, columns=None):
        return rio.Table(os.path.join(self.path, "analysis", "average_forces.csv"), columns)


class CollectedCondition:
    """A condition of a collected study whose run folder is not here: its average face forces as kept in
    report/average_forces_all.csv (ALL_FORCES_BIN_DEG bins). No path: what needs the run's own files (front
    views, single pulses) leaves it out."""

    def __init__(self, source, speed, fill, columns):
        self.speed, self.fill, self.path, self.analysis = speed, fill, None, None
        self.name = f"c{100 * speed:g}-j{100 * fill:g}"  # the sweep's naming (sweep_spec.cpp)
        self.summary = {"speed_frac": speed, "fill_frac": fill}
        self.table = rio.Table.from_columns(f"{source} ({100 * speed:g} % speed, {100 * fill:g} % fill)", columns)

    def average_forces(self, columns=None):
        for c in columns or []:
            self.table[c]  # raises MissingInput naming the source
        return self.table


def collected_average_forces(sweep_dir):
    """{(speed, fill) key: {column: array}} from sweep_dir/report/average_forces_all.csv ({} without it)."""
    path = os.path.join(sweep_dir, "report", "average_forces_all.csv")
    try:
        t = rio.Table(path)
    except rio.MissingInput:
        return path, {}
    if not (t.has("speed_frac") and t.has("fill_frac") and t.has("theta_deg")):
        return path, {}
    rows_of = {}  # one pass: the row indices of each condition
    for i, k in enumerate(zip(t["speed_frac"], t["fill_frac"])):
        rows_of.setdefault((key(k[0]), key(k[1])), []).append(i)
    names = [n for n in t.names if n not in ("speed_frac", "fill_frac")]
    return path, {k: {n: t[n][idx] for n in names} for k, idx in rows_of.items()}


def collected_errors(sweep_dir):
    """{(speed, fill) key: row} of sweep_dir/report/summary_errors.csv ({} without it)."""
    try:
        rows = rio.read_text_table(os.path.join(sweep_dir, "report", "summary_errors.csv"))
    except rio.MissingInput:
        return {}
    out = {}
    for r in rows:
        v = {k: rio.to_float(x) for k, x in r.items()}
        if math.isfinite(v.get("speed_frac", math.nan)) and math.isfinite(v.get("fill_frac", math.nan)):
            out[(key(v["speed_frac"]), key(v["fill_frac"]))] = v
    return out


def finished_cases(sweep_dir, unreadable=None):
    """{(speed, fill) key: Case} of the finished case folders under sweep_dir/cases.

    A finished case (DONE) whose summary.json cannot be read is not dropped
    in silence: (name, reason) goes to `unreadable`, which the page lists."""
    out = {}
    root = os.path.join(sweep_dir, "cases")
    if not os.path.isdir(root):
        return out
    for name in sorted(os.listdir(root)):
        path = os.path.join(root, name)
        # DONE is the sweep's only proof that a case finished (simulate and
        # analyze): a running, interrupted or failed case must not feed a figure
        if not os.path.isfile(os.path.join(path, "DONE")):
            continue
        try:
            s = rio.read_json(os.path.join(path, "summary.json"))
            c = Case(name, path, s)
        except (rio.MissingInput, KeyError, TypeError, ValueError) as e:
            if unreadable is not None:
                unreadable.append((name, f"{e.__class__.__name__}: {e}"))
            continue
        out[(key(c.speed), key(c.fill))] = c
    return out


class SweepContext:
    def __init__(self, sweep_dir):
        self.dir = sweep_dir
        self.unreadable = []  # finished cases whose summary.json could not be read: listed on the page
        self.cases = finished_cases(sweep_dir, self.unreadable)
        self.source = os.path.join(sweep_dir, "summary.csv")
        self.rows, self.columns, self.rows_note = [], [], None
        try:
            text_rows = rio.read_text_table(self.source)
            self.columns = list(text_rows[0].keys())
            self.rows = [{k: rio.to_float(v) for k, v in r.items()} | {"_text": r} for r in text_rows]
        except rio.MissingInput as e:
            self.rows_note = str(e)
            self._rows_from_cases()
        # the rows whose run folder is gone (a collected study): what an earlier report kept of them
        row_keys = {(key(r["speed_frac"]), key(r["fill_frac"])) for r in self.rows
                    if math.isfinite(r.get("speed_frac", math.nan)) and math.isfinite(r.get("fill_frac", math.nan))}
        forces_path, forces = collected_average_forces(sweep_dir)
        self.collected = {k: CollectedCondition(forces_path, k[0], k[1], cols) for k, cols in forces.items()
                          if k in row_keys and k not in self.cases}
        self.collected_errors = {k: v for k, v in collected_errors(sweep_dir).items()
                                 if k in row_keys and k not in self.cases}
        self._attach_stderrs()
        self.case_links = []
        for c in sorted(self.conditions(), key=lambda c: (c.fill, c.speed)):
            # a collected condition's folder holds at most its run report (scripts/collect-study.sh)
            rep = os.path.join(c.path or os.path.join(sweep_dir, "cases", c.name), "report", "index.html")
            target = os.path.join("..", "cases", c.name, "report", "index.html") if os.path.isfile(rep) \
                else os.path.join("..", "cases", c.name, "")
            self.case_links.append((f"{c.name}: {100 * c.speed:g} % speed, {100 * c.fill:g} % fill", target))

    def _rows_from_cases(self):
        """No summary.csv: the same columns from each case's summary.json and analysis.json."""
        for c in self.cases.values():
            merged = dict(c.summary) | dict(c.analysis or {})
            self.rows.append({k: rio.to_float(merged.get(k)) for k in SUMMARY_COLUMNS})
        self.columns = list(SUMMARY_COLUMNS)
        if self.rows:
            self.rows_note = f"{self.rows_note}; values taken from the case folders instead"

    def _attach_stderrs(self):
        """p_dem_{ring,covers,mill}_stderr_w and t_<face>_stderr_nm of every row, from its case's
        signals.csv and analysis/torques.csv (report_stats; NaN without the case or those files). A column
        of summary.csv of the same name is kept."""
        for r in self.rows:
            k = (key(r["speed_frac"]), key(r["fill_frac"])) \
                if math.isfinite(r.get("speed_frac", math.nan)) and math.isfinite(r.get("fill_frac", math.nan)) \
                else None
            c = self.cases.get(k)
            if c:
                errs = rstats.power_stderrs(c.path, c.summary) | rstats.torque_stderrs(c.path, c.summary)
            else:  # a collected condition: the errors its own report computed from its run
                kept = self.collected_errors.get(k, {})
                errs = {n: kept.get(n, math.nan) for n in [e for _, e in ERROR_COLUMNS] + DIAGNOSTIC_COLUMNS}
            for k, v in errs.items():
                if not math.isfinite(r.get(k, math.nan)):
                    r[k] = v

    def need(self, *cols):
        if not self.rows:
            raise rio.MissingInput(self.rows_note or f"{self.source}: no rows")
        missing = [c for c in cols if c not in self.columns]
        if missing:
            raise rio.MissingInput(f"{self.source}: missing column(s) {', '.join(missing)}")

    def fills(self):
        return sorted({key(r["fill_frac"]) for r in self.rows if math.isfinite(r["fill_frac"])})

    def curve(self, fill, ycol, transform=None):
        """(speeds %, values) of one fill, sorted by speed, non-finite values dropped."""
        x, y, _ = self.curve_with_errors(fill, ycol, transform)
        return x, y

    def curve_with_errors(self, fill, ycol, transform=None, error=None):
        """(speeds %, values, standard errors) of one fill; error(row) gives the standard error (NaN
        where unknown; no error function: all NaN)."""
        pts = []
        for r in self.rows:
            if key(r["fill_frac"]) != fill:
                continue
            y = transform(r) if transform else r[ycol]
            if math.isfinite(r["speed_frac"]) and math.isfinite(y):
                pts.append((100 * r["speed_frac"], y, error(r) if error else math.nan))
        pts.sort()
        return tuple(np.array([p[k] for p in pts]) for k in range(3))

    def runs_at_target_fill(self):
        """Whether the fill nearest 35 % has run folders here (a collected study's have gone)."""
        try:
            self.nearest_fill_cases(with_files=True)
            return True
        except rio.MissingInput:
            return False

    def conditions(self, with_files=False):
        """The finished cases and, unless with_files (the run's own files are needed), the collected
        conditions."""
        return list(self.cases.values()) + ([] if with_files else list(self.collected.values()))

    def nearest_fill_cases(self, target=TARGET_FILL, with_files=False):
        """Cases (and collected conditions, unless with_files) at the available fill nearest to target,
        sorted by speed."""
        everything = self.conditions()
        if not everything:
            raise rio.MissingInput(f"{os.path.join(self.dir, 'cases')}: no case folder with summary.json "
                                   "and no report/average_forces_all.csv")
        # the fill is chosen over every condition, so a collected study and its run folders agree on it
        best = min(sorted({c.fill for c in everything}), key=lambda f: abs(f - target))
        chosen = sorted((c for c in self.conditions(with_files) if key(c.fill) == key(best)), key=lambda c: c.speed)
        if not chosen:
            raise rio.MissingInput(f"{os.path.join(self.dir, 'cases')}: no run folder at {100 * best:g} % fill "
                                   "(a collected study keeps the conditions' tables, not their runs)")
        return best, chosen

    def table_rows(self):
        def cell(r, c):
            v = r.get(c, float("nan"))
            if not math.isfinite(v):
                return r.get("_text", {}).get(c, "")
            return f"{v:.0f}" if v == round(v) and abs(v) < 1e9 else f"{v:.4g}"

        return self.columns, [[cell(r, c) for c in self.columns] for r in self.rows]


def pick_speeds(cases, wanted, most):
    """The paper's speeds when all present, else an even subset of at most `most` cases."""
    by_speed = {key(c.speed): c for c in cases}
    if all(key(s) in by_speed for s in wanted):
        return [by_speed[key(s)] for s in wanted]
    if len(cases) <= most:
        return list(cases)
    idx = np.unique(np.round(np.linspace(0, len(cases) - 1, most)).astype(int))
    return [cases[i] for i in idx]


# Powers and torques above this many W or N m are drawn in kW and kN m (an industrial mill's 280000 W
# reads as 280 kW); SetupD100's stay in W and N m.
KILO_ABOVE = 5e3
KILO_UNITS = {"(W)": "(kW)", "(N m)": "(kN m)"}


def kilo_unit(ylabel, values):
    """(divisor, label): 1e3 and the label's W or N m made kW or kN m when the largest finite |value| is
    above KILO_ABOVE, else 1 and the label as given."""
    finite = [abs(v) for v in values if math.isfinite(v)]
    for unit, kilo in KILO_UNITS.items():
        if ylabel.endswith(unit) and finite and max(finite) > KILO_ABOVE:
            return 1e3, ylabel[:-len(unit)] + kilo
    return 1.0, ylabel


def per_fill_panels(sw, panels, out_dir, name, height_in=2.7, decorate=None):
    """One panel per (column or function, y label, letter[, error function]); one curve per fill.
    decorate(ax, column) adds to a panel (a reference band) before the figure is saved."""
    fills = sw.fills()
    if not fills:
        raise rio.MissingInput(f"{sw.source}: no finite fill_frac")
    colours = st.sequence_colours(len(fills))
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, height_in, 1, len(panels))
    drawn = 0
    for ax, (ycol, transform, ylabel, letter, *error) in zip(axes[0], panels):
        curves = [sw.curve_with_errors(fill, ycol, transform, error[0] if error else None) for fill in fills]
        scale, ylabel = kilo_unit(ylabel, [v for _, y, _ in curves for v in y])
        for fill, colour, (x, y, e) in zip(fills, colours, curves):
            y, e = y / scale, e / scale
            if x.size:
                ax.plot(x, y, "o-", color=colour, label=f"{100 * fill:g} %")
                if np.isfinite(e).any():  # two standard errors: inside them a difference is not resolved
                    ax.errorbar(x, y, yerr=np.where(np.isfinite(e), 2 * e, 0.0), fmt="none", ecolor=colour,
                                elinewidth=0.6, capsize=1.5)
                drawn += 1
        ax.set_xlabel("speed (% of critical)")
        ax.set_ylabel(ylabel)
        st.panel_label(ax, letter)
        if decorate:
            decorate(ax, ycol)
    if not drawn:
        raise rio.MissingInput(f"{sw.source}: no finite values to plot")
    # One legend for the figure: every panel has the same fills.
    axes[0, -1].legend(loc="center left", bbox_to_anchor=(1.0, 0.5), title="fill level")
    return st.save_figure(fig, out_dir, name)


def ring_torque(r):
    """T_DEM,Ring = P_DEM,Ring / omega of a summary row (NaN without a positive speed)."""
    return r["p_dem_ring_w"] / r["omega_rad_s"] if r["omega_rad_s"] > 0 else math.nan


def ring_power_se(r):
    return r.get("p_dem_ring_stderr_w", math.nan)


def ring_torque_se(r):
    return ring_power_se(r) / r["omega_rad_s"] if r["omega_rad_s"] > 0 else math.nan


def fig25ab_power_torque(sw, out_dir):
    sw.need("speed_frac", "fill_frac", "p_dem_ring_w", "omega_rad_s")
    return per_fill_panels(sw, [("p_dem_ring_w", None, "power $P_{DEM,Ring}$ (W)", "a", ring_power_se),
                                (None, ring_torque, "torque $T_{DEM,Ring} = P_{DEM,Ring}/\\omega$ (N m)", "b",
                                 ring_torque_se)],
                           out_dir, "fig25ab_power_torque")


def fig25cd_face_torques(sw, out_dir):
    sw.need("speed_frac", "fill_frac", "t_ff_nm", "t_bf_nm")
    return per_fill_panels(sw, [("t_ff_nm", None, "front-face torque $\\bar{T}_{FF}$ (N m)", "c",
                                 lambda r: r.get("t_ff_stderr_nm", math.nan)),
                                ("t_bf_nm", None, "back-face torque $\\bar{T}_{BF}$ (N m)", "d",
                                 lambda r: r.get("t_bf_stderr_nm", math.nan))],
                           out_dir, "fig25cd_face_torques")


def ratio_se(y, e, i_top):
    """Standard error of y / y[i_top] with independent errors e (each condition is its own
    simulation): relative errors add in quadrature; the reference point itself is 1 exactly.
    Unknown errors draw no bar (0)."""
    y, e = np.asarray(y, float), np.asarray(e, float)
    top, e_top = y[i_top], e[i_top] if np.isfinite(e[i_top]) else 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        se = np.abs(y / top) * np.sqrt((e / y) ** 2 + (e_top / top) ** 2)
    se = np.where(np.isfinite(se), se, 0.0)
    se[i_top] = 0.0
    return se


def fig_power_by_face(sw, out_dir):
    """Why power falls beyond its peak: (a) P_DEM,Ring over its largest value, per fill; (b) at the fill
    nearest 35 %, each face's share omega T_face of P_Forces (eq. 32), their sum and P_DEM,Ring."""
    sw.need("speed_frac", "fill_frac", "p_dem_ring_w", "omega_rad_s", "t_ff_nm", "t_bf_nm")
    fills = sw.fills()
    if not fills:
        raise rio.MissingInput(f"{sw.source}: no finite fill_frac")
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, 2.7, 1, 2)
    ax = axes[0, 0]
    drawn, short = 0, []
    for fill, colour in zip(fills, st.sequence_colours(len(fills))):
        x, y, e = sw.curve_with_errors(fill, "p_dem_ring_w", None, ring_power_se)
        if 0 < x.size < 3:  # its largest value need not be a peak: over it, the curve would mislead
            short.append(f"{100 * fill:g} %")
            continue
        if x.size and np.nanmax(y) > 0:
            i_top = int(np.nanargmax(y))
            top = y[i_top]
            ax.plot(x, y / top, "o-", color=colour, label=f"{100 * fill:g} %")
            if np.isfinite(e).any():
                ax.errorbar(x, y / top, yerr=2 * ratio_se(y, e, i_top), fmt="none", ecolor=colour,
                            elinewidth=0.6, capsize=1.5)
            drawn += 1
    ax.set_xlabel("speed (% of critical)")
    ax.set_ylabel("$P_{DEM,Ring}$ / its largest value")
    if drawn:
        ax.legend(loc="lower center", ncol=3, title="fill level", fontsize="small", title_fontsize="small")
    else:
        ax.text(0.5, 0.5, "no fill with 3 or more speeds", transform=ax.transAxes, ha="center", va="center")
    st.panel_label(ax, "a")

    ax = axes[0, 1]
    fill = min(fills, key=lambda f: abs(f - TARGET_FILL))
    rows = sorted((r for r in sw.rows if key(r["fill_frac"]) == fill and math.isfinite(r["speed_frac"])
                   and r["omega_rad_s"] > 0), key=lambda r: r["speed_frac"])
    if not rows and not drawn:
        raise rio.MissingInput(f"{sw.source}: no finite ring power to plot")
    x = np.array([100 * r["speed_frac"] for r in rows])
    ring = np.array([r["p_dem_ring_w"] for r in rows])
    scale, plabel = kilo_unit("power (W)", ring)
    om = np.array([r["omega_rad_s"] for r in rows]) / scale  # omega T in the label's unit
    total = np.zeros_like(x)  # NaN where a face's torque is unknown: the sum is then no P_Forces
    for face in st.FACES:
        col = f"t_{face.lower()}_nm"
        t = np.array([r.get(col, math.nan) for r in rows])
        total = total + t
        if not np.isfinite(t).any():
            continue
        se = np.array([r.get(f"t_{face.lower()}_stderr_nm", math.nan) for r in rows])
        ax.plot(x, om * t, "o-", ms=3, color=st.FACE_COLOURS[face], label=f"$\\omega \\bar{{T}}_{{{face}}}$")
        if np.isfinite(se).any():
            ax.errorbar(x, om * t, yerr=np.where(np.isfinite(se), 2 * om * se, 0.0), fmt="none",
                        ecolor=st.FACE_COLOURS[face], elinewidth=0.6, capsize=1.5)
    ax.plot(x, om * total, "k-", lw=1.4, label="sum: $P_{Forces}$")
    ax.plot(x, ring / scale, "s--", ms=3, color="0.45", lw=0.9, label="$P_{DEM,Ring}$")
    ax.axhline(0, color="0.6", lw=0.6)
    ax.set_xlabel("speed (% of critical)")
    ax.set_ylabel(plabel)
    ax.set_title(f"{100 * fill:g} % fill")
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5))
    st.panel_label(ax, "b")
    notes = [] if abs(fill - TARGET_FILL) < 1e-6 else [f"no case at 35 % fill: the nearest fill, "
                                                          f"{100 * fill:g} %, is shown"]
    if short:
        notes.append(f"(a) leaves out the fills with fewer than 3 speeds: {', '.join(short)}")
    return st.save_figure(fig, out_dir, "fig_power_by_face"), notes


def fig_power_models(sw, out_dir):
    """(a) P_DEM,Mill against speed per fill, with Morrell's net power (dashed) and Bond's pinion power
    (dotted) for the same conditions; (b) P_DEM,Mill over Morrell's net power and, for a drum with covers,
    P_DEM,Ring over it (docs/power-models.md)."""
    sw.need("speed_frac", "fill_frac", "p_dem_mill_w", "p_morrell_net_w", "p_bond_pinion_w")
    fills = sw.fills()
    colours = st.sequence_colours(len(fills))
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, 2.7, 1, 2)
    a, b = axes[0]
    scale, label = kilo_unit("mill power (W)", [r["p_dem_mill_w"] for r in sw.rows])
    drawn = 0
    for fill, colour in zip(fills, colours):
        x, y, e = sw.curve_with_errors(fill, "p_dem_mill_w", None, lambda r: r.get("p_dem_mill_stderr_w", math.nan))
        xm, ym = sw.curve(fill, "p_morrell_net_w")
        xb, yb = sw.curve(fill, "p_bond_pinion_w")
        if not (x.size and xm.size):
            continue
        drawn += 1
        a.plot(x, y / scale, "o-", color=colour)
        if np.isfinite(e).any():
            a.errorbar(x, y / scale, yerr=np.where(np.isfinite(e), 2 * e, 0.0) / scale, fmt="none",
                       ecolor=colour, elinewidth=0.6, capsize=1.5)
        a.plot(xm, ym / scale, "--", color=colour)
        a.plot(xb, yb / scale, ":", color=colour)
        xr, r = sw.curve(fill, None, lambda row: row["p_dem_mill_w"] / row["p_morrell_net_w"]
                         if row["p_morrell_net_w"] > 0 else math.nan)
        b.plot(xr, r, "o-", color=colour, label=f"{100 * fill:g} %")
        # a drum with covers: Morrell's cylinder has no end walls, so the ring's share is the like-for-like
        xg, g = sw.curve(fill, None, lambda row: row["p_dem_ring_w"] / row["p_morrell_net_w"]
                         if row["p_morrell_net_w"] > 0 and row.get("p_dem_covers_w", 0) > 0 else math.nan)
        if xg.size:
            b.plot(xg, g, "s--", color=colour, mfc="none")
    if not drawn:
        raise rio.MissingInput(f"{sw.source}: no condition with both P_DEM,Mill and Morrell's power")
    a.set_xlabel("speed (% of critical)")
    a.set_ylabel(label)
    st.panel_label(a, "a")
    b.axhline(1.0, color="0.5", lw=0.8)
    b.set_xlabel("speed (% of critical)")
    b.set_ylabel("DEM power / Morrell's net power")
    st.panel_label(b, "b")
    # line styles say the source, colours the fill (the legend beside (b))
    a.legend(handles=[Line2D([], [], color="0.2", marker="o", ls="-", label="DEM $P_{DEM,Mill}$"),
                      Line2D([], [], color="0.2", ls="--", label="Morrell, net"),
                      Line2D([], [], color="0.2", ls=":", label="Bond, pinion")],
             fontsize="small", loc="best")
    b.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), title="fill level")
    return st.save_figure(fig, out_dir, "fig_power_models")


def fig_load_shape(sw, out_dir):
    """Toe, shoulder and impact point (analyze's load-shape angles) vs speed, one curve per fill."""
    sw.need("speed_frac", "fill_frac", "toe_deg", "shoulder_deg")
    panels = [("toe_deg", None, "toe $\\theta_T$ (deg)", "a"),
              ("shoulder_deg", None, "shoulder $\\theta_S$ (deg)", "b")]
    if "impact_deg" in sw.columns:
        panels.append(("impact_deg", None, "impact point $\\varphi_E$ (deg)", "c"))

    def arc(ax, col):
        if col == "impact_deg":  # where the paper finds cataracting balls landing on the back faces
            ax.axhspan(135, 250, color="0.93", zorder=0, lw=0)

    return per_fill_panels(sw, panels, out_dir, "fig_load_shape", height_in=2.5, decorate=arc)


def fig25ef_forces(sw, out_dir):
    fill, cases = sw.nearest_fill_cases()
    chosen = pick_speeds(cases, PAPER_PROFILE_SPEEDS, 5)
    colours = st.sequence_colours(len(chosen))
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, 2.7, 1, 2, sharey=False)
    notes, drawn = [], 0
    for c, colour in zip(chosen, colours):
        try:
            t = c.average_forces(["theta_deg", "FN_FF", "FN_BF"])
        except rio.MissingInput as e:
            notes.append(str(e))
            continue
        for ax, col in ((axes[0, 0], "FN_FF"), (axes[0, 1], "FN_BF")):
            ax.plot(t["theta_deg"], t[col], color=colour, lw=0.8, label=f"{100 * c.speed:g} %")
        drawn += 1
    if not drawn:
        raise rio.MissingInput("; ".join(notes) or "no case at the chosen fill")
    for ax, face, letter in ((axes[0, 0], "FF", "e"), (axes[0, 1], "BF", "f")):
        st.angle_axis(ax, f"face position $\\theta_{{{face}}}$ (deg)")
        ax.set_ylabel(f"average normal force $F_{{N,{face}}}$ (N)")
        ax.set_title(f"{st.FACE_NAMES[face]}, {100 * fill:g} % fill")
        ax.axvspan(135, 250, color="0.93", zorder=0, lw=0)
        st.panel_label(ax, letter)
    axes[0, 1].legend(loc="center left", bbox_to_anchor=(1.0, 0.5), title="speed\n(% of critical)")
    if abs(fill - TARGET_FILL) > 1e-6:
        notes.append(f"no case at 35 % fill: the nearest fill, {100 * fill:g} %, is shown")
    return st.save_figure(fig, out_dir, "fig25ef_normal_forces"), notes


def condition_grid(sw, value):
    """(speeds, fills, grid[fill, speed]) of value(row) over the sweep's conditions; NaN where a condition
    has no row or no finite value."""
    speeds = sorted({key(r["speed_frac"]) for r in sw.rows if math.isfinite(r["speed_frac"])})
    fills = sw.fills()
    grid = np.full((len(fills), len(speeds)), np.nan)
    for r in sw.rows:
        if math.isfinite(r["speed_frac"]) and math.isfinite(r["fill_frac"]):
            grid[fills.index(key(r["fill_frac"])), speeds.index(key(r["speed_frac"]))] = value(r)
    return speeds, fills, grid


def heatmap(ax, grid, speeds, fills, fmt, cmap, vmin, vmax, dark_at_top=True):
    """One cell per condition, its value written in it (– where unknown); white text on the dark end of
    cmap (its top when dark_at_top)."""
    im = ax.imshow(np.ma.masked_invalid(grid), origin="lower", cmap=cmap, vmin=vmin, vmax=vmax, aspect="auto")
    span = max(vmax - vmin, 1e-12)
    for i in range(len(fills)):
        for j in range(len(speeds)):
            v = grid[i, j]
            u = (v - vmin) / span if np.isfinite(v) else 0.5
            dark = u > 0.6 if dark_at_top else u < 0.4
            ax.text(j, i, "–" if not np.isfinite(v) else fmt.format(v), ha="center", va="center", fontsize=5.5,
                    color="w" if np.isfinite(v) and dark else "k")
    ax.set_xticks(range(len(speeds)), [f"{100 * s:g}" for s in speeds])
    ax.set_yticks(range(len(fills)), [f"{100 * f:g}" for f in fills])
    ax.set_xlabel("speed (% of critical)")
    ax.set_ylabel("fill level (%)")
    ax.grid(False)
    return im


def fig16a_diff_map(sw, out_dir):
    sw.need("speed_frac", "fill_frac", "diff_forces_dem_pct")
    speeds, fills, grid = condition_grid(sw, lambda r: r["diff_forces_dem_pct"])
    if not np.isfinite(grid).any():
        raise rio.MissingInput(f"{sw.source}: diff_forces_dem_pct has no finite value")
    fig, axes = st.new_figure(st.SINGLE_COLUMN_IN, 2.9)
    im = heatmap(axes[0, 0], grid, speeds, fills, "{:.1f}", "YlOrRd", 0.0, max(float(np.nanmax(grid)), 1e-9))
    fig.colorbar(im, ax=axes[0, 0], label="diff$_{Forces,DEM}$ (%), eq. 33")
    return st.save_figure(fig, out_dir, "fig16a_diff_forces_dem")


def specific_power(r):
    """P_DEM,Mill per kilogram of load (W/kg; NaN without a positive load mass)."""
    m = r.get("load_mass_kg", math.nan)
    return r["p_dem_mill_w"] / m if math.isfinite(m) and m > 0 else math.nan


def fig_power_map(sw, out_dir):
    """What the motor delivers over the grid: (a) P_DEM,Mill = ring + covers, (b) the same per kilogram
    of load, with each fill's power peak (the parabola through its largest value and neighbours)."""
    sw.need("speed_frac", "fill_frac", "p_dem_mill_w", "load_mass_kg")
    speeds, fills, mill = condition_grid(sw, lambda r: r["p_dem_mill_w"])
    _, _, specific = condition_grid(sw, specific_power)
    if not np.isfinite(mill).any():
        raise rio.MissingInput(f"{sw.source}: p_dem_mill_w has no finite value")
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, 2.9, 1, 2)
    peaks = []  # (speed index, fill index) of each fill's interior peak
    for i, fill in enumerate(fills):
        x, y = sw.curve(fill, "p_dem_mill_w")
        sp, _, interior = rstats.peak(x, y)
        if interior:
            peaks.append((float(np.interp(sp / 100, speeds, range(len(speeds)))), i))
    scale, mill_label = kilo_unit("$P_{DEM,Mill}$ (W)", mill.ravel())
    mill = mill / scale
    for ax, grid, fmt, label, letter in ((axes[0, 0], mill, "{:.0f}", mill_label, "a"),
                                         (axes[0, 1], specific, "{:.2f}", "$P_{DEM,Mill}$ / load mass (W/kg)",
                                          "b")):
        finite = grid[np.isfinite(grid)]
        lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
        im = heatmap(ax, grid, speeds, fills, fmt, "viridis", lo, hi, dark_at_top=False)
        if peaks:  # on the top edge of each fill's row, clear of the values
            ax.plot([p[0] for p in peaks], [p[1] + 0.36 for p in peaks], "v", color="w", mec="k", mew=0.6, ms=4,
                    clip_on=False)
            ax.set_title("▼ each fill's peak power", fontsize="small")
        fig.colorbar(im, ax=ax, label=label)
        st.panel_label(ax, letter)
    notes = [] if peaks else ["no fill has an interior power peak (3 or more speeds around it): none marked"]
    return st.save_figure(fig, out_dir, "fig_power_map"), notes


def front_view_ticks(radius_m):
    """Three ticks, -t, 0, t, with t 0.85 of the mill's radius to one significant digit, rounded down:
    0.4 m for SetupD100 (0.4725 m), 2 m for a 5.5 m mill (2.69 m inside the liner)."""
    top = 0.85 * radius_m
    decade = 10.0 ** math.floor(math.log10(top))
    t = math.floor(top / decade * (1 + 1e-9)) * decade
    return [-t, 0.0, t]


def fig26_front_views(sw, out_dir):
    fill, cases = sw.nearest_fill_cases(with_files=True)  # each run's last particle snapshot
    # a restored condition keeps its tables, not its particles: only the runs that have them are panels
    # (or the lean copy that scripts/collect-cases.py keeps of it for these conditions)
    kept = {c.name: fv.has_final_particles(c.path) for c in cases}
    notes = [f"{c.name}: no {fv.PARTICLES_FILE} (nor {fv.LEAN_PARTICLES_FILE})" for c in cases if not kept[c.name]]
    cases = [c for c in cases if kept[c.name]]
    if not cases:
        raise rio.MissingInput(f"no condition at {100 * fill:g} % fill has its {fv.PARTICLES_FILE}")
    chosen = pick_speeds(cases, PAPER_FRONT_VIEW_SPEEDS, 4)
    radius_m = 0.5 * float(chosen[0].summary.get("geometry", {}).get("diameter_m", 0.945))
    omega_max = max(rio.json_number(c.summary, "omega_rad_s", "summary.json") for c in chosen)
    vmax = 2.0 * radius_m * omega_max  # one colour scale for all panels
    ticks = front_view_ticks(radius_m)
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, 2.3, 1, len(chosen))
    mappable = None
    for ax, c, letter in zip(axes[0], chosen, "abcdefgh"):
        try:
            mappable, _, _ = fv.particles_panel(ax, c.path, c.summary, radius_m, vmax)
            ax.set_title(f"{100 * c.speed:g} % speed")
            st.panel_label(ax, letter)
            ax.set_xticks(ticks)
            ax.set_yticks(ticks)
            if ax is not axes[0, 0]:
                ax.set_ylabel("")
        except rio.MissingInput as e:
            notes.append(f"{c.name}: {e}")
            ax.set_axis_off()
    if mappable is None:
        raise rio.MissingInput("; ".join(notes))
    fig.colorbar(mappable, ax=axes[0, :].tolist(), shrink=0.8, label="speed $|v|$ (m/s)", extend="max")
    if abs(fill - TARGET_FILL) > 1e-6:
        notes.append(f"no case at 35 % fill: the nearest fill, {100 * fill:g} %, is shown")
    return st.save_figure(fig, out_dir, "fig26_front_views"), notes


# summary_errors.csv: each condition's means beside their standard errors (batch means, report_stats).
ERROR_COLUMNS = [("p_dem_ring_w", "p_dem_ring_stderr_w"), ("p_dem_covers_w", "p_dem_covers_stderr_w"),
                 ("p_dem_mill_w", "p_dem_mill_stderr_w"), ("p_forces_w", "p_forces_batch_stderr_w"),
                 ("t_ff_nm", "t_ff_stderr_nm"), ("t_al_nm", "t_al_stderr_nm"), ("t_bf_nm", "t_bf_stderr_nm"),
                 ("t_tf_nm", "t_tf_stderr_nm")]


# How far the errors can be taken at their word (report_stats): the ring and the covers trading load
# (why the mill's power is more precise than either), and the lag-1 correlation of neighbouring
# blocks (negative: the batch-means error is too large).
DIAGNOSTIC_COLUMNS = ["ring_covers_block_corr", "p_dem_ring_block_lag1_corr", "p_dem_mill_block_lag1_corr"]


def errors_row(values):
    """A row of summary_errors.csv from a dict holding (some of) its columns: speed_frac, fill_frac, then
    each value of ERROR_COLUMNS followed by its standard error, then DIAGNOSTIC_COLUMNS; NaN where absent."""
    return {c: rio.to_float(values.get(c)) for c in ["speed_frac", "fill_frac"] + [c for p in ERROR_COLUMNS
                                                                                  for c in p]
            + DIAGNOSTIC_COLUMNS}


def write_errors_csv(sw, out_dir):
    """out_dir/summary_errors.csv, one row per summary row (its order) (nan where the case's signals.csv
    or analysis/torques.csv is absent). None when there are no rows."""
    if not sw.rows:
        return None
    rows = [errors_row(r) for r in sw.rows]
    path = os.path.join(out_dir, "summary_errors.csv")
    rio.write_csv(path, rows)
    return path


# average_forces_all.csv: every condition's average face forces vs angle in one file (the data of Figs.
# 21 and 25e-f for the whole grid), at this resolution to keep the file small.
ALL_FORCES_BIN_DEG = 2.0


def rebin(theta, columns, bin_deg):
    """(theta, columns) with groups of k consecutive bins averaged, k = bin_deg / the native bin when it
    divides the turn evenly (else the native bins): the means of the groups keep every curve's mean over
    the turn, and theta is each group's centre."""
    native = float(np.median(np.diff(theta))) if theta.size > 1 else bin_deg
    k = int(round(bin_deg / native)) if native > 0 else 1
    if k <= 1 or abs(k * native - bin_deg) > 1e-9 or theta.size % k:
        return theta, columns
    return theta.reshape(-1, k).mean(axis=1), {c: v.reshape(-1, k).mean(axis=1) for c, v in columns.items()}


def write_average_forces_csv(sw, out_dir):
    """out_dir/average_forces_all.csv: speed_frac, fill_frac, theta_deg and each case's average-force
    columns (analysis/average_forces.csv: F_N and F_P of every face, N) in bins of ALL_FORCES_BIN_DEG, one
    block of rows per finished case (by fill, then speed), 4 significant digits. Returns (path or None,
    notes about cases left out)."""
    rows, notes, columns = [], [], None
    for c in sorted(sw.conditions(), key=lambda c: (c.fill, c.speed)):
        try:
            t = c.average_forces()
        except rio.MissingInput as e:
            notes.append(str(e))
            continue
        names = [n for n in t.names if n != "theta_deg"]
        if columns is None:
            columns = names
        elif names != columns:
            notes.append(f"{c.name}: average_forces.csv has other columns ({', '.join(names)}): left out")
            continue
        theta, vals = rebin(t["theta_deg"], {n: t[n] for n in names}, ALL_FORCES_BIN_DEG)
        for i in range(theta.size):
            rows.append({"speed_frac": f"{c.speed:g}", "fill_frac": f"{c.fill:g}", "theta_deg": f"{theta[i]:g}"}
                        | {n: f"{vals[n][i]:.4g}" for n in names})
    if not rows:
        return None, notes
    path = os.path.join(out_dir, "average_forces_all.csv")
    rio.write_csv(path, rows)
    return path, notes


# Figures of the fill nearest 35 % drawn from the runs' own files (particle snapshots; the average forces at
# their full resolution), which a collected study does not keep: when those runs are gone, the files an
# earlier report drew from them stay (millsense_report.draw); without such files, what the study kept is
# drawn (Fig. 25e-f from its 2-degree curves).
KEPT_WHEN_RUNS_GONE = {"fig25ef_normal_forces", "fig26_front_views"}

SWEEP_FIGURES = [
    ("fig25ab_power_torque", "Fig. 25a-b: power and torque vs speed",
     "(a) Power drawn by the ring (shell and lifters), P_DEM,Ring, and (b) its torque T_DEM,Ring = "
     "P_DEM,Ring/ω, against the speed, one curve per fill level; error bars: two standard errors of the "
     "window mean (batch means of the ring torque in signals.csv, docs/compare.md).", fig25ab_power_torque),
    ("fig25cd_face_torques", "Fig. 25c-d: front-face and back-face torques vs speed",
     "Mean torques of (c) the front faces and (d) the back faces of all lifters (eqs. 27, 29, 31), "
     "positive when resisting the rotation: a negative T_BF is a back-face load that drives the mill.",
     fig25cd_face_torques),
    ("fig_power_by_face", "Why the power falls: the faces' shares",
     "(a) P_DEM,Ring of each fill over its largest value: how steeply the power falls beyond its peak. "
     "(b) At the fill nearest 35 %, each face's share ω T̄_face of the power (eq. 32; positive: the face "
     "resists the rotation and draws power, negative: the load on it drives the mill), their sum P_Forces "
     "and P_DEM,Ring from the ring's contact forces; error bars: two standard errors (batch means, "
     "docs/compare.md).", fig_power_by_face),
    ("fig_power_models", "The DEM's mill power against Morrell's and Bond's",
     "(a) P_DEM,Mill against the speed, one colour per fill (error bars: two standard errors), with "
     "Morrell's C-model net power of the same mill and condition (dashed) and Bond's pinion power in "
     "Rowland's form (dotted), and (b) P_DEM,Mill over Morrell's net power (circles) and, for a drum with "
     "covers, P_DEM,Ring over it (open squares, dashed): Morrell's cylinder has no end walls "
     "(docs/power-models.md).",
     fig_power_models),
    ("fig_load_shape", "Load shape vs speed: toe, shoulder, impact point",
     "(a) Toe θ_T, where the lifters start lifting the load, (b) shoulder θ_S, where the load leaves the "
     "shell, and (c) impact point φ_E, the highest point of the free shell that falling balls reach (where "
     "their inward flux crosses 10 % of its peak, between 2° shell bins), against the speed, one curve per fill (angles counter-clockwise from +x, "
     "the direction of rotation; docs/analysis.md, load shape). Grey: 135-250°, the arc of Fig. 25f.",
     fig_load_shape),
    ("fig25ef_normal_forces", "Fig. 25e-f: F_N,FF and F_N,BF vs angle at 35 % fill",
     "Average normal forces on (e) the front face and (f) the back face against the face angle, at the fill "
     "nearest 35 %, one curve per speed (55-95 % of critical where available); grey: 135-250°, where the "
     "paper finds cataracting balls landing on the back faces above the toe.", fig25ef_forces),
    ("fig_power_map", "Power map: what the motor delivers",
     "(a) P_DEM,Mill = P_DEM,Ring + P_DEM,Covers (eqs. 2-7), the power the drive delivers to the load, and (b) "
     "the same per kilogram of load, for each operating condition (– : no value); ▼: each fill's "
     "peak power (parabola through its largest value and neighbours, between the speeds sampled).",
     fig_power_map),
    ("fig16a_diff_forces_dem", "Fig. 16a: diff_Forces,DEM over the grid",
     "|P_Forces − P_DEM,Ring| / P_DEM,Ring (eq. 33) in % for each operating condition; – : no value.",
     fig16a_diff_map),
    ("fig26_front_views", "Fig. 26: front views at 35 % fill",
     "Particles at the end of each run, seen along the drum axis and coloured by speed (one scale), at the "
     "fill nearest 35 % and speeds of 65-95 % of critical where available.", fig26_front_views),
]
