// General liner profiles (docs/mill-geometry.md, "General liner profiles"):
// the default spec still builds SetupD100's mesh bit for bit, and the face
// angles and heights of industrial liners measured back from the built mesh
// are the ones they were specified with.
#include <cmath>

#include <gtest/gtest.h>

#include "mill/filling.hpp"
#include "mill/lifter_outline.hpp"
#include "mill/mill_measure.hpp"
#include "mill/mill_mesh.hpp"
#include "mill/operating.hpp"

using namespace ms;
using namespace ms::mill;

namespace {

/// SetupD100's cross-section as the mesher built it before general profiles
/// (commit f98a28c): the closed-form corners of a trapezoid with a radial BF,
/// with the multiply-adds the native build fused written out as fma.
MillProfile setupd100_profile_before_general_profiles(const MillGeometrySpec& spec) {
    const double R = spec.diameter_m / 2, h = spec.lifter.height_m;
    const double k = std::tan(deg2rad(spec.lifter.front_face_angle_deg));
    const double w_top = std::fma(-h, k, spec.lifter.base_width_m);
    const double qa = std::fma(k, k, 1.0), qb = 2 * std::fma(w_top, k, R - h);
    const double qc = std::fma(-R, R, std::fma(R - h, R - h, w_top * w_top));
    const double tau = -2 * qc / (qb + std::sqrt(std::fma(qb, qb, -(4 * qa * qc))));
    const double ff_n = R - h + tau, ff_s = std::fma(tau, k, w_top), foot = std::atan2(ff_s, ff_n);
    const double pitch = 2 * kPi / spec.n_lifters;
    const int m = spec.liner_segments;
    MillProfile prof;
    for (int i = 0; i < spec.n_lifters; ++i) {
        const double th = deg2rad(spec.first_lifter_back_face_deg) + i * pitch;
        const Vec3 u{std::cos(th), std::sin(th), 0}, t{-std::sin(th), std::cos(th), 0};
        const auto at = [&](double n, double s) { return u * n + t * s; };
        const int g = kFacesPerLifter * i;
        prof.points.push_back(at(R, 0));
        prof.edge_group.push_back(g + static_cast<int>(LifterFace::BF));
        prof.points.push_back(at(R - h, 0));
        prof.edge_group.push_back(g + static_cast<int>(LifterFace::TF));
        prof.points.push_back(at(R - h, w_top));
        prof.edge_group.push_back(g + static_cast<int>(LifterFace::FF));
        prof.points.push_back(at(ff_n, ff_s));
        for (int j = 0; j < m; ++j) {
            if (j > 0) {
                const double a = th + foot + (pitch - foot) * j / m;
                prof.points.push_back({R * std::cos(a), R * std::sin(a), 0});
            }
            prof.edge_group.push_back(g + static_cast<int>(LifterFace::AL));
        }
    }
    return prof;
}

/// The ball mill: 5.5 m shell, 38 rows of 65 mm lifters with a 100 mm
/// top, FF 30 deg, BF 15 deg, on 60 mm plates; a 0.5 m slice.
MillGeometrySpec ball_mill() {
    MillGeometrySpec g;
    g.diameter_m = 5.5;
    g.length_m = 0.5;
    g.n_lifters = 38;
    g.plate_thickness_m = 0.06;
    g.liner_segments = 0;
    g.lifter.height_m = 0.065;
    g.lifter.base_width_m = 0;
    g.lifter.top_width_m = 0.1;
    g.lifter.front_face_angle_deg = 30;
    g.lifter.back_face_angle_deg = 15;
    return g;
}

/// The SAG mill: 10.4 m shell, 64 rows of high-low lifters (200 and
/// 150 mm) with a 150 mm top, FF 25 deg, BF 10 deg, on 75 mm plates.
MillGeometrySpec sag_mill() {
    MillGeometrySpec g;
    g.diameter_m = 10.4;
    g.length_m = 0.5;
    g.n_lifters = 64;
    g.plate_thickness_m = 0.075;
    g.liner_segments = 0;
    LifterProfile high;
    high.height_m = 0.2;
    high.base_width_m = 0;
    high.top_width_m = 0.15;
    high.front_face_angle_deg = 25;
    high.back_face_angle_deg = 10;
    LifterProfile low = high;
    low.height_m = 0.15;
    g.lifter_rows = {high, low};
    return g;
}

/// The problem build_profile reports for `spec` (an empty key when it builds).
LinerProblem problem_of(const MillGeometrySpec& spec) {
    try {
        (void)build_profile(spec);
    } catch (const LinerError& e) {
        return e.problem();
    }
    return {};
}

/// Angle of (n, s) = (x, y) . (u, t) for the frame of the BF foot at th.
struct Frame {
    Vec3 u, t;
    explicit Frame(double th_deg)
        : u{std::cos(deg2rad(th_deg)), std::sin(deg2rad(th_deg)), 0}, t{-std::sin(deg2rad(th_deg)),
                                                                        std::cos(deg2rad(th_deg)), 0} {}
};

} // namespace

