"""Numbers behind the paper's §6 claims, from a sweep's summary.csv and case
analyses, so a study reports them instead of leaving them to the eye:

* power rises with speed to a peak (about 80 % of critical in the paper) and
  then falls, more steeply at higher fills;
* the torque peaks at a lower speed (about 70 %);
* between 55 and 70 % the magnitude of T_FF grows slightly faster than that of
  T_BF; above 70 % the magnitude of T_BF grows faster (T_BF acts in the sense
  of rotation, so the ring torque falls);
* F_N,FF and the angular interval where it is non-zero grow slightly with speed;
* at high speed F_N,BF grows between 135 and 250 deg (balls landing above the toe).

A peak is located by the parabola through the largest sample and its two
neighbours; a largest sample at either end of the speed range is reported as
an edge (the curve has no interior maximum in the range).
"""

import math
import os

import numpy as np

import report_io as rio
import report_stats as rstats
import report_sweep as rs

BF_ARC_DEG = (135.0, 250.0)
# A face is "loaded" where its average normal force exceeds this fraction of
# the curve's peak: 5 % leaves out the tail of single stray impacts.
LOADED_FRACTION = 0.05
ABOVE_SPEED_PCT = 70.0


def slope_with_error(x, y, se, x_min, x_max=math.inf):
    """(slope, its standard error) of the least-squares line through the samples with x_min <= x <= x_max.
    The error propagates the samples' own standard errors se (independent runs) through the slope,
    b = sum (x_i - mean x) y_i / sum (x_i - mean x)^2; NaN without se or with fewer than 2 samples."""
    m = (x >= x_min - 1e-9) & (x <= x_max + 1e-9)
    if m.sum() < 2:
        return float("nan"), float("nan")
    dx = x[m] - x[m].mean()
    b = float(np.polyfit(x[m], y[m], 1)[0])
    if se is None or not np.isfinite(se[m]).all():
        return b, float("nan")
    return b, float(math.sqrt(np.sum(dx ** 2 * se[m] ** 2)) / np.sum(dx ** 2))


def above_neighbours(y, se):
    """How far the largest sample stands above its neighbours, in standard errors of the difference
    (the smaller of the two sides; NaN at an edge or without errors). Below 2 the samples do not place
    the peak between those neighbours."""
    if y.size < 3:
        return float("nan")
    i = int(np.argmax(y))
    if i == 0 or i == y.size - 1:
        return float("nan")
    sides = [(y[i] - y[j]) / math.hypot(se[i], se[j]) for j in (i - 1, i + 1)]
    return float(min(sides)) if all(math.isfinite(v) for v in sides) else float("nan")


def per_fill(sw):
    out = []
    for fill in sw.fills():
        x, p, se = sw.curve_with_errors(fill, "p_dem_ring_w", error=rs.ring_power_se)
        xt, t, tse = sw.curve_with_errors(fill, None, rs.ring_torque, rs.ring_torque_se)
        empty = (np.array([]),) * 3
        xf, tff, ffse = sw.curve_with_errors(fill, "t_ff_nm", error=lambda r: r.get("t_ff_stderr_nm", math.nan)) \
            if "t_ff_nm" in sw.columns else empty
        xb, tbf, bfse = sw.curve_with_errors(fill, "t_bf_nm", error=lambda r: r.get("t_bf_stderr_nm", math.nan)) \
            if "t_bf_nm" in sw.columns else empty
        slopes = {}
        for name, xs, ys, es in (("ff", xf, tff, ffse), ("bf", xb, tbf, bfse)):
            for rng, lo, hi in (("55_70", 55.0, ABOVE_SPEED_PCT), (f"above_{ABOVE_SPEED_PCT:.0f}", ABOVE_SPEED_PCT,
                                                                    math.inf)):
                b, e = slope_with_error(xs, np.abs(ys), es, lo, hi)
                slopes[f"abs_t_{name}_slope_{rng}_nm_per_pct"] = b
                slopes[f"abs_t_{name}_slope_{rng}_stderr_nm_per_pct"] = e
        sp, pv, interior = rstats.peak(x, p)
        # the drive's power, ring + covers: what the motor delivers, and per kilogram of load
        xm, pm = sw.curve(fill, "p_dem_mill_w") if "p_dem_mill_w" in sw.columns else empty[:2]
        msp, mpv, m_interior = rstats.peak(xm, pm)
        _, mass = sw.curve(fill, "load_mass_kg") if "load_mass_kg" in sw.columns else empty[:2]
        st_, tv, t_interior = rstats.peak(xt, t)
        fall = 100 * (pv - p[-1]) / pv if p.size and interior and pv > 0 else float("nan")
        # Is the fall resolved? The largest sample against the top-speed sample, in standard errors of
        # their difference (the parabola's peak has no error of its own here; its sample's is used).
        i_max = int(np.argmax(p)) if p.size else -1
        fall_se = math.hypot(se[i_max], se[-1]) if p.size and i_max != p.size - 1 else float("nan")
        fall_w = float(p[i_max] - p[-1]) if p.size and i_max != p.size - 1 else float("nan")
        out.append({
            "fill_pct": round(100 * fill, 3),
            "speeds_pct": [round(v, 3) for v in x.tolist()],
            "power_peak_speed_pct": sp, "power_peak_w": pv, "power_peak_interior": interior,
            "power_fall_peak_to_top_speed_pct": fall,
            "power_stderr_w": [float(v) for v in se.tolist()],
            "power_fall_largest_to_top_speed_w": fall_w, "power_fall_stderr_w": fall_se,
            "power_fall_in_stderrs": fall_w / fall_se if math.isfinite(fall_se) and fall_se > 0 else float("nan"),
            "mill_power_peak_speed_pct": msp, "mill_power_peak_w": mpv, "mill_power_peak_interior": m_interior,
            "mill_specific_power_peak_w_per_kg": mpv / float(np.mean(mass)) if mass.size else float("nan"),
            "torque_peak_speed_pct": st_, "torque_peak_nm": tv, "torque_peak_interior": t_interior,
            "torque_stderr_nm": [float(v) for v in tse.tolist()],
            "torque_peak_above_neighbours_in_stderrs": above_neighbours(t, tse),
            # magnitudes, as the paper compares them (T_BF is negative: it drives the mill)
            **slopes,
        })
    return out


