"""Statistical errors of time means of a run's signals, shared by the run
comparison (report_compare.py) and the sweep figures and findings
(report_sweep.py, report_findings.py). Method and tests: docs/compare.md,
"Changes and their uncertainty"."""

import math
import os

import numpy as np

import report_io as rio
import report_style as st


def finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def peak(x, y):
    """(x of the maximum, its value, interior?) of samples y(x), x increasing."""
    if x.size == 0:
        return float("nan"), float("nan"), False
    i = int(np.argmax(y))
    if i == 0 or i == x.size - 1 or x.size < 3:
        return round(float(x[i]), 6), float(y[i]), False
    a, b, c = np.polyfit(x[i - 1:i + 2], y[i - 1:i + 2], 2)
    if a >= 0:  # flat or convex triple: keep the sample
        return round(float(x[i]), 6), float(y[i]), True
    xv = -b / (2 * a)
    return round(float(xv), 6), float(c - b * b / (4 * a)), True


BLOCK_REVOLUTIONS = (1 / 16, 1 / 8, 1 / 4, 1 / 2)  # block lengths of the batch-means error
MIN_BLOCKS = 5


def block_length_s(frac, revolution_s, n_lifters=None):
    """About frac of a revolution, a whole number of lifter periods when n_lifters is given (so a
    lifter's periodic passage averages out inside every block)."""
    if not n_lifters:
        return frac * revolution_s
    period = revolution_s / int(n_lifters)
    return max(1, round(frac * revolution_s / period)) * period