// The default spec builds the cross-section of before, bit for bit, and the
// ring is that profile extruded: two vertices and two triangles per point.
TEST(LinerProfiles, DefaultSpecIsSetupD100BitForBit) {
    const MillGeometrySpec spec;
    const MillProfile before = setupd100_profile_before_general_profiles(spec);
    const MillProfile now = build_profile(spec);
    ASSERT_EQ(now.points.size(), before.points.size());
    ASSERT_EQ(now.edge_group, before.edge_group);
    for (std::size_t k = 0; k < now.points.size(); ++k) {
        EXPECT_EQ(now.points[k].x, before.points[k].x) << k;
        EXPECT_EQ(now.points[k].y, before.points[k].y) << k;
        EXPECT_EQ(now.points[k].z, before.points[k].z) << k;
    }
    const MillMesh mesh = build_mill_mesh(spec, 0);
    const std::size_t np = before.points.size();
    ASSERT_EQ(mesh.ring.vertices.size(), 2 * np);
    ASSERT_EQ(mesh.ring.n_triangles(), 2 * np);
    EXPECT_EQ(mesh.n_triangles(), 4992u);
    for (std::size_t k = 0; k < np; ++k) {
        EXPECT_EQ(mesh.ring.vertices[2 * k].x, before.points[k].x);
        EXPECT_EQ(mesh.ring.vertices[2 * k + 1].y, before.points[k].y);
        EXPECT_EQ(mesh.ring.vertices[2 * k + 1].z, spec.length_m);
        const auto a0 = static_cast<std::uint32_t>(2 * k),
                   b0 = static_cast<std::uint32_t>(2 * ((k + 1) % np));
        EXPECT_EQ(mesh.ring.triangles[2 * k], (std::array<std::uint32_t, 3>{a0, b0 + 1, b0}));
        EXPECT_EQ(mesh.ring.triangles[2 * k + 1], (std::array<std::uint32_t, 3>{a0, a0 + 1, b0 + 1}));
        EXPECT_EQ(mesh.ring.triangle_group[2 * k], before.edge_group[k]);
    }
    // no plate: the critical speed is eq. 1's on D_M
    EXPECT_EQ(resolve_operating(spec, OperatingSpec{}).critical_speed_rad_s, critical_speed_rad_s(0.945));
}

