"""A small synthetic run folder in the formats millsense writes, for the
report tests: signals.csv and summary.json that `millsense analyze` accepts,
front_view.csv, vtk/particles_final.vtp (the layout of src/io/vtk_writer.cpp)
and geometry/ring.stl. Forces are raised-cosine bumps per face against the
face's own angle (like tests/analysis/fixture.cpp), plus a little noise."""

import json
import math
import os
import struct

import numpy as np

GEOMETRY = {"diameter_m": 0.945, "length_m": 0.06, "n_lifters": 30, "lifter_height_m": 0.034,
            "lifter_base_width_m": 0.04774, "front_face_angle_deg": 30.0, "first_lifter_back_face_deg": 90.0}
SENSORS = [{"name": "vs1", "lifter": 0, "theta0_deg": 90.0}, {"name": "vs2", "lifter": 10, "theta0_deg": 210.0}]
# (centre deg, half width deg, peak N) for the normal and parallel force on each face.
PROFILES = {"FF": ((300, 70, 40), (310, 50, 4)), "AL": ((290, 60, 30), (300, 50, -3)),
            "BF": ((220, 40, 15), (230, 30, 2)), "TF": ((320, 40, 10), (330, 30, 3))}


def bump(theta_rad, centre_deg, half_width_deg, peak):
    d = np.remainder(theta_rad - math.radians(centre_deg) + math.pi, 2 * math.pi) - math.pi
    w = math.radians(half_width_deg)
    return np.where(np.abs(d) < w, peak * 0.5 * (1 + np.cos(math.pi * d / w)), 0.0)


def face_offsets_rad(g):
    d, h, wb0 = g["diameter_m"], g["lifter_height_m"], g["lifter_base_width_m"]
    a = math.radians(g["front_face_angle_deg"])
    gamma = math.atan((wb0 - h * math.tan(a)) / (d - 2 * h))
    eps = math.atan((2 * wb0 - h * math.tan(a)) / (d - h))
    xi = math.pi / g["n_lifters"] + (eps - gamma)
    return {"BF": 0.0, "TF": gamma, "FF": eps, "AL": xi}


def to_global(face, theta, fn, fp, alpha):
    """Inverse of the local frames of docs/analysis.md: F = F_N n + F_P p."""
    if face == "FF":
        n = (np.sin(alpha + theta), -np.cos(alpha + theta))
        p = (-np.cos(alpha + theta), -np.sin(alpha + theta))
    elif face == "BF":
        n = (-np.sin(theta), np.cos(theta))
        p = (np.cos(theta), np.sin(theta))
    else:  # AL, TF
        n = (np.cos(theta), np.sin(theta))
        p = (np.sin(theta), -np.cos(theta))
    return fn * n[0] + fp * p[0], fn * n[1] + fp * p[1]


def write_signals(path, omega, revolutions, rate_hz, rng):
    g = GEOMETRY
    alpha = math.radians(g["front_face_angle_deg"])
    offs = face_offsets_rad(g)
    n = int(round(revolutions * 2 * math.pi / omega * rate_hz))
    t = (np.arange(n) + 0.5) / rate_hz
    mill = omega * t
    cols, names = [t, mill, np.full(n, omega)], ["t_s", "mill_angle_rad", "omega_rad_s"]
    radius = 0.5 * g["diameter_m"]
    for s in SENSORS:
        for face in ("FF", "BF", "TF", "AL"):
            th = math.radians(s["theta0_deg"]) + offs[face] + mill
            fn = bump(th, *PROFILES[face][0]) + rng.normal(0, 0.5, n)
            fp = bump(th, *PROFILES[face][1]) + rng.normal(0, 0.2, n)
            fx, fy = to_global(face, th, fn, fp, alpha)
            tz = radius * (-fx * np.sin(th) + fy * np.cos(th))
            cols += [fx, fy, np.zeros(n), tz]
            names += [f"{s['name']}_{face}_{q}" for q in ("fx_n", "fy_n", "fz_n", "tz_nm")]
    ring = np.zeros(n)
    for lifter in range(g["n_lifters"]):
        for face in ("FF", "BF", "TF", "AL"):
            th = math.radians(90.0) + offs[face] + mill - lifter * 2 * math.pi / g["n_lifters"]
            fx, fy = to_global(face, th, bump(th, *PROFILES[face][0]), bump(th, *PROFILES[face][1]), alpha)
            ring += radius * (-fx * np.sin(th) + fy * np.cos(th))
    cols += [ring, np.zeros(n), np.zeros(n)]
    names += ["ring_tz_nm", "cover1_tz_nm", "cover2_tz_nm"]
    with open(path, "w") as f:
        f.write("# millsense report test fixture (synthetic signals)\n")
        f.write(",".join(names) + "\n")
        np.savetxt(f, np.column_stack(cols), delimiter=",", fmt="%.9g")
    return t, ring


