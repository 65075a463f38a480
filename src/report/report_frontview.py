"""Front view of the load (paper Figs. 24 and 26): particles at the end of the
run coloured by speed, and the time-averaged speed map of front_view.csv."""

import gzip
import math
import os

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.patches import Circle

import report_io as rio
import report_style as st


def final_mill_angle_rad(run_dir, summary):
    """Drum angle when particles_final.vtp was written (end of the run).

    The last signals.csv row is the middle of the last sample interval, so
    the angle is advanced by omega over the remaining half interval."""
    t_end = rio.json_number(summary, "steps", "summary.json") * rio.json_number(summary, "dt_s", "summary.json")
    omega = rio.json_number(summary, "omega_rad_s", "summary.json")
    path = os.path.join(run_dir, "signals.csv")
    try:
        with open(path, "rb") as f:
            f.seek(max(0, os.path.getsize(path) - 65536))
            last = f.read().decode("utf-8", "replace").strip().splitlines()[-1].split(",")
        return float(last[1]) + omega * (t_end - float(last[0]))
    except (OSError, ValueError, IndexError) as e:
        # no guess (a constant speed from t = 0 would ignore the ramp and
        # draw the lifters at a wrong angle): the caller says so on the figure
        raise rio.MissingInput(f"{path}: no drum angle for the last frame ({e.__class__.__name__}: {e})")


def ring_section(run_dir, angle_rad):
    """Cross-section of the ring (shell and lifters) turned to angle_rad, or None."""
    try:
        seg = rio.section_segments(rio.read_stl_triangles(os.path.join(run_dir, "geometry", "ring.stl")))
    except rio.MissingInput:
        return None
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    x, y = seg[..., 0], seg[..., 1]
    return np.stack([c * x - s * y, s * x + c * y], axis=-1)


def draw_mill(ax, radius_m, section):
    if section is not None and len(section):
        ax.add_collection(LineCollection(section, colors="0.2", linewidths=0.5))
    else:
        ax.add_patch(Circle((0, 0), radius_m, fill=False, lw=0.6, color="0.2"))
    lim = 1.04 * radius_m
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.grid(False)
    ax.set_xlabel("$x$ (m)")
    ax.set_ylabel("$y$ (m)")


def draw_load_angles(ax, radius_m, analysis):
    """Toe, shoulder and impact rays from analysis.json (angles from +x, CCW)."""
    if not analysis:
        return
    for key, label, style in (("toe_deg", "toe", "--"), ("shoulder_deg", "shoulder", ":"),
                              ("impact_deg", "impact", "-.")):
        v = analysis.get(key)
        if isinstance(v, (int, float)) and math.isfinite(v):
            a = math.radians(v)
            ax.plot([0, radius_m * math.cos(a)], [0, radius_m * math.sin(a)], style, color="k", lw=0.7,
                    label=f"{label} {v:.0f}°")


# the run's last particle snapshot (a collected condition keeps the lean copy below instead)
PARTICLES_FILE = os.path.join("vtk", "particles_final.vtp")
# What a collected condition keeps of it instead (scripts/collect-cases.py writes them for the conditions
# Fig. 26 shows; restore-cases.py puts them back into the case folder): the particles' positions, radii and
# speeds, gzipped (about 90 KB for SetupD100's 10,000 balls against the snapshot's 1.3 MB), and the ring's
# section turned to the drum angle of the snapshot, so that a study assembled over several machines still
# draws its front views. Both are CSV that any reader opens (pandas, millsense.read_csv).
LEAN_PARTICLES_FILE = "front_particles.csv.gz"
LEAN_SECTION_FILE = "front_ring_section.csv"
LEAN_PARTICLE_COLUMNS = ("x_m", "y_m", "z_m", "radius_m", "speed_m_s")
LEAN_SECTION_COLUMNS = ("x0_m", "y0_m", "x1_m", "y1_m")


def has_final_particles(run_dir):
    """True when the run's last particle snapshot, or a collected condition's lean copy, is there."""
    return any(os.path.isfile(os.path.join(run_dir, f)) for f in (PARTICLES_FILE, LEAN_PARTICLES_FILE))