// The ball mill measured back from its mesh, every lifter: face angles from
// the triangles' normals, heights and widths from their vertices, the liner
// at R - plate, the covers at the shell. Round-off only (1e-9).
TEST(LinerProfiles, BallMillFaceAnglesAndHeightsFromTheMesh) {
    const MillGeometrySpec spec = ball_mill();
    const MillMesh mesh = build_mill_mesh(spec, 0);
    const double R = 2.75 - 0.06, h = 0.065, pitch = 360.0 / 38;
    const double tan_sum = std::tan(deg2rad(30.0)) + std::tan(deg2rad(15.0));
    const std::vector<double> feet = back_face_angles_deg(mesh);
    for (int i = 0; i < 38; ++i) {
        const MeasuredAngles m = measure_face_angles(mesh, i);
        EXPECT_NEAR(m.front_face_angle_deg, 30, 1e-9) << i;
        EXPECT_NEAR(m.back_face_angle_deg, 15, 1e-9) << i;
        EXPECT_NEAR(m.height_m, h, 1e-9) << i;
        EXPECT_NEAR(m.top_width_m, 0.1, 1e-9) << i;
        EXPECT_NEAR(m.projected_base_width_m, 0.1 + h * tan_sum, 1e-9) << i;
        EXPECT_NEAR(m.ring_radius_m, R, 1e-9) << i;
        EXPECT_NEAR(m.shell_radius_m, 2.75, 1e-9) << i;
        EXPECT_NEAR(m.pitch_deg, pitch, 1e-9) << i;
        EXPECT_NEAR(std::remainder(feet[static_cast<std::size_t>(i)] - (90 + i * pitch), 360.0), 0, 1e-9)
            << i;
    }
    // triangle by triangle, in each lifter's own frame (n, s) at its BF foot: the inward normals of
    // the faces are FF (-sin a, cos a), BF (-sin b, -cos b), TF (-1, 0); TF vertices at n = R - h;
    // AL vertices on the liner circle
    for (std::size_t k = 0; k < mesh.ring.n_triangles(); ++k) {
        const int g = mesh.ring.triangle_group[k] - mesh.first_group;
        const Frame fr(90 + (g / kFacesPerLifter) * pitch);
        const auto& tri = mesh.ring.triangles[k];
        const Vec3 &a = mesh.ring.vertices[tri[0]], &b = mesh.ring.vertices[tri[1]],
                   &c = mesh.ring.vertices[tri[2]];
        const Vec3 nrm = normalized(cross(b - a, c - a));
        const double nn = dot(nrm, fr.u), ns = dot(nrm, fr.t);
        switch (static_cast<LifterFace>(g % kFacesPerLifter)) {
        case LifterFace::FF:
            EXPECT_NEAR(rad2deg(std::atan2(-nn, ns)), 30, 1e-9) << k;
            break;
        case LifterFace::BF:
            EXPECT_NEAR(rad2deg(std::atan2(-nn, -ns)), 15, 1e-9) << k;
            break;
        case LifterFace::TF:
            EXPECT_NEAR(nn, -1, 1e-12) << k;
            for (const Vec3* p : {&a, &b, &c})
                EXPECT_NEAR(dot(*p, fr.u), R - h, 1e-9) << k;
            break;
        case LifterFace::AL:
            for (const Vec3* p : {&a, &b, &c})
                EXPECT_NEAR(std::hypot(p->x, p->y), R, 1e-9) << k;
            break;
        }
    }
    EXPECT_NEAR(ring_enclosed_volume_m3(mesh.ring), build_profile(spec).area_m2() * 0.5, 1e-9);
    // the critical speed is that of the diameter inside the plates, 5.38 m
    EXPECT_EQ(resolve_operating(spec, OperatingSpec{}).critical_speed_rad_s, critical_speed_rad_s(5.38));
}