def face_curves(sw, column):
    """(fill, [(case, theta_deg, force)]) of one average-force column at the fill nearest 35 %;
    None without such a fill. Cases without analysis/average_forces.csv are left out; a collected condition
    gives its kept curve (report_sweep.CollectedCondition)."""
    try:
        fill, cases = sw.nearest_fill_cases()
    except rio.MissingInput:
        return None
    curves = []
    for c in cases:
        try:
            t = c.average_forces(["theta_deg", column])
        except rio.MissingInput:
            continue
        curves.append((c, np.asarray(t["theta_deg"]), np.asarray(t[column])))
    return fill, curves


def back_face_arc(sw):
    """Mean and peak F_N,BF over 135-250 deg at the fill nearest 35 %, per speed."""
    found = face_curves(sw, "FN_BF")
    if found is None:
        return None
    fill, curves = found
    rows = []
    for c, th, fn in curves:
        m = (th >= BF_ARC_DEG[0]) & (th <= BF_ARC_DEG[1]) & np.isfinite(fn)
        if not m.any():
            continue
        rows.append({"speed_pct": round(100 * c.speed, 3), "mean_fn_bf_n": float(fn[m].mean()),
                     "mean_fn_bf_stderr_n": arc_mean_stderr(c),
                     "max_fn_bf_n": float(fn[m].max()), "mean_fn_bf_elsewhere_n": float(fn[~m & np.isfinite(fn)].mean())
                     if (~m & np.isfinite(fn)).any() else float("nan")})
    return {"fill_pct": round(100 * fill, 3), "arc_deg": list(BF_ARC_DEG), "by_speed": rows} if rows else None


def arc_mean_stderr(case):
    """Standard error of the arc mean of F_N,BF from the scatter of the pooled pulses' own arc means
    (analysis/pulses_BF.csv; each pulse is one lifter's passage, at its own time); NaN without them (a
    collected condition keeps no pulses)."""
    if case.path is None:
        return float("nan")
    try:
        t = rio.Table(os.path.join(case.path, "analysis", "pulses_BF.csv"))
    except rio.MissingInput:
        return float("nan")
    th = np.asarray(t["theta_deg"])
    m = (th >= BF_ARC_DEG[0]) & (th <= BF_ARC_DEG[1])
    means = [np.nanmean(np.asarray(t[c])[m]) for c in t.columns_matching(r"FN_.*") if np.isfinite(t[c][m]).any()]
    if len(means) < 2:
        return float("nan")
    return float(np.std(means, ddof=1) / math.sqrt(len(means)))


