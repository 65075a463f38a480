// Virtual sensors: which lifters a layout records (theta0 -> lifter, the
// 0.5 deg rule, wrapping), and what a sample holds (interval means of the
// group loads, the interval's midpoint time and drum angle) when the time
// step does not divide the sample interval.
#include <cmath>

#include <gtest/gtest.h>

#include "../dem/verification_util.hpp"
#include "common/error.hpp"
#include "mill/mill_mesh.hpp"
#include "sensors/virtual_sensors.hpp"

namespace ms::sensors {
namespace {

struct Drum {
    mill::MillGeometrySpec geom; // SetupD100: 30 lifters, lifter 0's back face at 90 deg
    mill::MillMesh mesh = mill::build_mill_mesh(geom, 0);
};

TEST(SensorLayout, Theta0PicksTheLifterAndWraps) {
    const Drum d;
    ASSERT_EQ(d.mesh.n_lifters, 30);
    mill::SensorSpec spec;
    spec.theta0_deg = {90, 210, 330, 450, -270, 90.4, 66};
    const SensorLayout L = make_layout(d.mesh, d.geom, spec);
    ASSERT_EQ(L.sensors.size(), 7u);
    const int lifter[7] = {0, 10, 20, 0, 0, 0, 28}; // 66 = 90 - 2 x 12 deg: lifter 28
    const double theta0[7] = {90, 210, 330, 90, 90, 90, 66};
    for (std::size_t k = 0; k < 7; ++k) {
        EXPECT_EQ(L.sensors[k].name, "vs" + std::to_string(k + 1));
        EXPECT_EQ(L.sensors[k].lifter, lifter[k]) << k;
        EXPECT_NEAR(L.sensors[k].theta0_deg, theta0[k], 1e-9) << k; // the lifter's own back face, in [0, 360)
        for (int f = 0; f < mill::kFacesPerLifter; ++f)
            EXPECT_EQ(L.sensors[k].sheets[f],
                      d.mesh.lifter_group(lifter[k], static_cast<mill::LifterFace>(f)));
    }
    EXPECT_EQ(L.ring_groups.size(), 4u * 30u); // every sheet of the ring
    EXPECT_EQ(L.cover1, d.mesh.cover1_group());
    EXPECT_EQ(L.cover2, d.mesh.cover2_group());
}

TEST(SensorLayout, AllLiftersInOrderWithinOneTurn) {
    const Drum d;
    mill::SensorSpec spec;
    spec.all_lifters = true;
    const SensorLayout L = make_layout(d.mesh, d.geom, spec);
    ASSERT_EQ(L.sensors.size(), 30u);
    for (int i = 0; i < 30; ++i) {
        EXPECT_EQ(L.sensors[i].lifter, i);
        EXPECT_NEAR(L.sensors[i].theta0_deg, std::fmod(90.0 + 12.0 * i, 360.0), 1e-9);
    }
}

TEST(SensorLayout, Theta0BetweenLiftersNamesTheKey) {
    const Drum d;
    mill::SensorSpec spec;
    spec.theta0_deg = {96};
    try {
        make_layout(d.mesh, d.geom, spec);
        FAIL() << "96 deg is half a pitch from every lifter";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("sensors.theta0_deg = 96"), std::string::npos) << e.what();
    }
    spec.theta0_deg = {90.6}; // just beyond 0.5 deg
    EXPECT_THROW(make_layout(d.mesh, d.geom, spec), Error);
}

// A user's liner (mill.user_stl): the sensors start where its own back faces
// are, whatever first_lifter_back_face_deg says (the case's parametric value
// describes a drum that is not simulated).
TEST(SensorLayout, UserMeshSensorsStartAtItsOwnBackFaces) {
    mill::MillGeometrySpec turned;
    turned.first_lifter_back_face_deg = 93; // the user's drum, turned by 3 deg
    const mill::MillMesh user = mill::build_mill_mesh(turned, 0);
    mill::MillGeometrySpec geom; // the case: back faces at 90 + 12 i
    geom.user_stl = {"user.stl"};
    mill::SensorSpec spec;
    spec.theta0_deg = {93, 213, 333};
    const SensorLayout L = make_layout(user, geom, spec);
    ASSERT_EQ(L.sensors.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(L.sensors[k].lifter, static_cast<int>(10 * k));
        EXPECT_NEAR(L.sensors[k].theta0_deg, 93 + 120.0 * static_cast<double>(k), 1e-9);
    }
    spec.theta0_deg = {90}; // the parametric angle is 3 deg off every user lifter
    EXPECT_THROW(make_layout(user, geom, spec), Error);
    // a user mesh without lifter 5's back face: lifter 5 cannot be a sensor, the others can
    mill::MillMesh gap = user;
    gap.group_names[gap.lifter_group(5, mill::LifterFace::BF) - gap.first_group] = "spare";
    spec.theta0_deg = {93, 105};
    EXPECT_EQ(make_layout(gap, geom, spec).sensors.at(1).lifter, 1);
    spec.theta0_deg = {153}; // lifter 5
    EXPECT_THROW(make_layout(gap, geom, spec), Error);
    spec.theta0_deg = {93};
    spec.all_lifters = true;
    const SensorLayout all = make_layout(user, geom, spec);
    ASSERT_EQ(all.sensors.size(), 30u);
    EXPECT_NEAR(all.sensors[29].theta0_deg, std::fmod(93 + 12.0 * 29, 360.0), 1e-9);
}

// A ball resting on a floor (one group) at x = 2 cm: the floor carries m g
// downwards and a z-torque x F_y = -0.02 m g. With dt = 30 us and 100 us
// samples an interval closes after 3 steps (90 us: the rule closes it within
// half a step); every sample is the mean over its own steps, timed at their
// midpoint, with the drum angle of that time. The sheet's moment about its
// centroid c (5 mm from the axis, turning with the drum at 2 rad/s) is the
// closed form -m g (0.02 - c_x(t)): the ball's weight acting 0.02 - c_x from
// the centroid, i.e. the centre of pressure at the ball's contact point.
TEST(SignalRecorder, SamplesAreIntervalMeansAtTheirMidpoints) {
    using namespace ms::dem;
    using namespace ms::dem::verify;
    const SingleThread one_thread;
    World w;
    const MaterialId ball = add_material(w, kBall), floor = add_material(w, kLiner);
    w.materials.set_interaction(ball, ball, interaction(0.3, 0.5, 0.5));
    w.materials.set_interaction(ball, floor, interaction(0.3, 0.5, 0.5));
    add_mesh_wall(w, "floor", floor, triangulated_square(0.05, 4, 0, 0));
    const double r = 0.005;
    w.particles.add({0.02, r, 0.001}, {}, {}, r, kBall.rho, ball);
    EngineSettings es;
    es.gravity = {0, -9.81, 0};
    es.dt_s = 3e-5;
    w.setup(es);
    const GroupId g = w.group_id("floor");
    SensorLayout L;
    L.sensors.push_back({"vs1", 0, 90, {g, g, g, g}});
    L.sensors[0].geometry[0].centroid = {0.005, 0, 0}; // FF: turns with the drum
    L.sensors[0].geometry[1].centroid = {0.02, 0, 0};  // BF: under the ball at t = 0
    L.ring_groups = {g, g};
    L.cover1 = L.cover2 = g;
    Kinematics turn;
    turn.omega_rad_s = 2;
    SignalRecorder rec(L, 1e-4, turn);
    ASSERT_EQ(rec.columns().size(), 3u + 4 * kPerSheet + 3u);
    EXPECT_EQ(rec.columns()[3], "vs1_FF_fx_n");
    EXPECT_EQ(rec.columns()[7], "vs1_FF_mc_nm");
    EXPECT_EQ(rec.columns()[8], "vs1_BF_fx_n");
    const double mg = w.particles.mass[0] * 9.81;
    int samples = 0;
    for (int step = 1; step <= 30000; ++step) {
        w.step();
        if (!rec.accumulate(w)) {
            EXPECT_NE(step % 3, 0) << step;
            continue;
        }
        EXPECT_EQ(step % 3, 0) << step;
        const SensorSample s = rec.take();
        EXPECT_NEAR(s.t_mid_s, (step - 1.5) * 3e-5, 1e-12);
        EXPECT_NEAR(s.mill_angle_rad, turn.angle_at(s.t_mid_s), 1e-12);
        EXPECT_NEAR(s.omega_rad_s, 2, 1e-12);
        if (step > 20000) { // settled (0.6 s): static load, to the engine's rounding
            EXPECT_NEAR(s.sheet[1], -mg, 1e-6 * mg);
            EXPECT_NEAR(s.sheet[0], 0, 1e-6 * mg);
            EXPECT_NEAR(s.sheet[3], -0.02 * mg, 1e-6 * mg);
            EXPECT_NEAR(s.ring_tz_nm, 2 * s.sheet[3], 1e-12); // two ring groups, both the floor
            EXPECT_EQ(s.cover1_tz_nm, s.sheet[3]);
            // the interval mean of cos(2 t) is cos(2 t_mid) to (2 dt_sample)^2 / 24 = 2e-9
            const double cx = 0.005 * std::cos(2 * s.t_mid_s);
            EXPECT_NEAR(s.sheet[4], -mg * (0.02 - cx), 1e-6 * mg);
            // BF's centroid is turned too: 0.02 m from the axis at the drum angle
            const double cx_bf = 0.02 * std::cos(2 * s.t_mid_s);
            EXPECT_NEAR(s.sheet[kPerSheet + 4], -mg * (0.02 - cx_bf), 1e-6 * mg);
        }
        ++samples;
    }
    EXPECT_EQ(samples, 10000);
}

} // namespace
} // namespace ms::sensors
