#include "mill/mill_measure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "common/error.hpp"

namespace ms::mill {
namespace {

struct FaceStats {
    double area = 0;
    Vec3 centroid{}; // area centroid
    Vec3 normal{};   // unit, area-weighted (inward)
    std::vector<Vec3> vertices;
};

FaceStats face_stats(const dem::TriangleMesh& mesh, dem::GroupId g, const std::string& name) {
    FaceStats fs;
    Vec3 moment{}, area_vec{};
    for (std::size_t k = 0; k < mesh.n_triangles(); ++k) {
        if (mesh.triangle_group[k] != g) continue;
        const auto& t = mesh.triangles[k];
        const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
        const Vec3 av = cross(b - a, c - a) * 0.5;
        const double ar = norm(av);
        fs.area += ar;
        moment += (a + b + c) * (ar / 3);
        area_vec += av;
        fs.vertices.push_back(a);
        fs.vertices.push_back(b);
        fs.vertices.push_back(c);
    }
    if (!(fs.area > 0)) throw Error(fmt::format("mill mesh: face group '{}' has no area", name));
    fs.centroid = moment / fs.area;
    fs.normal = normalized(area_vec);
    return fs;
}

double wrap_pi(double a) {
    while (a > kPi)
        a -= 2 * kPi;
    while (a <= -kPi)
        a += 2 * kPi;
    return a;
}

double polar_angle(const Vec3& p) {
    return std::atan2(p.y, p.x);
}

/// The BF foot: the BF's vertex farthest from the axis, on the liner (the BF
/// rises from it radially or leaning back); the lifter's angle.
Vec3 back_face_foot(const FaceStats& bf) {
    Vec3 foot = bf.vertices.front();
    for (const Vec3& p : bf.vertices)
        if (std::hypot(p.x, p.y) > std::hypot(foot.x, foot.y)) foot = p;
    return foot;
}

} // namespace

std::array<SheetGeometry, 4> measure_sheets(const MillMesh& mesh, int lifter) {
    std::array<SheetGeometry, 4> out;
    for (int f = 0; f < kFacesPerLifter; ++f) {
        const auto face = static_cast<LifterFace>(f);
        const FaceStats fs = face_stats(mesh.ring, mesh.lifter_group(lifter, face),
                                        fmt::format("lifter{}_{}", lifter, face_name(face)));
        SheetGeometry& g = out[static_cast<std::size_t>(f)];
        g.centroid = fs.centroid;
        g.centroid_radius_m = std::hypot(fs.centroid.x, fs.centroid.y);
        g.centroid_angle_deg = polar_angle(fs.centroid) * 180 / kPi;
        g.normal_angle_deg = std::atan2(-fs.normal.y, -fs.normal.x) * 180 / kPi;
        g.area_m2 = fs.area;
    }
    return out;
}

MeasuredAngles measure_face_angles(const MillMesh& mesh, int lifter) {
    if (mesh.n_lifters < 2) throw Error("mill mesh: measuring face angles needs at least two lifters");
    const auto stats = [&](int i, LifterFace f) {
        return face_stats(mesh.ring, mesh.lifter_group(i, f), fmt::format("lifter{}_{}", i, face_name(f)));
    };
    const FaceStats bf = stats(lifter, LifterFace::BF), tf = stats(lifter, LifterFace::TF),
                    ff = stats(lifter, LifterFace::FF), al = stats(lifter, LifterFace::AL);
    const FaceStats bf_next = stats((lifter + 1) % mesh.n_lifters, LifterFace::BF);

    // Lifter frame: n along the radial through the BF foot, s perpendicular (CCW).
    const Vec3 foot = back_face_foot(bf);
    const double th = polar_angle(foot);
    const Vec3 u{std::cos(th), std::sin(th), 0}, t{-std::sin(th), std::cos(th), 0};
    const auto rel = [&](const Vec3& p) { return wrap_pi(polar_angle(p) - th); };

    MeasuredAngles m;
    m.pitch_deg = rad2deg(rel(back_face_foot(bf_next)));
    if (m.pitch_deg <= 0) m.pitch_deg += 360;

    // the liner's radius at the foot; the height to the lifter's point nearest the axis along u
    m.ring_radius_m = dot(foot, u);
    double n_min = m.ring_radius_m;
    for (const FaceStats* f : {&bf, &tf, &ff})
        for (const Vec3& p : f->vertices)
            n_min = std::min(n_min, dot(p, u));
    m.height_m = m.ring_radius_m - n_min;
    for (const Vec3& p : mesh.cover1.vertices)
        m.shell_radius_m = std::max(m.shell_radius_m, std::hypot(p.x, p.y));
    double s_min = std::numeric_limits<double>::max(), s_max = -s_min;
    for (const Vec3& p : tf.vertices) {
        s_min = std::min(s_min, dot(p, t));
        s_max = std::max(s_max, dot(p, t));
    }
    m.top_width_m = s_max - s_min;

    // FF plane: inward normal (-sin a, cos a) in (n, s); s(n) = s_c + (n - n_c) tan a.
    const double nn = dot(ff.normal, u), ns = dot(ff.normal, t);
    const double alpha = std::atan2(-nn, ns);
    m.front_face_angle_deg = rad2deg(alpha);
    // BF leaning back by b: inward normal (-sin b, -cos b) in (n, s)
    m.back_face_angle_deg = rad2deg(std::atan2(-dot(bf.normal, u), -dot(bf.normal, t)));
    const double n_c = dot(ff.centroid, u), s_c = dot(ff.centroid, t);
    const auto ff_s_at = [&](double n) { return s_c + (n - n_c) * std::tan(alpha); };
    m.projected_base_width_m = ff_s_at(m.ring_radius_m);

    m.tf_centroid_deg = rad2deg(rel(tf.centroid));
    m.ff_centroid_deg = rad2deg(rel(ff.centroid));
    m.al_centroid_deg = rad2deg(rel(al.centroid));
    double base = std::numeric_limits<double>::max();
    for (const Vec3& p : al.vertices)
        base = std::min(base, rel(p));
    m.base_angle_deg = rad2deg(base);

    const double n_mid = m.ring_radius_m - m.height_m / 2;
    m.gamma_deg = m.tf_centroid_deg;                            // eq. 8
    m.epsilon_deg = rad2deg(std::atan2(ff_s_at(n_mid), n_mid)); // eq. 9
    m.beta_deg = 2 * (m.epsilon_deg - m.gamma_deg);             // eq. 10
    m.xi_deg = m.pitch_deg / 2 + m.beta_deg / 2;                // eq. 11
    return m;
}

std::vector<double> back_face_angles_deg(const MillMesh& mesh) {
    std::vector<double> out;
    for (int i = 0; i < mesh.n_lifters; ++i) {
        const std::string name = fmt::format("lifter{}_BF", i);
        if (!mesh.has_group(name)) { // a user mesh may skip a lifter: it just cannot be a sensor
            out.push_back(std::numeric_limits<double>::quiet_NaN());
            continue;
        }
        const Vec3 foot = back_face_foot(face_stats(mesh.ring, mesh.group_id(name), name));
        out.push_back(wrap_360(rad2deg(polar_angle(foot))));
    }
    return out;
}

double ring_enclosed_volume_m3(const dem::TriangleMesh& ring) {
    double v = 0;
    for (const auto& t : ring.triangles) {
        const Vec3 &a = ring.vertices[t[0]], &b = ring.vertices[t[1]], &c = ring.vertices[t[2]];
        const Vec3 area_inward = cross(b - a, c - a) * 0.5;
        const Vec3 cen = (a + b + c) / 3;
        v -= 0.5 * (cen.x * area_inward.x + cen.y * area_inward.y);
    }
    return v;
}

double internal_volume_m3(const MillGeometrySpec& spec) {
    return ring_enclosed_volume_m3(build_mill_mesh(spec, 0).ring);
}

} // namespace ms::mill
