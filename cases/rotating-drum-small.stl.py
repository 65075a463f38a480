#!/usr/bin/env python3
"""Writes rotating-drum-small.stl (ASCII, millimetres): the inside of a drum of
radius 100 mm and length 40 mm along z (z = 0..40), with 4 rectangular
lifters 15 mm high and 12 mm wide. The covers are plane walls in the case file.
Run: python3 cases/rotating-drum-small.stl.py > cases/rotating-drum-small.stl"""
import math

R, L, SEG, NLIF, H, W = 100.0, 40.0, 48, 4, 15.0, 12.0
tris = []

def quad(a, b, c, d):
    tris.append((a, b, c))
    tris.append((a, c, d))

for k in range(SEG):
    a0, a1 = 2 * math.pi * k / SEG, 2 * math.pi * (k + 1) / SEG
    p0 = (R * math.cos(a0), R * math.sin(a0))
    p1 = (R * math.cos(a1), R * math.sin(a1))
    quad((*p0, 0.0), (*p0, L), (*p1, L), (*p1, 0.0))  # normals point inwards

for j in range(NLIF):
    th = 2 * math.pi * j / NLIF
    ux, uy = math.cos(th), math.sin(th)      # radial
    tx, ty = -uy, ux                          # tangential
    r_base = R + 1.0                          # base slightly inside the shell
    r_top = R - H
    def pt(r, s, z):
        return (r * ux + s * tx, r * uy + s * ty, z)
    s0, s1 = -W / 2, W / 2
    quad(pt(r_base, s0, 0), pt(r_top, s0, 0), pt(r_top, s0, L), pt(r_base, s0, L))  # trailing side
    quad(pt(r_base, s1, 0), pt(r_base, s1, L), pt(r_top, s1, L), pt(r_top, s1, 0))  # leading side
    quad(pt(r_top, s0, 0), pt(r_top, s1, 0), pt(r_top, s1, L), pt(r_top, s0, L))    # top

def normal(a, b, c):
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    m = math.sqrt(sum(x * x for x in n)) or 1.0
    return tuple(x / m for x in n)

print("solid drum")
for t in tris:
    n = normal(*t)
    print(f"  facet normal {n[0]:.6e} {n[1]:.6e} {n[2]:.6e}\n    outer loop")
    for p in t:
        print(f"      vertex {p[0]:.6e} {p[1]:.6e} {p[2]:.6e}")
    print("    endloop\n  endfacet")
print("endsolid drum")
