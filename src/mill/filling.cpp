#include "mill/filling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <random>

#include <fmt/format.h>

#include "common/error.hpp"
#include "dem/mesh_grid.hpp"
#include "dem/triangle_contact.hpp"
#include "mill/mill_mesh.hpp"

namespace ms::mill {

double signed_profile_distance(const std::vector<Vec3>& pts, double x, double y) {
    double d2 = std::numeric_limits<double>::max();
    bool inside = false;
    const std::size_t n = pts.size();
    for (std::size_t k = 0, l = n - 1; k < n; l = k++) {
        const Vec3 &a = pts[l], &b = pts[k];
        // crossing test (even-odd) for a ray towards +x
        if ((a.y > y) != (b.y > y) && x < a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y)) inside = !inside;
        const double ex = b.x - a.x, ey = b.y - a.y;
        const double len2 = ex * ex + ey * ey;
        double t = len2 > 0 ? ((x - a.x) * ex + (y - a.y) * ey) / len2 : 0;
        t = std::clamp(t, 0.0, 1.0);
        const double dx = a.x + t * ex - x, dy = a.y + t * ey - y;
        d2 = std::min(d2, dx * dx + dy * dy);
    }
    return inside ? std::sqrt(d2) : -std::sqrt(d2);
}

namespace {

/// Whether a lattice column at (x, y), with balls at the layer heights zs, is
/// clear of the walls by `clearance_xy` (the parametric profile) or
/// `clearance_3d` (a triangle mesh: xy and z jitter both move a ball).
using SiteTest = std::function<bool(double x, double y, const std::vector<double>& zs, double clearance_xy,
                                    double clearance_3d)>;

std::vector<Vec3> fill_lattice(const MillGeometrySpec& spec, int n, double radius_m, unsigned seed,
                               const FillOptions& opt, const SiteTest& site_clear) {
    if (n < 0) throw Error(fmt::format("fill: ball count {} must be >= 0", n));
    if (!(radius_m > 0)) throw Error(fmt::format("fill: ball radius {} m must be positive", radius_m));
    if (n == 0) return {};
    const double R = spec.diameter_m / 2;
    const double d = 2 * radius_m;
    const double jitter = opt.jitter_frac * d, wall_gap = opt.wall_gap_frac * d;
    const double pitch = d * (1 + opt.pair_gap_frac + 2 * opt.jitter_frac); // >= d + gap + 2 jitter
    // xy jitter moves a ball by at most jitter * sqrt(2) towards a wall
    const double clearance_xy = radius_m + wall_gap + jitter * std::sqrt(2.0);

    // z layers, spread evenly between the covers
    const double z_lo = radius_m + wall_gap + jitter, z_hi = spec.length_m - z_lo;
    if (z_hi < z_lo)
        throw Error(fmt::format("fill: balls of diameter {} m do not fit between covers {} m apart", d,
                                spec.length_m));
    const int n_layers = 1 + static_cast<int>(std::floor((z_hi - z_lo) / pitch));
    const double dz = n_layers > 1 ? (z_hi - z_lo) / (n_layers - 1) : 0;

    struct Site {
        int row, col;
        double x, y;
    };
    std::vector<double> zs(static_cast<std::size_t>(n_layers));
    for (int l = 0; l < n_layers; ++l)
        zs[static_cast<std::size_t>(l)] = n_layers > 1 ? z_lo + l * dz : spec.length_m / 2;
    const double clearance_3d = radius_m + wall_gap + jitter * std::sqrt(3.0);
    std::vector<Site> sites; // xy sites clear of the walls
    const int half = static_cast<int>(std::ceil(R / pitch));
    const double y0 = -R + clearance_xy;
    for (int row = 0; y0 + row * pitch <= R; ++row)
        for (int col = -half; col <= half; ++col) {
            const double x = col * pitch, y = y0 + row * pitch;
            if (site_clear(x, y, zs, clearance_xy, clearance_3d)) sites.push_back({row, col, x, y});
        }
    const std::size_t capacity = sites.size() * static_cast<std::size_t>(n_layers);
    if (static_cast<std::size_t>(n) > capacity)
        throw Error(fmt::format("fill: {} balls of diameter {} mm do not fit in the drum: the loose lattice "
                                "(pitch {:.2f} mm, {} layers) holds {}",
                                n, d * 1e3, pitch * 1e3, n_layers, capacity));

    struct Cand {
        int site, layer;
        std::uint64_t key;
    };
    std::mt19937_64 rng(seed);
    std::vector<Cand> cands;
    cands.reserve(capacity);
    for (std::size_t s = 0; s < sites.size(); ++s)
        for (int l = 0; l < n_layers; ++l)
            cands.push_back({static_cast<int>(s), l, rng()});
    // lowest rows first; within a row a seeded shuffle decides who gets in
    std::sort(cands.begin(), cands.end(), [&](const Cand& a, const Cand& b) {
        const int ra = sites[a.site].row, rb = sites[b.site].row;
        return ra != rb ? ra < rb : a.key < b.key;
    });
    cands.resize(static_cast<std::size_t>(n));
    std::sort(cands.begin(), cands.end(), [&](const Cand& a, const Cand& b) {
        const Site &sa = sites[a.site], &sb = sites[b.site];
        if (sa.row != sb.row) return sa.row < sb.row;
        if (sa.col != sb.col) return sa.col < sb.col;
        return a.layer < b.layer;
    });
    std::uniform_real_distribution<double> u(-jitter, jitter);
    std::vector<Vec3> out;
    out.reserve(cands.size());
    for (const Cand& c : cands) {
        const Site& s = sites[c.site];
        const double z = zs[static_cast<std::size_t>(c.layer)];
        const double jx = u(rng), jy = u(rng), jz = u(rng);
        out.push_back({s.x + jx, s.y + jy, z + jz});
    }
    return out;
}

/// Which side of a liner surface a point is on. A ray from the point outwards
/// (radially, turned by a hair so that it never runs along an edge or a
/// facet) meets the surface first on its particle side (the side the STL
/// winding's normal faces) when the point is in the open drum, and from behind
/// when the point is inside a lifter or the liner; no hit: beyond the liner.
/// An unsigned distance cannot tell these apart: the middle of a lifter is far
/// from all of its faces. Triangles are binned by polar angle, so a ray only
/// tests its own sector.
class OpenDrumTest {
  public:
    explicit OpenDrumTest(const dem::TriangleMesh& m) : m_(m), sector_(kSectors) {
        for (std::uint32_t t = 0; t < m.n_triangles(); ++t) {
            const auto& tri = m.triangles[t];
            const double a0 = polar(m.vertices[tri[0]]);
            double lo = a0, hi = a0;
            for (int k = 1; k < 3; ++k) {
                const double a = a0 + std::remainder(polar(m.vertices[tri[k]]) - a0, 2 * kPi);
                lo = std::min(lo, a), hi = std::max(hi, a);
            }
            if (hi - lo > kPi / 2) { // a triangle around the axis: every ray may meet it
                for (auto& s : sector_)
                    s.push_back(t);
                continue;
            }
            for (long k = sector_of(lo); k <= sector_of(hi); ++k)
                sector_[static_cast<std::size_t>(((k % kSectors) + kSectors) % kSectors)].push_back(t);
        }
    }

