// An axially periodic domain (dem/periodic.hpp): two balls meet through the
// seam and exchange their velocities as an elastic head-on impact does; a
// periodic gas between frictionless side walls conserves its axial momentum
// to round-off and its energy (kinetic + the Hertz springs, pairs measured to
// the nearest image) to the integrator's error; the lists miss no pair across
// the seam; 1 and 2 threads give the same bits; a short period and a wall
// turning about another axis are refused.
#include <random>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "verification_util.hpp"

namespace ms::dem::verify {
namespace {

constexpr double kPeriod = 0.12, kOrigin = -0.03;

double nearest_image_dz(double dz) {
    return dz - kPeriod * std::nearbyint(dz / kPeriod);
}
double nearest_distance(const Vec3& a, const Vec3& b) {
    Vec3 d = a - b;
    d.z = nearest_image_dz(d.z);
    return norm(d);
}

EngineSettings periodic_settings() {
    EngineSettings s;
    s.gravity = {0, 0, 0};
    s.periodic_z_length_m = kPeriod;
    s.periodic_z_origin_m = kOrigin;
    return s;
}

/// Two equal spheres 2 mm apart closing at 2 m/s, head-on along z; through
/// the seam of the period when periodic, in open space otherwise. Steps until
/// their one impact is over (then they fly apart and, periodic, would meet
/// again through the middle of the period) and returns the rebound velocity
/// of the first.
double head_on_rebound(bool periodic) {
    const SingleThread one_thread;
    World w;
    const MaterialId ball = add_material(w, kBall);
    w.materials.set_interaction(ball, ball, interaction(1.0, 0, 0));
    const double r = 0.005;
    const double za = periodic ? kOrigin + r + 0.001 : 0.05 + r + 0.001;
    const double zb = periodic ? kOrigin + kPeriod - r - 0.001 : 0.05 - r - 0.001;
    w.particles.add({0, 0, za}, {0, 0, -1}, {}, r, kBall.rho, ball);
    w.particles.add({0, 0, zb}, {0, 0, 1}, {}, r, kBall.rho, ball);
    EngineSettings s = periodic_settings();
    if (!periodic) s.periodic_z_length_m = 0;
    s.dt_s = 3e-6; // the contact lasts 1.5e-4 s: 50 steps
    w.setup(s);
    bool touched = false;
    int steps = 0;
    for (; steps < 20000 && !(touched && w.pair_contact_count() == 0); ++steps) {
        w.step();
        touched |= w.pair_contact_count() > 0;
        if (periodic)
            for (const Vec3& x : w.particles.pos)
                if (x.z < kOrigin || x.z >= kOrigin + kPeriod)
                    ADD_FAILURE() << "z = " << x.z << " outside the period";
    }
    EXPECT_TRUE(touched);
    EXPECT_LT(steps, 20000);
    const Particles& p = w.particles;
    const std::size_t a = slot_of(p, 0), b = slot_of(p, 1);
    EXPECT_NEAR(p.vel[a].z + p.vel[b].z, 0.0, 1e-14); // momentum
    return p.vel[a].z;
}

TEST(Periodic, HeadOnImpactThroughTheSeamIsTheImpactInOpenSpace) {
    const double through_seam = head_on_rebound(true), open = head_on_rebound(false);
    // the same contact, met through the nearest image: the same rebound up to
    // the rounding of positions near z0 + L against positions near 0.05 m
    EXPECT_NEAR(through_seam, open, 1e-9);
    // an undamped Hertz impact of equal spheres exchanges the velocities; the
    // rebound speed is short by the integrator's error, O(dt^2): 50 steps per contact
    RecordProperty("rebound_speed_error", sci(std::abs(through_seam - 1.0)));
    EXPECT_NEAR(through_seam, 1.0, 1e-4);
}

// A gas of 2400 spheres (enough for the parallel paths) in a column with
// frictionless side planes at x, y = 0 and 0.06 m, periodic along z.
void gas_scene(World& w, int refine = 1, bool sides = true) {
    const MaterialId ball = add_material(w, kBall);
    w.materials.set_interaction(ball, ball, interaction(1.0, 0, 0));
    const double side = 0.06, r = 0.0022;
    std::vector<PlaneSpec> planes{{{0, 0, 0}, {1, 0, 0}, "x-"},
                                  {{side, 0, 0}, {-1, 0, 0}, "x+"},
                                  {{0, 0, 0}, {0, 1, 0}, "y-"},
                                  {{0, side, 0}, {0, -1, 0}, "y+"}};
    if (sides) add_plane_wall(w, "sides", ball, planes);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Vec3> v;
    Vec3 mean{};
    const std::size_t first = w.particles.size(); // after any sphere the test put there
    for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 10; ++j)
            for (int k = 0; k < 24; ++k) {
                const Vec3 x{0.003 + 0.006 * i, 0.003 + 0.006 * j, kOrigin + 0.0025 + 0.005 * k};
                v.push_back(Vec3{u(rng), u(rng), u(rng)} * 0.6);
                mean += v.back();
                w.particles.add(x, {}, {}, r, kBall.rho, ball);
            }
    mean = mean / static_cast<double>(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
        w.particles.vel[first + i] = v[i] - mean + Vec3{0, 0, 0.3}; // and a drift through the seam
    EngineSettings s = periodic_settings();
    s.rayleigh_fraction /= refine;
    w.setup(s);
}

/// Kinetic energy plus the Hertz springs of every overlapping pair (nearest
/// image) and side-plane contact: what an undamped, frictionless run keeps.
double mechanical_energy(const World& w) {
    const Particles& p = w.particles;
    const double e_pair = e_star_of(kBall, kBall);
    double e = p.kinetic_energy();
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            const double ov = p.radius[i] + p.radius[j] - nearest_distance(p.pos[i], p.pos[j]);
            if (ov > 0)
                e +=
                    hertz_elastic_energy(e_pair, p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]), ov);
        }
        const Vec3& x = p.pos[i];
        for (double gap : {x.x, 0.06 - x.x, x.y, 0.06 - x.y})
            if (p.radius[i] - gap > 0) e += hertz_elastic_energy(e_pair, p.radius[i], p.radius[i] - gap);
    }
    return e;
}

