// Neighbour search edge cases: a particle flung far from the others must not
// make the cell grid ask for memory without bound, and the contacts near the
// origin must come out exactly as without it; a mesh spinning under sliding
// spheres (rebuilds on a whole skin of motion in its frame) misses no contact,
// and neither do projectiles shot through resting spheres nor pairs closing
// head-on (the two largest moves since the build sum to less than the skin).
#include <gtest/gtest.h>

#include "dem/triangle_contact.hpp"
#include "verification_util.hpp"

namespace ms::dem::verify {
namespace {

/// Pairs that overlap now, by brute force over all pairs (what the lists
/// must never miss).
std::size_t touching_pairs(const Particles& p) {
    std::size_t touching = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j)
            touching +=
                norm2(p.pos[i] - p.pos[j]) < (p.radius[i] + p.radius[j]) * (p.radius[i] + p.radius[j]);
    return touching;
}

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

// The wall-candidate lists hold the triangles within r + skin of each sphere
// at the build, in the mesh's body frame, and are rebuilt only when a sphere
// has moved a whole skin in that frame (half a skin in the world frame, for
// pairs). Spheres resting on a frictionless floor spinning about its normal
// at 60 rad/s stay put in the world while the floor slides under them at up
// to 2.4 m/s: only the body-frame rule can trigger a rebuild. Every step,
// each sphere's "touches the mesh" (brute force over all triangles) must
// equal "holds an active wall contact"; a rule that waited far too long (4
// skins, tried by hand) loses contacts of the outer spheres and fails here.
TEST(NeighborList, SpinningMeshMissesNoContactBetweenRebuilds) {
    const SingleThread one_thread;
    World w;
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    w.materials.set_interaction(ball, ball, interaction(0.5, 0, 0));
    w.materials.set_interaction(ball, liner, interaction(0.5, 0, 0));
    Kinematics spin;
    spin.axis_dir = {0, 1, 0};
    spin.omega_rad_s = 60;
    const std::size_t wi = add_mesh_wall(w, "floor", liner, triangulated_square(0.05, 8, 0, 0), spin);
    const double r = 0.004;
    for (int i = -4; i <= 4; ++i)
        for (int k = -4; k <= 4; ++k)
            if (i * i + k * k <= 16)
                w.particles.add({0.01 * i, 0.99 * r, 0.01 * k}, {}, {}, r, kBall.rho, ball);
    EngineSettings es;
    es.gravity = {0, -9.81, 0};
    w.setup(es);
    const TriangleMesh& mesh = w.walls[wi].mesh;
    std::size_t touching_steps = 0;
    const std::uint64_t rebuilds0 = w.rebuild_count();
    for (int step = 0; step < 4000; ++step) {
        w.step();
        const WallPose pose = w.walls[wi].pose_at(w.time());
        for (std::size_t i = 0; i < w.particles.size(); ++i) {
            const Vec3 pb = pose.to_body(w.particles.pos[i]);
            bool touches = false;
            for (const auto& t : mesh.triangles)
                touches = touches || closest_point_on_triangle(pb, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                                               mesh.vertices[t[2]])
                                             .dist2 < r * r;
            bool contact = false;
            for (int q = 0; q < kWallSlots; ++q)
                contact = contact || w.wall_slots(i)[q].active;
            ASSERT_EQ(touches, contact) << "sphere slot " << i << " at step " << w.step_count();
            touching_steps += touches;
        }
    }
    EXPECT_GT(touching_steps, 4000u * 20u);          // most spheres have landed and slide on the floor
    EXPECT_LT(w.rebuild_count() - rebuilds0, 4000u); // lists are kept over several steps
}

// Pair lists are rebuilt once a particle has moved half a skin since the
// build (a missing pair needs |dx_i| + |dx_j| > skin to touch). A lattice of
// resting spheres is shot through by projectiles at 2-6 m/s from six
// directions, and eight pairs meet head on at 5 m/s each, their gaps a
// fraction of the skin apart so that, whatever the rebuild phase, some close
// the last skin between two rebuilds. Every step the contacts the engine holds
// must equal the overlapping pairs by brute force; elastic and frictionless,
// so a contact carries a force while it overlaps. A rule on a whole skin of
// the largest move (tried by hand) misses contacts here at step 501.
// (A rule on the sum of the two largest moves also passes, but on the
// cataracting SetupD100 load it rebuilt 281 times in 1500 steps against 285:
// many balls fly at once, so it was not kept.)
// Pairs closing head-on are the case the rebuild test must catch: each of the
// two moves less than a skin while together they close it.
TEST(NeighborList, TwoLargestMovesRuleMissesNoPairContact) {
    const SingleThread one_thread;
    World w;
    const MaterialId ball = add_material(w, kBall);
    w.materials.set_interaction(ball, ball, interaction(1.0, 0, 0));
    const double r = 0.004, a = 0.012; // lattice spacing: 4 mm gaps
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            for (int k = 0; k < 4; ++k)
                w.particles.add({a * i, a * j, a * k}, {}, {}, r, kBall.rho, ball);
    const Vec3 c{1.5 * a, 1.5 * a, 1.5 * a};
    const Vec3 dirs[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0.6, 0, 0.8}, {0, -0.8, 0.6}};
    for (int q = 0; q < 6; ++q) {
        // start 3 cm outside, aimed slightly off the lattice rows so the hits are glancing
        const Vec3 start = c - dirs[q] * 0.06 + Vec3{0.001 * q, 0.0015 * q, -0.001 * q};
        w.particles.add(start, dirs[q] * (2.0 + 0.8 * q), {}, r, kBall.rho, ball);
    }
    // head-on pairs whose gaps differ by a fraction of the skin: whatever the
    // rebuild phase, some of them close the last skin between two rebuilds
    for (int q = 0; q < 8; ++q) {
        const double x0 = 0.1 + 0.0002 * q, y = 0.2 + 0.03 * q;
        w.particles.add({-x0, y, 0}, {5, 0, 0}, {}, r, kBall.rho, ball);
        w.particles.add({x0, y, 0.002}, {-5, 0, 0}, {}, r, kBall.rho, ball);
    }
    EngineSettings es;
    es.gravity = {0, 0, 0};
    w.setup(es);
    std::size_t contact_steps = 0;
    const Particles& p = w.particles;
    for (int step = 0; step < 1500; ++step) {
        w.step();
        const std::size_t touching = touching_pairs(p);
        ASSERT_EQ(w.pair_contact_count(), touching) << "at step " << w.step_count();
        contact_steps += touching;
    }
    EXPECT_GT(contact_steps, 100u); // the projectiles did hit
    EXPECT_LT(w.rebuild_count(), 1500u);
}

