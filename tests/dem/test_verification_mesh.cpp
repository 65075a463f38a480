// Verification: a sphere at rest on a triangulated plane gets the one contact
// force the smooth plane would give, wherever it sits: on a face, on a shared
// edge (two triangles), on a shared vertex (six triangles). Issue 2, items 4, 9.
//
// Closed form: a sphere of weight m g resting on a plane carries Fn = m g, at
// the Hertz overlap d0 = (3 m g / (4 E* sqrt(r)))^(2/3). Note that at static
// equilibrium any count of contacts sums to m g, so the test places the
// sphere at d0 and reads the force on the FIRST step (a double-counted edge
// would give 2 m g, a vertex up to 6 m g), then lets it settle and checks
// that the equilibrium overlap is d0 (double counting would settle higher, at
// d0 k^(-2/3)) and that exactly one contact is active.
// 0.1 %: the criterion; one step of motion from the exact
// equilibrium changes the force by far less (the sphere is at rest).
#include <gtest/gtest.h>

#include "verification_util.hpp"

namespace ms::dem::verify {
namespace {

constexpr double kG = 9.81;

struct SpotCase {
    const char* name;
    double x, z; // foot point of the sphere on the plane, in units of the cell size h
};

class MeshRest : public ::testing::TestWithParam<SpotCase> {};

TEST_P(MeshRest, OneContactCarryingTheWeight) {
    const SingleThread one_thread;
    const SpotCase spot = GetParam();
    World w;
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    w.materials.set_interaction(ball, ball, interaction(0.5, 0.5, 0.4));
    w.materials.set_interaction(ball, liner, interaction(0.5, 0.5, 0.4));
    const int cells = 8;
    const double half = 0.04, h = 2 * half / cells; // 10 mm cells, sphere radius 5 mm
    add_mesh_wall(w, "floor", liner, triangulated_square(half, cells, 0.0, 0));
    const double r = 0.005, m = sphere_mass(r, kBall.rho), weight = m * kG;
    const double d0 = hertz_static_overlap(weight, e_star_of(kBall, kLiner), r);
    w.particles.add({spot.x * h, r - d0, spot.z * h}, {}, {}, r, kBall.rho, ball);
    EngineSettings es;
    es.gravity = {0, -kG, 0};
    w.setup(es);
    const GroupId g = w.group_id("floor");

    w.step();
    RecordProperty("first_step_force_rel_err", sci(rel_err(-w.group_loads()[g].force.y, weight)));
    EXPECT_EQ(w.group_loads()[g].contacts, 1u);
    EXPECT_LT(rel_err(-w.group_loads()[g].force.y, weight), 1e-3)
        << "first-step force " << -w.group_loads()[g].force.y / weight << " m g";

    w.run_steps(3000);
    const GroupLoad& load = w.group_loads()[g];
    EXPECT_EQ(load.contacts, 1u);
    EXPECT_LT(rel_err(-load.force.y, weight), 1e-3) << "settled force " << -load.force.y / weight << " m g";
    EXPECT_LT(std::abs(load.force.x) + std::abs(load.force.z), 1e-6 * weight);
    const double overlap = r - w.particles.pos[0].y;
    RecordProperty("settled_force_rel_err", sci(rel_err(-load.force.y, weight)));
    RecordProperty("overlap_rel_err", sci(rel_err(overlap, d0)));
    EXPECT_LT(rel_err(overlap, d0), 5e-3) << "settled overlap " << overlap << " vs smooth plane " << d0;
    // the sphere stays on its spot: no spurious tangential push from the edges
    EXPECT_LT(std::abs(w.particles.pos[0].x - spot.x * h) + std::abs(w.particles.pos[0].z - spot.z * h),
              1e-7);
}

INSTANTIATE_TEST_SUITE_P(VerificationMesh, MeshRest,
                         ::testing::Values(SpotCase{"Face", 0.25, 0.25}, SpotCase{"SharedVertex", 0.0, 0.0},
                                           SpotCase{"SharedAxisEdge", 0.0, 0.5},
                                           SpotCase{"SharedDiagonalEdge", 0.5, 0.5}),
                         [](const auto& tp) { return std::string(tp.param.name); });

} // namespace
} // namespace ms::dem::verify
