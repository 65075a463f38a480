// The edge-contact meter (issue 18, item 4): which ring triangles border
// another sheet, and a ball resting on the BF/TF edge of a lifter at rest,
// in the wedge between the two faces, gravity along the edge's bisector. The
// engine gives it one edge contact, credited to the back face (the sheet
// first in the profile; docs/walls.md): the sheets' forces add up to its
// weight, all of it on the BF, and the meter counts all of the BF's force as
// from a shared edge. A ball straight above the corner rests on the top face
// (its centre is within the TF's prism: a face contact, which outranks the
// BF's edge contact at the same point) and loads the TF alone.
#include <cmath>

#include <gtest/gtest.h>

#include "../dem/verification_util.hpp"
#include "mill/mill_mesh.hpp"
#include "sensors/edge_contacts.hpp"

namespace ms::sensors {
namespace {

using namespace ms::dem;
using namespace ms::dem::verify;

/// The mesh's ring alone as the world's walls (its groups keep the mesh's ids), with a ball and a
/// liner material; returns the ball material.
MaterialId add_ring(World& w, const mill::MillMesh& mesh) {
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    w.materials.set_interaction(ball, ball, interaction(0.5, 0.5, 0.4));
    w.materials.set_interaction(ball, liner, interaction(0.5, 0.5, 0.4));
    Wall ring;
    ring.name = "ring";
    ring.material = liner;
    ring.mesh = mesh.ring;
    w.add_wall(std::move(ring));
    for (std::size_t g = 0; g < mesh.group_names.size(); ++g)
        if (mesh.group_wall[g] == 0) w.add_group(mesh.group_names[g], 0);
    return ball;
}

TEST(EdgeContacts, OnlyTheSheetsBoundariesAreShared) {
    const mill::MillGeometrySpec spec; // SetupD100
    const mill::MillMesh mesh = mill::build_mill_mesh(spec, 0);
    const EdgeContactMeter meter(mesh, 0);
    const auto& m = mesh.ring;
    const double R = 0.5 * spec.diameter_m, h = spec.lifter.height_m;
    int shared_edges = 0, top_corner_edges = 0;
    for (std::size_t t = 0; t < m.n_triangles(); ++t)
        for (int k = 0; k < 3; ++k) {
            if (!((meter.shared_mask(t) >> k) & 1u)) continue;
            ++shared_edges;
            const Vec3& a = m.vertices[m.triangles[t][static_cast<std::size_t>(k)]];
            const Vec3& b = m.vertices[m.triangles[t][static_cast<std::size_t>((k + 1) % 3)]];
            // a shared edge runs along the drum axis (the profile's corners), never across a sheet
            EXPECT_NEAR(a.x, b.x, 1e-12);
            EXPECT_NEAR(a.y, b.y, 1e-12);
            if (std::abs(std::hypot(a.x, a.y) - (R - h)) < 1e-9) ++top_corner_edges;
        }
    EXPECT_GT(shared_edges, 0);
    // the BF/TF corner (the only one at R - h: the flat top's far end lies further out), seen
    // from the two triangles that share it, at every axial segment of the mesh
    EXPECT_EQ(top_corner_edges % (2 * spec.n_lifters), 0);
    EXPECT_GT(top_corner_edges, 0);
}

TEST(EdgeContacts, ABallOnTheBackAndTopFacesEdgeLoadsTheBackFaceOnly) {
    const SingleThread one_thread;
    mill::MillGeometrySpec spec;
    spec.first_lifter_back_face_deg = 270; // lifter 0 at the bottom, its top face up
    const mill::MillMesh mesh = mill::build_mill_mesh(spec, 0);
    World w;
    const MaterialId ball = add_ring(w, mesh);
    const double R = 0.5 * spec.diameter_m, h = spec.lifter.height_m, r = 0.0055;
    const double weight = sphere_mass(r, kBall.rho) * 9.81;
    const double d0 = hertz_static_overlap(weight, e_star_of(kBall, kLiner), r);
    // the BF/TF corner is the line x = 0, y = -(R - h); the BF faces -x, the TF +y: the ball in the
    // wedge on their bisector (-1, 1)/sqrt 2, mid-length, gravity along minus the bisector
    const Vec3 bis = normalized(Vec3{-1, 1, 0});
    w.particles.add(Vec3{0, -(R - h), 0.5 * spec.length_m} + bis * (r - d0), {}, {}, r, kBall.rho, ball);
    EngineSettings es;
    es.gravity = bis * -9.81;
    w.setup(es);
    w.step();
    const GroupId bf = mesh.lifter_group(0, mill::LifterFace::BF),
                  tf = mesh.lifter_group(0, mill::LifterFace::TF);
    Vec3 total{};
    for (const GroupLoad& L : w.group_loads())
        total += L.force;
    EXPECT_NEAR(-dot(total, bis), weight, 1e-3 * weight); // one contact carrying the weight
    EXPECT_NEAR(-dot(w.group_loads()[bf].force, bis), weight, 1e-3 * weight);
    EXPECT_EQ(w.group_loads()[tf].contacts, 0u);
    EXPECT_EQ(w.group_loads()[bf].contacts, 1u);

    EdgeContactMeter meter(mesh, 0);
    meter.sample(w);
    const auto j = meter.to_json();
    EXPECT_DOUBLE_EQ(j["BF"]["edge_force_share"].get<double>(), 1.0);
    EXPECT_NEAR(j["BF"]["edge_torque_share"].get<double>(), 1.0, 1e-12);
    EXPECT_TRUE(j["TF"]["edge_force_share"].is_null()); // no contact on the top face

    // straight above the corner, gravity down: the top face's contact, not an edge's
    World w2;
    const MaterialId ball2 = add_ring(w2, mesh);
    w2.particles.add({0, -(R - h) + r - d0, 0.5 * spec.length_m}, {}, {}, r, kBall.rho, ball2);
    EngineSettings es2;
    es2.gravity = {0, -9.81, 0};
    w2.setup(es2);
    w2.step();
    EXPECT_NEAR(-w2.group_loads()[tf].force.y, weight, 1e-3 * weight);
    EXPECT_EQ(w2.group_loads()[bf].contacts, 0u);
}

} // namespace
} // namespace ms::sensors