    bool open(const Vec3& p) const {
        const double phi = (std::hypot(p.x, p.y) > 0 ? std::atan2(p.y, p.x) : 0.0) + 1e-7;
        const Vec3 d = normalized(Vec3{std::cos(phi), std::sin(phi), 3.1e-7});
        double best = std::numeric_limits<double>::infinity();
        bool front = false;
        for (std::uint32_t t :
             sector_[static_cast<std::size_t>(((sector_of(phi) % kSectors) + kSectors) % kSectors)]) {
            const auto& tri = m_.triangles[t];
            const Vec3 &a = m_.vertices[tri[0]], &b = m_.vertices[tri[1]], &c = m_.vertices[tri[2]];
            // Moller-Trumbore
            const Vec3 e1 = b - a, e2 = c - a, q = cross(d, e2);
            const double det = dot(e1, q);
            if (std::abs(det) < 1e-300) continue; // the ray runs in the triangle's plane
            const Vec3 s = p - a;
            const double u = dot(s, q) / det;
            if (u < 0 || u > 1) continue;
            const Vec3 r = cross(s, e1);
            const double v = dot(d, r) / det;
            if (v < 0 || u + v > 1) continue;
            const double tt = dot(e2, r) / det;
            if (tt > 0 && tt < best) best = tt, front = dot(d, cross(e1, e2)) < 0;
        }
        return front;
    }

