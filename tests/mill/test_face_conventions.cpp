// The analysis (src/analysis, which knows nothing of meshes) and the mill mesh
// the engine turns must agree on what each face is: its centre angle from the
// back face (eqs. 13-15: TF gamma, FF epsilon, AL xi), the direction in which
// pressing balls push it (F_N > 0), and the sense of F_P (> 0 resists the
// counter-clockwise rotation). The analysis tests build their signals with
// the analysis's own conventions, so only this test would notice, say, the
// offsets of FF and AL swapped or a frame's sign flipped.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/face_geometry.hpp"
#include "dem/triangle_contact.hpp"
#include "mill/mill_measure.hpp"
#include "mill/mill_mesh.hpp"

namespace {

using ms::Vec3;
namespace an = ms::analysis;
namespace mi = ms::mill;

constexpr double kDeg = 3.14159265358979323846 / 180;

struct Sheet {
    Vec3 centroid{};    // area centroid
    Vec3 mean_normal{}; // area-weighted, unit; points into the drum (mesh convention)
};

Sheet sheet_of(const mi::MillMesh& mesh, int lifter, mi::LifterFace f) {
    const ms::dem::GroupId g = mesh.lifter_group(lifter, f);
    const auto& m = mesh.ring;
    Sheet s;
    double area = 0;
    Vec3 n_sum{};
    for (std::size_t t = 0; t < m.n_triangles(); ++t) {
        if (m.triangle_group[t] != g) continue;
        const Vec3 &a = m.vertices[m.triangles[t][0]], &b = m.vertices[m.triangles[t][1]],
                   &c = m.vertices[m.triangles[t][2]];
        const Vec3 n2 = cross(b - a, c - a); // twice the area, along the normal
        const double A = 0.5 * norm(n2);
        s.centroid += (a + b + c) * (A / 3);
        area += A;
        n_sum += n2;
    }
    s.centroid = s.centroid / area;
    s.mean_normal = normalized(Vec3{n_sum.x, n_sum.y, 0});
    return s;
}

an::Face analysis_face(mi::LifterFace f) {
    switch (f) {
    case mi::LifterFace::FF:
        return an::Face::FF;
    case mi::LifterFace::BF:
        return an::Face::BF;
    case mi::LifterFace::TF:
        return an::Face::TF;
    case mi::LifterFace::AL:
        return an::Face::AL;
    }
    return an::Face::FF;
}

TEST(FaceConventions, AnalysisFacesAreTheMeshSheets) {
    const mi::MillGeometrySpec spec; // SetupD100
    const mi::MillMesh mesh = mi::build_mill_mesh(spec, 0);
    an::LifterGeometry g;
    g.diameter_m = spec.diameter_m;
    g.n_lifters = spec.n_lifters;
    g.lifter_height_m = spec.lifter.height_m;
    g.base_width_m = spec.lifter.base_width_m;
    g.front_face_angle_rad = spec.lifter.front_face_angle_deg * kDeg;
    const an::FaceAngles fa = an::face_angles(g);
    for (int lifter : {0, 7, 29}) {
        const double theta_bf = (spec.first_lifter_back_face_deg + 12.0 * lifter) * kDeg;
        for (int k = 0; k < mi::kFacesPerLifter; ++k) {
            const auto mf = static_cast<mi::LifterFace>(k);
            const an::Face af = analysis_face(mf);
            ASSERT_STREQ(an::face_name(af), mi::face_name(mf));
            const Sheet s = sheet_of(mesh, lifter, mf);
            // 1. Centre angle: the analysis's offset against the sheet's area
            // centroid. They differ by up to 0.2 deg (the paper puts the FF and
            // AL centres on the projected, uncurved base; docs/mill-geometry.md);
            // the faces' offsets are 1.8 deg or more apart, so 0.3 deg tells
            // every face from its neighbours.
            double d = std::atan2(s.centroid.y, s.centroid.x) - theta_bf;
            d -= 2 * 3.14159265358979323846 * std::round(d / (2 * 3.14159265358979323846));
            EXPECT_NEAR(d / kDeg, fa.offset_rad(af) / kDeg, 0.3) << mi::face_name(mf) << " lifter " << lifter;
            // 2. Normal: balls pressing on the sheet push the wall against its
            // into-the-drum normal; that is F_N > 0. The frame at the analysis's
            // face angle is that normal to 0.3 deg (the AL is a 6 deg arc of
            // liner facets, its mean normal at the arc's middle), except where
            // the paper takes a flat face's frame at its centre angle instead of
            // the back face's: eq. 16 measures alpha from the radial at theta_FF
            // (the face is tilted by alpha from the BF radial): turned by
            // epsilon; eq. 22 uses e_r(theta_TF) for the TF, which is
            // perpendicular to the BF radial: turned by gamma (docs/analysis.md,
            // "Local frames"; the torques are not affected).
            const double th = theta_bf + fa.offset_rad(af);
            const an::FaceFrame fr = an::face_frame(af, th, g.front_face_angle_rad);
            const double cosang = -(fr.nx * s.mean_normal.x + fr.ny * s.mean_normal.y);
            const double expected_deg =
                af == an::Face::FF ? fa.epsilon_rad / kDeg : (af == an::Face::TF ? fa.gamma_rad / kDeg : 0.0);
            EXPECT_NEAR(std::acos(std::min(cosang, 1.0)) / kDeg, expected_deg, 0.3)
                << mi::face_name(mf) << " lifter " << lifter;
            // 3. Parallel: a force on the wall along +p at the sheet's centroid
            // turns it clockwise (resists the drive), except on the radial BF,
            // whose parallel force has no arm.
            const double tz = s.centroid.x * fr.py - s.centroid.y * fr.px;
            if (af == an::Face::BF)
                EXPECT_NEAR(tz, 0, 1e-6) << "lifter " << lifter;
            else
                EXPECT_LT(tz, -0.2) << mi::face_name(mf) << " lifter " << lifter; // 0.44 m (FF: x sin 30 deg)
        }
    }
}

} // namespace

