#include "mill/mill_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "common/error.hpp"
#include "mill/lifter_outline.hpp"

namespace ms::mill {

double MillProfile::area_m2() const {
    double a = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
        const Vec3& p = points[k];
        const Vec3& q = points[(k + 1) % points.size()];
        a += p.x * q.y - q.x * p.y;
    }
    return a / 2;
}

namespace {

int liner_facets(const MillGeometrySpec& spec, double span_rad) {
    if (spec.liner_segments > 0) return spec.liner_segments;
    if (spec.liner_segments < 0) throw LinerError({-1, "liner_segments", "must be >= 0 (0: automatic)"});
    return std::max(1, static_cast<int>(std::ceil(span_rad / deg2rad(1.5))));
}

/// The outline of each profile row, after the checks of the ring as a whole:
/// each lifter stays behind the next one, with some liner between them.
std::vector<LifterOutline> row_outlines(const MillGeometrySpec& spec) {
    if (!(spec.diameter_m > 0))
        throw LinerError({-1, "diameter_m", fmt::format("{} m must be positive", spec.diameter_m)});
    if (!(spec.length_m > 0))
        throw LinerError({-1, "length_m", fmt::format("{} m must be positive", spec.length_m)});
    if (spec.n_lifters < 1)
        throw LinerError({-1, "n_lifters", fmt::format("{} must be >= 1", spec.n_lifters)});
    const double R = liner_radius_m(spec);
    if (!(spec.plate_thickness_m >= 0) || !(R > 0))
        throw LinerError({-1, "plate_thickness_m",
                          fmt::format("{} m must be in [0, {} m), the shell radius", spec.plate_thickness_m,
                                      spec.diameter_m / 2)});
    const int rows = n_profile_rows(spec);
    std::vector<LifterOutline> out;
    for (int r = 0; r < rows; ++r)
        out.push_back(lifter_outline(row_profile(spec, r), R, spec.lifter_rows.empty() ? -1 : r));
    const double pitch = 2 * kPi / spec.n_lifters;
    for (int i = 0; i < spec.n_lifters; ++i) { // every pair of neighbours: a count not a multiple of the rows
        const int row = i % rows;              // puts two of the same row side by side at the wrap
        const LifterOutline &o = out[static_cast<std::size_t>(row)],
                            &next = out[static_cast<std::size_t>((i + 1) % spec.n_lifters % rows)];
        if (o.foot_angle_rad < pitch * 0.999 && o.max_angle_rad < pitch + next.min_angle_rad) continue;
        const std::string which =
            spec.lifter_rows.empty() ? "" : fmt::format(" of mill.lifter_rows[{}]", row);
        throw LinerError(
            {-1, "n_lifters",
             fmt::format(
                 "{} lifters do not fit: the lifter{} reaches {:.3f} deg ahead of its BF foot (FF foot "
                 "at {:.3f} deg), the pitch is {:.3f} deg and the next lifter starts {:.3f} deg behind "
                 "its own; make the lifters narrower, lower or their faces steeper, or use fewer",
                 spec.n_lifters, which, rad2deg(o.max_angle_rad), rad2deg(o.foot_angle_rad), rad2deg(pitch),
                 rad2deg(std::max(0.0, -next.min_angle_rad)))});
    }
    return out;
}

/// No edge of the cross-section meets another one of its own lifter or of
/// the next (an outline reaching over a liner facet, its own or its
/// neighbour's). first[i]: the index of lifter i's first point, its BF foot.
void check_no_crossings(const MillGeometrySpec& spec, const MillProfile& prof,
                        const std::vector<std::size_t>& first) {
    const std::size_t np = prof.points.size();
    const auto n = static_cast<std::size_t>(spec.n_lifters);
    const auto edges_of = [&](std::size_t i) { return std::pair{first[i], i + 1 < n ? first[i + 1] : np}; };
    const auto adjacent = [&](std::size_t a, std::size_t b) {
        return (a + 1) % np == b || (b + 1) % np == a;
    };
    for (std::size_t i = 0; i < n; ++i) {
        const auto [lo, hi] = edges_of(i);
        const auto [next_lo, next_hi] = edges_of((i + 1) % n);
        for (std::size_t a = lo; a < hi; ++a) {
            const auto crosses = [&](std::size_t b) {
                return !adjacent(a, b) && segments_touch(prof.points[a], prof.points[(a + 1) % np],
                                                         prof.points[b], prof.points[(b + 1) % np]);
            };
            bool crossed = false;
            for (std::size_t b = a + 1; b < hi && !crossed; ++b)
                crossed = crosses(b);
            for (std::size_t b = next_lo; n > 1 && b < next_hi && !crossed; ++b)
                crossed = crosses(b);
            if (!crossed) continue;
            const int row = static_cast<int>(i) % n_profile_rows(spec);
            const bool polyline = !row_profile(spec, static_cast<int>(i)).profile_polyline_m.empty();
            throw LinerError({polyline && !spec.lifter_rows.empty() ? row : -1,
                              polyline ? "profile_polyline_m" : "n_lifters",
                              fmt::format("the cross-section crosses itself between lifters {} and {}: a "
                                          "lifter's outline reaches over a facet of the liner",
                                          i, (i + 1) % n)});
        }
    }
}

} // namespace

