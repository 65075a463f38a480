// The energy the engine books as dissipated against the mechanical energy a
// contact takes, on oblique impacts of a sphere on a wall and on a sphere,
// over the contact parameters of an industrial mill (e = 0.3, mu = 0.75) and
// SetupD100's: in a closed system every joule lost must be booked, or a
// mill's energy balance does not close.
#include <gtest/gtest.h>

#include "verification_util.hpp"

namespace ms::dem::verify {
namespace {

struct Books {
    double lost_j = 0, booked_j = 0;
};

Books oblique_impact(bool pair, double e, double mu, double angle_deg, RollingModel rolling, double mu_r) {
    World w;
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    w.materials.set_interaction(ball, ball, interaction(e, mu, mu, mu_r));
    w.materials.set_interaction(ball, liner, interaction(e, mu, mu, mu_r));
    const double r = 0.01, v = 3.0, a = angle_deg * kPi / 180;
    const Vec3 vel{v * std::sin(a), -v * std::cos(a), 0};
    if (pair) {
        w.particles.add({0, 0, 0}, {}, {}, r, kBall.rho, ball);
        w.particles.add({0, 2 * r + 0.0005, 0}, vel, {0, 0, 5}, r, kBall.rho, ball);
    } else {
        add_plane_wall(w, "floor", liner, {{{0, 0, 0}, {0, 1, 0}, "floor"}});
        w.particles.add({0, r + 0.0005, 0}, vel, {0, 0, 5}, r, kBall.rho, ball);
    }
    EngineSettings s = impact_settings(NormalModel::HertzMindlin, 2e-6); // ~140 steps per contact
    s.rolling = rolling;
    w.setup(s);
    const EnergyReport e0 = w.energy();
    bool touched = false;
    for (int k = 0; k < 200000; ++k) {
        w.step();
        const bool now = w.overlapping_listed_pairs() + w.wall_contact_count() > 0;
        touched |= now;
        if (touched && !now) break;
    }
    EXPECT_TRUE(touched);
    const EnergyReport e1 = w.energy();
    return {(e0.kinetic_j + e0.potential_j) - (e1.kinetic_j + e1.potential_j),
            e1.dissipated_j - e0.dissipated_j};
}

class EnergyBooks : public ::testing::TestWithParam<std::tuple<bool, double, double, double>> {};

TEST_P(EnergyBooks, EveryJouleLostIsBooked) {
    const SingleThread one_thread;
    const auto [pair, e, mu, angle] = GetParam();
    for (RollingModel rm : {RollingModel::None, RollingModel::EPSD}) {
        const Books b = oblique_impact(pair, e, mu, angle, rm, rm == RollingModel::None ? 0 : 0.01);
        RecordProperty(rm == RollingModel::None ? "rel_err" : "rel_err_epsd",
                       sci(rel_err(b.booked_j, b.lost_j)));
        EXPECT_LT(rel_err(b.booked_j, b.lost_j), 1e-3)
            << "lost " << b.lost_j << " J, booked " << b.booked_j << " J, rolling " << static_cast<int>(rm);
    }
}

INSTANTIATE_TEST_SUITE_P(VerificationEnergy, EnergyBooks,
                         ::testing::Combine(::testing::Bool(), ::testing::Values(0.3, 0.91),
                                            ::testing::Values(0.0, 0.36, 0.75),
                                            ::testing::Values(10.0, 30.0, 60.0)),
                         [](const auto& tp) {
                             return std::string(std::get<0>(tp.param) ? "Pair" : "Wall") + "_e" +
                                    std::to_string(static_cast<int>(std::get<1>(tp.param) * 100 + 0.5)) +
                                    "_mu" +
                                    std::to_string(static_cast<int>(std::get<2>(tp.param) * 100 + 0.5)) +
                                    "_a" + std::to_string(static_cast<int>(std::get<3>(tp.param)));
                         });

} // namespace
} // namespace ms::dem::verify