// High-low: 64 rows alternating 200 and 150 mm, every BF foot on the
// 5.625 deg pitch, the same face angles on both.
TEST(LinerProfiles, SagHighLowRowsAlternateHeights) {
    const MillMesh mesh = build_mill_mesh(sag_mill(), 0);
    ASSERT_EQ(mesh.n_lifters, 64);
    const std::vector<double> feet = back_face_angles_deg(mesh);
    for (int i = 0; i < 64; ++i) {
        const MeasuredAngles m = measure_face_angles(mesh, i);
        EXPECT_NEAR(m.height_m, i % 2 == 0 ? 0.2 : 0.15, 1e-9) << i;
        EXPECT_NEAR(m.front_face_angle_deg, 25, 1e-9) << i;
        EXPECT_NEAR(m.back_face_angle_deg, 10, 1e-9) << i;
        EXPECT_NEAR(m.top_width_m, 0.15, 1e-9) << i;
        EXPECT_NEAR(m.ring_radius_m, 5.2 - 0.075, 1e-9) << i;
        EXPECT_NEAR(m.pitch_deg, 5.625, 1e-9) << i;
        EXPECT_NEAR(std::remainder(feet[static_cast<std::size_t>(i)] - (90 + i * 5.625), 360.0), 0, 1e-9)
            << i;
    }
    // an odd number of lifters still cycles the rows: lifter 62 (high) is followed by lifter 0 (high)
    MillGeometrySpec odd = sag_mill();
    odd.n_lifters = 63;
    const MillMesh odd_mesh = build_mill_mesh(odd, 0);
    EXPECT_NEAR(measure_face_angles(odd_mesh, 62).height_m, 0.2, 1e-9);
    EXPECT_NEAR(measure_face_angles(odd_mesh, 61).height_m, 0.15, 1e-9);
}

// A polyline that traces the trapezoid builds the trapezoid's lifter; one
// with a chamfered top and a two-slope FF keeps its points, its groups (1 BF,
// 2 TF, 2 FF segments) and ends on the liner circle.
TEST(LinerProfiles, PolylineProfiles) {
    const MillGeometrySpec trapezoid = ball_mill();
    const double h = 0.065, kb = std::tan(deg2rad(15.0)), k = std::tan(deg2rad(30.0));
    MillGeometrySpec traced = trapezoid;
    traced.lifter.profile_polyline_m = {{0, 0}, {h, h * kb}, {h, h * kb + 0.1}, {0, h * kb + 0.1 + h * k}};
    const MeasuredAngles a = measure_face_angles(build_mill_mesh(trapezoid, 0), 5);
    const MeasuredAngles b = measure_face_angles(build_mill_mesh(traced, 0), 5);
    EXPECT_NEAR(a.front_face_angle_deg, b.front_face_angle_deg, 1e-9);
    EXPECT_NEAR(a.back_face_angle_deg, b.back_face_angle_deg, 1e-9);
    EXPECT_NEAR(a.height_m, b.height_m, 1e-12);
    EXPECT_NEAR(a.top_width_m, b.top_width_m, 1e-12);
    EXPECT_NEAR(a.base_angle_deg, b.base_angle_deg, 1e-9);
    const LifterDimensions d = lifter_dimensions(traced.lifter, liner_radius_m(traced));
    EXPECT_NEAR(d.projected_base_width_m, 0.1 + h * (k + kb), 1e-12);
    EXPECT_NEAR(d.front_face_angle_deg, 30, 1e-9);
    EXPECT_NEAR(d.back_face_angle_deg, 15, 1e-9);
    EXPECT_NEAR(d.top_width_m, 0.1, 1e-12);

    MillGeometrySpec worn = trapezoid;
    worn.lifter.profile_polyline_m = {{0, 0},        {0.06, 0.01}, {0.065, 0.02},
                                      {0.065, 0.08}, {0.05, 0.1},  {0, 0.14}};
    worn.lifter.profile_ff_segments = 2;
    const double R = liner_radius_m(worn);
    const LifterOutline o = lifter_outline(worn.lifter, R);
    ASSERT_EQ(o.points.size(), 6u);
    EXPECT_EQ(o.segment_face, (std::vector<LifterFace>{LifterFace::BF, LifterFace::TF, LifterFace::TF,
                                                       LifterFace::FF, LifterFace::FF}));
    EXPECT_NEAR(std::hypot(o.points.back().n, o.points.back().s), R, 1e-12); // the foot is on the liner
    EXPECT_EQ(o.points[3].n, R - 0.065);
    EXPECT_EQ(o.points[3].s, 0.08);
    // the foot is on the last segment's line: cut a little short of the tangent's s = 0.14
    const double slope = (o.points[5].s - 0.1) / (o.points[5].n - (R - 0.05));
    EXPECT_NEAR(slope, (0.14 - 0.1) / 0.05, 1e-9);
    EXPECT_LT(o.points[5].s, 0.14);
    const MillProfile prof = build_profile(worn);
    const std::vector<int> first(prof.edge_group.begin(), prof.edge_group.begin() + 5);
    EXPECT_EQ(first, (std::vector<int>{1, 2, 2, 0, 0})); // BF, TF, TF, FF, FF of lifter 0
    EXPECT_EQ(prof.edge_group[5], 3);                    // then its AL
    const MeasuredAngles w = measure_face_angles(build_mill_mesh(worn, 0), 0);
    EXPECT_NEAR(w.height_m, 0.065, 1e-12);
    EXPECT_NEAR(w.top_width_m, 0.07, 1e-12);
    EXPECT_NEAR(w.back_face_angle_deg, rad2deg(std::atan2(0.01, 0.06)), 1e-9);
}

