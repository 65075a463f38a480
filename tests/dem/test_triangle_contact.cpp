// Closest point on a triangle and sphere-mesh contacts against closed forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "dem/triangle_contact.hpp"
#include "mesh_shapes.hpp"

namespace ms::dem {
namespace {

using test::add_quad;
using test::cylinder;
using test::fan_square;

std::vector<std::uint32_t> all_triangles(const TriangleMesh& m) {
    std::vector<std::uint32_t> c(m.n_triangles());
    std::iota(c.begin(), c.end(), 0u);
    return c;
}

int contacts(const TriangleMesh& m, const Vec3& p, double r, WallContact* out, int max_out = 8,
             double merge_cos = 0.9848) {
    const auto c = all_triangles(m);
    return sphere_mesh_contacts(m, c.data(), static_cast<int>(c.size()), p, r, out, max_out, merge_cos);
}

void expect_vec_near(const Vec3& a, const Vec3& b, double tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

// Right triangle a=(0,0,0), b=(1,0,0), c=(0,1,0): the closest point in each
// Voronoi region is known by inspection (projection onto the plane, an edge
// line or a vertex). Tolerance 1e-15: a few roundings of O(1) numbers.
TEST(ClosestPoint, EachVoronoiRegion) {
    const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
    struct Case {
        Vec3 p, q;
        Feature f;
    };
    const Case cases[] = {
        {{0.2, 0.3, 0.5}, {0.2, 0.3, 0}, Feature::Face},
        {{0.2, 0.3, -0.7}, {0.2, 0.3, 0}, Feature::Face},
        {{-1, -1, 0.3}, a, Feature::Vertex},
        {{2, -0.5, 1}, b, Feature::Vertex},
        {{-0.5, 2, -1}, c, Feature::Vertex},
        {{0.5, -1, 0.5}, {0.5, 0, 0}, Feature::Edge},
        {{-1, 0.25, 0}, {0, 0.25, 0}, Feature::Edge},
        {{1, 1, 0.2}, {0.5, 0.5, 0}, Feature::Edge},
        {{0.9, 0.4, 0}, {0.75, 0.25, 0}, Feature::Edge},
        {{3, 0.5, 0}, b, Feature::Vertex},
    };
    for (const Case& k : cases) {
        const ClosestPoint cp = closest_point_on_triangle(k.p, a, b, c);
        expect_vec_near(cp.point, k.q, 1e-15);
        EXPECT_EQ(cp.feature, k.f) << k.p.x << " " << k.p.y << " " << k.p.z;
        EXPECT_NEAR(cp.dist2, norm2(k.p - k.q), 1e-15);
    }
}

// Optimality on random triangles: no point of a dense barycentric sample is
// nearer than the returned one (up to rounding), and the returned point lies
// in the triangle (its barycentric coordinates are in [0, 1]).
TEST(ClosestPoint, NoSampledPointIsNearer) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int trial = 0; trial < 200; ++trial) {
        const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
        const Vec3 p{2 * u(rng), 2 * u(rng), 2 * u(rng)};
        const ClosestPoint cp = closest_point_on_triangle(p, a, b, c);
        const int n = 60;
        for (int i = 0; i <= n; ++i)
            for (int j = 0; i + j <= n; ++j) {
                const Vec3 s = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
                EXPECT_LE(cp.dist2, norm2(p - s) + 1e-12);
            }
    }
}

// A zero-area triangle has no face region: the answer is the nearest point of
// its sides (here the segment from (0,0,0) to (2,0,0)).
TEST(ClosestPoint, DegenerateTriangleFallsBackToSides) {
    const ClosestPoint cp = closest_point_on_triangle({0.5, 1, 0}, {0, 0, 0}, {1, 0, 0}, {2, 0, 0});
    expect_vec_near(cp.point, {0.5, 0, 0}, 1e-15);
    EXPECT_TRUE(std::isfinite(cp.dist2));
    EXPECT_NEAR(cp.dist2, 1.0, 1e-15);
}

// Smooth surface: the plane z = 0. A sphere at height h < r has one contact,
// overlap r - h, normal +z. The fan square shares its centre vertex among 8
// triangles and has 8 internal edges, the worst case for double counting.
TEST(SphereMesh, SharedVertexOfTriangulatedPlaneGivesOneContact) {
    const TriangleMesh m = fan_square(1.0);
    const double r = 0.1;
    for (double h : {0.099, 0.09, 0.05, 0.01}) {
        WallContact out[8];
        ASSERT_EQ(contacts(m, {0, 0, h}, r, out), 1) << "h=" << h;
        expect_vec_near(out[0].normal, {0, 0, 1}, 1e-12);
        EXPECT_NEAR(out[0].overlap, r - h, 1e-15);
        expect_vec_near(out[0].point, {0, 0, 0}, 1e-15);
    }
}

TEST(SphereMesh, SharedEdgeOfTriangulatedPlaneGivesOneContact) {
    const TriangleMesh m = fan_square(1.0);
    const double r = 0.1, h = 0.092;
    WallContact out[8];
    // On the internal edge from the centre to the side midpoint (1, 0), and
    // on the one to the corner (1, 1).
    for (const Vec3 p : {Vec3{0.5, 0, h}, Vec3{0.4, 0.4, h}}) {
        ASSERT_EQ(contacts(m, p, r, out), 1);
        expect_vec_near(out[0].normal, {0, 0, 1}, 1e-12);
        EXPECT_NEAR(out[0].overlap, r - h, 1e-15);
    }
}

// Anywhere over the interior of the plane, with overlaps up to 20 % of r (far
// beyond what a DEM run allows), still exactly one contact of depth r - h:
// neighbours' edge contacts are not local minima of the distance (rule 1),
// even when their normals are tilted by more than the 10 deg merge angle.
TEST(SphereMesh, RandomPositionsOverTriangulatedPlaneGiveOneContact) {
    const TriangleMesh m = fan_square(1.0);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> xy(-0.85, 0.85), depth(1e-4, 0.2);
    const double r = 0.1;
    for (int trial = 0; trial < 2000; ++trial) {
        const double h = r * (1 - depth(rng));
        const Vec3 p{xy(rng), xy(rng), h};
        WallContact out[8];
        ASSERT_EQ(contacts(m, p, r, out), 1) << p.x << " " << p.y << " " << h;
        expect_vec_near(out[0].normal, {0, 0, 1}, 1e-12);
        EXPECT_NEAR(out[0].overlap, r - h, 1e-15);
    }
}

// Inside a cylinder of radius R, a sphere whose centre is at distance R - r + d
// from the axis overlaps the smooth cylinder by d. The 360-facet polygon lies
// inside the circle by at most the sagitta R (1 - cos(pi/N)), so the one
// contact's overlap is in [d, d + sagitta] and its normal is within pi/N of
// the inward radial direction.
TEST(SphereMesh, FinelyTriangulatedCylinderGivesOneContact) {
    const double R = 0.5, r = 0.01, d = 1e-4;
    const int N = 360;
    const TriangleMesh m = cylinder(R, 0.2, N);
    const double sagitta = R * (1 - std::cos(kPi / N));
    int raw_multi = 0;
    for (int k = 0; k < 97; ++k) {
        const double phi = 2 * kPi * k / 97.0 + 0.001;
        const Vec3 radial{std::cos(phi), std::sin(phi), 0};
        const Vec3 p = radial * (R - r + d) + Vec3{0, 0, 0.1};
        WallContact out[8];
        ASSERT_EQ(contacts(m, p, r, out), 1) << "phi=" << phi;
        EXPECT_GE(out[0].overlap, d - 1e-15);
        EXPECT_LE(out[0].overlap, d + sagitta + 1e-15);
        EXPECT_GE(dot(out[0].normal, -radial), std::cos(kPi / N) - 1e-12);
        // Without merging, several facets are in reach: the test is not trivial.
        WallContact raw[8];
        if (contacts(m, p, r, raw, 8, 2.0) > 1) ++raw_multi;
    }
    EXPECT_GT(raw_multi, 0);
}

// Two genuinely different surfaces: the floor z = 0 and a wall at angle alpha
// to it (concave corner along the y axis). A sphere touching both, each with
// overlap d, gets two contacts whose normals are the two face normals.
TEST(SphereMesh, ConcaveCornerGivesTwoContacts) {
    const double r = 0.01, d = 2e-4, L = 0.1;
    for (double alpha_deg : {60.0, 90.0, 120.0}) {
        const double alpha = deg2rad(alpha_deg);
        TriangleMesh m;
        // Floor: x in [0, L], normal +z. Wall: from the corner line (the y
        // axis) in direction wdir at angle alpha to the floor, normal n_w
        // facing the space between the two.
        add_quad(m, {0, -L, 0}, {L, -L, 0}, {L, L, 0}, {0, L, 0}, 0);
        const Vec3 wdir{std::cos(alpha), 0, std::sin(alpha)};
        const Vec3 n_w{std::sin(alpha), 0, -std::cos(alpha)};
        add_quad(m, {0, -L, 0}, {0, L, 0}, Vec3{0, L, 0} + wdir * L, Vec3{0, -L, 0} + wdir * L, 1);
        // Centre at distance r - d from both planes: on the bisector of the corner.
        const double s = (r - d) / std::sin(alpha / 2);
        const Vec3 bis{std::cos(alpha / 2), 0, std::sin(alpha / 2)};
        const Vec3 p = bis * s;
        WallContact out[8];
        ASSERT_EQ(contacts(m, p, r, out), 2) << alpha_deg;
        std::sort(out, out + 2, [](const WallContact& x, const WallContact& y) { return x.group < y.group; });
        expect_vec_near(out[0].normal, {0, 0, 1}, 1e-12);
        expect_vec_near(out[1].normal, n_w, 1e-12);
        EXPECT_NEAR(out[0].overlap, d, 1e-15);
        EXPECT_NEAR(out[1].overlap, d, 1e-15);
    }
}

// Convex edge (a step down): top face z = 0 for x <= 0, side face x = 0 for
// z <= 0. A sphere over the edge on the 45 deg bisector touches only the edge
// line: one contact at the edge, normal along the bisector, overlap r - |p|.
TEST(SphereMesh, ConvexEdgeGivesOneContact) {
    const double r = 0.01, d = 3e-4, L = 0.1;
    TriangleMesh m;
    add_quad(m, {-L, -L, 0}, {0, -L, 0}, {0, L, 0}, {-L, L, 0}, 0); // top, normal +z
    add_quad(m, {0, -L, 0}, {0, -L, -L}, {0, L, -L}, {0, L, 0}, 0); // side, normal +x
    const double s = (r - d) / std::sqrt(2.0);
    WallContact out[8];
    ASSERT_EQ(contacts(m, {s, 0.01, s}, r, out), 1);
    EXPECT_EQ(out[0].feature, Feature::Edge);
    expect_vec_near(out[0].normal, Vec3{1, 0, 1} / std::sqrt(2.0), 1e-12);
    EXPECT_NEAR(out[0].overlap, d, 1e-15);
}

// Deterministic: any permutation of the candidates gives bitwise the same contacts.
TEST(SphereMesh, ResultDoesNotDependOnCandidateOrder) {
    const TriangleMesh m = cylinder(0.3, 0.1, 90);
    std::mt19937_64 rng(11);
    const double r = 0.02;
    for (int trial = 0; trial < 50; ++trial) {
        const double phi = 0.1 * trial;
        const Vec3 p = Vec3{std::cos(phi), std::sin(phi), 0} * (0.3 - r + 5e-3) + Vec3{0, 0, 0.05};
        auto cand = all_triangles(m);
        WallContact ref[8], got[8];
        const int n_ref = sphere_mesh_contacts(m, cand.data(), int(cand.size()), p, r, ref, 8, 0.9999);
        ASSERT_GE(n_ref, 1);
        for (int s = 0; s < 5; ++s) {
            std::shuffle(cand.begin(), cand.end(), rng);
            ASSERT_EQ(sphere_mesh_contacts(m, cand.data(), int(cand.size()), p, r, got, 8, 0.9999), n_ref);
            for (int k = 0; k < n_ref; ++k) {
                EXPECT_EQ(got[k].primitive, ref[k].primitive);
                EXPECT_EQ(got[k].overlap, ref[k].overlap);
                EXPECT_EQ(got[k].normal.x, ref[k].normal.x);
                EXPECT_EQ(got[k].normal.y, ref[k].normal.y);
                EXPECT_EQ(got[k].normal.z, ref[k].normal.z);
            }
        }
    }
}

// Centre exactly on a triangle: (p - q) has no direction, the winding's face
// normal is used and the overlap is the full radius.
TEST(SphereMesh, CentreOnSurfaceUsesFaceNormal) {
    TriangleMesh m;
    m.add_triangle({0, 0, 0}, {0, 1, 0}, {1, 0, 0}, 3); // clockwise from +z: normal -z
    WallContact out[4];
    ASSERT_EQ(contacts(m, {0.2, 0.2, 0}, 0.05, out), 1);
    expect_vec_near(out[0].normal, {0, 0, -1}, 1e-15);
    EXPECT_NEAR(out[0].overlap, 0.05, 1e-15);
    EXPECT_EQ(out[0].group, 3);
}

TEST(SphereMesh, OnlyTrianglesNearerThanRadiusCount) {
    const TriangleMesh m = fan_square(1.0);
    WallContact out[4];
    EXPECT_EQ(contacts(m, {0.1, 0.2, 0.1}, 0.1, out), 0);     // touching, zero overlap
    EXPECT_EQ(contacts(m, {0.1, 0.2, 0.15}, 0.1, out), 0);    // apart
    EXPECT_EQ(contacts(m, {0.1, 0.2, 0.05}, 0.1, out, 0), 0); // no room
}

// A sphere in a corner of three orthogonal faces, max_out = 2: the two
// deepest of the three contacts are returned, deepest first.
TEST(SphereMesh, MaxOutKeepsTheDeepest) {
    const double L = 0.1, r = 0.01;
    TriangleMesh m;
    add_quad(m, {0, 0, 0}, {L, 0, 0}, {L, L, 0}, {0, L, 0}, 0); // z = 0, normal +z
    add_quad(m, {0, 0, 0}, {0, L, 0}, {0, L, L}, {0, 0, L}, 1); // x = 0, normal +x
    add_quad(m, {0, 0, 0}, {0, 0, L}, {L, 0, L}, {L, 0, 0}, 2); // y = 0, normal +y
    const Vec3 p{r - 1e-4, r - 3e-4, r - 2e-4};
    WallContact out[3];
    ASSERT_EQ(contacts(m, p, r, out, 3), 3);
    ASSERT_EQ(contacts(m, p, r, out, 2), 2);
    EXPECT_EQ(out[0].group, 2);
    EXPECT_NEAR(out[0].overlap, 3e-4, 1e-15);
    EXPECT_EQ(out[1].group, 0);
    EXPECT_NEAR(out[1].overlap, 2e-4, 1e-15);
}

// A plane triangulated much finer than the contact patch (triangles 0.05 r
// wide, ~250 of them within reach, beyond the 64-entry buffer): still one
// contact of depth r - h, since the nearest triangles are the ones kept.
TEST(SphereMesh, VeryFineTriangulationGivesOneContact) {
    const double r = 0.01, cellw = 0.05 * r, h = 0.95 * r;
    TriangleMesh m;
    for (int i = -20; i < 20; ++i)
        for (int j = -20; j < 20; ++j) {
            const double x = i * cellw, y = j * cellw;
            add_quad(m, {x, y, 0}, {x + cellw, y, 0}, {x + cellw, y + cellw, 0}, {x, y + cellw, 0}, 0);
        }
    WallContact out[8];
    for (const Vec3 p : {Vec3{0, 0, h}, Vec3{0.13 * cellw, 0.61 * cellw, h}}) {
        ASSERT_EQ(contacts(m, p, r, out), 1);
        expect_vec_near(out[0].normal, {0, 0, 1}, 1e-12);
        EXPECT_NEAR(out[0].overlap, r - h, 1e-15);
    }
}

TEST(SphereMesh, ZeroAreaTrianglesAreIgnored) {
    TriangleMesh m;
    m.add_triangle({0, 0, 0}, {1, 0, 0}, {2, 0, 0}, 0);
    WallContact out[2];
    EXPECT_EQ(contacts(m, {0.5, 0, 0.01}, 0.1, out), 0);
}

} // namespace
} // namespace ms::dem
