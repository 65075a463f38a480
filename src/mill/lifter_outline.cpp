#include "mill/lifter_outline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace ms::mill {

std::string LinerProblem::table() const {
    for (const char* ring_key : {"n_lifters", "diameter_m", "length_m", "liner_segments"})
        if (key == ring_key) return "mill";
    if (row < 0 || key == "plate_thickness_m") return "mill.lifter";
    return fmt::format("mill.lifter_rows[{}]", row);
}

LinerError::LinerError(LinerProblem p)
    : Error(fmt::format("mill geometry: {}.{}: {}", p.table(), p.key, p.message)), problem_(std::move(p)) {}

bool segments_touch(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const auto orient = [](const Vec3& p, const Vec3& q, const Vec3& r) {
        const double v = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
        return (v > 0) - (v < 0);
    };
    const auto within = [](const Vec3& p, const Vec3& q, const Vec3& r) { // r on the line pq: in the box?
        return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
               r.y <= std::max(p.y, q.y);
    };
    const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
    if (o1 != o2 && o3 != o4) return true;
    return (o1 == 0 && within(a, b, c)) || (o2 == 0 && within(a, b, d)) || (o3 == 0 && within(c, d, a)) ||
           (o4 == 0 && within(c, d, b));
}

namespace {

[[noreturn]] void fail(int row, const char* key, std::string message) {
    throw LinerError({row, key, std::move(message)});
}

// The arithmetic of the FF foot is written with explicit fma: these are the
// operations the native build contracted before general profiles, so that
// SetupD100's mesh stays the same bit for bit whatever the compiler now
// fuses (a product used twice is not fused: 1 ulp moved the FF foot).

/// n^2 + s^2 - R^2: negative inside the liner circle.
double power_of_point(FramePoint a, double R) {
    return std::fma(-R, R, std::fma(a.n, a.n, a.s * a.s));
}

/// Where the line from `a` (inside the liner circle) with slope ds/dn = k,
/// followed outwards (n growing), meets the circle of radius R.
FramePoint foot_on_liner(FramePoint a, double k, double R) {
    const double qa = std::fma(k, k, 1.0);
    const double qb = 2 * std::fma(a.s, k, a.n);
    const double qc = power_of_point(a, R);
    const double tau = -2 * qc / (qb + std::sqrt(std::fma(qb, qb, -(4 * qa * qc)))); // stable root, tau > 0
    return {a.n + tau, std::fma(tau, k, a.s)};
}

void check_face_angle(int row, const char* key, double deg) {
    if (!(deg >= 0) || !(deg < 80))
        fail(row, key,
             fmt::format("must be in [0, 80) deg, got {} (0: radial; near 90 the face lies flat)", deg));
}

LifterOutline trapezoid(const LifterProfile& p, double R, int row) {
    const double h = p.height_m;
    if (!(h > 0) || !(h < R))
        fail(row, "height_m", fmt::format("{} m must be in (0, {} m), the liner radius", h, R));
    check_face_angle(row, "front_face_angle_deg", p.front_face_angle_deg);
    check_face_angle(row, "back_face_angle_deg", p.back_face_angle_deg);
    const double k = std::tan(deg2rad(p.front_face_angle_deg));
    const double kb = std::tan(deg2rad(p.back_face_angle_deg));
    const bool by_base = p.base_width_m > 0, by_top = p.top_width_m > 0;
    if (by_base && by_top)
        fail(row, "top_width_m",
             fmt::format("give one of base_width_m ({} m) and top_width_m ({} m): each fixes the other",
                         p.base_width_m, p.top_width_m));
    if (!by_base && !by_top)
        fail(row, p.top_width_m < 0 ? "top_width_m" : "base_width_m",
             fmt::format("the lifter needs a width: base_width_m or top_width_m > 0 (got {} m and {} m)",
                         p.base_width_m, p.top_width_m));
    const double w_top = by_base ? std::fma(-h, k + kb, p.base_width_m) : p.top_width_m;
    if (!(w_top > 0))
        fail(row, "base_width_m",
             fmt::format(
                 "the lifter has no top face: {} = {:.4g} m must be positive",
                 p.back_face_angle_deg == 0
                     ? "base_width_m - height_m tan(front_face_angle_deg)"
                     : "base_width_m - height_m (tan(front_face_angle_deg) + tan(back_face_angle_deg))",
                 w_top));
    LifterOutline o;
    o.points = {{R, 0}, {R - h, h * kb}, {R - h, std::fma(h, kb, w_top)}};
    const FramePoint& front = o.points.back();
    if (!(power_of_point(front, R) < 0))
        fail(row, by_base ? "base_width_m" : "top_width_m",
             fmt::format("the top face ({:.4g} m wide at {:.4g} m from the axis) reaches beyond the liner "
                         "circle of radius {:.4g} m",
                         w_top, R - h, R));
    o.points.push_back(foot_on_liner(front, k, R));
    o.segment_face = {LifterFace::BF, LifterFace::TF, LifterFace::FF};
    return o;
}

void check_polyline_crossings(const LifterOutline& o, int row) {
    const auto at = [&](std::size_t k) { return Vec3{o.points[k].n, o.points[k].s, 0}; };
    const std::size_t m = o.points.size() - 1; // segments
    for (std::size_t k = 0; k < m; ++k)
        if (o.points[k].n == o.points[k + 1].n && o.points[k].s == o.points[k + 1].s)
            fail(row, "profile_polyline_m", fmt::format("points {} and {} coincide", k, k + 1));
    for (std::size_t k = 0; k < m; ++k) {
        const Vec3 a = at(k), b = at(k + 1);
        if (k + 1 < m) { // the next segment must not turn straight back along this one
            const Vec3 c = at(k + 2);
            const Vec3 d1 = b - a, d2 = c - b;
            if (d1.x * d2.y - d1.y * d2.x == 0 && d1.x * d2.x + d1.y * d2.y < 0)
                fail(row, "profile_polyline_m",
                     fmt::format("the polyline turns back on itself at point {}", k + 1));
        }
        for (std::size_t j = k + 2; j < m; ++j)
            if (segments_touch(a, b, at(j), at(j + 1)))
                fail(row, "profile_polyline_m",
                     fmt::format("the polyline crosses itself: segment {}-{} meets segment {}-{}", k, k + 1,
                                 j, j + 1));
    }
}

LifterOutline polyline(const LifterProfile& p, double R, int row) {
    const auto& q = p.profile_polyline_m;
    const int bf = p.profile_bf_segments, ff = p.profile_ff_segments;
    if (bf < 1) fail(row, "profile_bf_segments", fmt::format("must be >= 1, got {}", bf));
    if (ff < 1) fail(row, "profile_ff_segments", fmt::format("must be >= 1, got {}", ff));
    const int segments = static_cast<int>(q.size()) - 1;
    if (segments < bf + ff + 1)
        fail(row, "profile_polyline_m",
             fmt::format("has {} points; {} BF and {} FF segments with a TF between them need at least {}",
                         q.size(), bf, ff, bf + ff + 2));
    if (q[0][0] != 0 || q[0][1] != 0)
        fail(row, "profile_polyline_m",
             fmt::format("must start at the BF foot [0.0, 0.0] (the lifter's angle), got [{}, {}]", q[0][0],
                         q[0][1]));
    LifterOutline o;
    for (std::size_t k = 0; k < q.size(); ++k) {
        const double height = q[k][0], offset = q[k][1];
        if (!std::isfinite(height) || !std::isfinite(offset))
            fail(row, "profile_polyline_m", fmt::format("point {} is not finite", k));
        o.points.push_back({R - height, offset});
        const FramePoint& pt = o.points.back();
        const bool interior = k > 0 && k + 1 < q.size(); // the feet are put on the liner circle
        if (interior && !(pt.n > 0))
            fail(row, "profile_polyline_m",
                 fmt::format("point {} [{}, {}] reaches past the drum axis (heights < {} m)", k, height,
                             offset, R));
        if (interior && !(power_of_point(pt, R) < 0))
            fail(
                row, "profile_polyline_m",
                fmt::format("point {} [{}, {}] lies on or beyond the liner circle of radius {} m: the lifter "
                            "leaves the drum",
                            k, height, offset, R));
    }
    // The FF follows its last segment's line to the liner circle: a last point
    // on the tangent at the BF foot (height 0, as the trapezoid's w_b0) ends a
    // little early, where the ring curves away; one on the circle stays.
    const FramePoint a = o.points[o.points.size() - 2], b = o.points.back();
    if (!(b.n > a.n))
        fail(row, "profile_polyline_m",
             fmt::format("the last (FF) segment must descend towards the liner: point {} is not lower than "
                         "point {}",
                         q.size() - 1, q.size() - 2));
    o.points.back() = foot_on_liner(a, (b.s - a.s) / (b.n - a.n), R);
    for (int k = 0; k < segments; ++k)
        o.segment_face.push_back(k < bf               ? LifterFace::BF
                                 : k >= segments - ff ? LifterFace::FF
                                                      : LifterFace::TF);
    check_polyline_crossings(o, row);
    return o;
}

} // namespace