// The measured sheets of an inclined BF: its compressive normal is 90 - b
// ahead of the foot (the paper's radial BF: 90), the FF's a - 90 as before.
TEST(LinerProfiles, SheetsOfInclinedFaces) {
    const MillMesh mesh = build_mill_mesh(ball_mill(), 0);
    for (int i : {0, 19}) {
        const auto sheets = measure_sheets(mesh, i);
        const double foot = 90 + i * 360.0 / 38;
        const auto rel = [&](double a) { return std::remainder(a - foot, 360.0); };
        EXPECT_NEAR(rel(sheets[static_cast<int>(LifterFace::BF)].normal_angle_deg), 75, 1e-9);
        EXPECT_NEAR(rel(sheets[static_cast<int>(LifterFace::FF)].normal_angle_deg), -60, 1e-9);
        EXPECT_NEAR(rel(sheets[static_cast<int>(LifterFace::TF)].normal_angle_deg), 0, 1e-9);
        EXPECT_GT(rel(sheets[static_cast<int>(LifterFace::BF)].centroid_angle_deg), 0); // leaning back
    }
}

// The filling keeps clear of a general liner: plates, inclined faces, rows.
TEST(LinerProfiles, FillingKeepsClearOfTheGeneralLiner) {
    const MillGeometrySpec spec = sag_mill();
    const double r = 0.0625; // 125 mm balls
    const std::vector<Vec3> pos = fill_positions(spec, 1500, r, 7);
    const MillProfile prof = build_profile(spec);
    ASSERT_EQ(pos.size(), 1500u);
    for (const Vec3& p : pos)
        ASSERT_GE(signed_profile_distance(prof.points, p.x, p.y), r * 1.0099) << p.x << " " << p.y;
}

