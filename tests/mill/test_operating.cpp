// Operating condition: eq. 1 and Table 1.
#include <cmath>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "common/vec3.hpp"
#include "mill/operating.hpp"

using namespace ms;
using namespace ms::mill;

// Eq. 1: N_c = 42.3 / sqrt(0.945) = 43.51 rpm = 4.5567 rad/s; the paper
// prints 4.556, so 1e-3 is its rounding plus the constant 42.3's.
TEST(Operating, CriticalSpeedSetupD100) {
    EXPECT_NEAR(critical_speed_rad_s(0.945), 4.556, 1e-3);
    EXPECT_NEAR(critical_speed_rad_s(0.945), 42.3 / std::sqrt(0.945) * 2 * kPi / 60, 1e-12);
    EXPECT_THROW(critical_speed_rad_s(0), Error);
}

// Table 1's speed column is speed_frac * N_c, printed to 3 decimals.
TEST(Operating, Table1RotationSpeeds) {
    const double frac[] = {0.55, 0.60, 0.65, 0.70, 0.75, 0.80, 0.85, 0.90, 0.95};
    const double table[] = {2.506, 2.734, 2.961, 3.190, 3.418, 3.645, 3.874, 4.101, 4.329};
    for (int k = 0; k < 9; ++k) {
        OperatingSpec op;
        op.speed_frac = frac[k];
        EXPECT_NEAR(resolve_operating(MillGeometrySpec{}, op).omega_rad_s, table[k], 1e-3) << frac[k];
    }
}

TEST(Operating, LoadMassExactAtTableAndLinearBetween) {
    OperatingSpec op;
    for (std::size_t k = 0; k < op.table_fill.size(); ++k) {
        op.fill_frac = op.table_fill[k];
        EXPECT_DOUBLE_EQ(load_mass_kg(op), op.table_mass_kg[k]);
    }
    op.fill_frac = 0.3125; // midway between 30 % and 32.5 %
    EXPECT_NEAR(load_mass_kg(op), (55.49 + 60.12) / 2, 1e-12);
    op.mass_scale = 0.5;
    EXPECT_NEAR(load_mass_kg(op), (55.49 + 60.12) / 4, 1e-12);
}

TEST(Operating, FillOutsideTableNeedsExtrapolationFlag) {
    OperatingSpec op;
    op.fill_frac = 0.20;
    EXPECT_THROW(load_mass_kg(op), Error);
    op.fill_frac = 0.50;
    EXPECT_THROW(load_mass_kg(op), Error);
    op.allow_fill_extrapolation = true;
    // last segment extended: 83.24 + (0.05 / 0.025) (83.24 - 78.61)
    EXPECT_NEAR(load_mass_kg(op), 83.24 + 2 * (83.24 - 78.61), 1e-9);
    op.fill_frac = 0.20;
    EXPECT_NEAR(load_mass_kg(op), 46.25 - 2 * (50.87 - 46.25), 1e-9);
}

// Ball count = round(m / (rho pi d^3 / 6)). The default steel density is
// 7850 kg/m^3 (5.471 g per 11 mm ball): Table 1 then gives 8454 balls at 25 %
// and 15215 at 45 %, the "about 8,450 to 15,200".
TEST(Operating, BallCountsFromTable1) {
    OperatingSpec op;
    const double m_ball = 7850 * kPi * std::pow(0.011, 3) / 6;
    EXPECT_NEAR(ball_mass_kg(op), m_ball, 1e-15);
    op.fill_frac = 0.25;
    EXPECT_EQ(ball_count(op), static_cast<int>(std::round(46.25 / m_ball)));
    EXPECT_EQ(ball_count(op), 8454);
    op.fill_frac = 0.45;
    EXPECT_EQ(ball_count(op), static_cast<int>(std::round(83.24 / m_ball)));
    EXPECT_NEAR(ball_count(op), 15216, 1);
    op.ball_density_kg_m3 = 7800;
    EXPECT_EQ(ball_count(op), 15313);
    op.ball_density_kg_m3 = 7850;
    const OperatingCondition c = resolve_operating(MillGeometrySpec{}, op);
    EXPECT_NEAR(c.loaded_mass_kg, 83.24, c.ball_mass_kg / 2); // rounding to whole balls
    EXPECT_DOUBLE_EQ(c.ball_radius_m, 0.0055);
}

namespace ms::mill {
namespace {

// Table 1's masses are SetupD100's 945 x 60 mm drum: a slice of another
// length, or another shell, keeps the fill level a fraction of its own volume
// (the mass scales by D^2 L); a liner of other lifters keeps the charge, so
// that `compare` sets two liners against the same load.
TEST(Operating, Table1MassesScaleWithTheDrumsSizeNotItsLifters) {
    OperatingSpec op; // 30 %: 55.49 kg in SetupD100
    MillGeometrySpec g;
    EXPECT_EQ(table_drum_scale(g, op), 1.0);
    EXPECT_DOUBLE_EQ(resolve_operating(g, op).load_mass_kg, 55.49);
    g.length_m = 0.09;
    EXPECT_NEAR(table_drum_scale(g, op), 1.5, 1e-15);
    EXPECT_NEAR(resolve_operating(g, op).load_mass_kg, 1.5 * 55.49, 1e-12);
    EXPECT_NEAR(resolve_operating(g, op).ball_count, 1.5 * ball_count(op), 1.0); // whole balls
    g.length_m = 0.060;
    g.diameter_m = 2 * 0.945;
    EXPECT_NEAR(resolve_operating(g, op).load_mass_kg, 4 * 55.49, 1e-12);
    g = MillGeometrySpec{};
    g.lifter.height_m = 0.02; // another liner: the same charge
    EXPECT_DOUBLE_EQ(resolve_operating(g, op).load_mass_kg, 55.49);
    g = MillGeometrySpec{};
    g.length_m = 0.09; // a table measured in this drum itself
    op.table_length_m = 0.09;
    EXPECT_EQ(table_drum_scale(g, op), 1.0);
    op.table_diameter_m = 0;
    EXPECT_THROW(table_drum_scale(g, op), Error);
}

} // namespace
} // namespace ms::mill
