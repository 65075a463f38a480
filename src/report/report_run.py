"""Figures of one run folder (paper Figs. 11, 12, 13, 15, 21, 24) and its
power/energy table. Input files and columns: docs/analysis.md, "Outputs"."""

import math
import os

import numpy as np

import report_frontview as fv
import report_io as rio
import report_schema as rschema
import report_stats as rstats
import report_style as st


class RunContext:
    def __init__(self, run_dir):
        self.run_dir = run_dir
        self.summary = self._optional_json("summary.json")
        self.analysis = self._optional_json(os.path.join("analysis", "analysis.json"))
        self._signals = None

    def _optional_json(self, rel):
        try:
            return rio.read_json(os.path.join(self.run_dir, rel))
        except rio.MissingInput:
            return None

    def path(self, *rel):
        return os.path.join(self.run_dir, *rel)

    def need_summary(self):
        if self.summary is None:
            raise rio.MissingInput(f"{self.path('summary.json')}: missing or unreadable")
        return self.summary

    def first_sensor(self):
        sensors = self.need_summary().get("sensors") or []
        if not sensors or "name" not in sensors[0] or "theta0_deg" not in sensors[0]:
            raise rio.MissingInput("summary.json: no 'sensors' list with name and theta0_deg")
        return sensors[0]["name"], float(sensors[0]["theta0_deg"])

    def theta_ref_deg(self):
        v = (self.analysis or {}).get("theta_ref_deg")
        return float(v) if isinstance(v, (int, float)) else 135.0

    def ff_model(self):
        """The FF's centre and normal offsets from the back face (rad), as the analysis used them
        (analysis.json face_models: the mesh's sheet or the paper's eqs. 9, 16), else eqs. 9 and 16."""
        fm = ((self.analysis or {}).get("face_models") or {}).get("FF") or {}
        try:
            return math.radians(float(fm["centre_offset_deg"])), math.radians(float(fm["normal_offset_deg"]))
        except (KeyError, TypeError, ValueError):
            pass
        g = self.need_summary().get("geometry") or {}
        try:
            d, h, wb0 = float(g["diameter_m"]), float(g["lifter_height_m"]), float(g["lifter_base_width_m"])
            alpha = math.radians(float(g["front_face_angle_deg"]))
        except (KeyError, TypeError, ValueError):
            raise rio.MissingInput("summary.json: geometry needs diameter_m, lifter_height_m, "
                                   "lifter_base_width_m, front_face_angle_deg")
        eps = math.atan((2 * wb0 - h * math.tan(alpha)) / (d - h))  # eq. 9
        return eps, eps + alpha - math.pi / 2  # eq. 16: n = (sin(alpha + theta), -cos(alpha + theta))

    def local_ff_forces(self):
        """t, theta_FF (rad, unwrapped), F_N,FF, F_P,FF of the first sensor, in the analysis's frame
        (docs/analysis.md, "Face models": n at the normal offset, p = n turned by -90 deg)."""
        name, theta0_deg = self.first_sensor()
        ff_fx, ff_fy = rschema.sheet_column(name, "FF", "fx_n"), rschema.sheet_column(name, "FF", "fy_n")
        centre, normal = self.ff_model()
        if self._signals is None:
            self._signals = rio.Table(self.path("signals.csv"),
                                      ["t_s", "mill_angle_rad", ff_fx, ff_fy])
        s = self._signals
        theta_bf = math.radians(theta0_deg) + s["mill_angle_rad"]
        phi = theta_bf + normal
        fx, fy = s[ff_fx], s[ff_fy]
        fn = fx * np.cos(phi) + fy * np.sin(phi)
        fp = fx * np.sin(phi) - fy * np.cos(phi)
        return name, s["t_s"], theta_bf + centre, fn, fp

    def window(self):
        s = self.need_summary()
        return (rio.json_number(s, "window_start_s", "summary.json"),
                rio.json_number(s, "window_end_s", "summary.json"))


def pulse_boundaries_s(t, theta_rad, theta_ref_deg):
    """Times at which the front face passes theta_ref (linear interpolation)."""
    k = np.floor((theta_rad - math.radians(theta_ref_deg)) / (2 * math.pi))
    idx = np.nonzero(np.diff(k) > 0)[0]
    out = []
    for i in idx:
        target = math.radians(theta_ref_deg) + 2 * math.pi * k[i + 1]
        span = theta_rad[i + 1] - theta_rad[i]
        out.append(t[i] + (t[i + 1] - t[i]) * ((target - theta_rad[i]) / span if span > 0 else 0))
    return np.array(out)


