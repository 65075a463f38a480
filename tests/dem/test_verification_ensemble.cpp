// Verification on many-particle scenes (issue 2, item 9): energy conservation
// of an elastic gas and the weight balance of a settled packing.
#include <gtest/gtest.h>

#include <algorithm>

#include "verification_util.hpp"

namespace ms::dem::verify {
namespace {

constexpr double kG = 9.81;

/// Kinetic energy plus the elastic energy stored in every Hertz contact
/// (pairs by brute force, plane walls of wall 0), frictionless scenes only:
/// with mu = 0 the tangential springs store nothing.
double total_mechanical_energy(const World& w, double e_star_pp, double e_star_pw) {
    const Particles& p = w.particles;
    double e = p.kinetic_energy();
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            const double d = p.radius[i] + p.radius[j] - norm(p.pos[i] - p.pos[j]);
            if (d > 0)
                e += hertz_elastic_energy(e_star_pp, p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]),
                                          d);
        }
        for (const Plane& pl : w.walls[0].planes)
            e += hertz_elastic_energy(e_star_pw, p.radius[i],
                                      p.radius[i] - dot(p.pos[i] - pl.point, pl.normal));
    }
    return e;
}

// e = 1, mu = 0: Hertz contacts are conservative, velocity Verlet is
// symplectic, so the total energy (kinetic + elastic, computed here
// independently of the engine) only fluctuates, with an O((dt/t_c)^2) error
// per collision that does not accumulate systematically. With dt = 0.03 t_c
// (t_c at twice the largest component speed, the fastest plausible pair
// impact) the issue asks for a drift below 0.1 % over 1e5 steps.
TEST(VerificationEnsemble, ElasticGasEnergyDriftOver1e5Steps) {
    const SingleThread one_thread;
    World w;
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    w.materials.set_interaction(ball, ball, interaction(1, 0, 0));
    w.materials.set_interaction(ball, liner, interaction(1, 0, 0));
    const double side = 0.09, r = 0.005;
    add_box(w, "box", liner, {0, 0, 0}, {side, side, side}, true);
    Rng rng{42};
    fill_lattice(w, ball, kBall.rho, {0, 0, 0}, {side, side, side}, side / 6, r, 0.1, 1.0, 200, rng);
    ASSERT_EQ(w.particles.size(), 200u);
    const double e_pp = effective_modulus(kBall.youngs, kBall.nu, kBall.youngs, kBall.nu);
    const double e_pw = e_star_of(kBall, kLiner);
    const double r_min = 0.9 * r, m_min = sphere_mass(r_min, kBall.rho);
    const double tc = hertz_contact_time(0.5 * m_min, 0.5 * r_min, e_pp, 2 * std::sqrt(3.0));
    EngineSettings es = impact_settings(NormalModel::HertzMindlin, 0.03 * tc);
    w.setup(es);
    const double e0 = total_mechanical_energy(w, e_pp, e_pw);
    double drift = 0;
    for (int block = 0; block < 100; ++block) {
        w.run_steps(1000);
        drift = std::max(drift, std::abs(total_mechanical_energy(w, e_pp, e_pw) - e0) / e0);
    }
    RecordProperty("max_relative_drift", sci(drift));
    RecordProperty("rebuilds", sci(static_cast<double>(w.rebuild_count())));
    EXPECT_EQ(w.step_count(), 100000u);
    EXPECT_LT(drift, 1e-3) << "max |E - E0| / E0 over 1e5 steps";
    EXPECT_GT(w.rebuild_count(), 10u) << "the gas must actually move";
}

// A packing settled under gravity in an open box of planes: in equilibrium
// the walls carry the whole weight, sum_g F_y(g) = -sum m g (floor and,
// through friction, the side walls: Janssen). The wall forces are averaged
// over 0.1 s after 0.7 s of settling with e = 0.3 and friction. 0.5 %: the
// issue's criterion; the residual motion changes the momentum by far less
// than 0.5 % of M g times the window (checked via the kinetic energy).
TEST(VerificationEnsemble, SettledPackingWallsCarryTheWeight) {
    const SingleThread one_thread;
    World w;
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    w.materials.set_interaction(ball, ball, interaction(0.3, 0.5, 0.4, 0.05));
    w.materials.set_interaction(ball, liner, interaction(0.3, 0.5, 0.4, 0.05));
    const Vec3 lo{0, 0, 0}, hi{0.05, 0.2, 0.05};
    add_box(w, "box", liner, lo, hi, false);
    Rng rng{7};
    fill_lattice(w, ball, kBall.rho, lo, {hi.x, 0.1, hi.z}, 0.01, 0.004, 0.1, 0.05, 200, rng);
    ASSERT_EQ(w.particles.size(), 200u);
    double weight = 0;
    for (double m : w.particles.mass)
        weight += m * kG;
    EngineSettings es;
    es.gravity = {0, -kG, 0};
    es.rolling = RollingModel::EPSD;
    w.setup(es);
    while (w.time() < 0.7)
        w.step();
    double fy_sum = 0;
    long n = 0;
    while (w.time() < 0.8) {
        w.step();
        for (const GroupLoad& g : w.group_loads())
            fy_sum += g.force.y;
        ++n;
    }
    const double fy_mean = -fy_sum / static_cast<double>(n);
    RecordProperty("weight_rel_err", sci(rel_err(fy_mean, weight)));
    EXPECT_LT(rel_err(fy_mean, weight), 5e-3) << "walls carry " << fy_mean << " N of " << weight << " N";
    // settled: kinetic energy tiny against the potential energy of one radius of fall
    EXPECT_LT(w.particles.kinetic_energy(), 1e-3 * weight * 0.004);
}

} // namespace
} // namespace ms::dem::verify