def front_face_interval(sw):
    """Where F_N,FF is loaded (above LOADED_FRACTION of its peak), at the fill nearest 35 %, per speed:
    the contiguous loaded interval around the peak (width, first and last angle; it may wrap through
    0 deg), the mean force over it, the peak and the integral over the turn."""
    found = face_curves(sw, "FN_FF")
    if found is None:
        return None
    fill, curves = found
    rows = []
    for c, th, fn in curves:
        ok = np.isfinite(fn)
        if not ok.any() or th.size < 2:
            continue
        top = float(fn[ok].max())
        loaded = ok & (fn > LOADED_FRACTION * top)
        if not loaded.any():
            continue
        step = float(np.median(np.diff(th)))
        # the loaded run around the peak (wrapping through 0 deg); a stray
        # island of single impacts elsewhere on the turn is not part of it
        n = th.size
        i_top = int(np.nanargmax(np.where(ok, fn, -np.inf)))
        hi = lo = i_top
        length = 1
        while length < n and loaded[(hi + 1) % n]:
            hi, length = (hi + 1) % n, length + 1
        while length < n and loaded[(lo - 1) % n]:
            lo, length = (lo - 1) % n, length + 1
        run = np.array([(lo + k) % n for k in range(length)])
        rows.append({"speed_pct": round(100 * c.speed, 3), "loaded_width_deg": round(length * step, 6),
                     "start_deg": round(float(th[lo]), 6), "end_deg": round(float(th[hi]), 6),
                     "mean_fn_ff_loaded_n": float(fn[run].mean()), "max_fn_ff_n": top,
                     # the force summed over the turn, what T_FF follows
                     "integral_fn_ff_n_deg": float(fn[ok].sum() * step)})
    return {"fill_pct": round(100 * fill, 3), "loaded_fraction": LOADED_FRACTION, "by_speed": rows} if rows else None


def load_shape(sw):
    """Toe, shoulder and impact point per speed at the fill nearest 35 % (summary rows), and how far the
    impact lies above the toe (against the rotation: the falling balls land on the free shell before the
    toe, where the back faces of the rising lifters meet them). Angles counter-clockwise, the rotation of
    the paper's mill; 0 where analyze found no flux into the free shell and set the impact at the toe."""
    fills = sw.fills()
    if not fills or "toe_deg" not in sw.columns:
        return None
    fill = min(fills, key=lambda f: abs(f - rs.TARGET_FILL))
    rows = []
    for r in sorted((r for r in sw.rows if rs.key(r["fill_frac"]) == fill), key=lambda r: r["speed_frac"]):
        toe, sh, imp = (r.get(k, math.nan) for k in ("toe_deg", "shoulder_deg", "impact_deg"))
        if not math.isfinite(r["speed_frac"]) or not math.isfinite(toe):
            continue
        rows.append({"speed_pct": round(100 * r["speed_frac"], 3), "toe_deg": toe, "shoulder_deg": sh,
                     "impact_deg": imp,
                     "impact_above_toe_deg": (toe - imp) % 360 if math.isfinite(imp) else math.nan})
    return {"fill_pct": round(100 * fill, 3), "by_speed": rows} if rows else None


# Are the standard errors honest? Each condition is its own simulation, so
# the scatter of a fill's values about a smooth curve in speed should match
# their batch-means errors: chi^2 / dof near 1. A quartic follows the power's
# rise, peak and fall without following the noise (7 or more speeds: 2 or
# more degrees of freedom).
ERROR_CHECK_DEGREE = 4
ERROR_CHECK_MIN_SPEEDS = 7


def chi2_range(dof, z=1.959964):
    """The central 95 % range of chi^2 / dof for dof degrees of freedom (Wilson-Hilferty: within 0.01 of
    the exact quantiles from 4 degrees of freedom, 0.03 at 2)."""
    h = 2.0 / (9.0 * dof)
    return tuple(max(0.0, 1.0 - h + s * z * math.sqrt(h)) ** 3 for s in (-1.0, 1.0))


def smooth_fit_chi2(x, y, se, degree=ERROR_CHECK_DEGREE):
    """(chi^2, dof) of the weighted least-squares polynomial of the given degree through (x, y) with
    standard errors se; (nan, dof) when an error is unknown or not positive, or dof < 1."""
    dof = int(x.size) - degree - 1
    if dof < 1 or not (np.isfinite(se).all() and (se > 0).all()):
        return float("nan"), dof
    u = (x - x.mean()) / (np.ptp(x) or 1.0)  # centred, scaled: a well-conditioned fit
    c = np.polyfit(u, y, degree, w=1.0 / se)
    return float(np.sum(((y - np.polyval(c, u)) / se) ** 2)), dof


