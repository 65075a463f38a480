// SetupD100 drum geometry measured back from the built mesh.
#include <cmath>
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "dem/stl.hpp"
#include "mill/filling.hpp"
#include "mill/mill_measure.hpp"
#include "mill/mill_mesh.hpp"

using namespace ms;
using namespace ms::mill;

namespace {

const MillGeometrySpec kSetup{}; // defaults are SetupD100

double polar_deg(const Vec3& p) {
    return rad2deg(std::atan2(p.y, p.x));
}
double wrap360(double a) {
    return a - 360 * std::floor(a / 360);
}

} // namespace

// Paper eqs. 8-11 give gamma = 1.836, epsilon = 4.762, beta = 5.853, xi =
// 8.927 deg. The paper prints 3 decimals, and the lifter dimensions are
// derived (issue 3), so 0.01 deg is the agreement the derivation promises.
TEST(MillGeometry, FaceAnglesFromMeshMatchPaperEqs8to11) {
    const MillMesh mesh = build_mill_mesh(kSetup, 0);
    for (int i = 0; i < mesh.n_lifters; ++i) {
        const MeasuredAngles m = measure_face_angles(mesh, i);
        EXPECT_NEAR(m.gamma_deg, 1.836, 0.01) << "lifter " << i;
        EXPECT_NEAR(m.epsilon_deg, 4.762, 0.01) << "lifter " << i;
        EXPECT_NEAR(m.beta_deg, 5.853, 0.01) << "lifter " << i;
        EXPECT_NEAR(m.xi_deg, 8.927, 0.01) << "lifter " << i;
        EXPECT_NEAR(m.pitch_deg, 12.0, 1e-9);
    }
}

// The mesh measures back the dimensions it was built from (closed form:
// h, alpha, w_b0 and w_top = w_b0 - h tan(alpha) = 28.11 mm); 1e-9 is
// round-off on metre-sized coordinates.
TEST(MillGeometry, MeasuredLifterDimensionsAreTheSpec) {
    const MeasuredAngles m = measure_face_angles(build_mill_mesh(kSetup, 0));
    EXPECT_NEAR(m.ring_radius_m, 0.4725, 1e-9);
    EXPECT_NEAR(m.height_m, 0.034, 1e-9);
    EXPECT_NEAR(m.front_face_angle_deg, 30.0, 1e-7);
    EXPECT_NEAR(m.projected_base_width_m, 0.04774, 1e-9);
    EXPECT_NEAR(m.top_width_m, 0.04774 - 0.034 * std::tan(deg2rad(30.0)), 1e-9);
    EXPECT_NEAR(m.top_width_m, 0.0281, 2e-5); // the "top width 28.1 mm"
}

// Area centroids of the real (curved-ring) faces against their closed forms:
// TF centroid = eq. 8 exactly (flat TF perpendicular to the radial BF); FF
// centroid = midpoint of the segment TF corner -> FF foot on the liner circle;
// AL centroid = middle of the arc from the FF foot to the next BF (a uniformly
// faceted arc is symmetric about its middle). 1e-9 deg: round-off.
TEST(MillGeometry, CentroidAnglesMatchClosedForm) {
    const MeasuredAngles m = measure_face_angles(build_mill_mesh(kSetup, 0));
    const LifterOutline o = lifter_outline(kSetup.lifter, liner_radius_m(kSetup));
    const FramePoint &front = o.points[2], &foot = o.points[3]; // the TF's front corner, the FF foot
    const double gamma8 =
        rad2deg(std::atan((0.04774 - 0.034 * std::tan(deg2rad(30.0))) / (0.945 - 2 * 0.034)));
    EXPECT_NEAR(m.tf_centroid_deg, gamma8, 1e-9);
    EXPECT_NEAR(m.gamma_deg, gamma8, 1e-9);
    const double ff_mid = rad2deg(std::atan2((front.s + foot.s) / 2, (front.n + foot.n) / 2));
    EXPECT_NEAR(m.ff_centroid_deg, ff_mid, 1e-9);
    EXPECT_NEAR(m.base_angle_deg, rad2deg(o.foot_angle_rad), 1e-9);
    EXPECT_NEAR(m.al_centroid_deg, (rad2deg(o.foot_angle_rad) + 12.0) / 2, 1e-9);
    EXPECT_NEAR(std::hypot(foot.n, foot.s), 0.4725, 1e-12); // the FF ends on the liner
    // the documented size of the curvature effect (docs/mill-geometry.md)
    EXPECT_NEAR(m.epsilon_deg - m.ff_centroid_deg, 0.07, 0.01);
}

