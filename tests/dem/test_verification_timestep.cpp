// Verification: the automatic time step (issue 2, item 6). dt = fraction *
// Rayleigh time of the smallest particle, T_R = pi r sqrt(rho/G) / (0.1631 nu
// + 0.8766), G = E / (2 (1 + nu)) (Li et al., the form used by EDEM/Rocky),
// and a warning when dt is too large for the Hertz contact duration at the
// expected impact speed (t_c = 2.868 (m*^2/(R* E*^2 v))^(1/5), ball-ball).
#include <gtest/gtest.h>

#include "dem/contact_models.hpp"
#include "verification_util.hpp"

namespace ms::dem::verify {
namespace {

// Two materials and two sizes: the smallest Rayleigh time (small, soft
// particle) must set dt. Tolerance 1e-12: the same closed form evaluated in
// a different order; only rounding differs.
TEST(VerificationTimeStep, RayleighFractionOfSmallestParticle) {
    const SingleThread one_thread;
    World w;
    const MaterialId a = add_material(w, kBall), b = add_material(w, kLiner);
    w.materials.set_interaction(a, a, interaction(0.5, 0.5, 0.4));
    w.materials.set_interaction(a, b, interaction(0.5, 0.5, 0.4));
    w.materials.set_interaction(b, b, interaction(0.5, 0.5, 0.4));
    w.particles.add({0, 0, 0}, {}, {}, 0.006, kBall.rho, a);
    w.particles.add({0.1, 0, 0}, {}, {}, 0.004, kLiner.rho, b);
    w.particles.add({0.2, 0, 0}, {}, {}, 0.003, kBall.rho, a);
    EngineSettings es;
    es.gravity = {0, 0, 0};
    es.rayleigh_fraction = 0.2;
    w.setup(es);
    const double t_r = std::min({rayleigh_time(0.006, kBall.rho, kBall.youngs, kBall.nu),
                                 rayleigh_time(0.004, kLiner.rho, kLiner.youngs, kLiner.nu),
                                 rayleigh_time(0.003, kBall.rho, kBall.youngs, kBall.nu)});
    EXPECT_LT(rel_err(w.dt(), 0.2 * t_r), 1e-12) << w.dt() << " vs " << 0.2 * t_r;
    RecordProperty("dt_s", sci(w.dt()));
}

// One 5 mm ball: ratio t_c / dt with dt = f T_R. Far below and far above any
// sensible threshold (the engine warns below steps_for_restitution(e) steps).
double contact_steps(double fraction, double v) {
    const double r = 0.005, m = sphere_mass(r, kBall.rho);
    const double e_star = effective_modulus(kBall.youngs, kBall.nu, kBall.youngs, kBall.nu);
    return hertz_contact_time(0.5 * m, 0.5 * r, e_star, v) /
           (fraction * rayleigh_time(r, kBall.rho, kBall.youngs, kBall.nu));
}

std::size_t warnings_for(double fraction, double v) {
    World w;
    const MaterialId a = add_material(w, kBall);
    w.materials.set_interaction(a, a, interaction(0.5, 0.5, 0.4));
    w.particles.add({0, 0, 0}, {}, {}, 0.005, kBall.rho, a);
    EngineSettings es;
    es.gravity = {0, 0, 0};
    es.rayleigh_fraction = fraction;
    es.expected_impact_speed_m_s = v;
    w.setup(es);
    return w.warnings().size();
}

TEST(VerificationTimeStep, WarnsWhenContactIsUnderResolved) {
    const SingleThread one_thread;
    ASSERT_GT(contact_steps(0.1, 0.1), 30.0); // well resolved
    ASSERT_LT(contact_steps(0.8, 100), 3.0);  // two or three steps per contact
    EXPECT_EQ(warnings_for(0.1, 0.1), 0u);
    EXPECT_GE(warnings_for(0.8, 100), 1u);
}

// What the time-step warning guards: with steps_for_restitution(e) steps per
// Hertz contact, the achieved restitution of sphere-sphere and sphere-wall
// impacts is within 2 % of e, for e from 0.2 to 0.97, whatever the phase of
// the first touch within a step (five phases). Fewer steps than that can miss
// it: at half of them, e = 0.44 is off by more than 2 %.
TEST(VerificationTimeStep, StepsForRestitutionKeepTheAchievedEWithinTwoPercent) {
    const SingleThread one_thread;
    for (double e : {0.2, 0.3, 0.44, 0.55, 0.69, 0.8, 0.91, 0.97}) {
        ImpactSpec s;
        s.model = NormalModel::HertzMindlin;
        s.restitution = e;
        s.steps_per_contact = steps_for_restitution(e);
        double worst = 0;
        for (double phase : {0.0, 0.13, 0.37, 0.61, 0.89}) {
            s.v_normal = 3 * (1 + 0.01 * phase);
            worst = std::max({worst, rel_err(run_pair_impact(s).restitution, e),
                              rel_err(run_wall_impact(s).restitution, e)});
        }
        EXPECT_LE(worst, 0.02) << "e = " << e << " at " << s.steps_per_contact << " steps";
        RecordProperty("e_" + std::to_string(e), sci(worst));
    }
    ImpactSpec coarse;
    coarse.model = NormalModel::HertzMindlin;
    coarse.restitution = 0.44;
    coarse.steps_per_contact = 0.5 * steps_for_restitution(0.44);
    double worst = 0;
    for (double phase : {0.0, 0.13, 0.37, 0.61, 0.89}) {
        coarse.v_normal = 3 * (1 + 0.01 * phase);
        worst = std::max(worst, rel_err(run_pair_impact(coarse).restitution, 0.44));
    }
    EXPECT_GT(worst, 0.02); // the rule is not loose everywhere
}

} // namespace
} // namespace ms::dem::verify