def final_snapshot(run_dir, summary):
    """The last particle snapshot as (xyz (n, 3), radius (n,), speed (n,), section, why): from
    vtk/particles_final.vtp and the ring's mesh when the run folder has them, else from the lean copy.
    section is the ring's cross-section at the snapshot's drum angle ((m, 2, 2) segments), or None with
    why saying what is missing."""
    vtp = os.path.join(run_dir, PARTICLES_FILE)
    if os.path.isfile(vtp) or not os.path.isfile(os.path.join(run_dir, LEAN_PARTICLES_FILE)):
        parts = rio.read_vtp(vtp)
        if "velocity" not in parts:
            raise rio.MissingInput(f"{PARTICLES_FILE}: no velocity array")
        xyz = parts["points"]
        radius = parts.get("radius", np.full(len(xyz), 0.01))
        speed = np.linalg.norm(parts["velocity"], axis=1)
        try:
            section, why = ring_section(run_dir, final_mill_angle_rad(run_dir, summary)), ""
            if section is None:
                why = "geometry/ring.stl: no such file"
        except rio.MissingInput as e:
            section, why = None, str(e)
        return xyz, radius, speed, section, why
    t = rio.Table(os.path.join(run_dir, LEAN_PARTICLES_FILE), LEAN_PARTICLE_COLUMNS)
    xyz = np.stack([t["x_m"], t["y_m"], t["z_m"]], axis=1)
    path = os.path.join(run_dir, LEAN_SECTION_FILE)
    if not os.path.isfile(path):
        return xyz, t["radius_m"], t["speed_m_s"], None, f"{LEAN_SECTION_FILE}: no such file"
    sec = rio.Table(path, LEAN_SECTION_COLUMNS)
    section = np.stack([np.stack([sec["x0_m"], sec["y0_m"]], axis=1), np.stack([sec["x1_m"], sec["y1_m"]], axis=1)],
                       axis=1)
    return xyz, t["radius_m"], t["speed_m_s"], section, ""


def write_lean_snapshot(run_dir, summary, out_dir):
    """A run's last snapshot as the lean pair (LEAN_PARTICLES_FILE and, when the ring's section is known,
    LEAN_SECTION_FILE) in out_dir; returns the names written. Positions to 0.1 mm, radii to 1 um and
    speeds to 1 mm/s: finer than a figure's marker."""
    xyz, radius, speed, section, _ = final_snapshot(run_dir, summary)
    lines = ["# the last particle snapshot of the run (vtk/particles_final.vtp), kept for its front view",
             ",".join(LEAN_PARTICLE_COLUMNS)]
    lines += [f"{x:.4f},{y:.4f},{z:.4f},{r:.6f},{v:.3f}" for (x, y, z), r, v in zip(xyz, radius, speed)]
    written = [LEAN_PARTICLES_FILE]
    tmp = os.path.join(out_dir, LEAN_PARTICLES_FILE + ".tmp")
    # mtime 0 in the gzip header: the same run gives the same bytes (collect-cases compares what it keeps)
    with open(tmp, "wb") as raw, gzip.GzipFile(fileobj=raw, mode="wb", compresslevel=9, mtime=0) as f:
        f.write(("\n".join(lines) + "\n").encode("utf-8"))
    os.replace(tmp, os.path.join(out_dir, LEAN_PARTICLES_FILE))
    if section is not None:
        rows = ["# the ring's cross-section turned to the drum angle of that snapshot",
                ",".join(LEAN_SECTION_COLUMNS)]
        rows += [f"{a[0]:.5f},{a[1]:.5f},{b[0]:.5f},{b[1]:.5f}" for a, b in section]
        tmp = os.path.join(out_dir, LEAN_SECTION_FILE + ".tmp")
        with open(tmp, "w", encoding="utf-8") as f:
            f.write("\n".join(rows) + "\n")
        os.replace(tmp, os.path.join(out_dir, LEAN_SECTION_FILE))
        written.append(LEAN_SECTION_FILE)
    return written