// Internal volume: the 0.0397 m^3 (paper 0.0396) within 0.5 %; the
// divergence-theorem volume equals the cross-section (shoelace) area times L
// to round-off, and is below the unlined pi R^2 L by N_lf lifter sections.
TEST(MillGeometry, InternalVolume) {
    const double v = internal_volume_m3(kSetup);
    EXPECT_NEAR(v, 0.0397, 0.005 * 0.0397);
    EXPECT_NEAR(v, build_profile(kSetup).area_m2() * kSetup.length_m, 1e-12);
    const double trapezoid = 0.034 * (0.04774 + 0.04774 - 0.034 * std::tan(deg2rad(30.0))) / 2;
    const double unlined = kPi * 0.4725 * 0.4725 * 0.060;
    EXPECT_LT(v, unlined);
    // lifters inside the circle are a little smaller than the projected trapezoid
    EXPECT_GT(v, unlined - 30 * trapezoid * 0.060);
}

TEST(MillGeometry, GroupsUniqueAndEveryTriangleAssigned) {
    const dem::GroupId first = 7;
    const MillMesh mesh = build_mill_mesh(kSetup, first);
    ASSERT_EQ(mesh.group_names.size(), 4u * 30 + 2);
    std::set<std::string> names(mesh.group_names.begin(), mesh.group_names.end());
    EXPECT_EQ(names.size(), mesh.group_names.size());
    EXPECT_EQ(mesh.group_names[0], "lifter0_FF");
    EXPECT_EQ(mesh.group_id("lifter3_TF"), mesh.lifter_group(3, LifterFace::TF));
    EXPECT_EQ(mesh.cover1_group(), first + 120);
    EXPECT_EQ(mesh.cover2_group(), first + 121);
    EXPECT_THROW(mesh.group_id("lifter30_FF"), Error);
    std::vector<int> count(mesh.group_names.size(), 0);
    const auto tally = [&](const dem::TriangleMesh& m, int wall) {
        ASSERT_EQ(m.triangle_group.size(), m.n_triangles());
        for (dem::GroupId g : m.triangle_group) {
            ASSERT_GE(g, first);
            ASSERT_LT(g - first, static_cast<int>(count.size()));
            EXPECT_EQ(mesh.group_wall[g - first], wall);
            ++count[g - first];
        }
    };
    tally(mesh.ring, 0);
    tally(mesh.cover1, 1);
    tally(mesh.cover2, 2);
    for (std::size_t k = 0; k < count.size(); ++k)
        EXPECT_GT(count[k], 0) << mesh.group_names[k];
    const auto walls = make_mill_walls(mesh, 1, 2, dem::Kinematics{});
    ASSERT_EQ(walls.size(), 3u);
    EXPECT_EQ(walls[0].mesh.n_triangles(), mesh.ring.n_triangles());
    EXPECT_EQ(walls[2].material, 2);
}

// Normals point into the drum: a step along the normal from a ring triangle's
// centroid lands inside the lined cross-section, a step against it outside;
// cover1 (z = 0) faces +z, cover2 (z = L) faces -z.
TEST(MillGeometry, NormalsPointIntoTheDrum) {
    const MillMesh mesh = build_mill_mesh(kSetup, 0);
    const MillProfile prof = build_profile(kSetup);
    const double step = 1e-4;
    for (const auto& t : mesh.ring.triangles) {
        const Vec3 &a = mesh.ring.vertices[t[0]], &b = mesh.ring.vertices[t[1]],
                   &c = mesh.ring.vertices[t[2]];
        const Vec3 n = normalized(cross(b - a, c - a));
        const Vec3 cen = (a + b + c) / 3;
        EXPECT_NEAR(n.z, 0, 1e-12);
        const Vec3 in = cen + n * step, out = cen - n * step;
        EXPECT_GT(signed_profile_distance(prof.points, in.x, in.y), 0);
        EXPECT_LT(signed_profile_distance(prof.points, out.x, out.y), 0);
    }
    const auto check_cover = [](const dem::TriangleMesh& m, double nz, double z) {
        double area = 0;
        for (const auto& t : m.triangles) {
            const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
            const Vec3 av = cross(b - a, c - a) * 0.5;
            EXPECT_GT(av.z * nz, 0);
            EXPECT_EQ(a.z, z);
            area += std::abs(av.z);
        }
        // inscribed 6K-gon of the disc, K = 19 rings: within 0.2 % of pi R^2
        EXPECT_NEAR(area, kPi * 0.4725 * 0.4725, 0.002 * kPi * 0.4725 * 0.4725);
    };
    check_cover(mesh.cover1, +1, 0.0);
    check_cover(mesh.cover2, -1, 0.060);
}