// Every impossible liner names the key to change, in its row.
TEST(LinerProfiles, RejectsImpossibleLinersNamingTheKey) {
    const auto expect = [](const MillGeometrySpec& s, int row, const std::string& key,
                           const std::string& words) {
        const LinerProblem p = problem_of(s);
        EXPECT_EQ(p.key, key) << p.message;
        EXPECT_EQ(p.row, row) << p.key << ": " << p.message;
        EXPECT_NE(p.message.find(words), std::string::npos) << p.message;
    };
    MillGeometrySpec s = ball_mill();
    s.lifter.top_width_m = -0.01;
    expect(s, -1, "top_width_m", "needs a width");
    s = ball_mill();
    s.lifter.base_width_m = 0.2;
    expect(s, -1, "top_width_m", "give one of base_width_m");
    s = ball_mill();
    s.lifter.top_width_m = 0;
    s.lifter.base_width_m = 0.05; // 50 mm - 65 mm (tan 30 + tan 15) < 0
    expect(s, -1, "base_width_m", "no top face");
    s = ball_mill();
    s.lifter.front_face_angle_deg = 85;
    expect(s, -1, "front_face_angle_deg", "[0, 80)");
    s = ball_mill();
    s.lifter.back_face_angle_deg = -5;
    expect(s, -1, "back_face_angle_deg", "[0, 80)");
    s = ball_mill();
    s.lifter.height_m = 2.7; // the liner is at 2.69 m
    expect(s, -1, "height_m", "liner radius");
    s = ball_mill();
    s.plate_thickness_m = 2.75;
    expect(s, -1, "plate_thickness_m", "shell radius");
    s = ball_mill();
    s.n_lifters = 120; // 166 mm lifter bases on a 141 mm pitch
    expect(s, -1, "n_lifters", "do not fit");
    s = ball_mill();
    s.n_lifters = 52;                   // a 6.9 deg pitch: 30 deg lifters fit (3.3 deg),
    s.lifter.front_face_angle_deg = 79; // but this FF meets the liner 7.2 deg from the BF foot
    expect(s, -1, "n_lifters", "FF foot");
    s = sag_mill();
    s.lifter_rows[1].top_width_m = 0.45; // the low row overlaps the next high one
    expect(s, -1, "n_lifters", "mill.lifter_rows[1]");
    s = sag_mill();
    s.lifter_rows[1].height_m = 0;
    expect(s, 1, "height_m", "liner radius");

    const auto polyline = [](std::vector<std::array<double, 2>> pts) {
        MillGeometrySpec g = ball_mill();
        g.lifter.profile_polyline_m = std::move(pts);
        return g;
    };
    expect(polyline({{0, 0}, {0.06, 0}, {0.06, 0.05}}), -1, "profile_polyline_m", "at least 4");
    expect(polyline({{0, 0.01}, {0.06, 0}, {0.06, 0.05}, {0, 0.08}}), -1, "profile_polyline_m", "BF foot");
    expect(polyline({{0, 0}, {0.06, 0}, {-0.01, 0.05}, {0, 0.08}}), -1, "profile_polyline_m",
           "leaves the drum");
    expect(polyline({{0, 0}, {0.06, 0.08}, {0.06, 0.0}, {0.03, 0.1}, {0, 0.03}}), -1, "profile_polyline_m",
           "crosses itself");
    expect(polyline({{0, 0}, {0.06, 0}, {0.06, 0.05}, {0.07, 0.08}}), -1, "profile_polyline_m", "descend");
    expect(polyline({{0, 0}, {0.06, 0}, {0.06, 0}, {0, 0.08}}), -1, "profile_polyline_m", "coincide");
    s = polyline({{0, 0}, {0.06, 0}, {0.06, 0.05}, {0, 0.08}});
    s.lifter.profile_bf_segments = 0;
    expect(s, -1, "profile_bf_segments", ">= 1");

    // an outline that hooks over its own liner facet (one facet per span): between the chord and the
    // circle, outside the drum, although inside the liner circle
    s = ball_mill();
    s.liner_segments = 1;
    const double R = liner_radius_m(s), pitch = 2 * kPi / 38, foot = deg2rad(4.0);
    const double mid = (foot + pitch) / 2, phi = mid + 0.2 * (pitch - foot);
    const double chord = R * std::cos((pitch - foot) / 2) / std::cos(phi - mid), rho = (chord + R) / 2;
    s.lifter.profile_polyline_m = {{0, 0},
                                   {0.065, 0},
                                   {0.065, 0.1},
                                   {R - rho * std::cos(phi), rho * std::sin(phi)},
                                   {R - R * std::cos(foot), R * std::sin(foot)}};
    s.lifter.profile_ff_segments = 2;
    expect(s, -1, "profile_polyline_m", "crosses itself between lifters 0 and 1");
}
