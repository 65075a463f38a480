// Instability checks (dem/health): each kind of bad state is found and named
// by its particle; the overlap bound's closed form matches what the engine
// does in an impact.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "dem/health.hpp"

using namespace ms;
using namespace ms::dem;

namespace {

constexpr double kR = 0.01, kRho = 7850, kE = 1e8, kNu = 0.3;

/// Two steel balls 3 cm apart on the x axis, no gravity, elastic contacts.
void two_balls(World& w, double v_rel = 0) {
    const MaterialId steel = w.materials.add(Material{"steel", kRho, kE, kNu});
    Interaction in;
    in.restitution = 1.0;
    in.mu_static = in.mu_dynamic = 0.0;
    w.materials.set_interaction(steel, steel, in);
    w.particles.add({-0.015, 0, 0}, {0.5 * v_rel, 0, 0}, {}, kR, kRho, steel);
    w.particles.add({0.015, 0, 0}, {-0.5 * v_rel, 0, 0}, {}, kR, kRho, steel);
    EngineSettings s;
    s.gravity = {0, 0, 0};
    s.rayleigh_fraction = 0.05;
    w.setup(s);
}

HealthLimits all_checks() {
    HealthLimits lim;
    lim.max_speed_m_s = 10;
    lim.max_overlap_ratio = 0.05;
    lim.check_container = true;
    lim.container_radius_m = 0.1;
    lim.axial_min_m = -0.05;
    lim.axial_max_m = 0.05;
    return lim;
}

} // namespace

TEST(Health, HealthyStatePasses) {
    World w;
    two_balls(w);
    const HealthReport r = check_health(w, all_checks());
    EXPECT_TRUE(r.ok()) << r.message();
}

TEST(Health, NonFiniteVelocityNamesTheParticle) {
    World w;
    two_balls(w);
    w.particles.vel[1].y = std::numeric_limits<double>::quiet_NaN();
    const HealthReport r = check_health(w, all_checks());
    EXPECT_EQ(r.problem, HealthProblem::NonFinite);
    EXPECT_EQ(r.particle_id, w.particles.id[1]);
    EXPECT_NE(r.message().find("particle 1"), std::string::npos) << r.message();
    EXPECT_NE(r.message().find("Rayleigh time"), std::string::npos) << r.message();
}

TEST(Health, SpeedAboveTheBound) {
    World w;
    two_balls(w);
    w.particles.vel[0] = {0, 12, 0};
    const HealthReport r = check_health(w, all_checks());
    EXPECT_EQ(r.problem, HealthProblem::TooFast);
    EXPECT_EQ(r.particle_id, 0u);
    EXPECT_DOUBLE_EQ(r.value, 12.0);
    EXPECT_DOUBLE_EQ(r.limit, 10.0);
}

TEST(Health, ParticleOutsideTheContainer) {
    World w;
    two_balls(w);
    HealthLimits lim = all_checks();
    // radially: 0.015 m from the axis is inside a 0.004 m cylinder only by the radius 0.01 m + ...
    lim.container_radius_m = 0.004; // 0.015 > 0.004 + 0.01
    HealthReport r = check_health(w, lim);
    EXPECT_EQ(r.problem, HealthProblem::Escaped);
    EXPECT_NEAR(r.value, 0.015 - 0.014, 1e-12);
    // axially: z beyond the range by more than the radius
    lim = all_checks();
    w.particles.pos[1].z = 0.05 + kR + 1e-3;
    r = check_health(w, lim);
    EXPECT_EQ(r.problem, HealthProblem::Escaped);
    EXPECT_EQ(r.particle_id, 1u);
    // by less than the radius: still inside (the ball touches the cover)
    w.particles.pos[1].z = 0.05 + 0.5 * kR;
    EXPECT_TRUE(check_health(w, lim).ok());
}

TEST(Health, DeepOverlapNamesBothParticles) {
    World w;
    two_balls(w);
    // 10 % of the radius: centres 2R - 0.1R apart; one step rebuilds the
    // contact list (the balls start at rest: the step moves them by ~1e-6 R)
    w.particles.pos[0].x = -0.5 * (2 * kR - 0.1 * kR);
    w.particles.pos[1].x = 0.5 * (2 * kR - 0.1 * kR);
    w.step();
    const HealthReport r = check_health(w, all_checks());
    ASSERT_EQ(r.problem, HealthProblem::DeepOverlap) << r.message();
    EXPECT_NEAR(r.value, 0.1, 1e-3);
    EXPECT_NE(r.what.find("particle 0"), std::string::npos) << r.what;
    EXPECT_NE(r.what.find("particle 1"), std::string::npos) << r.what;
}

TEST(Health, ImpactOverlapBoundIsTheHertzClosedForm) {
    // Closed form of an undamped head-on Hertz impact of equal spheres at
    // relative speed v: delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), with
    // m* = m/2, R* = R/2, E* = E / (2 (1 - nu^2)). The engine's own impact
    // (restitution 1: no damping) must reach the same depth; 1 % covers the
    // sampling of the peak by steps of 1/50 of the contact duration.
    const double v = 2.0;
    World w;
    two_balls(w, v);
    const double m = kRho * 4.0 / 3.0 * kPi * kR * kR * kR;
    const double e_star = kE / (2 * (1 - kNu * kNu));
    const double expected = std::pow(15 * 0.5 * m * v * v / (16 * e_star * std::sqrt(0.5 * kR)), 0.4) / kR;
    EXPECT_NEAR(impact_overlap_ratio(w, v), expected, 1e-12 * expected);
    double deepest = 0;
    for (int i = 0; i < 20000 && w.particles.vel[0].x >= 0; ++i) {
        w.step();
        deepest = std::max(deepest, w.deepest_contact().overlap_ratio);
    }
    RecordProperty("impact_overlap_ratio", std::to_string(expected));
    RecordProperty("simulated_peak_overlap_ratio", std::to_string(deepest));
    EXPECT_NEAR(deepest, expected, 0.01 * expected);
}

TEST(Health, LikelyCauseBlamesALargeTimeStep) {
    World w;
    const MaterialId steel = w.materials.add(Material{"steel", kRho, kE, kNu});
    w.materials.set_interaction(steel, steel, Interaction{});
    w.particles.add({}, {}, {}, kR, kRho, steel);
    EngineSettings s;
    s.dt_s = 2 * rayleigh_time_step(w.particles, w.materials, 1.0); // twice the Rayleigh time
    w.setup(s);
    w.particles.vel[0] = {std::numeric_limits<double>::infinity(), 0, 0};
    const HealthReport r = check_health(w, HealthLimits{});
    EXPECT_EQ(r.problem, HealthProblem::NonFinite);
    EXPECT_NE(r.likely_cause.find("time step too large for the stiffness"), std::string::npos)
        << r.likely_cause;
    EXPECT_NE(r.likely_cause.find("simulation.dt_s"), std::string::npos) << r.likely_cause;
}