// Walking the cross-section CCW (the sense of rotation) every lifter shows
// BF, TF, FF, then its AL, and the BF of lifter i sits at 90 + 12 i deg, so
// the default sensor lifters (theta_0 = 90, 210, 330) are lifters 0, 10, 20.
TEST(MillGeometry, CcwSequenceIsBfTfFfAl) {
    const MillProfile prof = build_profile(kSetup);
    const std::size_t n = prof.points.size();
    double prev = polar_deg(prof.points[0]);
    double turned = 0;
    std::vector<int> order;
    for (std::size_t k = 0; k < n; ++k) {
        const Vec3 mid = (prof.points[k] + prof.points[(k + 1) % n]) / 2;
        const double a = polar_deg(mid);
        double d = a - prev;
        if (d < -180) d += 360;
        EXPECT_GE(d, -1e-9) << "edge " << k << " goes clockwise";
        turned += d;
        prev = a;
        const int f = prof.edge_group[k] % kFacesPerLifter;
        if (order.empty() || order.back() != f) order.push_back(f);
    }
    EXPECT_LT(turned, 360.0);
    ASSERT_EQ(order.size(), 4u * 30);
    for (std::size_t k = 0; k < order.size(); ++k) {
        const LifterFace expect[] = {LifterFace::BF, LifterFace::TF, LifterFace::FF, LifterFace::AL};
        EXPECT_EQ(order[k], static_cast<int>(expect[k % 4])) << "position " << k;
    }
    const std::size_t per_lifter = n / 30; // the BF foot starts each lifter's points
    for (int i : {0, 10, 20})
        EXPECT_NEAR(wrap360(polar_deg(prof.points[i * per_lifter])), 90.0 + 12.0 * i, 1e-9);
}

TEST(MillGeometry, RejectsImpossibleLifters) {
    MillGeometrySpec s;
    s.lifter.base_width_m = 0.015; // top width 15 - 19.6 mm < 0
    EXPECT_THROW(build_mill_mesh(s, 0), Error);
    s = MillGeometrySpec{};
    s.n_lifters = 70; // 5.6 deg bases on a 5.1 deg pitch
    EXPECT_THROW(build_mill_mesh(s, 0), Error);
    s = MillGeometrySpec{};
    s.liner_segments = -1;
    EXPECT_THROW(build_mill_mesh(s, 0), Error);
    s.liner_segments = 0; // automatic: facets <= 1.5 deg
    const MillProfile p = build_profile(s);
    EXPECT_EQ(p.points.size(), 30u * (3 + 5));
}

TEST(MillGeometry, StlExportReadsBack) {
    const MillMesh mesh = build_mill_mesh(kSetup, 0);
    const auto dir = std::filesystem::temp_directory_path() / "ms_mill_stl_test";
    std::filesystem::remove_all(dir);
    export_stl(mesh, dir.string(), true);
    EXPECT_EQ(dem::read_stl((dir / "ring.stl").string(), 0).n_triangles(), mesh.ring.n_triangles());
    EXPECT_EQ(dem::read_stl((dir / "cover2.stl").string(), 0).n_triangles(), mesh.cover2.n_triangles());
    EXPECT_EQ(dem::read_stl((dir / "lifter0_FF.stl").string(), 0).n_triangles(), 2u);
    // a user geometry made of the per-group files measures like the built one (float STL: 1e-4 deg)
    std::vector<std::string> files;
    for (const auto& name : mesh.group_names)
        files.push_back((dir / (name + ".stl")).string());
    const MillMesh user = load_mill_mesh_from_stl(files, 0, kSetup.length_m);
    EXPECT_EQ(user.n_lifters, 30);
    EXPECT_EQ(user.n_triangles(), mesh.n_triangles());
    EXPECT_NEAR(measure_face_angles(user).epsilon_deg, measure_face_angles(mesh).epsilon_deg, 1e-4);
    std::filesystem::remove_all(dir);
}
