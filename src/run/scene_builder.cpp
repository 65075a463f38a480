#include "run/scene_builder.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_map>

#include <fmt/format.h>

#include "common/error.hpp"
#include "dem/mesh_grid.hpp"
#include "dem/stl.hpp"
#include "dem/triangle_contact.hpp"

namespace ms::run {

using namespace ms::io; // the case types this file turns into a World
namespace {

/// Uniform hash grid of spheres; cell >= the largest diameter, so only the
/// 27 neighbouring cells can hold an overlapping sphere.
class SphereHash {
  public:
    explicit SphereHash(double cell) : cell_(cell) {}
    void add(std::uint32_t i, const Vec3& x) { cells_[key(x, 0, 0, 0)].push_back(i); }
    template <class F> void for_near(const Vec3& x, F&& f) const {
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz)
                    if (auto it = cells_.find(key(x, dx, dy, dz)); it != cells_.end())
                        for (std::uint32_t j : it->second)
                            f(j);
    }

  private:
    double cell_;
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
    std::uint64_t key(const Vec3& x, int dx, int dy, int dz) const {
        auto c = [&](double v, int d) {
            return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / cell_)) + d +
                                              (1 << 20)) &
                   0x1fffff;
        };
        return c(x.x, dx) | (c(x.y, dy) << 21) | (c(x.z, dz) << 42);
    }
};

bool overlaps_any(const SphereHash& h, const std::vector<Sphere>& all, const Vec3& x, double r) {
    bool hit = false;
    h.for_near(x, [&](std::uint32_t j) {
        const double reach = (r + all[j].r) * (1 - 1e-9); // exact touching is not an overlap
        hit = hit || norm2(all[j].x - x) < reach * reach;
    });
    return hit;
}

double max_radius(const std::vector<Sphere>& s, double r) {
    for (const auto& e : s)
        r = std::max(r, e.r);
    return r;
}

} // namespace

dem::EngineSettings settings_from(const CaseSpec& c) {
    dem::EngineSettings e = c.simulation.engine; // [simulation] parses straight into it
    e.accumulate_triangle_forces = c.output.vtk_meshes && c.output.vtk_interval_s > 0;
    return e;
}

void add_materials(const CaseSpec& c, dem::World& w) {
    for (const auto& m : c.materials)
        w.materials.add(m);
    for (const auto& in : c.interactions)
        w.materials.set_interaction(w.materials.id(in.material_a), w.materials.id(in.material_b), in.values);
}

std::vector<Sphere> fill_block(const BlockSpec& b, std::size_t block_index,
                               const std::vector<Sphere>& existing) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(b.seed));
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto radius = [&] {
        return b.radius_max_m > b.radius_min_m
                   ? b.radius_min_m + (b.radius_max_m - b.radius_min_m) * unit(rng)
                   : b.radius_min_m;
    };
    std::vector<Sphere> all = existing;
    SphereHash hash(2 * max_radius(existing, b.radius_max_m));
    for (std::size_t i = 0; i < all.size(); ++i)
        hash.add(static_cast<std::uint32_t>(i), all[i].x);
    std::vector<Sphere> placed;
    auto place = [&](const Vec3& x, double r) {
        if (overlaps_any(hash, all, x, r)) return false;
        hash.add(static_cast<std::uint32_t>(all.size()), x);
        all.push_back({x, r});
        placed.push_back({x, r});
        return true;
    };
    const Vec3 lo = b.min_corner_m + Vec3{b.radius_max_m, b.radius_max_m, b.radius_max_m};
    const Vec3 hi = b.max_corner_m - Vec3{b.radius_max_m, b.radius_max_m, b.radius_max_m};
    if (b.arrangement == Arrangement::Lattice) {
        auto sites = [&](double a, double z) {
            return static_cast<int>(std::floor((z - a) / b.spacing_m + 1e-9)) + 1;
        };
        const int nx = sites(lo.x, hi.x), ny = sites(lo.y, hi.y), nz = sites(lo.z, hi.z);
        std::size_t skipped = 0;
        for (int k = 0; k < nz; ++k)
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) {
                    if (b.count > 0 && placed.size() >= static_cast<std::size_t>(b.count)) return placed;
                    const Vec3 x = lo + Vec3{i * b.spacing_m, j * b.spacing_m, k * b.spacing_m};
                    if (!place(x, radius())) ++skipped;
                }
        if (b.count > 0 && placed.size() < static_cast<std::size_t>(b.count))
            throw Error(
                fmt::format("blocks[{}]: only {} lattice sites fit in the box ({} x {} x {} sites{}), "
                            "count = {}; enlarge the box or reduce spacing_m",
                            block_index, placed.size(), nx, ny, nz,
                            skipped ? fmt::format(", {} taken by other particles", skipped) : "", b.count));
        return placed;
    }
    // Random sequential addition: it jams near 38 % solid fraction, so a
    // denser request fails here with a clear message instead of looping.
    const std::size_t max_attempts = 200 * static_cast<std::size_t>(b.count) + 10000;
    std::size_t attempts = 0;
    while (placed.size() < static_cast<std::size_t>(b.count)) {
        if (++attempts > max_attempts)
            throw Error(
                fmt::format("blocks[{}]: placed only {} of {} random particles without overlap; the box is "
                            "too small for that count (random placement jams near 38 % solid fraction), "
                            "enlarge it or use arrangement = \"lattice\"",
                            block_index, placed.size(), b.count));
        const double r = radius();
        const Vec3 span = b.max_corner_m - b.min_corner_m - Vec3{2 * r, 2 * r, 2 * r};
        const Vec3 x =
            b.min_corner_m + Vec3{r, r, r} + Vec3{span.x * unit(rng), span.y * unit(rng), span.z * unit(rng)};
        place(x, r);
    }
    return placed;
}