def fig11_local_forces(ctx, out_dir):
    name, t, theta, fn, fp = ctx.local_ff_forces()
    bounds = pulse_boundaries_s(t, theta, ctx.theta_ref_deg())
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, 3.6, 2, 1, sharex=True)
    try:
        w0, w1 = ctx.window()
    except rio.MissingInput:
        w0 = w1 = None
    for ax, f, label, letter in ((axes[0, 0], fn, "$F_{N,FF}$ (N)", "a"), (axes[1, 0], fp, "$F_{P,FF}$ (N)", "b")):
        ax.plot(t, f, color=st.SIGNAL_COLOUR, lw=0.5, label=f"sensor {name}, front face")
        for b in bounds:
            ax.axvline(b, color="k", ls=":", lw=0.6)
        if w0 is not None:
            ax.axvspan(w0, w1, color="0.92", zorder=0, lw=0, label="steady-state window")
        ax.set_ylabel(label)
        st.panel_label(ax, letter)
    axes[0, 0].plot([], [], "k:", lw=0.6, label=f"pulse boundaries ($\\theta_{{FF}}$ = {ctx.theta_ref_deg():g}°)")
    axes[0, 0].legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=3)
    axes[1, 0].set_xlabel("time $t$ (s)")
    axes[1, 0].set_xlim(t[0], t[-1])
    return st.save_figure(fig, out_dir, "fig11_local_forces")


def fig12_pulses(ctx, out_dir):
    pulses = rio.Table(ctx.path("analysis", "pulses_FF.csv"))
    avg = rio.Table(ctx.path("analysis", "average_forces.csv"), ["theta_deg", "FN_FF", "FP_FF"])
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, 2.6, 1, 2)
    for ax, comp, letter in ((axes[0, 0], "FN", "a"), (axes[0, 1], "FP", "b")):
        cols = pulses.columns_matching(comp + r"_.+")
        if not cols:
            raise rio.MissingInput(f"{pulses.path}: no {comp}_* pulse columns")
        # translucent, so that 60-90 pulses show their spread instead of merging into a blob over the average
        alpha = min(0.5, max(0.04, 6.0 / len(cols)))
        for k, c in enumerate(cols):
            ax.plot(pulses["theta_deg"], pulses[c], color="k", lw=0.4, alpha=alpha, zorder=1,
                    label=f"individual pulses ({len(cols)})" if k == 0 else None)
        ax.plot(avg["theta_deg"], avg[comp + "_FF"], color=st.AVERAGE_COLOUR, lw=1.3, zorder=3,
                label="average pulse")
        st.angle_axis(ax, "front-face position $\\theta_{FF}$ (deg)")
        ax.set_ylabel(f"$F_{{{comp[1]},FF}}$ (N)")
        st.panel_label(ax, letter)
        ax.legend(loc="upper center", bbox_to_anchor=(0.36, 1.0))  # over 60-190 deg, free of load
    return st.save_figure(fig, out_dir, "fig12_pulses")


def fig13_decomposition(ctx, out_dir):
    name, t, theta, fn, fp = ctx.local_ff_forces()
    avg = rio.Table(ctx.path("analysis", "average_forces.csv"), ["theta_deg", "FN_FF", "FP_FF"])
    w0, w1 = ctx.window()
    inside = (t >= w0) & (t <= w1)
    if not inside.any():
        raise rio.MissingInput("signals.csv: no sample inside the steady-state window")
    grid = avg["theta_deg"]
    pos_deg = np.mod(np.degrees(theta[inside]), 360.0)
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, 3.6, 2, 1, sharex=True)
    for ax, f, comp, letter in ((axes[0, 0], fn, "N", "a"), (axes[1, 0], fp, "P", "b")):
        mean = np.interp(pos_deg, grid, avg[f"F{comp}_FF"], period=360.0)
        ax.plot(t[inside], f[inside], color=st.SIGNAL_COLOUR, lw=0.6, label=f"force (sensor {name})")
        ax.plot(t[inside], f[inside] - mean, color=st.RANDOM_COLOUR, lw=0.5, label="random part")
        ax.plot(t[inside], mean, color=st.AVERAGE_COLOUR, lw=0.9, label="average part")
        ax.set_ylabel(f"$F_{{{comp},FF}}$ (N)")
        st.panel_label(ax, letter)
    axes[0, 0].legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=3)
    axes[1, 0].set_xlabel("time $t$ (s)")
    axes[1, 0].set_xlim(t[inside][0], t[inside][-1])
    return st.save_figure(fig, out_dir, "fig13_decomposition")


