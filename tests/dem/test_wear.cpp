// The wear measures of a wall triangle (World::triangle_wear_sums) against
// closed forms: a ball launched sliding on a floor does friction work m v0^2 / 7
// on it before it rolls (Archard's mu F_N times the sliding distance v0^2 /
// (7 mu g)); a ball striking a plate head-on without gravity leaves
// m v^2 (1 + e^2) / 2 of normal work (its approach energy plus its rebound
// energy) and no shear work. The sums live in the checkpointed state.
#include <sstream>

#include <gtest/gtest.h>

#include "verification_util.hpp"

namespace ms::dem::verify {
namespace {

TriangleWear wear_of_wall(const World& w, std::size_t wall) {
    TriangleWear sum;
    for (const TriangleWear& t : w.triangle_wear_sums()[wall]) {
        sum.shear_j += t.shear_j;
        sum.impact_j += t.impact_j;
    }
    return sum;
}

TEST(Wear, ShearWorkOfABallSlidingIntoRollingIsMuTimesNormalForceTimesSlidingDistance) {
    const SingleThread one_thread;
    World w;
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    const double mu = 0.3, r = 0.005, v0 = 1.0, g = 9.81;
    w.materials.set_interaction(ball, liner, interaction(0.5, mu, mu));
    w.materials.set_interaction(ball, ball, interaction(0.5, mu, mu));
    const std::size_t floor = add_mesh_wall(w, "floor", liner, triangulated_square(0.5, 8, 0, 0));
    // resting at its static overlap: no impact at the start
    const double m = sphere_mass(r, kBall.rho);
    const double d0 = hertz_static_overlap(m * g, e_star_of(kBall, kLiner), r);
    w.particles.add({-0.2, r - d0, 0.01}, {v0, 0, 0}, {}, r, kBall.rho, ball);
    EngineSettings s;
    s.accumulate_triangle_forces = true;
    w.setup(s);
    const double t_slide = v0 / (3.5 * mu * g); // slip speed falls at (1 + 5/2) mu g
    w.run_steps(static_cast<std::uint64_t>(1.5 * t_slide / w.dt()));
    const TriangleWear sum = wear_of_wall(w, floor);
    const double expected = m * v0 * v0 / 7; // mu m g * v0^2 / (7 mu g)
    RecordProperty("shear_work_rel_err", sci(rel_err(sum.shear_j, expected)));
    RecordProperty("impact_work_over_shear", sci(sum.impact_j / sum.shear_j));
    // the stick phase after the slide adds the tangential spring's small
    // oscillations (|F_t . v_t| counts both their halves); 1 % bounds them
    EXPECT_NEAR(sum.shear_j, expected, 0.01 * expected);
    EXPECT_LT(sum.impact_j, 1e-3 * expected); // resting on it, no impact
    // the triangles under the path carry it, the others nothing
    std::size_t loaded = 0;
    for (const TriangleWear& t : w.triangle_wear_sums()[floor])
        loaded += t.shear_j > 0;
    EXPECT_GT(loaded, 0u);
    EXPECT_LT(loaded, w.walls[floor].mesh.n_triangles() / 4);
}

TEST(Wear, ImpactWorkOfAHeadOnStrikeIsApproachPlusReboundEnergy) {
    const SingleThread one_thread;
    World w;
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    const double e = 0.6, r = 0.005, v = 2.0;
    w.materials.set_interaction(ball, liner, interaction(e, 0.4, 0.4));
    w.materials.set_interaction(ball, ball, interaction(e, 0.4, 0.4));
    const std::size_t plate = add_mesh_wall(w, "plate", liner, triangulated_square(0.1, 4, 0, 0));
    w.particles.add({0.013, r + 0.001, 0.007}, {0, -v, 0}, {}, r, kBall.rho, ball);
    EngineSettings s = impact_settings(NormalModel::HertzMindlin, 2e-6);
    s.accumulate_triangle_forces = true;
    w.setup(s);
    w.run_steps(3000); // 0.5 ms to the plate, ~0.2 ms in contact
    ASSERT_EQ(w.wall_contact_count(), 0u);
    const double m = sphere_mass(r, kBall.rho);
    const double v_out = w.particles.vel[0].y;
    const TriangleWear sum = wear_of_wall(w, plate);
    // work-energy on each half of the impact: what the normal force took on
    // the way in (1/2 m v^2) and gave on the way out (1/2 m v_out^2); the
    // calibrated damping makes v_out = e v up to its 1 % calibration
    const double expected = 0.5 * m * (v * v + v_out * v_out);
    RecordProperty("impact_work_rel_err", sci(rel_err(sum.impact_j, expected)));
    EXPECT_NEAR(sum.impact_j, expected, 1e-3 * expected);
    EXPECT_NEAR(v_out / v, e, 0.01 * e);
    EXPECT_LT(sum.shear_j, 1e-9 * expected); // head-on: no tangential motion
}

TEST(Wear, SumsSurviveACheckpointAndReset) {
    const SingleThread one_thread;
    auto scene = [](World& w) {
        const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
        w.materials.set_interaction(ball, liner, interaction(0.5, 0.3, 0.3));
        w.materials.set_interaction(ball, ball, interaction(0.5, 0.3, 0.3));
        add_mesh_wall(w, "floor", liner, triangulated_square(0.5, 8, 0, 0));
        w.particles.add({-0.2, 0.0049, 0.01}, {1, 0, 0}, {}, 0.005, kBall.rho, ball);
        EngineSettings s;
        s.accumulate_triangle_forces = true;
        w.setup(s);
    };
    World a, b;
    scene(a);
    scene(b);
    a.run_steps(500);
    std::stringstream state;
    a.save_state(state);
    b.load_state(state);
    a.run_steps(300);
    b.run_steps(300);
    const TriangleWear wa = wear_of_wall(a, 0), wb = wear_of_wall(b, 0);
    EXPECT_GT(wa.shear_j, 0);
    EXPECT_EQ(wa.shear_j, wb.shear_j);
    EXPECT_EQ(wa.impact_j, wb.impact_j);
    a.reset_triangle_force_sums();
    EXPECT_EQ(wear_of_wall(a, 0).shear_j, 0);
}

} // namespace
} // namespace ms::dem::verify