def particles_panel(ax, run_dir, summary, radius_m, vmax):
    xyz, radius, speed, section, why = final_snapshot(run_dir, summary)
    # Marker area in points^2 from the particle radius at the axes' scale.
    fig_w_in = ax.figure.get_size_inches()[0]
    pts_per_m = ax.get_position().width * fig_w_in * 72 / (2.08 * radius_m)
    order = np.argsort(xyz[:, 2])  # back to front along the axis: the front cover side on top
    sc = ax.scatter(xyz[order, 0], xyz[order, 1], s=(2 * radius[order] * pts_per_m) ** 2, c=speed[order],
                    cmap=st.SPEED_CMAP, vmin=0, vmax=vmax, linewidths=0.15, edgecolors="0.15", rasterized=True)
    draw_mill(ax, radius_m, section)
    if section is None:
        ax.text(0.5, 0.02, f"lifters not drawn: {why}", transform=ax.transAxes, ha="center", va="bottom",
                fontsize=5, color="C3", wrap=True)
    return sc, len(xyz), float(np.max(speed)) if len(speed) else 0.0


def speed_map_panel(ax, run_dir, radius_m, vmax, occupancy_min=0.02):
    fv = rio.read_front_view(os.path.join(run_dir, "front_view.csv"))
    occ = fv["occupancy"]
    speed = np.ma.masked_where(~(occ > occupancy_min), fv["speed"])
    dx = np.diff(fv["x"]).mean() if fv["x"].size > 1 else 0.01
    dy = np.diff(fv["y"]).mean() if fv["y"].size > 1 else 0.01
    extent = (fv["x"][0] - dx / 2, fv["x"][-1] + dx / 2, fv["y"][0] - dy / 2, fv["y"][-1] + dy / 2)
    im = ax.imshow(speed, origin="lower", extent=extent, cmap=st.SPEED_CMAP, vmin=0, vmax=vmax,
                   interpolation="nearest", rasterized=True)
    if np.nanmax(occ) > 0:
        ax.contour(fv["x"], fv["y"], np.nan_to_num(occ), levels=[0.5 * np.nanpercentile(occ[occ > occupancy_min], 95)],
                   colors="w", linewidths=0.6)
    draw_mill(ax, radius_m, None)
    return im, float(np.nanmax(fv["speed"]))


def window_animation(ctx, out_dir, name="anim_window_revolution", fps=12):
    """The first revolution of the analysis window as an animated GIF: the balls of each VTK frame
    (vtk/particles.pvd) seen along the axis, coloured by speed, and the lifters turned to the drum
    angle of that frame (signals.csv). Frames: output.vtk_window_frames_per_revolution."""
    import matplotlib.pyplot as plt
    from matplotlib.animation import PillowWriter

    s = ctx.need_summary()
    omega = rio.json_number(s, "omega_rad_s", "summary.json")
    t0 = rio.json_number(s, "window_start_s", "summary.json")
    dt = rio.json_number(s, "dt_s", "summary.json")
    rev = 2 * math.pi / abs(omega)
    series = rio.read_pvd(os.path.join(ctx.run_dir, "vtk", "particles.pvd"))
    frames = [(t, f) for t, f in series if t0 - dt <= t <= t0 + rev + dt]
    if len(frames) < 4:
        raise rio.MissingInput(f"vtk/particles.pvd: {len(frames)} frames in the window's first revolution, at "
                               "least 4 wanted (output.vtk_window_frames_per_revolution)")
    sig = rio.Table(os.path.join(ctx.run_dir, "signals.csv"), ["t_s", "mill_angle_rad"])
    angle_t, angle = sig["t_s"], np.unwrap(sig["mill_angle_rad"])
    radius_m = 0.5 * float((s.get("geometry") or {}).get("diameter_m", 0.945))
    parts = [rio.read_vtp(f) for _, f in frames]
    for p, (_, f) in zip(parts, frames):
        if "velocity" not in p:
            raise rio.MissingInput(f"{os.path.relpath(f, ctx.run_dir)}: no velocity array")
    vmax = max(float(np.percentile(np.linalg.norm(p["velocity"], axis=1), 99)) for p in parts) or 1.0
    fig, ax = plt.subplots(figsize=(st.SINGLE_COLUMN_IN, st.SINGLE_COLUMN_IN))
    draw_mill(ax, radius_m, None)
    fig_w_in = fig.get_size_inches()[0]
    pts_per_m = ax.get_position().width * fig_w_in * 72 / (2.08 * radius_m)
    xyz = parts[0]["points"]
    sc = ax.scatter(xyz[:, 0], xyz[:, 1], s=(2 * parts[0].get("radius", np.full(len(xyz), 0.01)) * pts_per_m) ** 2,
                    c=np.zeros(len(xyz)), cmap=st.SPEED_CMAP, vmin=0, vmax=vmax, linewidths=0.1, edgecolors="0.15")
    fig.colorbar(sc, ax=ax, shrink=0.8, label="speed (m/s)")
    lines = None
    path = os.path.join(out_dir, name + ".gif")
    writer = PillowWriter(fps=fps)
    # every frame the same size: the figures' tight bounding box would change it from frame to frame
    with plt.rc_context({"savefig.bbox": "standard"}), writer.saving(fig, path, dpi=100):
        for (t, _), p in zip(frames, parts):
            order = np.argsort(p["points"][:, 2])  # back to front along the axis
            sc.set_offsets(p["points"][order, :2])
            sc.set_array(np.linalg.norm(p["velocity"], axis=1)[order])
            if lines is not None:
                lines.remove()
            section = ring_section(ctx.run_dir, float(np.interp(t, angle_t, angle)))
            lines = LineCollection(section, colors="0.2", linewidths=0.5) if section is not None else None
            if lines is not None:
                ax.add_collection(lines)
            ax.set_title(f"t = {t:.2f} s, {360 * (t - t0) / rev:.0f}° into the window")
            writer.grab_frame()
    plt.close(fig)
    return [name + ".gif"]