def fig15_torques(ctx, out_dir):
    """(a) the torque of each face of one instrumented lifter over two revolutions of the window: pulses
    as the lifter passes through the load (the sheet's exact torque of signals.csv, sign turned so that
    resisting is positive); (b) each face summed over all lifters with the time delay of eq. 24
    (analysis/torques.csv), nearly constant in steady state."""
    tq = rio.Table(ctx.path("analysis", "torques.csv"), ["t_s"] + [f"T_{f}" for f in st.FACES])
    name, _ = ctx.first_sensor()
    cols = {f: rschema.sheet_column(name, f, "tz_nm") for f in st.FACES}
    sig = rio.Table(ctx.path("signals.csv"), ["t_s", *cols.values()])
    t0, t1 = ctx.window()
    omega = rio.json_number(ctx.need_summary(), "omega_rad_s", "summary.json")
    w = (sig["t_s"] >= t0) & (sig["t_s"] <= min(t1, t0 + 2 * 2 * math.pi / abs(omega)))
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, 4.6, 2, 1)
    ax = axes[0, 0]
    for face in st.FACES:
        ax.plot(sig["t_s"][w], -sig[cols[face]][w], color=st.FACE_COLOURS[face], lw=0.6, label=f"$T_{{{face}}}$")
    ax.axhline(0, color="k", lw=0.4)
    ax.set_ylabel(f"torque per face, lifter {name} (N m)")
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5))
    st.panel_label(ax, "a")
    ax = axes[1, 0]
    for face in st.FACES:
        series = tq[f"T_{face}"]
        mean = (ctx.analysis or {}).get(f"t_{face.lower()}_nm")
        if not isinstance(mean, (int, float)):
            mean = float(np.mean(series))
        c = st.FACE_COLOURS[face]
        ax.plot(tq["t_s"], series, color=c, lw=0.7, label=f"$T_{{{face}}}$, mean {mean:.1f} N m")
        ax.axhline(mean, color=c, ls="--", lw=0.8)
    ax.axhline(0, color="k", lw=0.4)
    ax.set_xlabel("time $t$ (s)")
    ax.set_ylabel("torque per face, all lifters (N m)\npositive = resisting the rotation")
    ax.set_xlim(tq["t_s"][0], tq["t_s"][-1])
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5))
    st.panel_label(ax, "b")
    return st.save_figure(fig, out_dir, "fig15_torques")


def fig21_average_forces(ctx, out_dir):
    cols = ["theta_deg"] + [f"F{c}_{f}" for f in st.FACES for c in "NP"]
    avg = rio.Table(ctx.path("analysis", "average_forces.csv"), cols)
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, 4.4, 2, 2, sharex=True)
    for ax, face, letter in zip(axes.flat, st.FACES, "abcd"):
        c = st.FACE_COLOURS[face]
        ax.plot(avg["theta_deg"], avg[f"FN_{face}"], color=c, label=f"normal $F_{{N,{face}}}$")
        ax.plot(avg["theta_deg"], avg[f"FP_{face}"], color=c, ls="--", lw=0.8, label=f"parallel $F_{{P,{face}}}$")
        ax.axhline(0, color="k", lw=0.4)
        ax.set_title(st.FACE_NAMES[face])
        ax.set_ylabel("average force (N)")
        st.angle_axis(ax, "face position $\\theta$ (deg)")
        st.panel_label(ax, letter)
        ax.legend(loc="upper center", bbox_to_anchor=(0.36, 1.0))  # over 60-190 deg, free of load
    for ax in axes[0]:
        ax.set_xlabel("")
    return st.save_figure(fig, out_dir, "fig21_average_forces")


def fig24_front_view(ctx, out_dir):
    files, notes = fv.front_view_figure(ctx, out_dir)
    return files, notes