namespace {

// The corner two sheets of lifter 0 share at mid-length, and the unit
// normals of a triangle of each (towards the particles).
struct Corner {
    Vec3 point, n_a, n_b;
};
Corner shared_corner(const mi::MillMesh& mm, ms::dem::GroupId a, ms::dem::GroupId b) {
    const auto& m = mm.ring;
    auto normal = [&](std::size_t t) {
        const auto& tri = m.triangles[t];
        return ms::normalized(
            ms::cross(m.vertices[tri[1]] - m.vertices[tri[0]], m.vertices[tri[2]] - m.vertices[tri[0]]));
    };
    Corner c{};
    std::size_t ta = 0, tb = 0;
    for (std::size_t t = 0; t < m.n_triangles(); ++t) {
        if (m.triangle_group[t] == a) ta = t;
        if (m.triangle_group[t] == b) tb = t;
    }
    for (std::uint32_t va : m.triangles[ta])
        for (std::uint32_t vb : m.triangles[tb])
            if (ms::norm(m.vertices[va] - m.vertices[vb]) < 1e-12) c.point = m.vertices[va];
    c.point.z = 0.5 * mm.length_m;
    c.n_a = normal(ta);
    c.n_b = normal(tb);
    return c;
}

} // namespace

// docs/walls.md, "Which group a contact on a shared edge goes to": a ball
// over a convex lifter edge gets one edge contact, on the sheet that comes
// first in the profile (back face, then top face, then front face).
TEST(FaceConventions, AConvexEdgeContactGoesToTheSheetFirstInTheProfile) {
    const mi::MillGeometrySpec spec; // SetupD100
    const mi::MillMesh mm = mi::build_mill_mesh(spec, 0);
    std::vector<std::uint32_t> lifter0;
    for (std::uint32_t t = 0; t < mm.ring.n_triangles(); ++t)
        for (mi::LifterFace f : {mi::LifterFace::FF, mi::LifterFace::BF, mi::LifterFace::TF})
            if (mm.ring.triangle_group[t] == mm.lifter_group(0, f)) lifter0.push_back(t);
    ASSERT_LE(lifter0.size(), 64u);
    const double r = 0.0055;
    const struct {
        mi::LifterFace a, b, expect;
    } edges[] = {{mi::LifterFace::BF, mi::LifterFace::TF, mi::LifterFace::BF},
                 {mi::LifterFace::TF, mi::LifterFace::FF, mi::LifterFace::TF}};
    for (const auto& e : edges) {
        const Corner c = shared_corner(mm, mm.lifter_group(0, e.a), mm.lifter_group(0, e.b));
        ASSERT_LT(ms::dot(c.n_a, c.n_b), 0.9848) << "an edge sharper than the merge angle (10 deg)";
        const Vec3 centre = c.point + ms::normalized(c.n_a + c.n_b) * (r - 1e-4); // 0.1 mm into the edge
        ms::dem::WallContact out[8];
        const int n = ms::dem::sphere_mesh_contacts(mm.ring, lifter0.data(), static_cast<int>(lifter0.size()),
                                                    centre, r, out, 8);
        ASSERT_EQ(n, 1) << "one contact: the force is counted once";
        EXPECT_EQ(out[0].feature, ms::dem::Feature::Edge);
        EXPECT_NEAR(out[0].overlap, 1e-4, 1e-9);
        EXPECT_EQ(out[0].group, mm.lifter_group(0, e.expect));
    }
}