def write_vtp(path, points, arrays):
    """VTK XML PolyData with raw appended data, as src/io/vtk_writer.cpp lays it out."""
    n = len(points)
    blobs, tags = [], []

    def add(name, vtk_type, comps, data):
        offset = sum(len(b) for b in blobs)
        raw = np.ascontiguousarray(data).tobytes()
        blobs.append(struct.pack("<Q", len(raw)) + raw)
        named = f' Name="{name}"' if name else ""
        return (f'        <DataArray type="{vtk_type}"{named} NumberOfComponents="{comps}" '
                f'format="appended" offset="{offset}"/>\n')

    for name, (vtk_type, comps, data) in arrays.items():
        tags.append(add(name, vtk_type, comps, data))
    pts = add(None, "Float64", 3, points.astype("<f8"))
    conn = add("connectivity", "Int64", 1, np.arange(n, dtype="<i8"))
    offs = add("offsets", "Int64", 1, np.arange(1, n + 1, dtype="<i8"))
    xml = ('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" '
           'header_type="UInt64">\n  <PolyData>\n'
           f'    <Piece NumberOfPoints="{n}" NumberOfVerts="{n}" NumberOfLines="0" NumberOfStrips="0" '
           'NumberOfPolys="0">\n      <PointData>\n' + "".join(tags) + "      </PointData>\n"
           "      <CellData>\n      </CellData>\n      <Points>\n" + pts + "      </Points>\n"
           "      <Verts>\n" + conn + offs + "      </Verts>\n      <Polys>\n      </Polys>\n"
           '    </Piece>\n  </PolyData>\n  <AppendedData encoding="raw">\n   _')
    with open(path, "wb") as f:
        f.write(xml.encode() + b"".join(blobs) + b"\n  </AppendedData>\n</VTKFile>\n")


def load_points(rng, n, radius, omega):
    """Balls in the lower right of the drum (a carried load), velocities of rigid rotation."""
    r = radius * np.sqrt(rng.uniform(0.45, 0.95, n))
    a = rng.uniform(math.radians(230), math.radians(390), n)
    x, y = r * np.cos(a), r * np.sin(a)
    z = rng.uniform(0.011, 0.049, n)
    v = np.column_stack([-omega * y, omega * x, np.zeros(n)])
    return np.column_stack([x, y, z]), v


def write_front_view(path, radius, omega, rng):
    cell = 0.022
    xs = np.arange(-radius + cell / 2, radius, cell)
    with open(path, "w") as f:
        f.write("# time-averaged front view of the load (synthetic)\n")
        f.write("x_m,y_m,occupancy,vx_m_s,vy_m_s,speed_m_s\n")
        for y in xs:
            for x in xs:
                r, a = math.hypot(x, y), math.degrees(math.atan2(y, x)) % 360
                inside = 0.6 * radius < r < radius and (a > 230 or a < 30)
                occ = 0.55 + 0.05 * rng.uniform() if inside else 0.0
                vx, vy = (-omega * y, omega * x) if inside else (0.0, 0.0)
                f.write(f"{x:.5f},{y:.5f},{occ:.5f},{vx:.5f},{vy:.5f},{math.hypot(vx, vy):.5f}\n")