MillProfile build_profile(const MillGeometrySpec& spec) {
    const std::vector<LifterOutline> rows = row_outlines(spec);
    const double R = liner_radius_m(spec);
    const double pitch = 2 * kPi / spec.n_lifters;
    MillProfile prof;
    std::vector<std::size_t> first;
    for (int i = 0; i < spec.n_lifters; ++i) {
        const LifterOutline& o = rows[static_cast<std::size_t>(i % static_cast<int>(rows.size()))];
        const int m = liner_facets(spec, pitch - o.foot_angle_rad);
        const double th = deg2rad(spec.first_lifter_back_face_deg) + i * pitch;
        const Vec3 u{std::cos(th), std::sin(th), 0}, t{-std::sin(th), std::cos(th), 0};
        const auto at = [&](double n, double s) { return u * n + t * s; };
        const int g = kFacesPerLifter * i;
        first.push_back(prof.points.size());
        for (std::size_t k = 0; k < o.segment_face.size(); ++k) {
            prof.points.push_back(at(o.points[k].n, o.points[k].s));
            prof.edge_group.push_back(g + static_cast<int>(o.segment_face[k]));
        }
        prof.points.push_back(at(o.points.back().n, o.points.back().s));
        // Liner arc from the FF foot to the next BF foot, vertices on the circle.
        for (int j = 0; j < m; ++j) {
            if (j > 0) {
                const double a = th + o.foot_angle_rad + (pitch - o.foot_angle_rad) * j / m;
                prof.points.push_back({R * std::cos(a), R * std::sin(a), 0});
            }
            prof.edge_group.push_back(g + static_cast<int>(LifterFace::AL));
        }
    }
    check_no_crossings(spec, prof, first);
    return prof;
}

dem::TriangleMesh build_cover_disc(double radius_m, double z_m, bool facing_plus_z, double target_edge_m,
                                   dem::GroupId group) {
    dem::TriangleMesh mesh;
    const int rings = std::max(1, static_cast<int>(std::ceil(radius_m / target_edge_m)));
    // ring k has 6k points (k >= 1), ring 0 is the centre: near-equilateral triangles
    std::vector<std::uint32_t> ring_start{0};
    mesh.vertices.push_back({0, 0, z_m});
    for (int k = 1; k <= rings; ++k) {
        ring_start.push_back(static_cast<std::uint32_t>(mesh.vertices.size()));
        const double r = radius_m * k / rings;
        for (int j = 0; j < 6 * k; ++j) {
            const double a = 2 * kPi * j / (6 * k);
            mesh.vertices.push_back({r * std::cos(a), r * std::sin(a), z_m});
        }
    }
    const auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        const Vec3 n = cross(mesh.vertices[b] - mesh.vertices[a], mesh.vertices[c] - mesh.vertices[a]);
        if ((n.z > 0) != facing_plus_z) std::swap(b, c);
        mesh.triangles.push_back({a, b, c});
        mesh.triangle_group.push_back(group);
    };
    for (int k = 1; k <= rings; ++k) {
        const int n_in = k == 1 ? 1 : 6 * (k - 1), n_out = 6 * k;
        const std::uint32_t in0 = ring_start[k - 1], out0 = ring_start[k];
        if (k == 1) {
            for (int j = 0; j < n_out; ++j)
                add(in0, out0 + j, out0 + (j + 1) % n_out);
            continue;
        }
        // merge the two rings by angle: advance whichever ring's next point comes first
        int i = 0, j = 0;
        while (i < n_in || j < n_out) {
            const double next_in = static_cast<double>(i + 1) / n_in,
                         next_out = static_cast<double>(j + 1) / n_out;
            if (j >= n_out || (i < n_in && next_in < next_out)) {
                add(in0 + i % n_in, out0 + j % n_out, in0 + (i + 1) % n_in);
                ++i;
            } else {
                add(in0 + i % n_in, out0 + j % n_out, out0 + (j + 1) % n_out);
                ++j;
            }
        }
    }
    return mesh;
}