  private:
    static constexpr long kSectors = 720;
    static double polar(const Vec3& v) { return std::atan2(v.y, v.x); }
    static long sector_of(double a) { return static_cast<long>(std::floor(a / (2 * kPi) * kSectors)); }
    const dem::TriangleMesh& m_;
    std::vector<std::vector<std::uint32_t>> sector_;
};

} // namespace

std::vector<Vec3> fill_positions(const MillGeometrySpec& spec, int n, double radius_m, unsigned seed,
                                 const FillOptions& opt) {
    const MillProfile prof = build_profile(spec);
    // the cross-section's boundary is at least this far from the axis (any liner, rows of any lifters)
    const double inner_radius = signed_profile_distance(prof.points, 0, 0);
    return fill_lattice(spec, n, radius_m, seed, opt,
                        [&](double x, double y, const std::vector<double>&, double clear_xy, double) {
                            return std::hypot(x, y) + clear_xy <= inner_radius ||
                                   signed_profile_distance(prof.points, x, y) >= clear_xy;
                        });
}

std::vector<Vec3> fill_positions_clear_of(const MillGeometrySpec& spec, const dem::TriangleMesh& liner, int n,
                                          double radius_m, unsigned seed, const FillOptions& opt) {
    if (liner.n_triangles() == 0) throw Error("fill: the liner mesh has no triangles");
    const double R = spec.diameter_m / 2;
    const double reach = radius_m * (1 + 2 * opt.wall_gap_frac + 4 * opt.jitter_frac); // >= clearance_3d
    dem::MeshGrid grid;
    grid.build(liner, 2 * reach);
    std::vector<std::uint32_t> near;
    const OpenDrumTest drum(liner);
    return fill_lattice(
        spec, n, radius_m, seed, opt,
        [&](double x, double y, const std::vector<double>& zs, double clear_xy, double clear_3d) {
            if (std::hypot(x, y) + clear_xy > R) return false; // inside the nominal ring
            for (double z : zs) {
                const Vec3 p{x, y, z};
                near.clear();
                grid.query(liner, p, clear_3d, near);
                for (std::uint32_t t : near) {
                    const auto& tri = liner.triangles[t];
                    const dem::ClosestPoint q = dem::closest_point_on_triangle(
                        p, liner.vertices[tri[0]], liner.vertices[tri[1]], liner.vertices[tri[2]]);
                    if (q.dist2 < clear_3d * clear_3d) return false;
                }
                if (!drum.open(p)) return false; // clear of every face, but inside a lifter
            }
            return true;
        });
}

LinerClearance profile_clearance(const MillGeometrySpec& spec) {
    auto points = std::make_shared<const std::vector<Vec3>>(build_profile(spec).points);
    double inner = std::numeric_limits<double>::max(); // no liner point is nearer the axis
    for (const Vec3& q : *points)
        inner = std::min(inner, std::hypot(q.x, q.y));
    return [points, inner](const Vec3& p, double clearance) {
        return std::hypot(p.x, p.y) + clearance <= inner ||
               signed_profile_distance(*points, p.x, p.y) >= clearance;
    };
}

LinerClearance mesh_clearance(const MillGeometrySpec& spec, const dem::TriangleMesh& liner,
                              double max_clearance) {
    if (liner.n_triangles() == 0) throw Error("fill: the liner mesh has no triangles");
    auto grid = std::make_shared<dem::MeshGrid>();
    grid->build(liner, 2 * max_clearance);
    auto drum = std::make_shared<const OpenDrumTest>(liner);
    auto near = std::make_shared<std::vector<std::uint32_t>>();
    const double R = spec.diameter_m / 2;
    return [&liner, grid, drum, near, R](const Vec3& p, double clearance) {
        if (std::hypot(p.x, p.y) + clearance > R) return false; // inside the nominal ring
        near->clear();
        grid->query(liner, p, clearance, *near);
        for (std::uint32_t t : *near) {
            const auto& tri = liner.triangles[t];
            const dem::ClosestPoint q = dem::closest_point_on_triangle(
                p, liner.vertices[tri[0]], liner.vertices[tri[1]], liner.vertices[tri[2]]);
            if (q.dist2 < clearance * clearance) return false;
        }
        return drum->open(p); // clear of every face, but maybe inside a lifter
    };
}

} // namespace ms::mill