def power_table(ctx):
    """Rows (quantity, value, unit) for the index page; missing values are left out."""
    s, a = ctx.summary or {}, ctx.analysis or {}
    rows = []

    def add(label, obj, key, unit, scale=1.0, fmt="{:.4g}"):
        v = obj.get(key)
        if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v):
            rows.append((label, fmt.format(v * scale), unit))

    add("speed", s, "speed_frac", "% of critical", 100, "{:.1f}")
    add("drum speed ω", s, "omega_rad_s", "rad/s")
    add("fill level", s, "fill_frac", "%", 100, "{:.1f}")
    add("load mass", s, "load_mass_kg", "kg")
    add("balls", s, "ball_count", "", 1, "{:.0f}")
    charge = s.get("charge")
    if isinstance(charge, list) and len(charge) > 1:  # a polydisperse charge: its classes (docs/charge.md)
        for c in charge:
            numbers = isinstance(c, dict) and all(isinstance(c.get(k), (int, float))
                                                  for k in ("diameter_m", "count", "mass_kg"))
            if numbers:
                rows.append((f"class {c.get('material', '?')} {1e3 * c['diameter_m']:.1f} mm",
                             f"{c['count']:.0f} ({c['mass_kg']:.4g} kg)", "particles"))
    add("P_DEM,Ring (ring: shell + lifters)", s, "p_dem_ring_w", "W")
    add("P_DEM,Covers", s, "p_dem_covers_w", "W")
    add("P_DEM,Mill", s, "p_dem_mill_w", "W")
    if s:  # the window means' own noise, to read the differences below against (docs/compare.md)
        errs = run_errors(ctx)
        for label, k in (("Ring", "p_dem_ring_stderr_w"), ("Covers", "p_dem_covers_stderr_w"),
                         ("Mill", "p_dem_mill_stderr_w")):
            add(f"standard error of P_DEM,{label} (batch means of signals.csv)", errs, k, "W")
    add("P_Forces (eq. 32)", a, "p_forces_w", "W")
    add("standard error of P_Forces (pulse scatter)", a, "p_forces_stderr_w", "W")
    if s:
        add("standard error of P_Forces (batch means of the direct torques)", run_errors(ctx),
            "p_forces_batch_stderr_w", "W")
    add("diff_Forces,DEM (eq. 33)", a, "diff_forces_dem_pct", "%", 1, "{:.2f}")
    add("P_Forces from exact sheet torques", a, "p_forces_exact_w", "W")
    for face in st.FACES:
        add(f"mean torque T_{face}", a, f"t_{face.lower()}_nm", "N m")
    add("drive power (window)", s, "drive_power_w", "W")
    add("dissipation (window)", s, "dissipation_w", "W")
    add("rate of change of stored energy", s, "energy_change_w", "W")
    add("energy balance relative error", s, "energy_balance_rel_err", "%", 100, "{:.2f}")
    add("toe θ_T", a, "toe_deg", "deg", 1, "{:.1f}")
    add("shoulder θ_S", a, "shoulder_deg", "deg", 1, "{:.1f}")
    add("impact φ_E", a, "impact_deg", "deg", 1, "{:.1f}")
    add("pulses averaged", a, "n_pulses", "", 1, "{:.0f}")
    add("steady-state window start", s, "window_start_s", "s")
    add("steady-state window end", s, "window_end_s", "s")
    add("time step", s, "dt_s", "s")
    add("wall-clock time", s, "wall_s", "s", 1, "{:.1f}")
    return rows


RUN_FIGURES = [
    ("fig11_local_forces", "Fig. 11: local forces on the front face vs time",
     "Normal and parallel force on the front face of the first virtual sensor (eqs. 16-17, "
     "compressive normal positive); dotted lines: pulse boundaries where the face passes θ_ref; "
     "grey: steady-state window used for averaging.", fig11_local_forces),
    ("fig12_pulses", "Fig. 12: individual pulses and their average",
     "Every accepted pulse of every sensor (translucent black: where many overlap the band is dark) "
     "against the front-face angle, and the average pulse (red) on top.",
     fig12_pulses),
    ("fig13_decomposition", "Fig. 13: average/random decomposition",
     "Front-face forces of the first sensor in the steady-state window (blue), the average pulse at the "
     "face's angle (red) and the random part, their difference (yellow).", fig13_decomposition),
    ("fig15_torques", "Fig. 15: torque per face vs time",
     "(a) Torque of each face of the first instrumented lifter over two revolutions of the window (the "
     "sheets' torques of signals.csv): a pulse each time the lifter passes through the load. (b) Each face "
     "summed over all lifters with the time delay of eq. 24 (eqs. 27-31); dashed: time means. Positive "
     "torques resist the rotation.", fig15_torques),
    ("fig21_average_forces", "Fig. 21: average forces on the four faces vs angle",
     "Normal (solid) and parallel (dashed) average forces on the front face, adjacent liner, back face and "
     "top face against the centre angle of that face (angles from +x, counter-clockwise, the direction "
     "of rotation).", fig21_average_forces),
    ("fig24_front_view", "Fig. 24: front view of the load",
     "(a) Particles at the end of the run seen along the drum axis, coloured by speed, with the ring "
     "cross-section. (b) Time-averaged speed of the cells of front_view.csv holding load, white contour "
     "at half the dense solid fraction, toe/shoulder/impact angles from the analysis.", fig24_front_view),
]


def errors_row(ctx):
    """The run's row of summary_errors.csv (the columns of a sweep's, report_sweep.ERROR_COLUMNS): each
    power and face torque beside its batch-means standard error; None without summary.json."""
    import report_sweep as rs

    if not ctx.summary:
        return None
    return rs.errors_row(dict(ctx.summary) | dict(ctx.analysis or {}) | run_errors(ctx))


def run_errors(ctx):
    """The run's batch-means standard errors (report_stats.power_stderrs | torque_stderrs), computed once
    per report (they read signals.csv and analysis/torques.csv)."""
    if getattr(ctx, "_errors", None) is None:
        ctx._errors = rstats.power_stderrs(ctx.run_dir, ctx.summary) | rstats.torque_stderrs(ctx.run_dir,
                                                                                              ctx.summary)
    return ctx._errors