std::size_t touching_pairs(const Particles& p, std::size_t& across_seam) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j)
            if (nearest_distance(p.pos[i], p.pos[j]) < p.radius[i] + p.radius[j]) {
                ++n;
                across_seam += std::abs(p.pos[i].z - p.pos[j].z) > 0.5 * kPeriod;
            }
    return n;
}

struct GasRun {
    double worst_energy_error = 0; // |E - E0| / E0 over the checks
    std::size_t across_seam = 0;   // touching pairs seen through the seam
};

/// 3000 steps of the gas at the Rayleigh time step divided by `refine`: at
/// every 150th, the listed contacts against all pairs (nearest image), the
/// mechanical energy; at the end the axial momentum and the dissipation.
GasRun run_gas(int refine) {
    World w;
    gas_scene(w, refine);
    auto axial_momentum = [&w] {
        double pz = 0, scale = 0;
        for (std::size_t i = 0; i < w.particles.size(); ++i) {
            pz += w.particles.mass[i] * w.particles.vel[i].z;
            scale += w.particles.mass[i] * std::abs(w.particles.vel[i].z);
        }
        return std::pair{pz, scale};
    };
    const auto [pz0, scale] = axial_momentum();
    const double e0 = mechanical_energy(w);
    GasRun run;
    for (int k = 1; k <= 3000 * refine; ++k) {
        w.step();
        if (k % (150 * refine)) continue;
        EXPECT_EQ(w.pair_contact_count(), touching_pairs(w.particles, run.across_seam)) << "at step " << k;
        run.worst_energy_error = std::max(run.worst_energy_error, std::abs(mechanical_energy(w) - e0) / e0);
    }
    // only the frictionless side planes act on the gas, normal to z: the
    // axial momentum changes by round-off alone
    EXPECT_NEAR(axial_momentum().first, pz0, 1e-12 * scale);
    EXPECT_NEAR(w.energy().dissipated_j, 0.0, 1e-12 * e0);
    for (const Vec3& x : w.particles.pos) {
        EXPECT_GE(x.z, kOrigin);
        EXPECT_LT(x.z, kOrigin + kPeriod);
    }
    return run;
}

