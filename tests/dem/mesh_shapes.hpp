#pragma once
// Small meshes built in code for the wall tests.
#include <cmath>

#include "dem/walls.hpp"

namespace ms::dem::test {

/// Square [-h, h]^2 in the plane z = z0, as 8 triangles fanned around the
/// centre vertex (0, 0, z0) through the 4 corners and 4 side midpoints.
/// Normals +z (counter-clockwise seen from above).
inline TriangleMesh fan_square(double h, double z0 = 0, GroupId g = 0) {
    TriangleMesh m;
    const Vec3 centre{0, 0, z0};
    Vec3 rim[8];
    for (int k = 0; k < 8; ++k) {
        const double a = kPi / 4 * k; // corners at odd k
        const double s = (k % 2 == 1) ? h * std::sqrt(2.0) : h;
        rim[k] = Vec3{s * std::cos(a), s * std::sin(a), z0};
    }
    for (int k = 0; k < 8; ++k)
        m.add_triangle(centre, rim[k], rim[(k + 1) % 8], g);
    return m;
}

/// Quad (a, b, c, d counter-clockwise seen from the normal side) as 2 triangles.
inline void add_quad(TriangleMesh& m, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, GroupId g) {
    m.add_triangle(a, b, c, g);
    m.add_triangle(a, c, d, g);
}

/// Cylinder of radius R about the z axis, z in [0, len], n_facets flat facets
/// whose vertices lie on the circle; normals point inward (particles inside).
inline TriangleMesh cylinder(double R, double len, int n_facets, GroupId g = 0) {
    TriangleMesh m;
    for (int k = 0; k < n_facets; ++k) {
        const double a0 = 2 * kPi * k / n_facets, a1 = 2 * kPi * (k + 1) / n_facets;
        const Vec3 p0{R * std::cos(a0), R * std::sin(a0), 0}, p1{R * std::cos(a1), R * std::sin(a1), 0};
        const Vec3 up{0, 0, len};
        add_quad(m, p0, p0 + up, p1 + up, p1, g); // winding chosen so the normal points to the axis
    }
    return m;
}

} // namespace ms::dem::test