// The sheets the virtual sensors record about and the analysis's mesh frames
// use (mill::measure_sheets): SetupD100's closed forms. The BF is the radial
// strip from R - h to R: centroid at (D - h)/2 on the BF radial, compressive
// normal +e_t (90 deg ahead). The TF is the flat top, perpendicular to the BF
// radial at R - h, w_t wide: centroid at angle gamma (eq. 8) and radius
// (R - h)/cos(gamma), normal e_r(theta_BF). The FF is tilted by alpha from
// the BF radial: normal at alpha - 90 deg. The AL is the liner's arc of equal
// facets from the FF foot to the next lifter's BF: centroid and mean normal
// at the arc's middle angle. Rounding only (1e-9).
TEST(FaceConventions, MeasuredSheetsAreTheLiftersClosedForms) {
    const mi::MillGeometrySpec spec; // SetupD100
    const mi::MillMesh mesh = mi::build_mill_mesh(spec, 0);
    const double R = 0.5 * spec.diameter_m, h = spec.lifter.height_m,
                 alpha = spec.lifter.front_face_angle_deg;
    const double wt = spec.lifter.base_width_m - h * std::tan(alpha * kDeg);
    const mi::MeasuredAngles ma = mi::measure_face_angles(mesh, 0);
    for (int lifter : {0, 13}) {
        const auto sh = mi::measure_sheets(mesh, lifter);
        const double bf = spec.first_lifter_back_face_deg + 12.0 * lifter;
        const auto rel = [&](double a) { return std::remainder(a - bf, 360.0); };
        const mi::SheetGeometry &ff = sh[0], &b = sh[1], &tf = sh[2], &al = sh[3];
        EXPECT_NEAR(rel(b.centroid_angle_deg), 0, 1e-9);
        EXPECT_NEAR(b.centroid_radius_m, R - 0.5 * h, 1e-9);
        EXPECT_NEAR(rel(b.normal_angle_deg), 90, 1e-9);
        EXPECT_NEAR(rel(tf.centroid_angle_deg), std::atan(0.5 * wt / (R - h)) / kDeg, 1e-9);
        EXPECT_NEAR(tf.centroid_radius_m, std::hypot(R - h, 0.5 * wt), 1e-9);
        EXPECT_NEAR(rel(tf.normal_angle_deg), 0, 1e-9);
        EXPECT_NEAR(rel(ff.normal_angle_deg), alpha - 90, 1e-9);
        const double mid = 0.5 * (ma.base_angle_deg + ma.pitch_deg);
        EXPECT_NEAR(rel(al.centroid_angle_deg), mid, 1e-9);
        EXPECT_NEAR(rel(al.normal_angle_deg), mid, 1e-9);
        // N equal chords of dth each: their midpoints at R cos(dth/2), spread over N dth, average to
        // R cos(dth/2) sin(N dth/2) / (N sin(dth/2))
        const int n = spec.liner_segments;
        const double dth = (ma.pitch_deg - ma.base_angle_deg) / n * kDeg;
        EXPECT_NEAR(al.centroid_radius_m,
                    R * std::cos(0.5 * dth) * std::sin(0.5 * n * dth) / (n * std::sin(0.5 * dth)), 1e-9);
        // 8.819 deg against the paper's xi = 8.927 deg: the 0.11 deg that leaks the liner's normal
        // force into F_P,AL under the paper's frame (docs/analysis.md, "Where the gap comes from")
        EXPECT_NEAR(rel(al.centroid_angle_deg), 8.819, 0.001);
    }
}
