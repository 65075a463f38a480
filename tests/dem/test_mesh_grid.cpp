// MeshGrid: the query is a superset of the exact brute-force answer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "common/error.hpp"
#include "dem/mesh_grid.hpp"
#include "dem/triangle_contact.hpp"
#include "mesh_shapes.hpp"

namespace ms::dem {
namespace {

// A drum-like mesh: 72-facet cylinder plus a fan-triangulated end plate (large
// triangles spanning many cells) and one tilted triangle.
TriangleMesh drum() {
    TriangleMesh m = test::cylinder(0.5, 0.4, 72, 0);
    m.append(test::fan_square(0.5, 0.0, 1));
    m.add_triangle({-0.3, -0.2, 0.05}, {0.25, 0.1, 0.35}, {0.1, -0.4, 0.2}, 2);
    return m;
}

std::vector<std::uint32_t> brute_force(const TriangleMesh& m, const Vec3& p, double reach) {
    std::vector<std::uint32_t> r;
    for (std::uint32_t t = 0; t < m.n_triangles(); ++t) {
        const auto& tri = m.triangles[t];
        const ClosestPoint cp =
            closest_point_on_triangle(p, m.vertices[tri[0]], m.vertices[tri[1]], m.vertices[tri[2]]);
        if (cp.dist2 <= reach * reach) r.push_back(t);
    }
    return r;
}

// Exact answer: every triangle whose closest point is within reach (Ericson's
// closest point, tested on its own). The grid must list all of them, sorted
// and without duplicates, for points inside, on and outside the mesh box.
TEST(MeshGrid, QueryIsSupersetOfBruteForce) {
    const TriangleMesh m = drum();
    MeshGrid grid;
    grid.build(m, 0.03);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-0.62, 0.62), z(-0.12, 0.52), reach_d(0.0, 0.06);
    std::vector<std::uint32_t> got;
    got.reserve(4096);
    std::size_t total_got = 0, total_exact = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const Vec3 p{u(rng), u(rng), z(rng)};
        const double reach = reach_d(rng);
        got.clear();
        grid.query(m, p, reach, got);
        ASSERT_TRUE(std::is_sorted(got.begin(), got.end()));
        ASSERT_EQ(std::adjacent_find(got.begin(), got.end()), got.end()) << "duplicate";
        const auto exact = brute_force(m, p, reach);
        ASSERT_TRUE(std::includes(got.begin(), got.end(), exact.begin(), exact.end()))
            << p.x << " " << p.y << " " << p.z << " reach " << reach;
        total_got += got.size();
        total_exact += exact.size();
    }
    EXPECT_GT(total_exact, 1000u); // the random points do meet the walls
    // Conservative but not wasteful: on average well under 10x the exact count.
    EXPECT_LT(total_got, 10 * total_exact);
}

// Points exactly on the mesh (reach 0) still find their triangle, including
// points on the far faces of the bounding box where the cell index is clamped.
TEST(MeshGrid, PointsOnTheSurfaceFindTheirTriangle) {
    const TriangleMesh m = drum();
    MeshGrid grid;
    grid.build(m, 0.05);
    std::vector<std::uint32_t> got;
    for (std::uint32_t t = 0; t < m.n_triangles(); ++t) {
        const auto& tri = m.triangles[t];
        for (const Vec3& p : {m.vertices[tri[0]], m.vertices[tri[1]],
                              (m.vertices[tri[0]] + m.vertices[tri[1]] + m.vertices[tri[2]]) / 3.0}) {
            got.clear();
            grid.query(m, p, 0.0, got);
            EXPECT_TRUE(std::binary_search(got.begin(), got.end(), t)) << t;
        }
    }
}

TEST(MeshGrid, FarAndInvalidPointsReturnNothing) {
    const TriangleMesh m = drum();
    MeshGrid grid;
    grid.build(m, 0.03);
    std::vector<std::uint32_t> got{42}; // query appends; existing content stays
    grid.query(m, {5, 0, 0}, 0.1, got);
    grid.query(m, {0, 0, -1e300}, 0.1, got);
    grid.query(m, {NAN, 0, 0}, 0.1, got);
    grid.query(m, {0, 0, 0.2}, NAN, got);
    grid.query(m, {0, 0, 0.2}, -1.0, got);
    EXPECT_EQ(got, std::vector<std::uint32_t>{42});
    // Just outside the box but within reach of the end plate at z = 0.
    grid.query(m, {0.1, 0.1, -0.02}, 0.03, got);
    EXPECT_GT(got.size(), 1u);
}

TEST(MeshGrid, QueryDoesNotAllocateWithCapacity) {
    const TriangleMesh m = drum();
    MeshGrid grid;
    grid.build(m, 0.03);
    std::vector<std::uint32_t> got;
    got.reserve(1024);
    const auto* data = got.data();
    for (int k = 0; k < 100; ++k) {
        got.clear();
        grid.query(m, {0.45 * std::cos(k * 0.1), 0.45 * std::sin(k * 0.1), 0.01}, 0.05, got);
    }
    EXPECT_EQ(got.data(), data);
    EXPECT_EQ(got.capacity(), 1024u);
}

// Memory for a 1 m x 0.5 m drum with 15 mm cells: cells cover only the mesh
// box (67 x 67 x 34 = 153 k cells, 0.6 MB of offsets) and, thanks to the
// plane test, the references stay below one per cell (0.4 measured).
TEST(MeshGrid, MemoryIsBoundedForAMillSizedDrum) {
    TriangleMesh m = test::cylinder(0.5, 0.5, 360, 0);
    m.append(test::fan_square(0.5, 0.0, 1));
    m.append(test::fan_square(0.5, 0.5, 2));
    MeshGrid grid;
    grid.build(m, 0.015);
    EXPECT_EQ(grid.n_cells(), 67u * 67u * 34u);
    EXPECT_LT(grid.n_entries(), grid.n_cells());
    // A tiny cell on the same mesh hits the 4 M cell cap instead of 37 G cells.
    MeshGrid fine;
    fine.build(m, 1e-5);
    EXPECT_LE(fine.n_cells(), 4u * 1024u * 1024u);
    EXPECT_GT(fine.cell_size(), 1e-5);
}

TEST(MeshGrid, EmptyMeshAndBadCell) {
    MeshGrid grid;
    const TriangleMesh none;
    grid.build(none, 0.01);
    EXPECT_TRUE(grid.empty());
    std::vector<std::uint32_t> got;
    grid.query(none, {0, 0, 0}, 1.0, got);
    EXPECT_TRUE(got.empty());
    EXPECT_THROW(grid.build(drum(), 0.0), Error);
}

} // namespace
} // namespace ms::dem