def write_ring_stl(path, g):
    """Shell with rectangular-ish lifters as a closed polygon extruded along z (binary STL)."""
    radius, h, n_l = 0.5 * g["diameter_m"], g["lifter_height_m"], g["n_lifters"]
    half = math.asin(0.5 * g["lifter_base_width_m"] / radius)
    poly = []
    for i in range(n_l):
        a0 = math.radians(g["first_lifter_back_face_deg"]) + i * 2 * math.pi / n_l
        for a, r in ((a0, radius), (a0, radius - h), (a0 + 2 * half, radius - h), (a0 + 2 * half, radius)):
            poly.append((r * math.cos(a), r * math.sin(a)))
    tris = []
    for k in range(len(poly)):
        (x0, y0), (x1, y1) = poly[k], poly[(k + 1) % len(poly)]
        p00, p10 = (x0, y0, 0.0), (x1, y1, 0.0)
        p01, p11 = (x0, y0, g["length_m"]), (x1, y1, g["length_m"])
        tris += [(p00, p10, p11), (p00, p11, p01)]
    with open(path, "wb") as f:
        f.write(b"millsense report test fixture".ljust(80, b"\0"))
        f.write(struct.pack("<I", len(tris)))
        for tri in tris:
            f.write(struct.pack("<3f", 0, 0, 0))
            for v in tri:
                f.write(struct.pack("<3f", *v))
            f.write(struct.pack("<H", 0))


def make_run(run_dir, speed_frac=0.75, fill_frac=0.30, seed=3):
    """Writes the run folder; returns its summary dict."""
    rng = np.random.default_rng(seed)
    g = GEOMETRY
    os.makedirs(os.path.join(run_dir, "vtk"), exist_ok=True)
    os.makedirs(os.path.join(run_dir, "geometry"), exist_ok=True)
    radius = 0.5 * g["diameter_m"]
    omega_c = math.sqrt(9.81 / (radius - 0.011))
    omega = speed_frac * omega_c
    revolutions, rate = 5, 400.0 * omega / (2 * math.pi)  # 400 samples per revolution
    t, ring = write_signals(os.path.join(run_dir, "signals.csv"), omega, revolutions, rate, rng)
    period = 2 * math.pi / omega
    inside = t >= period
    p_ring = float(np.mean(-ring[inside]) * omega)
    n_balls = 300
    pts, vel = load_points(rng, n_balls, radius - 0.045, omega)
    write_vtp(os.path.join(run_dir, "vtk", "particles_final.vtp"), pts, {
        "id": ("Int32", 1, np.arange(n_balls, dtype="<i4")),
        "radius": ("Float64", 1, np.full(n_balls, 0.011)),
        "material": ("Int32", 1, np.zeros(n_balls, dtype="<i4")),
        "velocity": ("Float64", 3, vel),
        "angular_velocity": ("Float64", 3, np.zeros((n_balls, 3))),
        "force": ("Float64", 3, np.zeros((n_balls, 3)))})
    # the VTK series over the window's first revolution (t = period + k period / 12): the load turned
    # with the drum, as the mill's frames are written (vtk/particles.pvd)
    entries = []
    for k in range(13):
        t_k = period + k * period / 12
        a = omega * (t_k - period)
        rot = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
        name = f"particles_{k:06d}.vtp"
        write_vtp(os.path.join(run_dir, "vtk", name), pts @ rot.T, {
            "radius": ("Float64", 1, np.full(n_balls, 0.011)), "velocity": ("Float64", 3, vel @ rot.T)})
        entries.append(f'    <DataSet timestep="{t_k!r}" group="" part="0" file="{name}"/>')
    with open(os.path.join(run_dir, "vtk", "particles.pvd"), "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
                "  <Collection>\n" + "\n".join(entries) + "\n  </Collection>\n</VTKFile>\n")
    write_front_view(os.path.join(run_dir, "front_view.csv"), radius, omega, rng)
    write_ring_stl(os.path.join(run_dir, "geometry", "ring.stl"), g)
    dt = 1e-4
    summary = {
        "ball_count": n_balls, "speed_frac": speed_frac, "fill_frac": fill_frac, "omega_rad_s": omega,
        "critical_speed_rad_s": omega_c, "load_mass_kg": 55.49 * fill_frac / 0.3, "dt_s": dt,
        "steps": int(round(revolutions * period / dt)), "wall_s": 12.5,
        "p_dem_ring_w": p_ring, "p_dem_cover1_w": 0.2 * p_ring, "p_dem_cover2_w": 0.2 * p_ring,
        "p_dem_covers_w": 0.4 * p_ring, "p_dem_mill_w": 1.4 * p_ring, "drive_power_w": 1.4 * p_ring,
        "dissipation_w": 1.4 * p_ring, "energy_change_w": 0.0, "energy_balance_rel_err": 0.001,
        "window_start_s": period, "window_end_s": revolutions * period, "window_revolutions": revolutions - 1,
        "geometry": g, "sensors": SENSORS, "steady_state_detected": True,
    }
    with open(os.path.join(run_dir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    return summary
