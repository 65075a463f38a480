// Verification: thread-count determinism (issue 2, item 7) and the energy
// balance with a driven (rotating) wall (item 5).
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <sstream>

#include "dem/world_impl.hpp" // kParallelMin
#include "verification_util.hpp"

namespace ms::dem::verify {
namespace {

constexpr double kG = 9.81;

struct RunFingerprint {
    std::uint64_t state_hash;
    double dissipated_j, drive_work_j;
    std::vector<GroupLoad> loads;
};

RunFingerprint run_with_threads(int threads, bool with_mesh, int steps, bool large = false) {
    const int old = omp_get_max_threads();
    omp_set_num_threads(threads);
    World w;
    w.set_adaptive_threads(false); // exactly `threads` (the governor could use fewer)
    build_dense_scene(w, with_mesh, large);
    if (large) {
        EXPECT_GE(static_cast<long>(w.particles.size()), kParallelMin);
    }
    EngineSettings es;
    es.gravity = {0, -kG, 0};
    es.rolling = RollingModel::EPSD;
    es.sort_every_rebuilds = 3; // exercise the spatial sort too
    w.setup(es);
    w.run_steps(static_cast<std::uint64_t>(steps));
    omp_set_num_threads(old);
    return {hash_state(w.particles), w.energy().dissipated_j, w.energy().drive_work_j, w.group_loads()};
}

bool same_bits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// Bitwise identity (not a tolerance): every contact writes its own slot and
// every sum runs in a fixed order, so the thread count must not change a bit.
void expect_bitwise_identical(bool with_mesh, bool large = false, int steps = 2000) {
    const RunFingerprint one = run_with_threads(1, with_mesh, steps, large);
    const RunFingerprint two = run_with_threads(2, with_mesh, steps, large);
    EXPECT_EQ(one.state_hash, two.state_hash) << "particle states differ between 1 and 2 threads";
    EXPECT_TRUE(same_bits(one.dissipated_j, two.dissipated_j));
    EXPECT_TRUE(same_bits(one.drive_work_j, two.drive_work_j));
    ASSERT_EQ(one.loads.size(), two.loads.size());
    for (std::size_t g = 0; g < one.loads.size(); ++g) {
        EXPECT_TRUE(same_bits(one.loads[g].force.x, two.loads[g].force.x)) << "group " << g;
        EXPECT_TRUE(same_bits(one.loads[g].force.y, two.loads[g].force.y)) << "group " << g;
        EXPECT_TRUE(same_bits(one.loads[g].torque_axis, two.loads[g].torque_axis)) << "group " << g;
    }
    EXPECT_GT(one.drive_work_j, 0.0);
    if (with_mesh) {
        EXPECT_LT(one.loads.back().force.y, 0.0) << "nothing rests on the mesh floor"; // pushed down
    }
}

TEST(VerificationDeterminism, OneAndTwoThreadsBitwiseIdenticalPlanes) {
    expect_bitwise_identical(false);
}
TEST(VerificationDeterminism, OneAndTwoThreadsBitwiseIdenticalMesh) {
    expect_bitwise_identical(true);
}
// The scenes above are below kParallelMin and so run serially whatever the
// thread count; this one runs the parallel passes (pair kernel, gather with
// its scattered reverse-side writes, chunked accounting) on 2 threads.
TEST(VerificationDeterminism, OneAndTwoThreadsBitwiseIdenticalParallelPasses) {
    expect_bitwise_identical(false, true, 1000);
}
// The same on a turning triangle-mesh floor: the wall-contact pass, the
// wall-slot history and the per-group sums of a mill's liner, in parallel.
TEST(VerificationDeterminism, OneAndTwoThreadsBitwiseIdenticalParallelPassesMesh) {
    expect_bitwise_identical(true, true, 1000);
}

// Resume on the parallel paths: a state saved mid-run and loaded into a new
// World continues bit for bit, at 2 threads, across list rebuilds and sorts
// (the rebuild's swapped list buffers and the per-step velocity scratch are
// not state, and must not change a continuation).
TEST(VerificationDeterminism, ResumeBitwiseOnParallelPasses) {
    const int old = omp_get_max_threads();
    omp_set_num_threads(2);
    EngineSettings es;
    es.gravity = {0, -kG, 0};
    es.rolling = RollingModel::EPSD;
    es.sort_every_rebuilds = 3;
    World a;
    build_dense_scene(a, true, true);
    ASSERT_GE(static_cast<long>(a.particles.size()), kParallelMin);
    a.setup(es);
    a.run_steps(400);
    std::stringstream saved;
    a.save_state(saved);
    a.run_steps(400);
    World b;
    build_dense_scene(b, true, true);
    b.setup(es);
    b.load_state(saved);
    b.run_steps(400);
    omp_set_num_threads(old);
    EXPECT_GT(a.rebuild_count(), 2u) << "the continuation must cross list rebuilds";
    EXPECT_EQ(hash_state(a.particles), hash_state(b.particles));
    EXPECT_TRUE(same_bits(a.energy().dissipated_j, b.energy().dissipated_j));
    EXPECT_TRUE(same_bits(a.energy().drive_work_j, b.energy().drive_work_j));
}

// The thread governor changes the team size between steps: a run whose team
// alternates between 1 and 2 threads mid-run (across rebuilds and sorts)
// ends bit for bit where a run at 2 threads throughout does.
TEST(VerificationDeterminism, TeamSizeChangesBetweenStepsKeepTheBits) {
    const int old = omp_get_max_threads();
    EngineSettings es;
    es.gravity = {0, -kG, 0};
    es.rolling = RollingModel::EPSD;
    es.sort_every_rebuilds = 3;
    World a, b;
    for (World* w : {&a, &b}) {
        w->set_adaptive_threads(false);
        build_dense_scene(*w, true, true);
    }
    omp_set_num_threads(2);
    a.setup(es);
    a.run_steps(600);
    b.setup(es);
    for (int k = 0; k < 600; ++k) {
        omp_set_num_threads(1 + (k / 7) % 2); // World::step follows the new count
        b.step();
        EXPECT_EQ(b.team(), 1 + (k / 7) % 2);
    }
    omp_set_num_threads(old);
    EXPECT_GT(b.rebuild_count(), 2u);
    EXPECT_EQ(hash_state(a.particles), hash_state(b.particles));
    EXPECT_TRUE(same_bits(a.energy().dissipated_j, b.energy().dissipated_j));
    EXPECT_TRUE(same_bits(a.energy().drive_work_j, b.energy().drive_work_j));
}

// The per-phase timers: every phase is timed, none is negative, and they
// count every step; the rebuild phase is timed only when lists are rebuilt.
TEST(PhaseTimes, EveryStepAndPhaseCounted) {
    World w;
    build_dense_scene(w, true, false);
    EngineSettings es;
    es.gravity = {0, -kG, 0};
    w.setup(es);
    w.reset_phase_times();
    const auto rebuilds0 = w.rebuild_count();
    w.run_steps(300);
    const PhaseTimes& t = w.phase_times();
    EXPECT_EQ(t.steps, 300u);
    for (double s : {t.integrate_s, t.pairs_s, t.walls_s, t.accounting_s})
        EXPECT_GT(s, 0.0);
    EXPECT_GE(t.rebuild_s, 0.0);
    if (w.rebuild_count() > rebuilds0) {
        EXPECT_GT(t.rebuild_s, 0.0);
    }
    EXPECT_NEAR(t.total_s(), t.integrate_s + t.rebuild_s + t.pairs_s + t.walls_s + t.accounting_s, 1e-12);
    w.reset_phase_times();
    EXPECT_EQ(w.phase_times().steps, 0u);
    EXPECT_EQ(w.phase_times().total_s(), 0.0);
}

// Energy balance with a driven wall: the work the turning wall does on the
// particles goes into kinetic and potential energy and into dissipation,
//   W_drive = D + dKE + dPE (+ elastic energy stored in contacts, < 1e-4 W here).
// Tolerance 3 %: W_drive and D are accumulated per step with first-order
// rules (force times surface velocity, loss from the half-step velocity), so
// they agree only to O(dt / t_c): measured 3.7 % excess dissipation at the
// default dt = 0.2 T_R (contacts resolved in ~14 steps), 1.9 % at 0.1, 0.7 %
// at 0.05, in a settling box without drive. Hence dt = 0.05 T_R here.
class DriveWork : public ::testing::TestWithParam<NormalModel> {};

TEST_P(DriveWork, RotatingWallDriveWorkBalances) {
    const SingleThread one_thread;
    World w;
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    w.materials.set_interaction(ball, ball, interaction(0.5, 0.5, 0.4, 0.02));
    w.materials.set_interaction(ball, liner, interaction(0.5, 0.5, 0.4, 0.02));
    Kinematics spin;
    spin.axis_dir = {0, 0, 1};
    spin.omega_rad_s = 3;
    add_box(w, "drum", liner, {-0.03, -0.03, -0.01}, {0.03, 0.03, 0.01}, true, spin);
    Rng rng{5};
    fill_lattice(w, ball, kBall.rho, {-0.03, -0.03, -0.01}, {0.03, 0.0, 0.01}, 0.0095, 0.004, 0.05, 0.0, 40,
                 rng);
    EngineSettings es;
    es.normal = GetParam();
    es.gravity = {0, -kG, 0};
    es.rolling = RollingModel::ConstantTorque;
    es.rayleigh_fraction = 0.05;
    w.setup(es);
    auto potential = [&w]() {
        double e = 0;
        for (std::size_t i = 0; i < w.particles.size(); ++i)
            e += w.particles.mass[i] * kG * w.particles.pos[i].y;
        return e;
    };
    const double ke0 = w.particles.kinetic_energy(), pe0 = potential();
    while (w.time() < 0.5)
        w.step();
    const EnergyReport en = w.energy();
    const double d_ke = w.particles.kinetic_energy() - ke0, d_pe = potential() - pe0;
    const double balance = en.dissipated_j + d_ke + d_pe;
    RecordProperty("drive_work_j", sci(en.drive_work_j));
    RecordProperty("balance_rel_err", sci(rel_err(balance, en.drive_work_j)));
    ASSERT_GT(en.drive_work_j, 0.0);
    EXPECT_LT(rel_err(balance, en.drive_work_j), 0.03)
        << "drive " << en.drive_work_j << " J; dissipated " << en.dissipated_j << " + dKE " << d_ke
        << " + dPE " << d_pe;
    // the engine's potential energy agrees with m g y (same gravity, same origin)
    EXPECT_NEAR(en.potential_j, potential(), 1e-12 * std::abs(potential()) + 1e-15);
}

INSTANTIATE_TEST_SUITE_P(VerificationEnergy, DriveWork,
                         ::testing::Values(NormalModel::HertzMindlin, NormalModel::LinearHysteretic),
                         [](const auto& tp) {
                             return std::string(tp.param == NormalModel::HertzMindlin ? "Hertz" : "Linear");
                         });

} // namespace
} // namespace ms::dem::verify
