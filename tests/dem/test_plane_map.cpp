// A plane wall's force map (the covers' discs in the VTK drum): the look-up
// finds the triangle under a point exactly (against a brute-force search),
// and the engine sums each plane contact's force on the map triangle under
// its contact point, so the map's triangles add up to the plane's group load.
#include <random>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "dem/plane_map.hpp"
#include "verification_util.hpp"

namespace ms::dem::verify {
namespace {

/// Barycentric test of p's projection along n against triangle t (closed, tolerance tol).
bool holds(const TriangleMesh& m, std::size_t t, const Vec3& p, const Vec3& n, double tol) {
    const Vec3 &a = m.vertices[m.triangles[t][0]], &b = m.vertices[m.triangles[t][1]],
               &c = m.vertices[m.triangles[t][2]];
    const Vec3 q = p - n * dot(p - a, n);
    const double area = dot(cross(b - a, c - a), n);
    const double wa = dot(cross(b - q, c - q), n) / area, wb = dot(cross(c - q, a - q), n) / area,
                 wc = dot(cross(a - q, b - q), n) / area;
    return wa >= -tol && wb >= -tol && wc >= -tol;
}

/// A tilted plane through (0.1, 0.2, 0.3), the square mesh of the verification tests laid into it.
struct TiltedSquare {
    Plane plane;
    TriangleMesh mesh;
    TiltedSquare() {
        const Vec3 n = normalized(Vec3{0.3, 1.0, -0.2}), o{0.1, 0.2, 0.3};
        const Vec3 u = normalized(cross(n, Vec3{1, 0, 0})), v = cross(n, u);
        plane = Plane{o, n, 0};
        const TriangleMesh flat = triangulated_square(0.05, 7, 0.0, 0); // in y = 0: x, z in [-0.05, 0.05]
        for (const Vec3& x : flat.vertices)
            mesh.vertices.push_back(o + u * x.x + v * x.z);
        mesh.triangles = flat.triangles;
        mesh.triangle_group = flat.triangle_group;
    }
};

} // namespace

TEST(PlaneMap, FindsTheLowestIndexTriangleUnderAPointAsABruteForceSearchDoes) {
    const TiltedSquare sq;
    PlaneMap map;
    map.build(sq.mesh, sq.plane, "test");
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> c(-0.06, 0.06), h(-0.01, 0.01);
    const Vec3 n = sq.plane.normal, u = normalized(cross(n, Vec3{1, 0, 0})), v = cross(n, u);
    int inside = 0, outside = 0;
    for (int k = 0; k < 20000; ++k) {
        // points off the plane too: the look-up projects along the normal
        const Vec3 p = sq.plane.point + u * c(rng) + v * c(rng) + n * h(rng);
        std::int64_t expect = -1;
        for (std::size_t t = 0; t < sq.mesh.n_triangles() && expect < 0; ++t)
            if (holds(sq.mesh, t, p, n, 1e-12)) expect = static_cast<std::int64_t>(t);
        ASSERT_EQ(map.locate(p), expect) << k;
        (expect < 0 ? outside : inside)++;
    }
    EXPECT_GT(inside, 10000); // (0.1 / 0.12)^2 of the points fall on the square
    EXPECT_GT(outside, 2000);
    // a vertex shared by six triangles goes to the lowest of them; the centre of each triangle to itself
    for (std::size_t t = 0; t < sq.mesh.n_triangles(); ++t) {
        const auto& tri = sq.mesh.triangles[t];
        const Vec3 centre =
            (sq.mesh.vertices[tri[0]] + sq.mesh.vertices[tri[1]] + sq.mesh.vertices[tri[2]]) / 3.0;
        EXPECT_EQ(map.locate(centre), static_cast<std::int64_t>(t));
        std::int64_t lowest = -1;
        const Vec3& vertex = sq.mesh.vertices[tri[0]];
        for (std::size_t s = 0; s < sq.mesh.n_triangles() && lowest < 0; ++s)
            if (holds(sq.mesh, s, vertex, n, 1e-12)) lowest = static_cast<std::int64_t>(s);
        EXPECT_EQ(map.locate(vertex), lowest);
    }
}

TEST(PlaneMap, RefusesAMapThatIsNotInItsPlane) {
    TiltedSquare sq;
    sq.mesh.vertices[3] = sq.mesh.vertices[3] + sq.plane.normal * 1e-3;
    PlaneMap map;
    EXPECT_THROW(map.build(sq.mesh, sq.plane, "cover1"), Error);
}

TEST(PlaneMap, TheMapTrianglesOfAPlaneAddUpToItsGroupLoadAndEachBallLoadsTheOneUnderIt) {
    const SingleThread one_thread;
    World w;
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    w.materials.set_interaction(ball, ball, interaction(0.5, 0.5, 0.4));
    w.materials.set_interaction(ball, liner, interaction(0.5, 0.5, 0.4));
    // a floor y = 0 turning about the y axis (as a cover turns about the mill's axis), mapped by 8 x 8 cells
    Kinematics spin;
    spin.axis_dir = {0, 1, 0};
    spin.omega_rad_s = 2.0;
    const std::size_t wi = add_plane_wall(w, "floor", liner, {{{0, 0, 0}, {0, 1, 0}, "floor"}}, spin);
    const double half = 0.04, hcell = 2 * half / 8, r = 0.004;
    w.walls[wi].plane_map = triangulated_square(half, 8, 0.0, w.group_id("floor"));
    // three balls on the floor, far apart, and one off the map (its force is the group's, not the map's)
    const std::vector<Vec3> feet{{0.3 * hcell, 0, 0.2 * hcell},
                                 {-2.6 * hcell, 0, 1.3 * hcell},
                                 {2.1 * hcell, 0, -3.4 * hcell},
                                 {0.06, 0, 0.06}};
    for (const Vec3& f : feet)
        w.particles.add({f.x, r * 0.999, f.z}, {}, {}, r, kBall.rho, ball);
    EngineSettings es;
    es.gravity = {0, -9.81, 0};
    es.accumulate_triangle_forces = true;
    w.setup(es);
    const GroupId g = w.group_id("floor");
    Vec3 group_sum{}, off_map_sum{};
    const int steps = 400;
    for (int k = 0; k < steps; ++k) {
        w.step();
        group_sum += w.group_loads()[g].force;
        const std::size_t off = slot_of(w.particles, 3);
        for (int s = 0; s < kWallSlots; ++s)
            if (w.wall_slots(off)[s].active) off_map_sum -= w.wall_slots(off)[s].force;
    }
    const auto& sums = w.triangle_force_sums()[wi];
    ASSERT_EQ(sums.size(), w.walls[wi].plane_map.n_triangles());
    EXPECT_EQ(w.triangle_force_steps(), static_cast<std::uint64_t>(steps));
    Vec3 map_sum{};
    int loaded = 0;
    for (const Vec3& f : sums) {
        map_sum += f;
        loaded += norm2(f) > 0;
    }
    // every contact but the off-map ball's is on the map: the same numbers summed in another order
    EXPECT_LT(norm(map_sum + off_map_sum - group_sum), 1e-12 * norm(group_sum));
    EXPECT_GT(norm(off_map_sum), 0.2 * norm(group_sum)); // the off-map ball was pressing too
    // the turning floor carries the balls round: each stays over the triangle it started on (it moves
    // by less than a tenth of a cell in 400 steps), or over a neighbour, and only those carry force
    EXPECT_GE(loaded, 3);
    EXPECT_LE(loaded, 6);
    for (std::size_t t = 0; t < sums.size(); ++t) {
        if (norm2(sums[t]) == 0) continue;
        bool under_a_ball = false;
        for (std::size_t b = 0; b < 3; ++b) {
            const Vec3 x0{feet[b].x, 0, feet[b].z};
            const auto& tri = w.walls[wi].plane_map.triangles[t];
            const Vec3 centre =
                (w.walls[wi].plane_map.vertices[tri[0]] + w.walls[wi].plane_map.vertices[tri[1]] +
                 w.walls[wi].plane_map.vertices[tri[2]]) /
                3.0;
            under_a_ball = under_a_ball || norm(centre - x0) < 1.2 * hcell;
        }
        EXPECT_TRUE(under_a_ball) << t;
    }
}

TEST(PlaneMap, AWallWithAMapNeedsExactlyOnePlane) {
    World w;
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    w.materials.set_interaction(ball, ball, interaction(0.5, 0.5, 0.4));
    w.materials.set_interaction(ball, liner, interaction(0.5, 0.5, 0.4));
    const std::size_t wi = add_box(w, "box", liner, {-0.05, 0, -0.05}, {0.05, 0.1, 0.05}, false);
    w.walls[wi].plane_map = triangulated_square(0.04, 2, 0.0, 0);
    w.particles.add({0, 0.05, 0}, {}, {}, 0.004, kBall.rho, ball);
    EXPECT_THROW(w.setup(EngineSettings{}), Error);
}

} // namespace ms::dem::verify