def block_means(x, dt, block_s):
    """Means of consecutive blocks of block_s (samples dt apart), None when fewer than MIN_BLOCKS fit. A
    window that is a whole number of blocks but for rounding (5441 samples for 6 blocks of 907.3) is cut
    into that many blocks, one sample shorter each, rather than losing a block."""
    nb = int(round(x.size * dt / block_s))
    if nb < MIN_BLOCKS:
        return None
    length = min(max(1, int(round(block_s / dt))), x.size // nb)
    return x[:nb * length].reshape(nb, length).mean(axis=1)


def finite_samples(t, revolution_s, *series):
    """(sample spacing, series...) over the instants where t and every series are finite; None with
    fewer than 2 such samples or without a positive revolution time."""
    t = np.asarray(t, dtype=float)
    series = [np.asarray(v, dtype=float) for v in series]
    ok = np.isfinite(t)
    for v in series:
        ok &= np.isfinite(v)
    if ok.sum() < 2 or not finite(revolution_s) or revolution_s <= 0:
        return None
    return (float(np.median(np.diff(t[ok]))), *(v[ok] for v in series))


def mean_stderr(t, x, revolution_s, n_lifters=None):
    """Standard error of the time mean of x (samples at times t) by batch means: the largest estimate
    over blocks of about 1/16, 1/8, 1/4 and 1/2 revolution (block_length_s) that leave at least
    MIN_BLOCKS blocks.

    The samples are correlated (the load's slow surges): the estimate grows with the block length until
    blocks are longer than the correlation; on the SetupD100 runs it still grows up to half a revolution
    (c75-j35, ring power: 0.85 W with blocks of 1/30 revolution, 1.9 W with 1/4, 2.1 W with 1/2), so the
    largest estimate is taken. NaN when even the shortest block leaves fewer than MIN_BLOCKS blocks."""
    clean = finite_samples(t, revolution_s, x)
    if clean is None:
        return float("nan")
    dt, x = clean
    best = float("nan")
    for frac in BLOCK_REVOLUTIONS:
        means = block_means(x, dt, block_length_s(frac, revolution_s, n_lifters))
        if means is None:
            continue
        se = float(means.std(ddof=1) / math.sqrt(means.size))
        best = se if not finite(best) else max(best, se)
    return best


def block_correlation(t, x, y, revolution_s, n_lifters=None, frac=1 / 8):
    """Correlation of the block means of x and y (blocks of about frac of a revolution, whole lifter
    periods): near -1 when x and y trade a common total on that time scale, as the ring and the covers
    do (their sum, the mill's power, is then far more precise than either). NaN with fewer than
    MIN_BLOCKS blocks or a constant signal."""
    clean = finite_samples(t, revolution_s, x, y)
    if clean is None:
        return float("nan")
    dt, x, y = clean
    block_s = block_length_s(frac, revolution_s, n_lifters)
    mx, my = block_means(x, dt, block_s), block_means(y, dt, block_s)
    if mx is None or mx.std() == 0 or my.std() == 0:
        return float("nan")
    return float(np.corrcoef(mx, my)[0, 1])


def block_lag1_autocorrelation(t, x, revolution_s, n_lifters=None, frac=1 / 8):
    """Lag-1 autocorrelation of the block means of x (blocks as in block_correlation). Batch means
    takes block means as independent: a negative value says neighbouring blocks give back what the one
    before took (the mill's power is the load's dissipation plus the rate of change of its mechanical
    energy), so the batch-means error is too large; a positive one, that longer blocks are needed. NaN
    with fewer than MIN_BLOCKS blocks or a constant signal. Biased by about -1 / (number of blocks)."""
    clean = finite_samples(t, revolution_s, x)
    if clean is None:
        return float("nan")
    dt, x = clean
    m = block_means(x, dt, block_length_s(frac, revolution_s, n_lifters))
    if m is None or m.std() == 0:
        return float("nan")
    m = m - m.mean()
    return float(np.sum(m[:-1] * m[1:]) / np.sum(m * m))


def n_lifters(summary):
    """The run's lifter count (summary.json geometry), None when it does not say."""
    g = summary.get("geometry", {})
    return int(g["n_lifters"]) if isinstance(g, dict) and finite(g.get("n_lifters")) and g["n_lifters"] >= 1 \
        else None


def power_stderrs(run_dir, summary):
    """Standard errors of P_DEM,Ring, P_DEM,Covers and P_DEM,Mill over the summary's window, from the
    wall torques of signals.csv (P = -T_z omega per sample); NaN where the file or a column is absent."""
    nan = {"p_dem_ring_stderr_w": float("nan"), "p_dem_covers_stderr_w": float("nan"),
           "p_dem_mill_stderr_w": float("nan"), "ring_covers_block_corr": float("nan"),
           "p_dem_ring_block_lag1_corr": float("nan"), "p_dem_mill_block_lag1_corr": float("nan")}
    omega, t0, t1 = (summary.get(k) for k in ("omega_rad_s", "window_start_s", "window_end_s"))
    if not (finite(omega) and finite(t0) and finite(t1)) or omega == 0:
        return nan
    try:
        sig = rio.Table(os.path.join(run_dir, "signals.csv"),
                        ["t_s", "omega_rad_s", "ring_tz_nm", "cover1_tz_nm", "cover2_tz_nm"])
    except rio.MissingInput:
        return nan
    t = sig["t_s"]
    w = (t >= t0) & (t <= t1)
    om, ring, covers = sig["omega_rad_s"][w], sig["ring_tz_nm"][w], sig["cover1_tz_nm"][w] + sig["cover2_tz_nm"][w]
    rev, nl = 2 * math.pi / abs(omega), n_lifters(summary)
    return {"p_dem_ring_stderr_w": mean_stderr(t[w], -ring * om, rev, nl),
            "p_dem_covers_stderr_w": mean_stderr(t[w], -covers * om, rev, nl),
            "p_dem_mill_stderr_w": mean_stderr(t[w], -(ring + covers) * om, rev, nl),
            "ring_covers_block_corr": block_correlation(t[w], -ring * om, -covers * om, rev, nl),
            "p_dem_ring_block_lag1_corr": block_lag1_autocorrelation(t[w], -ring * om, rev, nl),
            "p_dem_mill_block_lag1_corr": block_lag1_autocorrelation(t[w], -(ring + covers) * om, rev, nl)}


def torque_stderrs(run_dir, summary):
    """Standard errors from the direct torques of analysis/torques.csv (every lifter's own recorded face
    forces, present when all lifters were recorded): of each face's mean torque, and of P_Forces as
    omega times that of the four faces' sum (`p_forces_batch_stderr_w`).

    The time-delay torques t_<face>_nm and P_Forces are built from the one average pulse and carry no
    time scatter of their own; their means and the direct torques' estimate the same quantities (within
    a few %, docs/compare.md). The pulse scatter (`p_forces_stderr_w` of analyze) counts the fixed
    differences between lifters as noise, although with every lifter recorded they average out over
    the turn: 3-8 times this error on the liner example."""
    out = {f"t_{f.lower()}_stderr_nm": float("nan") for f in st.FACES}
    out["p_forces_batch_stderr_w"] = float("nan")
    omega = summary.get("omega_rad_s")
    if not finite(omega) or omega == 0:
        return out
    path = os.path.join(run_dir, "analysis", "torques.csv")
    try:
        tq = rio.Table(path, ["t_s"] + [f"T_{f}_direct" for f in st.FACES])
    except rio.MissingInput:
        return out
    rev, nl = 2 * math.pi / abs(omega), n_lifters(summary)
    for f in st.FACES:
        out[f"t_{f.lower()}_stderr_nm"] = mean_stderr(tq["t_s"], tq[f"T_{f}_direct"], rev, nl)
    total = sum(tq[f"T_{f}_direct"] for f in st.FACES)
    out["p_forces_batch_stderr_w"] = abs(omega) * mean_stderr(tq["t_s"], total, rev, nl)
    return out