def charge_noun(summary):
    """'balls' for a charge of steel balls, 'particles' when rock (another material) is in it."""
    materials = {c.get("material") for c in summary.get("charge", []) if isinstance(c, dict)}
    return "particles" if len(materials) > 1 else "balls"


def front_view_figure(ctx, out_dir, name="fig24_front_view"):
    """Figs. 24/26: (a) particles at the end, (b) time-averaged speed map."""
    summary = ctx.summary
    if summary is None:
        raise rio.MissingInput("summary.json missing")
    radius_m = 0.5 * float(summary.get("geometry", {}).get("diameter_m", 0.945))
    # Twice the shell speed: the carried load spans the lower half of the scale, fast cataracts saturate.
    vmax = 2.0 * radius_m * rio.json_number(summary, "omega_rad_s", "summary.json")
    fig, axes = st.new_figure(st.DOUBLE_COLUMN_IN, 3.3, 1, 2)
    notes, mappable = [], None
    try:
        mappable, n, _ = particles_panel(axes[0, 0], ctx.run_dir, summary, radius_m, vmax)
        axes[0, 0].set_title(f"(a) particles at the end of the run ({n} {charge_noun(summary)})")
    except rio.MissingInput as e:
        notes.append(str(e))
        axes[0, 0].set_axis_off()
    try:
        im, _ = speed_map_panel(axes[0, 1], ctx.run_dir, radius_m, vmax)
        mappable = mappable or im
        draw_load_angles(axes[0, 1], radius_m, ctx.analysis)
        axes[0, 1].set_title("(b) time-averaged speed (solid fraction > 0.02)")
        if axes[0, 1].get_legend_handles_labels()[0]:
            axes[0, 1].legend(loc="upper left", bbox_to_anchor=(0.0, 0.93), fontsize=6, handlelength=2.5)
    except rio.MissingInput as e:
        notes.append(str(e))
        axes[0, 1].set_axis_off()
    if mappable is None:
        raise rio.MissingInput("; ".join(notes))
    # the panel letters lead the titles: a letter outside the square axes' corner ran into the title
    fig.colorbar(mappable, ax=axes[0, :].tolist(), shrink=0.85, label="speed $|v|$ (m/s)", extend="max")
    return st.save_figure(fig, out_dir, name), notes