LifterOutline lifter_outline(const LifterProfile& p, double liner_radius_m, int row) {
    LifterOutline o =
        p.profile_polyline_m.empty() ? trapezoid(p, liner_radius_m, row) : polyline(p, liner_radius_m, row);
    const FramePoint& foot = o.points.back();
    o.foot_angle_rad = std::atan2(foot.s, foot.n);
    o.min_angle_rad = std::numeric_limits<double>::max();
    o.max_angle_rad = -o.min_angle_rad;
    for (const FramePoint& pt : o.points) {
        const double a = std::atan2(pt.s, pt.n);
        o.min_angle_rad = std::min(o.min_angle_rad, a);
        o.max_angle_rad = std::max(o.max_angle_rad, a);
    }
    if (!(o.foot_angle_rad > 0))
        fail(row, p.profile_polyline_m.empty() ? "front_face_angle_deg" : "profile_polyline_m",
             "the FF foot must lie ahead (counter-clockwise) of the BF foot");
    return o;
}

int n_profile_rows(const MillGeometrySpec& spec) {
    return spec.lifter_rows.empty() ? 1 : static_cast<int>(spec.lifter_rows.size());
}

const LifterProfile& row_profile(const MillGeometrySpec& spec, int lifter) {
    if (spec.lifter_rows.empty()) return spec.lifter;
    return spec.lifter_rows[static_cast<std::size_t>(lifter % n_profile_rows(spec))];
}