void build_world(const CaseSpec& c, dem::World& w) {
    add_materials(c, w);
    std::vector<Sphere> spheres;
    auto add = [&](const Vec3& x, const Vec3& v, const Vec3& om, double r, const std::string& material) {
        const dem::MaterialId m = w.materials.id(material);
        w.particles.add(x, v, om, r, w.materials[m].density_kg_m3, m);
    };
    for (const auto& p : c.particles) {
        add(p.position_m, p.velocity_m_s, p.angular_velocity_rad_s, p.radius_m, p.material);
        spheres.push_back({p.position_m, p.radius_m});
    }
    for (std::size_t bi = 0; bi < c.blocks.size(); ++bi) {
        const BlockSpec& b = c.blocks[bi];
        for (const Sphere& s : fill_block(b, bi, spheres)) {
            add(s.x, b.velocity_m_s, {}, s.r, b.material);
            spheres.push_back(s);
        }
    }
    for (const auto& ws : c.walls) {
        dem::Wall wall;
        wall.name = ws.name;
        wall.material = w.materials.id(ws.material);
        wall.kinematics = ws.rotation;
        const auto index = static_cast<std::uint16_t>(w.walls.size());
        const dem::GroupId g = w.add_group(ws.group, index);
        if (ws.type == WallType::Plane)
            wall.planes.push_back({ws.point_m, ws.normal, g});
        else
            wall.mesh = dem::read_stl(ws.file, g, ws.scale);
        w.add_wall(std::move(wall));
    }
    check_initial_state(w);
}

std::vector<std::string> initial_state_problems(const dem::World& w, double overlap_tol,
                                                std::size_t max_report) {
    const dem::Particles& p = w.particles;
    std::vector<std::string> out;
    std::size_t total = 0;
    auto report = [&](std::string s) {
        if (total++ < max_report) out.push_back(std::move(s));
    };
    const double rmax = p.size() ? p.max_radius() : 0;
    if (p.size() > 0) {
        SphereHash hash(2 * rmax);
        for (std::size_t i = 0; i < p.size(); ++i)
            hash.add(static_cast<std::uint32_t>(i), p.pos[i]);
        for (std::size_t i = 0; i < p.size(); ++i)
            hash.for_near(p.pos[i], [&](std::uint32_t j) {
                if (j <= i) return;
                const double overlap = p.radius[i] + p.radius[j] - norm(p.pos[i] - p.pos[j]);
                const double rmin = std::min(p.radius[i], p.radius[j]);
                if (overlap > overlap_tol * rmin)
                    report(fmt::format(
                        "particles {} and {} overlap by {:.3g} m ({:.3g} % of the smaller radius)", p.id[i],
                        p.id[j], overlap, 100 * overlap / rmin));
            });
    }
    for (const dem::Wall& wall : w.walls) {
        const dem::WallPose pose = wall.pose_at(w.time());
        for (const dem::Plane& pl : wall.planes) {
            const Vec3 pt = pose.to_world(pl.point), n = pose.dir_to_world(pl.normal);
            for (std::size_t i = 0; i < p.size(); ++i) {
                const double d = dot(p.pos[i] - pt, n);
                if (d < 0)
                    report(fmt::format(
                        "particle {} at ({:.4g}, {:.4g}, {:.4g}) m is outside plane wall '{}' (centre "
                        "{:.3g} m behind it)",
                        p.id[i], p.pos[i].x, p.pos[i].y, p.pos[i].z, wall.name, -d));
                else if (p.radius[i] - d > overlap_tol * p.radius[i])
                    report(fmt::format("particle {} overlaps plane wall '{}' by {:.3g} m", p.id[i], wall.name,
                                       p.radius[i] - d));
            }
        }
        if (wall.mesh.n_triangles() == 0 || p.size() == 0) continue;
        dem::MeshGrid grid;
        grid.build(wall.mesh, 2 * rmax);
        std::vector<std::uint32_t> cand;
        for (std::size_t i = 0; i < p.size(); ++i) {
            const Vec3 xb = pose.to_body(p.pos[i]);
            cand.clear();
            grid.query(wall.mesh, xb, p.radius[i], cand);
            double worst = 0;
            for (std::uint32_t t : cand) {
                const auto& tri = wall.mesh.triangles[t];
                const auto cp = dem::closest_point_on_triangle(
                    xb, wall.mesh.vertices[tri[0]], wall.mesh.vertices[tri[1]], wall.mesh.vertices[tri[2]]);
                worst = std::max(worst, p.radius[i] - std::sqrt(cp.dist2));
            }
            if (worst > overlap_tol * p.radius[i])
                report(fmt::format("particle {} overlaps mesh wall '{}' by {:.3g} m", p.id[i], wall.name,
                                   worst));
        }
    }
    if (total > max_report) out.push_back(fmt::format("... and {} more", total - max_report));
    return out;
}

void check_initial_state(const dem::World& w, double overlap_tol) {
    const auto problems = initial_state_problems(w, overlap_tol);
    if (problems.empty()) return;
    std::string msg = fmt::format("the initial state is invalid (tolerance {} of the radius):", overlap_tol);
    for (const auto& s : problems)
        msg += "\n  " + s;
    throw Error(msg);
}

} // namespace ms::run