// One fast ball among resting ones: the two largest moves are its own and
// zero, so the lists are rebuilt when it has moved a whole skin, not half of
// one (the usual test, which rebuilt a cataracting charge for its single
// fastest ball). Every contact it makes is still found (pair_contact_count
// against all pairs at every step).
TEST(NeighborList, ALoneFastBallRebuildsOncePerSkinItMoves) {
    const SingleThread one_thread;
    World w;
    const MaterialId ball = add_material(w, kBall);
    // e = 1: no damping, so a contact's force is zero only when it has ended
    w.materials.set_interaction(ball, ball, interaction(1.0, 0, 0));
    const double r = 0.004;
    for (int i = 0; i < 10; ++i) // a row of resting balls 2 mm apart along x
        w.particles.add({0.01 * i, 0, 0}, {}, {}, r, kBall.rho, ball);
    const double v = 3.0;
    w.particles.add({-0.05, 0.0079, 0}, {v, 0, 0}, {}, r, kBall.rho, ball); // grazes the row: 0.1 mm overlap
    EngineSettings es;
    es.gravity = {0, 0, 0};
    es.skin_fraction = 0.4;
    w.setup(es);
    const std::uint64_t before = w.rebuild_count();
    const int steps = 2000;
    const Particles& p = w.particles;
    std::size_t contact_steps = 0;
    for (int s = 0; s < steps; ++s) {
        w.step();
        const std::size_t touching = touching_pairs(p);
        ASSERT_EQ(w.pair_contact_count(), touching) << "at step " << w.step_count();
        contact_steps += touching;
    }
    EXPECT_GT(contact_steps, 0u) << "the ball grazes the row";
    // moved in all: v t; one rebuild per skin it moves (its speed barely
    // changes in the grazing contacts), where half a skin gave twice as many
    const double skin = 0.4 * r, moved = v * w.dt() * steps;
    const auto rebuilds = static_cast<double>(w.rebuild_count() - before);
    EXPECT_NEAR(rebuilds, moved / skin, 0.1 * moved / skin + 1) << "moved " << moved << " m, skin " << skin;
}

// The spatial sort only renumbers the particles: with it at every rebuild or
// never, 400 balls tumbling in a turning box (friction, EPSD rolling) must
// follow the same trajectories but for round-off. The history of a pair is
// stored from its lower slot's side, and a sort that swaps the two slots must
// turn it round; copied unchanged, sticking friction reversed at such sorts.
TEST(NeighborList, SpatialSortLeavesThePhysicsAlone) {
    const SingleThread one_thread;
    auto run = [](int sort_every) {
        World w;
        build_dense_scene(w, false);
        EngineSettings es;
        es.gravity = {0, -9.81, 0};
        es.rolling = RollingModel::EPSD;
        es.sort_every_rebuilds = sort_every;
        w.setup(es);
        w.run_steps(3000);
        std::vector<Vec3> pos(w.particles.size());
        for (std::size_t i = 0; i < w.particles.size(); ++i)
            pos[w.particles.id[i]] = w.particles.pos[i];
        return std::make_pair(pos, w.rebuild_count());
    };
    const auto [never, rebuilds] = run(0);
    const auto [always, rebuilds_sorted] = run(1);
    double worst = 0;
    for (std::size_t k = 0; k < never.size(); ++k)
        worst = std::max(worst, norm(never[k] - always[k]));
    EXPECT_EQ(rebuilds, rebuilds_sorted);
    // measured 1.9e-11 m after 3000 steps (0.2 s); the reversed springs moved balls by 3.7 mm
    EXPECT_LT(worst, 1e-8);
}