double liner_radius_m(const MillGeometrySpec& spec) {
    return spec.diameter_m / 2 - spec.plate_thickness_m;
}

LifterDimensions lifter_dimensions(const LifterProfile& p, double liner_radius_m) {
    LifterDimensions d;
    if (p.profile_polyline_m.empty()) {
        const double k = std::tan(deg2rad(p.front_face_angle_deg)),
                     kb = std::tan(deg2rad(p.back_face_angle_deg));
        d.height_m = p.height_m;
        d.front_face_angle_deg = p.front_face_angle_deg;
        d.back_face_angle_deg = p.back_face_angle_deg;
        d.projected_base_width_m =
            p.base_width_m > 0 ? p.base_width_m : p.top_width_m + p.height_m * (k + kb);
        d.top_width_m = p.top_width_m > 0 ? p.top_width_m : p.base_width_m - p.height_m * (k + kb);
        return d;
    }
    const double R = liner_radius_m;
    const LifterOutline o = lifter_outline(p, R);
    double tf_lo = std::numeric_limits<double>::max(), tf_hi = -tf_lo;
    for (std::size_t k = 0; k < o.segment_face.size(); ++k) {
        d.height_m = std::max(d.height_m, R - o.points[k + 1].n);
        if (o.segment_face[k] != LifterFace::TF) continue;
        for (const FramePoint& pt : {o.points[k], o.points[k + 1]})
            tf_lo = std::min(tf_lo, pt.s), tf_hi = std::max(tf_hi, pt.s);
    }
    d.top_width_m = tf_hi - tf_lo;
    const FramePoint &b1 = o.points[1], &fa = o.points[o.points.size() - 2], &fb = o.points.back();
    d.back_face_angle_deg = rad2deg(std::atan2(b1.s, R - b1.n));
    const double k = (fb.s - fa.s) / (fb.n - fa.n);
    d.front_face_angle_deg = rad2deg(std::atan(k));
    d.projected_base_width_m = fa.s + (R - fa.n) * k;
    return d;
}

} // namespace ms::mill