TEST(Periodic, GasConservesAxialMomentumAndEnergyAndMissesNoPairAcrossTheSeam) {
    const GasRun coarse = run_gas(1), fine = run_gas(2);
    EXPECT_GT(coarse.across_seam, 0u); // pairs did touch through the seam
    // undamped Hertz contacts under velocity Verlet: the mechanical energy
    // is off by the integrator's O(dt^2) error within contacts, and nothing
    // else: halving dt divides it by about four (a pair missed or counted
    // twice through the seam would be an error that does not shrink with dt)
    RecordProperty("worst_relative_energy_error_dt", sci(coarse.worst_energy_error));
    RecordProperty("worst_relative_energy_error_dt_half", sci(fine.worst_energy_error));
    EXPECT_LT(coarse.worst_energy_error, 1e-3);
    EXPECT_LT(fine.worst_energy_error, coarse.worst_energy_error / 2.5);
}

// A particle flung far out in x makes the grid grow its cells (the memory
// cap of make_grid) until fewer than three fit in the period: one z cell then
// spans it, and the nearest-image distance test alone must still find every
// contact through the seam.
TEST(Periodic, CellsGrownPastAThirdOfThePeriodMissNoContact) {
    const SingleThread one_thread;
    World w;
    // the gas without its side planes (a plane is infinite: a particle far
    // out would be deep behind it), and one more sphere far out in x, at rest
    w.particles.add({4e3, 0.03, 0.0}, {}, {}, 0.0022, kBall.rho, 0);
    gas_scene(w, 1, false);
    std::size_t across = 0;
    for (int k = 1; k <= 600; ++k) {
        w.step();
        if (k % 150) continue;
        ASSERT_EQ(w.overlapping_listed_pairs(), touching_pairs(w.particles, across)) << "at step " << k;
    }
    EXPECT_GT(across, 0u);
}

TEST(Periodic, OneAndTwoThreadsGiveTheSameBits) {
    std::uint64_t h[2];
    for (int t = 1; t <= 2; ++t) {
        const int before = omp_get_max_threads();
        omp_set_num_threads(t);
        World w;
        gas_scene(w);
        w.run_steps(1200);
        h[t - 1] = hash_state(w.particles);
        omp_set_num_threads(before);
    }
    EXPECT_EQ(h[0], h[1]);
}

TEST(Periodic, RefusesAPeriodShorterThanThreeCutoffsAndAWallTurningAboutAnotherAxis) {
    const SingleThread one_thread;
    {
        World w;
        const MaterialId ball = add_material(w, kBall);
        w.materials.set_interaction(ball, ball, interaction(0.5, 0.3, 0.3));
        w.particles.add({0, 0, 0}, {}, {}, 0.01, kBall.rho, ball);
        EngineSettings s = periodic_settings();
        s.periodic_z_length_m = 0.06; // 3 x (2 r + skin) = 0.072 m
        EXPECT_THROW(
            {
                try {
                    w.setup(s);
                } catch (const Error& e) {
                    EXPECT_NE(std::string(e.what()).find("three list cutoffs"), std::string::npos)
                        << e.what();
                    throw;
                }
            },
            Error);
    }
    {
        World w;
        const MaterialId ball = add_material(w, kBall);
        w.materials.set_interaction(ball, ball, interaction(0.5, 0.3, 0.3));
        w.particles.add({0, 0, 0}, {}, {}, 0.005, kBall.rho, ball);
        Kinematics kin;
        kin.axis_dir = {1, 0, 0};
        kin.omega_rad_s = 1;
        add_mesh_wall(w, "floor", ball, triangulated_square(0.1, 2, -0.2, 0), kin);
        EXPECT_THROW(w.setup(periodic_settings()), Error);
    }
}

} // namespace
} // namespace ms::dem::verify
