// Verification: normal impacts against closed forms (issue 2, item 9).
//
// Hertz (undamped, e = 1): t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5) and
// F_max = 4/3 E* sqrt(R*) d_max^1.5, d_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5).
// Linear hysteretic (Walton-Braun, k_u = k_l / e^2): loading and unloading are
// quarter periods of two harmonic oscillators, t_c = pi/2 (sqrt(m*/k_l) + sqrt(m*/k_u)),
// F_max = v sqrt(m* k_l), restitution sqrt(k_l / k_u) = e exactly.
// Hertz with damping: beta is calibrated for the achieved e (contact_models.hpp).
//
// Why 1 %: the criterion. The discretisation error of velocity Verlet
// at dt = t_c / 400 is O((dt/t_c)^2) ~ 1e-5, the contact entry/exit times are
// interpolated linearly (force ~ 0 there, so the velocity is constant and the
// interpolation is nearly exact), and the force-count duration of the linear
// model has +- dt = 0.1 % resolution at t_c / 1000. So 1 % leaves a margin of
// ten or more for anything but a wrong law.
#include <gtest/gtest.h>

#include <tuple>

#include "verification_util.hpp"

namespace ms::dem::verify {
namespace {

TEST(VerificationImpact, HertzSphereWallDurationAndPeakForce) {
    const SingleThread one_thread;
    ImpactSpec s;
    s.model = NormalModel::HertzMindlin;
    s.restitution = 1;
    const ImpactResult r = run_wall_impact(s);
    const double m = sphere_mass(s.radius, kBall.rho), e_star = e_star_of(kBall, kLiner);
    const double tc = hertz_contact_time(m, s.radius, e_star, s.v_normal);
    const double fmax = hertz_peak_force(m, s.radius, e_star, s.v_normal);
    RecordProperty("tc_rel_err", sci(rel_err(r.contact_time_geometric_s, tc)));
    RecordProperty("fmax_rel_err", sci(rel_err(r.peak_force_n, fmax)));
    EXPECT_LT(rel_err(r.contact_time_geometric_s, tc), 0.01) << r.contact_time_geometric_s << " vs " << tc;
    EXPECT_LT(rel_err(r.peak_force_n, fmax), 0.01) << r.peak_force_n << " vs " << fmax;
    EXPECT_NEAR(r.restitution, 1.0, 1e-3); // e = 1: elastic to Verlet accuracy
}

TEST(VerificationImpact, HertzSphereSphereDurationAndPeakForce) {
    const SingleThread one_thread;
    ImpactSpec s;
    s.model = NormalModel::HertzMindlin;
    s.restitution = 1;
    s.v_normal = 2;
    const ImpactResult r = run_pair_impact(s);
    const double m = sphere_mass(s.radius, kBall.rho);
    const double e_star = effective_modulus(kBall.youngs, kBall.nu, kBall.youngs, kBall.nu);
    const double tc = hertz_contact_time(0.5 * m, 0.5 * s.radius, e_star, s.v_normal);
    const double fmax = hertz_peak_force(0.5 * m, 0.5 * s.radius, e_star, s.v_normal);
    RecordProperty("tc_rel_err", sci(rel_err(r.contact_time_geometric_s, tc)));
    RecordProperty("fmax_rel_err", sci(rel_err(r.peak_force_n, fmax)));
    EXPECT_LT(rel_err(r.contact_time_geometric_s, tc), 0.01) << r.contact_time_geometric_s << " vs " << tc;
    EXPECT_LT(rel_err(r.peak_force_n, fmax), 0.01) << r.peak_force_n << " vs " << fmax;
    EXPECT_NEAR(r.restitution, 1.0, 1e-3);
}

// Linear model at e = 1 (one oscillator, geometric duration = force duration)
// and e = 0.5 (the unloading branch is stiffer, so the duration is shorter
// and the sphere leaves at overlap d_max (1 - e^2): measure by force).
class LinearImpact : public ::testing::TestWithParam<std::tuple<bool, double>> {};

TEST_P(LinearImpact, DurationAndPeakForce) {
    const SingleThread one_thread;
    const auto [pair, e] = GetParam();
    ImpactSpec s;
    s.model = NormalModel::LinearHysteretic;
    s.restitution = e;
    s.steps_per_contact = 1000;
    const ImpactResult r = pair ? run_pair_impact(s) : run_wall_impact(s);
    const double m = sphere_mass(s.radius, kBall.rho);
    const double m_eff = pair ? 0.5 * m : m, r_eff = pair ? 0.5 * s.radius : s.radius;
    const double kl = s.linear_stiffness_scale * 2 * r_eff, ku = kl / (e * e);
    const double tc = 0.5 * kPi * (std::sqrt(m_eff / kl) + std::sqrt(m_eff / ku));
    const double fmax = s.v_normal * std::sqrt(m_eff * kl);
    RecordProperty("tc_rel_err", sci(rel_err(r.contact_time_force_s, tc)));
    RecordProperty("fmax_rel_err", sci(rel_err(r.peak_force_n, fmax)));
    RecordProperty("e_rel_err", sci(rel_err(r.restitution, e)));
    EXPECT_LT(rel_err(r.contact_time_force_s, tc), 0.01) << r.contact_time_force_s << " vs " << tc;
    EXPECT_LT(rel_err(r.peak_force_n, fmax), 0.01) << r.peak_force_n << " vs " << fmax;
    EXPECT_LT(rel_err(r.restitution, e), 0.01) << r.restitution;
}

INSTANTIATE_TEST_SUITE_P(VerificationImpact, LinearImpact,
                         ::testing::Combine(::testing::Bool(), ::testing::Values(1.0, 0.5)),
                         [](const auto& tp) {
                             return std::string(std::get<0>(tp.param) ? "SphereSphere" : "SphereWall") +
                                    (std::get<1>(tp.param) < 1 ? "_e050" : "_e100");
                         });

// Restitution achieved, and the energy the engine books as dissipated equals
// the kinetic energy lost, (1 - e^2) times the relative-motion kinetic energy.
// 1 % on e: the criterion (Hertz: the calibration of beta is solved to
// 1e-15 with RK4 on a fine grid; the engine's own dt = t_c/400 error is ~1e-4).
// 1 % on the dissipated energy: it is summed per step from the damping force
// times the overlap rate, a first-order rule, so it is consistent with the
// exact kinetic-energy loss only to O(dt/t_c) ~ 0.3 %.
class Restitution : public ::testing::TestWithParam<std::tuple<NormalModel, bool, double>> {};

TEST_P(Restitution, AchievedAndDissipationBooked) {
    const SingleThread one_thread;
    const auto [model, pair, e] = GetParam();
    ImpactSpec s;
    s.model = model;
    s.restitution = e;
    const ImpactResult r = pair ? run_pair_impact(s) : run_wall_impact(s);
    RecordProperty("e_rel_err", sci(rel_err(r.restitution, e)));
    RecordProperty("dissipation_rel_err", sci(rel_err(r.dissipated_j, r.ke_lost_j)));
    EXPECT_LT(rel_err(r.restitution, e), 0.01) << "achieved e = " << r.restitution;
    EXPECT_LT(rel_err(r.dissipated_j, r.ke_lost_j), 0.01)
        << "dissipated " << r.dissipated_j << " J, kinetic energy lost " << r.ke_lost_j << " J";
    const double m = sphere_mass(s.radius, kBall.rho), m_eff = pair ? 0.5 * m : m;
    const double ke_rel = 0.5 * m_eff * s.v_normal * s.v_normal;
    EXPECT_LT(rel_err(r.ke_lost_j, (1 - e * e) * ke_rel), 0.01);
}

INSTANTIATE_TEST_SUITE_P(VerificationImpact, Restitution,
                         ::testing::Combine(::testing::Values(NormalModel::HertzMindlin,
                                                              NormalModel::LinearHysteretic),
                                            ::testing::Bool(), ::testing::Values(0.2, 0.5, 0.91)),
                         [](const auto& tp) {
                             const bool hertz = std::get<0>(tp.param) == NormalModel::HertzMindlin;
                             return std::string(hertz ? "Hertz" : "Linear") +
                                    (std::get<1>(tp.param) ? "_SphereSphere" : "_SphereWall") + "_e" +
                                    std::to_string(static_cast<int>(std::get<2>(tp.param) * 100 + 0.5));
                         });

} // namespace
} // namespace ms::dem::verify
