// Neighbour search edge cases: a particle flung far from the others must not
// make the cell grid ask for memory without bound, and the contacts near the
// origin must come out exactly as without it.
#include <gtest/gtest.h>

#include "verification_util.hpp"

namespace ms::dem::verify {
namespace {

/// Two spheres pressed together (overlap 0.1 mm) and, optionally, a third one
/// far away in all three directions. No gravity, no walls.
void pair_scene(World& w, bool with_stray) {
    const MaterialId ball = add_material(w, kBall);
    w.materials.set_interaction(ball, ball, interaction(0.5, 0.4, 0.3));
    w.particles.add({0, 0, 0}, {}, {}, 0.005, kBall.rho, ball);
    w.particles.add({0.0099, 0, 0}, {}, {}, 0.005, kBall.rho, ball);
    if (with_stray) w.particles.add({1e4, -2e4, 3e4}, {}, {}, 0.005, kBall.rho, ball);
    EngineSettings es;
    es.gravity = {0, 0, 0};
    w.setup(es);
}

// Before the cap, cells of the contact size (~1 cm) over a 40 km box were
// clamped to 1024 per axis: 1024^3 cell counters, 4 GB. Now the cells grow
// until there are at most max(4096, 8 n) of them: the step is instant.
TEST(NeighborList, StrayParticleNeitherExplodesTheGridNorChangesContacts) {
    World ref, stray;
    pair_scene(ref, false);
    pair_scene(stray, true);
    ref.run_steps(1);
    stray.run_steps(1);
    EXPECT_EQ(stray.pair_contact_count(), 1u);
    ref.run_steps(49);
    stray.run_steps(49);
    for (std::size_t i = 0; i < 2; ++i) {
        const std::size_t a = slot_of(ref.particles, static_cast<std::uint32_t>(i)),
                          b = slot_of(stray.particles, static_cast<std::uint32_t>(i));
        EXPECT_EQ(ref.particles.pos[a].x, stray.particles.pos[b].x) << i;
        EXPECT_EQ(ref.particles.vel[a].x, stray.particles.vel[b].x) << i;
    }
    EXPECT_GT(ref.particles.vel[slot_of(ref.particles, 1)].x, 0); // pushed apart
}

} // namespace
} // namespace ms::dem::verify