MillMesh build_mill_mesh(const MillGeometrySpec& spec, dem::GroupId first_group) {
    const MillProfile prof = build_profile(spec);
    const int n_groups = kFacesPerLifter * spec.n_lifters + 2;
    if (first_group + n_groups > std::numeric_limits<dem::GroupId>::max())
        throw Error(fmt::format("mill geometry: {} groups from id {} exceed the group id range", n_groups,
                                first_group));
    MillMesh mm;
    mm.first_group = first_group;
    mm.n_lifters = spec.n_lifters;
    mm.length_m = spec.length_m;
    for (int i = 0; i < spec.n_lifters; ++i)
        for (int f = 0; f < kFacesPerLifter; ++f) {
            mm.group_names.push_back(fmt::format("lifter{}_{}", i, face_name(static_cast<LifterFace>(f))));
            mm.group_wall.push_back(0);
        }
    mm.group_names.push_back("cover1");
    mm.group_wall.push_back(1);
    mm.group_names.push_back("cover2");
    mm.group_wall.push_back(2);

    // Ring: the profile extruded from z = 0 to z = L, two triangles per edge,
    // wound so the normal is the edge's left (interior) normal.
    const std::size_t np = prof.points.size();
    for (const Vec3& p : prof.points) {
        mm.ring.vertices.push_back(p);
        mm.ring.vertices.push_back({p.x, p.y, spec.length_m});
    }
    for (std::size_t k = 0; k < np; ++k) {
        const auto a0 = static_cast<std::uint32_t>(2 * k), a1 = a0 + 1;
        const auto b0 = static_cast<std::uint32_t>(2 * ((k + 1) % np)), b1 = b0 + 1;
        const auto g = static_cast<dem::GroupId>(first_group + prof.edge_group[k]);
        mm.ring.triangles.push_back({a0, b1, b0});
        mm.ring.triangle_group.push_back(g);
        mm.ring.triangles.push_back({a0, a1, b1});
        mm.ring.triangle_group.push_back(g);
    }
    const double R = spec.diameter_m / 2; // the covers reach the shell, behind the plates
    // cover triangles ~ 2 ball diameters of SetupD100, at most 40 rings on an industrial mill
    const double edge = std::max(std::min(0.025, R / 4), R / 40);
    mm.cover1 = build_cover_disc(R, 0.0, true, edge, mm.cover1_group());
    mm.cover2 = build_cover_disc(R, spec.length_m, false, edge, mm.cover2_group());
    return mm;
}

dem::GroupId MillMesh::lifter_group(int lifter, LifterFace f) const {
    if (lifter < 0 || lifter >= n_lifters)
        throw Error(fmt::format("mill mesh: lifter {} out of range (0..{})", lifter, n_lifters - 1));
    // by name, so user meshes with their own group order work too
    return group_id(fmt::format("lifter{}_{}", lifter, face_name(f)));
}

dem::GroupId MillMesh::cover1_group() const {
    return group_id("cover1");
}
dem::GroupId MillMesh::cover2_group() const {
    return group_id("cover2");
}

bool MillMesh::has_group(const std::string& name) const {
    return std::find(group_names.begin(), group_names.end(), name) != group_names.end();
}

dem::GroupId MillMesh::group_id(const std::string& name) const {
    const auto it = std::find(group_names.begin(), group_names.end(), name);
    if (it == group_names.end()) {
        std::string known;
        for (std::size_t k = 0; k < group_names.size() && k < 12; ++k)
            known += (k ? ", " : "") + group_names[k];
        if (group_names.size() > 12) known += ", ...";
        throw Error(fmt::format("mill mesh: no group '{}' (known: {})", name, known));
    }
    return static_cast<dem::GroupId>(first_group + (it - group_names.begin()));
}

std::vector<dem::Wall> make_mill_walls(const MillMesh& mesh, dem::MaterialId ring_material,
                                       dem::MaterialId cover_material, const dem::Kinematics& motion) {
    std::vector<dem::Wall> walls(3);
    walls[0].name = "ring";
    walls[0].material = ring_material;
    walls[0].mesh = mesh.ring;
    walls[1].name = "cover1";
    walls[1].material = cover_material;
    walls[1].mesh = mesh.cover1;
    walls[2].name = "cover2";
    walls[2].material = cover_material;
    walls[2].mesh = mesh.cover2;
    for (auto& w : walls)
        w.kinematics = motion;
    return walls;
}

} // namespace ms::mill