def error_check(sw):
    """Per fill with ERROR_CHECK_MIN_SPEEDS or more speeds and per quantity of summary_errors.csv: chi^2
    / dof of a quartic in speed against the batch-means standard errors, with its central 95 % range.
    Well above the range: the errors are too small (correlations longer than the blocks); well below: too
    large. None without such a fill."""
    rows = []
    for fill in sw.fills():
        for value, err in rs.ERROR_COLUMNS:
            if value not in sw.columns:
                continue
            x, y, se = sw.curve_with_errors(fill, value, error=lambda r, err=err: r.get(err, math.nan))
            if x.size < ERROR_CHECK_MIN_SPEEDS:
                continue
            chi2, dof = smooth_fit_chi2(x, y, se)
            if not math.isfinite(chi2):
                continue
            lo, hi = chi2_range(dof)
            rows.append({"fill_pct": round(100 * fill, 3), "quantity": value, "speeds": int(x.size),
                         "chi2_per_dof": chi2 / dof, "dof": dof, "range95_lo": lo, "range95_hi": hi,
                         "median_rel_stderr": float(np.median(se / np.abs(y)))})
    return {"degree": ERROR_CHECK_DEGREE, "by_fill": rows} if rows else None


# Parts computed from the average-force curves of the fill nearest 35 % at the runs' full resolution (and
# their single pulses): a collected study without those runs keeps them from its earlier findings.json.
FACE_CURVE_PARTS = {"back_face_arc": back_face_arc, "front_face_interval": front_face_interval}


def findings(sw, earlier=None):
    """The findings of the sweep; earlier: a findings.json whose face-curve parts stay when the runs at the
    fill nearest 35 % are not in the folder (marked kept_from_earlier_report)."""
    old = {}
    if earlier and not sw.runs_at_target_fill():
        try:
            old = rio.read_json(earlier)
        except rio.MissingInput:
            old = {}
    try:
        fill_pct = round(100 * sw.nearest_fill_cases()[0], 3)
    except rio.MissingInput:
        fill_pct = None
    parts = {}
    for name, fn in FACE_CURVE_PARTS.items():
        kept = old.get(name) if isinstance(old, dict) else None
        same_fill = isinstance(kept, dict) and fill_pct is not None and kept.get("fill_pct") == fill_pct
        parts[name] = dict(kept, kept_from_earlier_report=True) if same_fill else fn(sw)
    return rio.json_ready({"per_fill": per_fill(sw), **parts, "load_shape": load_shape(sw),
                           "error_check": error_check(sw), "conditions": len(sw.rows)})


def table(f):
    """Header and rows of the findings table of the index page."""
    key_ff = f"abs_t_ff_slope_above_{ABOVE_SPEED_PCT:.0f}_nm_per_pct"
    key_bf = f"abs_t_bf_slope_above_{ABOVE_SPEED_PCT:.0f}_nm_per_pct"

    def n(v, fmt="{:.1f}"):
        return "–" if v is None else fmt.format(v)

    def pm(r, stem):
        """A slope with its standard error when it has one."""
        v, e = r.get(f"{stem}_nm_per_pct"), r.get(f"{stem}_stderr_nm_per_pct")
        return n(v, "{:.3f}") + ("" if e is None else f" ± {e:.3f}")

    def where(speed, interior):
        return "–" if speed is None else (f"{speed:.1f}" if interior else f"{speed:.0f} (edge)")

    header = ["fill (%)", "power peak at (% crit.)", "peak power (W)", "fall peak→top speed (%)",
              "fall largest→top sample (W, ± standard error)",
              "torque peak at (% crit.)", "d|T_FF|/dspeed 55-70 %", "d|T_BF|/dspeed 55-70 %",
              "d|T_FF|/dspeed ≥ 70 %", "d|T_BF|/dspeed ≥ 70 % (N m per %)"]
    rows = [[n(r["fill_pct"], "{:g}"), where(r["power_peak_speed_pct"], r["power_peak_interior"]),
             n(r["power_peak_w"]), n(r["power_fall_peak_to_top_speed_pct"]),
             "–" if r["power_fall_largest_to_top_speed_w"] is None else
             f"{r['power_fall_largest_to_top_speed_w']:.1f} ± {n(r['power_fall_stderr_w'])}",
             where(r["torque_peak_speed_pct"], r["torque_peak_interior"]),
             pm(r, "abs_t_ff_slope_55_70"), pm(r, "abs_t_bf_slope_55_70"),
             pm(r, key_ff[:-len("_nm_per_pct")]), pm(r, key_bf[:-len("_nm_per_pct")])] for r in f["per_fill"]]
    return header, rows
