// A wear step of the liner (mill/liner_wear.hpp): every profile edge of the
// worn ring lies parallel to its old position, moved into the liner by the
// depth asked for it (exactly at the lifters' corners, to the cosine of half
// a liner facet's angle between the nearly parallel facets); worn 2 mm off
// its top face a lifter is 2 mm lower; a step deeper than a face is refused,
// and so is a ring that is not an extrusion.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "common/error.hpp"
#include "mill/liner_wear.hpp"
#include "mill/mill_measure.hpp"
#include "mill/mill_mesh.hpp"

namespace ms::mill {
namespace {

TEST(LinerWear, EveryEdgeMovesIntoTheLinerByItsDepth) {
    const MillGeometrySpec spec; // SetupD100
    const MillMesh mesh = build_mill_mesh(spec, 0);
    std::vector<double> depth(mesh.ring.n_triangles());
    for (std::size_t t = 0; t < depth.size(); ++t) {
        const std::string& g = mesh.group_names[mesh.ring.triangle_group[t]];
        depth[t] = g.ends_with("_FF")   ? 1.0e-3
                   : g.ends_with("_TF") ? 0.6e-3
                   : g.ends_with("_BF") ? 0.3e-3
                                        : 0.5e-3;
    }
    const WornRing worn = wear_ring(mesh.ring, depth);
    double worst_corner = 0, worst_facet = 0;
    for (std::size_t t = 0; t < depth.size(); ++t) {
        const auto& tr = mesh.ring.triangles[t];
        const Vec3 a = mesh.ring.vertices[tr[0]], b = mesh.ring.vertices[tr[1]],
                   c = mesh.ring.vertices[tr[2]];
        const Vec3 n = normalized(cross(b - a, c - a));
        const std::string& g = mesh.group_names[mesh.ring.triangle_group[t]];
        double& worst = g.ends_with("_AL") ? worst_facet : worst_corner;
        for (int k = 0; k < 3; ++k)
            worst = std::max(
                worst, std::abs(dot(worn.ring.vertices[tr[static_cast<std::size_t>(k)]] - a, n) + depth[t]));
    }
    RecordProperty("corner_offset_error_m", fmt::format("{:.3e}", worst_corner));
    RecordProperty("facet_offset_error_m", fmt::format("{:.3e}", worst_facet));
    // BF, TF, FF: both edges at every corner offset exactly (round-off)
    EXPECT_LT(worst_corner, 1e-12);
    // the liner's facets meet at 0.8 deg: a shared point moves along their mean normal,
    // off each facet by d (1 - cos 0.4 deg) = 1.2e-8 m at 0.5 mm
    EXPECT_LT(worst_facet, 0.5e-3 * (1 - std::cos(0.5 * kPi / 180)));
    EXPECT_NEAR(worn.max_vertex_move_m, 1.0e-3 / std::cos(30 * kPi / 180), 1.0e-3); // an obtuse FF corner
}

TEST(LinerWear, TopFaceWornTwoMillimetresLowersTheLifterByTwo) {
    const MillGeometrySpec spec;
    MillMesh mesh = build_mill_mesh(spec, 0);
    std::vector<double> depth(mesh.ring.n_triangles(), 0.0);
    for (std::size_t t = 0; t < depth.size(); ++t)
        if (mesh.group_names[mesh.ring.triangle_group[t]].ends_with("_TF")) depth[t] = 2e-3;
    const MeasuredAngles before = measure_face_angles(mesh, 0);
    mesh.ring = wear_ring(mesh.ring, depth).ring;
    const MeasuredAngles after = measure_face_angles(mesh, 0);
    EXPECT_NEAR(after.height_m, before.height_m - 2e-3, 1e-12);
    EXPECT_NEAR(after.front_face_angle_deg, before.front_face_angle_deg, 1e-9); // the faces only shortened
}

TEST(LinerWear, RefusesAStepDeeperThanAFaceAndARingThatIsNoExtrusion) {
    const MillGeometrySpec spec;
    const MillMesh mesh = build_mill_mesh(spec, 0);
    std::vector<double> depth(mesh.ring.n_triangles(), 0.0);
    for (std::size_t t = 0; t < depth.size(); ++t)
        if (mesh.group_names[mesh.ring.triangle_group[t]].ends_with("_TF"))
            depth[t] = 0.05; // > the 28 mm top
    EXPECT_THROW(wear_ring(mesh.ring, depth), Error);
    dem::TriangleMesh tilted = mesh.ring;
    tilted.vertices[1].x += 0.01; // one end of the extrusion moved: a face no longer parallel to z
    EXPECT_THROW(wear_ring(tilted, std::vector<double>(tilted.n_triangles(), 0.0)), Error);
}

} // namespace
} // namespace ms::mill
