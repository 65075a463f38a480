// Topology check of wall meshes (dem::mesh_boundary_edges): a liner with a
// hole lets particles escape, so a user STL must be closed except where the
// covers close it. Shapes are built in code; the counts are exact (each quad
// is two triangles, each open facet loses its edges to the boundary).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "../dem/mesh_shapes.hpp"
#include "common/error.hpp"
#include "dem/mesh_check.hpp"
#include "dem/stl.hpp"

using namespace ms;
using namespace ms::dem;

namespace {

/// Unit cube [0, 1]^3 as 12 triangles, normals inward (particles inside).
TriangleMesh closed_box() {
    TriangleMesh m;
    const Vec3 p[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                       {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    test::add_quad(m, p[0], p[1], p[2], p[3], 0); // z = 0, normal +z
    test::add_quad(m, p[4], p[7], p[6], p[5], 0); // z = 1, normal -z
    test::add_quad(m, p[0], p[4], p[5], p[1], 0); // y = 0, normal +y
    test::add_quad(m, p[3], p[2], p[6], p[7], 0); // y = 1, normal -y
    test::add_quad(m, p[0], p[3], p[7], p[4], 0); // x = 0, normal +x
    test::add_quad(m, p[1], p[5], p[6], p[2], 0); // x = 1, normal -x
    return m;
}

TriangleMesh without_triangle(const TriangleMesh& m, std::size_t drop) {
    TriangleMesh out;
    for (std::size_t t = 0; t < m.n_triangles(); ++t)
        if (t != drop) {
            const auto& tri = m.triangles[t];
            out.add_triangle(m.vertices[tri[0]], m.vertices[tri[1]], m.vertices[tri[2]], m.triangle_group[t]);
        }
    return out;
}

} // namespace

TEST(ValidationMesh, ClosedBoxHasNoBoundaryEdges) {
    const MeshEdgeReport r = mesh_boundary_edges(closed_box(), 1e-9);
    EXPECT_EQ(r.welded_vertices, 8u);
    EXPECT_EQ(r.edges, 18u); // Euler: V - E + F = 2 with V = 8, F = 12
    EXPECT_TRUE(r.closed());
    EXPECT_TRUE(r.misoriented.empty());
    EXPECT_EQ(describe_edges(r.boundary, "boundary"), "no boundary edges");
}

TEST(ValidationMesh, MissingTriangleLeavesAHoleOfThreeEdges) {
    const MeshEdgeReport r = mesh_boundary_edges(without_triangle(closed_box(), 4), 1e-9);
    ASSERT_EQ(r.boundary.size(), 3u);
    EXPECT_FALSE(r.closed());
    EXPECT_EQ(describe_edges(r.boundary, "boundary"),
              "3 boundary edges, the first from (0, 0, 1) to (1, 0, 1) in triangle 4");
}

TEST(ValidationMesh, DoubledFaceIsNonManifoldAndFlippedFaceMisoriented) {
    TriangleMesh doubled = closed_box();
    doubled.add_triangle({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, 0); // the first triangle again
    const MeshEdgeReport r = mesh_boundary_edges(doubled, 1e-9);
    EXPECT_EQ(r.non_manifold.size(), 3u);
    EXPECT_TRUE(r.boundary.empty());

    TriangleMesh flipped = without_triangle(closed_box(), 0);
    flipped.add_triangle({0, 0, 0}, {1, 1, 0}, {1, 0, 0}, 0); // wound the other way
    const MeshEdgeReport f = mesh_boundary_edges(flipped, 1e-9);
    EXPECT_TRUE(f.closed());
    EXPECT_EQ(f.misoriented.size(), 3u);
}

// Binary STL stores floats: after a write/read the shared corners of
// neighbouring triangles are still bit-identical, and a tolerance of 1e-6 m
// welds them even after an offset that rounds differently per triangle.
TEST(ValidationMesh, WeldsWithinTolerance) {
    TriangleMesh m = closed_box();
    for (std::size_t v = 0; v < m.vertices.size(); ++v)
        m.vertices[v] += Vec3{1, 1, 1} * (1e-8 * static_cast<double>(v % 3)); // per-copy jitter << tol
    EXPECT_TRUE(mesh_boundary_edges(m, 1e-6).closed());
    EXPECT_FALSE(mesh_boundary_edges(m, 1e-9).closed()); // below the jitter nothing welds
    const std::string p =
        (std::filesystem::temp_directory_path() / ("ms_vmesh_" + std::to_string(::getpid()) + ".stl"))
            .string();
    write_stl_binary(p, closed_box(), "box");
    const MeshEdgeReport r = mesh_boundary_edges(read_stl(p, 0), 1e-9);
    std::filesystem::remove(p);
    EXPECT_TRUE(r.closed());
}

// A drum liner is open at its two ends, where the covers close it: those rim
// edges are expected; an edge anywhere else is a hole.
TEST(ValidationMesh, LinerRimInTheCoverPlanesIsIgnoredAHoleIsNot) {
    const double len = 0.06;
    const TriangleMesh liner = test::cylinder(0.4725, len, 48);
    const std::vector<Plane> covers = {{{0, 0, 0}, {0, 0, 1}, 0}, {{0, 0, len}, {0, 0, -1}, 0}};
    const MeshEdgeReport whole = mesh_boundary_edges(liner, 1e-9);
    EXPECT_EQ(whole.boundary.size(), 2u * 48); // both rims
    EXPECT_TRUE(boundary_edges_off_planes(whole.boundary, covers, 1e-9).empty());

    const MeshEdgeReport holed = mesh_boundary_edges(without_triangle(liner, 10), 1e-9);
    const auto holes = boundary_edges_off_planes(holed.boundary, covers, 1e-9);
    // The triangle's vertical edge and the quad's diagonal; its third edge is on the rim.
    ASSERT_EQ(holes.size(), 2u);
    EXPECT_EQ(holes[0].uses, 1u);
}

TEST(ValidationMesh, BadArguments) {
    EXPECT_THROW(mesh_boundary_edges(closed_box(), 0.0), Error);
    TriangleMesh bad = closed_box();
    bad.vertices[3].x = std::nan("");
    EXPECT_THROW(mesh_boundary_edges(bad, 1e-9), Error);
}

// The shipped drum's lifters are separate boxes pushed 1 mm into the shell,
// not welded to it: their base edges are boundary edges, but they lie behind
// the liner (radius > R = 100 mm), where no particle is. A caller that makes
// holes an error must therefore look only at edges the particles can reach
// (this is why the check is a separate function and not part of read_stl).
TEST(ValidationMesh, ShippedDrumHasOnlyBoundaryEdgesBehindTheShell) {
    const TriangleMesh drum =
        read_stl(std::string(MILLSENSE_SOURCE_DIR) + "/cases/rotating-drum-small.stl", 0, 1e-3);
    const std::vector<Plane> covers = {{{0, 0, 0}, {0, 0, 1}, 0}, {{0, 0, 0.04}, {0, 0, -1}, 0}};
    const MeshEdgeReport r = mesh_boundary_edges(drum, 1e-9);
    const auto off = boundary_edges_off_planes(r.boundary, covers, 1e-9);
    EXPECT_EQ(off.size(), 8u); // the two open vertical base edges of each of the 4 lifters
    for (const MeshEdge& e : off) {
        EXPECT_GT(std::hypot(e.a.x, e.a.y), 0.1);
        EXPECT_GT(std::hypot(e.b.x, e.b.y), 0.1);
    }
}