// Two balls shuttle between two planes 0.5 mm beyond them and hit each other
// again every few milliseconds (linear hysteretic model, e = 0.9, elastic
// walls, no gravity, no friction), never parting by more than the skin, so
// the pair stays in the list. A third ball flies off at 40 m/s: it moves
// more than half a skin every step, so the lists are rebuilt every step and
// every pair contact ends on a rebuild step. Every impact must rebound with
// e: a contact ending on a rebuild step used to keep its history (the
// Walton-Braun maximum overlap), and the next impact then started on the
// unloading branch and came out nearly elastic.
TEST(NeighborList, EveryReimpactStartsFromAnEmptyHistory) {
    const SingleThread one_thread;
    World w;
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    w.materials.set_interaction(ball, ball, interaction(0.9, 0, 0));
    w.materials.set_interaction(ball, liner, interaction(1.0, 0, 0));
    const double r = 0.004;
    add_plane_wall(w, "ends", liner,
                   {{{-0.0087, 0, 0}, {1, 0, 0}, "x-"}, {{0.0087, 0, 0}, {-1, 0, 0}, "x+"}});
    w.particles.add({-0.0042, 0, 0}, {0.3, 0, 0}, {}, r, kBall.rho, ball);
    w.particles.add({0.0042, 0, 0}, {-0.2, 0, 0}, {}, r, kBall.rho, ball);
    w.particles.add({0, 0.05, 0}, {0, 40, 0}, {}, r, kBall.rho, ball);
    EngineSettings es;
    es.normal = NormalModel::LinearHysteretic;
    es.gravity = {0, 0, 0};
    w.setup(es);
    auto vn = [&] { // approach speed of the pair along x, by id
        const std::size_t a = slot_of(w.particles, 0), b = slot_of(w.particles, 1);
        return w.particles.vel[a].x - w.particles.vel[b].x;
    };
    int impacts = 0;
    double before = 0, worst = 0;
    std::size_t touching = 0;
    bool clean = true; // no wall contact during this pair contact: the rebound is the pair's alone
    for (int step = 0; step < 20000 && impacts < 40; ++step) {
        const double v = vn();
        w.step();
        const std::size_t now = w.pair_contact_count();
        if (!touching && now) before = v, clean = true;
        if (now && w.wall_contact_count() > 0) clean = false;
        if (touching && !now && clean) {
            worst = std::max(worst, std::abs(-vn() / before - 0.9));
            ++impacts;
        }
        touching = now;
    }
    EXPECT_GE(impacts, 20);
    // At the default step (t_c / 20 or so) entry and exit fall between steps:
    // measured within 2.3 % of e; the kept history gave e = 1.008 (10.8 %).
    EXPECT_LT(worst, 0.05);
}

// A ball resting on a floor of 0.5 mm triangles (r = 10 mm: hundreds of
// candidates within r + skin, 300 of them touching) stays on it: all of a
// wall's candidates go to the sphere-mesh contact, which keeps the nearest 64.
// (The force pass used to keep the 64 lowest triangle indices, all of them
// more than 1.3 r away here: the ball fell through.)
TEST(NeighborList, FineMeshWithHundredsOfCandidatesHoldsABall) {
    const SingleThread one_thread;
    World w;
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    w.materials.set_interaction(ball, ball, interaction(0.5, 0.5, 0.4));
    w.materials.set_interaction(ball, liner, interaction(0.5, 0.5, 0.4));
    add_mesh_wall(w, "floor", liner, triangulated_square(0.02, 80, 0, 0));
    const double r = 0.01;
    w.particles.add({0.0003, r, 0.0002}, {}, {}, r, kBall.rho, ball);
    EngineSettings es;
    es.gravity = {0, -9.81, 0};
    w.setup(es);
    w.run_steps(3000);
    const double d0 = hertz_static_overlap(sphere_mass(r, kBall.rho) * 9.81, e_star_of(kBall, kLiner), r);
    // at rest on the floor: the static Hertz overlap to 5 % (damped settling)
    EXPECT_NEAR(w.particles.pos[0].y, r - d0, 0.05 * d0);
    EXPECT_EQ(w.wall_contact_count(), 1u); // one contact where the smooth floor has one
}

} // namespace
} // namespace ms::dem::verify
