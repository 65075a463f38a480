// Verification: the rolling couple at a wall contact belongs to the wall's
// load. A ball held at the bottom of a turning drum by friction rolls on the
// liner without sliding; its only loss is rolling resistance. Steady state,
// with the constant-torque model M_r = mu_r r F_n (r_eff = r at a wall):
//   tangential balance  F_t = m g sin(phi),  spin balance  r F_t = M_r
//   => tan(phi) = mu_r,  F_n = m g cos(phi);
//   the ball spins at w = Omega R / r (no slip), so the relative rolling rate
//   is Omega (R - r) / r and the loss is  D = M_r Omega (R - r) / r.
// The drum delivers F_t R Omega through the force and -M_r Omega through the
// couple: together exactly D. Without the couple the drive power and the
// drum torque read R / (R - r) = 5.3 % high here (the mill: r / R ~ 1 %
// of its rolling share).
#include <cmath>

#include <gtest/gtest.h>

#include "mesh_shapes.hpp"
#include "verification_util.hpp"

namespace ms::dem::verify {
namespace {

TEST(VerificationRollingDrive, DrumDriveIncludesTheRollingCouple) {
    const SingleThread one_thread;
    constexpr double kG = 9.81, R = 0.1, r = 0.005, omega = 2.0, mu_r = 0.05;
    World w;
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    w.materials.set_interaction(ball, ball, interaction(0.5, 0.8, 0.7, mu_r)); // (one ball: unused)
    w.materials.set_interaction(ball, liner, interaction(0.5, 0.8, 0.7, mu_r));
    Kinematics spin; // at full speed from the start: the ball starts in its steady state
    spin.axis_dir = {0, 0, 1};
    spin.omega_rad_s = omega;
    add_mesh_wall(w, "drum", liner, test::cylinder(R, 0.02, 720), spin);
    // At the equilibrium angle phi up the rising side, spinning at Omega R / r,
    // pressed into the liner by the static Hertz overlap of F_n = m g cos(phi):
    // only the tangential spring has to build up (micrometres), so the rolling
    // pendulum the ball could swing in (period ~0.6 s, undamped when rolling
    // at the torque limit) is hardly excited.
    const double phi = std::atan(mu_r);
    const double m = kBall.rho * 4.0 / 3.0 * kPi * r * r * r;
    const double fn = m * kG * std::cos(phi);
    const double overlap = std::pow(3 * fn / (4 * e_star_of(kBall, kLiner) * std::sqrt(r)), 2.0 / 3.0);
    const double rc = R - r + overlap;
    w.particles.add({rc * std::sin(phi), -rc * std::cos(phi), 0.01}, {}, {0, 0, omega * R / r}, r, kBall.rho,
                    ball);
    EngineSettings es;
    es.gravity = {0, -kG, 0};
    es.rolling = RollingModel::ConstantTorque;
    w.setup(es);
    while (w.time() < 0.5)
        w.step();
    // means over 1 s of steady rolling
    double drive = 0, diss = 0, torque = 0;
    long steps = 0;
    while (w.time() < 1.5) {
        w.step();
        drive += w.energy().drive_power_w;
        diss += w.energy().dissipation_rate_w;
        torque += w.group_loads()[0].torque_axis;
        ++steps;
    }
    drive /= static_cast<double>(steps), diss /= static_cast<double>(steps),
        torque /= static_cast<double>(steps);
    const double expected = mu_r * r * m * kG * std::cos(phi) * omega * (R - r) / r;
    RecordProperty("drive_w", sci(drive));
    RecordProperty("expected_w", sci(expected));
    // 1 %: the contact wanders over 720 facets (chord sag 1e-6 m) and the
    // tangential spring settles to within ~1e-3 of its static value
    EXPECT_LT(rel_err(drive, expected), 0.01) << "drive " << drive << " W, closed form " << expected << " W";
    EXPECT_LT(rel_err(diss, expected), 0.01) << "dissipation " << diss << " W";
    // the drum's power is minus its load torque times its speed, couple included
    EXPECT_LT(rel_err(-torque * omega, drive), 1e-6) << "torque " << torque << " N m";
}

} // namespace
} // namespace ms::dem::verify
