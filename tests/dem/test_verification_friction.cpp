// Verification: tangential contact, Coulomb friction and rolling resistance
// against closed forms (issue 2, item 9).
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "verification_util.hpp"

namespace ms::dem::verify {
namespace {

constexpr double kG = 9.81;

// Oblique impact, gross sliding. While the contact slides throughout, the
// tangential impulse is mu_k times the normal impulse (1 + e) m vn, so the
// rigid-body impulse solution is
//   dvt = mu_k (1 + e) vn,  d(omega) = r dvt m / I = 5 dvt / (2 r).
// It holds if the contact point never stops slipping: vt - 7/2 dvt > 0, i.e.
// vt / vn > 7/2 mu_k (1 + e) = 1.58 here; vt / vn = 5 is well inside.
// 1 %: the impulse is the integral of mu_k Fn, exact up to the O(dt^2)
// integration error of the normal impulse (see the restitution tests). The
// closed form is for rigid bodies: the engine applies the force at the
// middle of the overlap, lever arm r - d/2, so the spin change is lower by
// about <d>/(2r). With the paper's E = 1e8 Pa, d_max = 4.5 % of r at 1 m/s
// and the spin is 1.3-1.7 % low; the stiff (steel-like) materials used here
// keep d_max / r < 0.7 % and that systematic part below 0.3 %.
class ObliqueSliding : public ::testing::TestWithParam<NormalModel> {};

TEST_P(ObliqueSliding, ReboundMatchesImpulseSolution) {
    const SingleThread one_thread;
    ImpactSpec s;
    s.model = GetParam();
    s.restitution = 0.5;
    s.mu_static = 0.4;
    s.mu_dynamic = 0.3;
    s.v_normal = 1;
    s.v_tangential = 5;
    s.ball = kStiffBall;
    s.wall = kStiffLiner;
    s.linear_stiffness_scale = 1e9; // d_max = v sqrt(m / k_l) = 0.4 % of r
    const ImpactResult r = run_wall_impact(s);
    const double dvt_expected = s.mu_dynamic * (1 + s.restitution) * s.v_normal;
    const double dw_expected = 5 * dvt_expected / (2 * s.radius);
    const double dvt = r.vt_in - r.vt_out;
    // rolling in +x on a +y floor spins about -z
    const double dw = -r.omega_out;
    RecordProperty("dvt_rel_err", sci(rel_err(dvt, dvt_expected)));
    RecordProperty("dw_rel_err", sci(rel_err(dw, dw_expected)));
    EXPECT_LT(rel_err(dvt, dvt_expected), 0.01) << "dvt " << dvt << " vs " << dvt_expected;
    EXPECT_LT(rel_err(dw, dw_expected), 0.01) << "d omega " << dw << " vs " << dw_expected;
    EXPECT_LT(rel_err(r.restitution, s.restitution), 0.01);
    EXPECT_EQ(r.sliding_steps, r.contact_steps) << "the contact must slide throughout";
}

INSTANTIATE_TEST_SUITE_P(VerificationFriction, ObliqueSliding,
                         ::testing::Values(NormalModel::HertzMindlin, NormalModel::LinearHysteretic),
                         [](const auto& tp) {
                             return std::string(tp.param == NormalModel::HertzMindlin ? "Hertz" : "Linear");
                         });

// Small incidence (vt / vn = 0.1, far below the sliding threshold 7/2 mu_k (1+e)):
// the contact sticks. For the linear model with k_t / k_n = 2/7 and e = 1 the
// tangential motion of the contact point (effective mass m / (1 + m r^2 / I)
// = 2m/7) oscillates at the same frequency as the normal one, so Ft / Fn is
// constant = (2/7) u / vn < mu_s (no slip at any time, not even at the end),
// and after exactly half a period the contact-point velocity u = vx + omega_z r
// is reversed: u' = -u (Maw, Barber & Fawcett's elastic limit). Then
// J_t = -4 m u / 7, dvx = -4u/7, d omega_z = -10 u / (7 r). 1 %: as above
// (rigid-body lever arm, hence the stiff spring: d_max = 0.4 % of r). One
// sliding step is allowed, at the onset: the first contact step adds a full
// u dt to the spring while the overlap may be only a fraction of vn dt, so
// Ft / Fn can exceed mu_s for that single step (a discretisation artefact
// shared with LIGGGHTS' incremental spring, worth < 1e-3 of the impulse).
TEST(VerificationFriction, SmallIncidenceSticksLinearReversal) {
    const SingleThread one_thread;
    ImpactSpec s;
    s.model = NormalModel::LinearHysteretic;
    s.restitution = 1;
    s.mu_static = 0.4;
    s.mu_dynamic = 0.3;
    s.v_tangential = 0.1;
    s.tangential_ratio = 2.0 / 7.0;
    s.steps_per_contact = 1000;
    s.linear_stiffness_scale = 1e9;
    const ImpactResult r = run_wall_impact(s);
    EXPECT_LE(r.sliding_steps, 1);
    const double u = s.v_tangential;
    const double u_out = r.vt_out + r.omega_out * s.radius;
    RecordProperty("u_reversal_rel_err", sci(rel_err(u_out, -u)));
    RecordProperty("sliding_steps", sci(r.sliding_steps));
    EXPECT_LT(rel_err(u_out, -u), 0.01) << "contact-point velocity after " << u_out;
    EXPECT_LT(rel_err(r.vt_in - r.vt_out, 4 * u / 7), 0.01);
    EXPECT_LT(rel_err(-r.omega_out, 10 * u / (7 * s.radius)), 0.01);
}

// Hertz-Mindlin at small incidence: the stiffness ratio k_t/k_n = 4 G*/E* is
// constant but both springs are non-linear, so there is no simple closed form
// for the rebound; Maw's theory predicts micro-slip only near the end of the
// unloading (Fn -> 0). Checked: the contact sticks most of the time, and the
// impulses meet the rigid-body bounds of a sticking contact (below).
TEST(VerificationFriction, SmallIncidenceSticksHertz) {
    const SingleThread one_thread;
    ImpactSpec s;
    s.model = NormalModel::HertzMindlin;
    s.restitution = 0.5;
    s.mu_static = 0.4;
    s.mu_dynamic = 0.3;
    s.v_tangential = 0.1;
    const ImpactResult r = run_wall_impact(s);
    // Rigid-body bounds for a solid sphere without initial spin: a tangential
    // impulse J slows the centre by J/m and spins it to omega R = (5/2) J/m,
    // so the contact point's slip goes from vt to vt - (7/2) J/m. Full stick
    // ends the slip at Delta vt = (2/7) vt; an elastic tangential spring can
    // at most reverse it, Delta vt <= (4/7) vt. (The gross-sliding impulse
    // mu_k (1 + e) m vn, 0.45 m/s here, is 16 times that and bounds nothing.)
    const double dvt = std::abs(r.vt_in - r.vt_out);
    EXPECT_LE(dvt, 4.0 / 7.0 * s.v_tangential);
    // the contact point leaves nearly rolling: measured 3.7 % of vt
    const double slip_out = r.vt_out + r.omega_out * s.radius; // omega_z < 0 rolls along +x
    EXPECT_LT(std::abs(slip_out), 0.1 * s.v_tangential) << slip_out;
    // the angular impulse is the linear one times the lever arm: omega R /
    // Delta vt = 5/2 for an arm of R, less by the overlap's share of the arm
    // (measured 2.4816, an arm 0.74 % short on average)
    const double ratio = -r.omega_out * s.radius / dvt;
    EXPECT_LE(ratio, 2.5 * (1 + 1e-12));
    EXPECT_GT(ratio, 2.45);
    EXPECT_LT(r.sliding_steps, r.contact_steps / 5) << r.sliding_steps << " of " << r.contact_steps;
    RecordProperty("sliding_fraction", sci(double(r.sliding_steps) / r.contact_steps));
}

// A sphere resting on a plane (rotation locked: inv_inertia = 0, so it acts
// as a block) is pushed along x by a force growing linearly in time. Coulomb:
// it stays put while F <= mu_s m g and slides once F > mu_s m g, after which
// the friction force is mu_k m g. The push is applied as an impulse F dt / m
// after every step (between steps, velocity Verlet sees it as a constant force).
// Tolerance 2 % for the onset: the ramp moves F by 1e-5 mu_s m g per step and
// the sphere starts at its Hertz equilibrium overlap, so Fn = m g to < 1e-3;
// 1 % for the sliding friction, which is mu_k Fn by construction.
TEST(VerificationFriction, StaticOnsetAndDynamicFriction) {
    const SingleThread one_thread;
    World w;
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    const double mu_s = 0.5, mu_k = 0.3;
    w.materials.set_interaction(ball, ball, interaction(0.3, mu_s, mu_k));
    w.materials.set_interaction(ball, liner, interaction(0.3, mu_s, mu_k));
    const std::size_t floor = add_plane_wall(w, "floor", liner, {{{0, 0, 0}, {0, 1, 0}, "floor"}});
    (void)floor;
    const double r = 0.005, m = sphere_mass(r, kBall.rho), weight = m * kG;
    const double d0 = hertz_static_overlap(weight, e_star_of(kBall, kLiner), r);
    w.particles.add({0, r - d0, 0}, {}, {}, r, kBall.rho, ball);
    w.particles.inv_inertia[0] = 0;
    EngineSettings es;
    es.gravity = {0, -kG, 0};
    w.setup(es);
    const double dt = w.dt();
    const double ramp_s = 0.2; // F reaches mu_s m g at t = ramp_s
    const double rate = mu_s * weight / ramp_s;
    double f_onset = -1, t_onset = -1;
    double x_a = 0, d_a = -1;           // position and booked dissipation when the sliding window opens
    std::vector<double> friction_ratio; // |Ft| / Fn while sliding
    const auto n = static_cast<int>(1.5 * ramp_s / dt);
    for (int k = 0; k < n; ++k) {
        const double f_push = rate * w.time();
        w.particles.vel[0].x += f_push * dt / m;
        w.step();
        const WallSlot* slot = w.wall_slots(0);
        for (int q = 0; q < kWallSlots; ++q) {
            if (!slot[q].active) continue;
            const Vec3 nrm = slot[q].normal_body;
            const double fn = dot(slot[q].force, nrm);
            const double ft = norm(slot[q].force - nrm * fn);
            if (slot[q].hist.sliding && f_onset < 0) {
                f_onset = f_push;
                t_onset = w.time();
            }
            if (f_onset > 0 && w.time() > t_onset + 0.05 * ramp_s) {
                friction_ratio.push_back(ft / fn);
                if (d_a < 0) {
                    x_a = w.particles.pos[0].x;
                    d_a = w.energy().dissipated_j;
                }
            }
        }
        if (f_onset < 0) {
            ASSERT_LT(std::abs(w.particles.pos[0].x), 1e-4) << "crept before the onset";
        }
    }
    ASSERT_GT(f_onset, 0) << "never slid";
    RecordProperty("onset_rel_err", sci(rel_err(f_onset, mu_s * weight)));
    EXPECT_LT(rel_err(f_onset, mu_s * weight), 0.02) << "onset at F = " << f_onset / weight << " m g";
    ASSERT_FALSE(friction_ratio.empty());
    double mean = 0;
    for (double v : friction_ratio)
        mean += v;
    mean /= static_cast<double>(friction_ratio.size());
    RecordProperty("mu_k_rel_err", sci(rel_err(mean, mu_k)));
    EXPECT_LT(rel_err(mean, mu_k), 0.01) << "sliding friction " << mean;
    // the floor feels the friction as a force along +x of mu_k m g
    const GroupLoad& load = w.group_loads()[w.group_id("floor")];
    EXPECT_LT(rel_err(load.force.x, mu_k * weight), 0.02);
    EXPECT_LT(rel_err(-load.force.y, weight), 0.01);
    // energy booked while sliding on a fixed floor without rotation is the
    // friction work mu_k Fn times the slip distance (the slip is the displacement)
    const double slip = w.particles.pos[0].x - x_a, booked = w.energy().dissipated_j - d_a;
    RecordProperty("sliding_dissipation_rel_err", sci(rel_err(booked, mu_k * weight * slip)));
    EXPECT_LT(rel_err(booked, mu_k * weight * slip), 0.01)
        << "booked " << booked << " J for friction work " << mu_k * weight * slip << " J";
}

// Rolling resistance on a plane with gravity. The constant torque
// M_r = mu_r R* Fn = mu_r r m g opposes the rolling; the friction force F_x at
// the contact point keeps it rolling (v = -omega_z r):
//   m dv/dt = F_x,   I d(omega_z)/dt = mu_r r m g + r F_x
// with d(omega_z)/dt = -(dv/dt)/r and I = 2/5 m r^2:
//   -(dv/dt)(I/r + m r) = mu_r r m g  =>  dv/dt = -mu_r g / (1 + 2/5) = -5/7 mu_r g.
// The sphere then stops in t = v0 / (5/7 mu_r g) and stays at rest.
// 2 %: the item; the fitted slope is exact up to the vertical
// oscillation left from the start (the sphere starts at its static overlap).
struct RollingRun {
    std::vector<double> t, v, omega_z;
    double mechanical_lost_j = 0, dissipated_j = 0; // over the run
};
RollingRun run_rolling(RollingModel model, double mu_r, double v0, double duration_s) {
    World w;
    const MaterialId ball = add_material(w, kBall), liner = add_material(w, kLiner);
    w.materials.set_interaction(ball, ball, interaction(0.5, 0.5, 0.4, mu_r));
    w.materials.set_interaction(ball, liner, interaction(0.5, 0.5, 0.4, mu_r));
    add_plane_wall(w, "floor", liner, {{{0, 0, 0}, {0, 1, 0}, "floor"}});
    const double r = 0.005, m = sphere_mass(r, kBall.rho);
    const double d0 = hertz_static_overlap(m * kG, e_star_of(kBall, kLiner), r);
    w.particles.add({0, r - d0, 0}, {v0, 0, 0}, {0, 0, -v0 / r}, r, kBall.rho, ball);
    EngineSettings es;
    es.gravity = {0, -kG, 0};
    es.rolling = model;
    w.setup(es);
    RollingRun run;
    const EnergyReport e0 = w.energy();
    while (w.time() < duration_s) {
        w.step();
        run.t.push_back(w.time());
        run.v.push_back(w.particles.vel[0].x);
        run.omega_z.push_back(w.particles.omega[0].z);
    }
    const EnergyReport e1 = w.energy();
    run.mechanical_lost_j = (e0.kinetic_j + e0.potential_j) - (e1.kinetic_j + e1.potential_j);
    run.dissipated_j = e1.dissipated_j - e0.dissipated_j;
    return run;
}

double fitted_slope(const RollingRun& run, double t0, double t1) {
    double st = 0, sv = 0, stt = 0, stv = 0, n = 0;
    for (std::size_t k = 0; k < run.t.size(); ++k) {
        if (run.t[k] < t0 || run.t[k] > t1) continue;
        st += run.t[k];
        sv += run.v[k];
        stt += run.t[k] * run.t[k];
        stv += run.t[k] * run.v[k];
        n += 1;
    }
    return (n * stv - st * sv) / (n * stt - st * st);
}

TEST(VerificationRolling, ConstantTorqueDeceleratesAtFiveSeventhsMuRG) {
    const SingleThread one_thread;
    const double mu_r = 0.05, v0 = 0.2;
    const double a = 5.0 / 7.0 * mu_r * kG, t_stop = v0 / a;
    const RollingRun run = run_rolling(RollingModel::ConstantTorque, mu_r, v0, 1.3 * t_stop);
    const double slope = fitted_slope(run, 0.1 * t_stop, 0.8 * t_stop);
    RecordProperty("decel_rel_err", sci(rel_err(-slope, a)));
    EXPECT_LT(rel_err(-slope, a), 0.02) << "deceleration " << -slope << " vs " << a;
    // omega_z starts negative. The rolling torque itself never reverses it
    // (the cap), but when the sphere stops the tangential spring, which
    // carried the friction force m a, unloads and rings down with the
    // tangential damping: omega_z overshoots by ~3e-3 rad/s = 8e-5 omega_0,
    // decaying by ~3x per 1.4 ms period. The uncapped EDEM type A model would
    // instead flip by mu_r r m g dt / I = 1.2e-2 rad/s every step, forever.
    // Asserted: overshoot < 1e-4 omega_0 and gone (< 1e-8 omega_0) after 1.1 t_stop.
    const double w0 = v0 / 0.005;
    double w_max = -1e300;
    for (std::size_t k = 0; k < run.t.size(); ++k) {
        w_max = std::max(w_max, run.omega_z[k]);
        if (run.t[k] > 1.1 * t_stop) {
            ASSERT_LT(std::abs(run.omega_z[k]), 1e-8 * w0)
                << "sustained rolling oscillation at t = " << run.t[k];
        }
    }
    RecordProperty("omega_overshoot_over_omega0", sci(w_max / w0));
    EXPECT_LE(w_max, 1e-4 * w0) << "omega changed sign: max omega_z " << w_max;
    // at rest after t_stop (+5 % for the start-up transient)
    for (std::size_t k = 0; k < run.t.size(); ++k)
        if (run.t[k] > 1.1 * t_stop) {
            ASSERT_LT(std::abs(run.v[k]), 1e-3 * v0) << "t = " << run.t[k];
        }
}

// EPSD (Ai et al. 2011): while rolling, the spring torque sits at its limit
// mu_r R* Fn, so the deceleration is the same 5/7 mu_r g. At rest, the spring
// holds the sphere at an elastic angle ~ mu_r R* Fn / k_r and the dashpot
// damps the oscillation: the rotation angle after the stop must stay within a
// few times that elastic angle, and the angular velocity must decay. The
// energy booked as dissipated equals the mechanical energy lost.
TEST(VerificationRolling, EpsdDeceleratesAndComesToRest) {
    const SingleThread one_thread;
    const double mu_r = 0.05, v0 = 0.2, r = 0.005;
    const double a = 5.0 / 7.0 * mu_r * kG, t_stop = v0 / a;
    const RollingRun run = run_rolling(RollingModel::EPSD, mu_r, v0, 1.5 * t_stop);
    const double slope = fitted_slope(run, 0.1 * t_stop, 0.8 * t_stop);
    RecordProperty("decel_rel_err", sci(rel_err(-slope, a)));
    EXPECT_LT(rel_err(-slope, a), 0.02) << "deceleration " << -slope << " vs " << a;
    // elastic rolling angle at the limit: M / k_r = Fn / (2.25 kn mu_r R), kn = 1.5 Fn / d (Hertz)
    const double d0 = hertz_static_overlap(sphere_mass(r, kBall.rho) * kG, e_star_of(kBall, kLiner), r);
    const double angle_elastic = d0 / (1.5 * 2.25 * mu_r * r);
    double angle = 0, angle_min = 0, angle_max = 0, w_late = 0;
    for (std::size_t k = 1; k < run.t.size(); ++k) {
        if (run.t[k] < 1.1 * t_stop) continue;
        angle += run.omega_z[k] * (run.t[k] - run.t[k - 1]);
        angle_min = std::min(angle_min, angle);
        angle_max = std::max(angle_max, angle);
        if (run.t[k] > 1.4 * t_stop) w_late = std::max(w_late, std::abs(run.omega_z[k]));
    }
    RecordProperty("angle_range_over_elastic", sci((angle_max - angle_min) / angle_elastic));
    EXPECT_LT(angle_max - angle_min, 4 * angle_elastic) << "elastic angle " << angle_elastic;
    EXPECT_LT(w_late, 1e-3 * v0 / r) << "sustained rolling oscillation";
    // All the kinetic energy goes into rolling resistance (the contact sticks):
    // what is booked as dissipated must be what was lost. Measured 0.38 % (the
    // stop and the elastic rest oscillation are resolved step by step); 1 %.
    // Booking (|M_trial|^2 - M_lim^2) / 2 k_r at the limit gave +16 %.
    RecordProperty("energy_rel_err", sci(rel_err(run.dissipated_j, run.mechanical_lost_j)));
    EXPECT_LT(rel_err(run.dissipated_j, run.mechanical_lost_j), 0.01);
}

} // namespace
} // namespace ms::dem::verify
