#include "dem/mesh_check.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <fmt/format.h>

#include "common/error.hpp"

namespace ms::dem {
namespace {

struct CellKey {
    std::int64_t i, j, k;
    bool operator==(const CellKey&) const = default;
};
struct CellHash {
    std::size_t operator()(const CellKey& c) const {
        // Large odd multipliers spread neighbouring cells over the table.
        const auto u = static_cast<std::uint64_t>(c.i) * 0x9E3779B97F4A7C15ull ^
                       static_cast<std::uint64_t>(c.j) * 0xC2B2AE3D27D4EB4Full ^
                       static_cast<std::uint64_t>(c.k) * 0x165667B19E3779F9ull;
        return static_cast<std::size_t>(u ^ (u >> 29));
    }
};

// Welds positions on a grid of cells of the tolerance size: a point within
// tol of an earlier representative lies in the same or a neighbouring cell,
// so looking at the 27 cells around it finds it.
class Welder {
  public:
    explicit Welder(double tol) : tol_(tol), inv_(1.0 / tol) {}

    std::uint32_t id(const Vec3& p) {
        const CellKey c = cell(p);
        for (std::int64_t di = -1; di <= 1; ++di)
            for (std::int64_t dj = -1; dj <= 1; ++dj)
                for (std::int64_t dk = -1; dk <= 1; ++dk) {
                    const auto it = cells_.find({c.i + di, c.j + dj, c.k + dk});
                    if (it == cells_.end()) continue;
                    for (std::uint32_t v : it->second)
                        if (norm2(points_[v] - p) <= tol_ * tol_) return v;
                }
        const auto v = static_cast<std::uint32_t>(points_.size());
        points_.push_back(p);
        cells_[c].push_back(v);
        return v;
    }
    const Vec3& point(std::uint32_t v) const { return points_[v]; }
    std::size_t size() const { return points_.size(); }

  private:
    // Clamped so a tiny tolerance on a huge mesh cannot overflow the cast;
    // clamped points share a cell and are still compared by distance.
    static std::int64_t index(double x) {
        return static_cast<std::int64_t>(std::clamp(std::floor(x), -4e18, 4e18));
    }
    CellKey cell(const Vec3& p) const { return {index(p.x * inv_), index(p.y * inv_), index(p.z * inv_)}; }
    double tol_, inv_;
    std::vector<Vec3> points_;
    std::unordered_map<CellKey, std::vector<std::uint32_t>, CellHash> cells_;
};

struct EdgeUse {
    std::uint32_t uses = 0, forward = 0; // forward: runs low id -> high id
    std::uint32_t triangle = 0;
};

} // namespace

MeshEdgeReport mesh_boundary_edges(const TriangleMesh& mesh, double weld_tol_m) {
    if (!(weld_tol_m > 0) || !std::isfinite(weld_tol_m))
        throw Error(fmt::format("mesh_boundary_edges: weld tolerance must be > 0, got {}", weld_tol_m));
    for (const Vec3& v : mesh.vertices)
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
            throw Error("mesh_boundary_edges: mesh has a non-finite vertex");
    MeshEdgeReport rep;
    Welder welder(weld_tol_m);
    std::unordered_map<std::uint64_t, EdgeUse> edges;
    std::vector<std::uint64_t> order; // first-use order, for stable reports
    for (std::size_t t = 0; t < mesh.n_triangles(); ++t) {
        std::uint32_t w[3];
        for (int k = 0; k < 3; ++k)
            w[k] = welder.id(mesh.vertices[mesh.triangles[t][k]]);
        if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) {
            ++rep.collapsed_triangles;
            continue;
        }
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = w[k], b = w[(k + 1) % 3];
            const std::uint64_t key = (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
            auto [it, inserted] = edges.try_emplace(key);
            if (inserted) {
                it->second.triangle = static_cast<std::uint32_t>(t);
                order.push_back(key);
            }
            ++it->second.uses;
            if (a < b) ++it->second.forward;
        }
    }
    rep.welded_vertices = welder.size();
    rep.edges = edges.size();
    for (std::uint64_t key : order) {
        const EdgeUse& e = edges[key];
        const MeshEdge me{welder.point(static_cast<std::uint32_t>(key >> 32)),
                          welder.point(static_cast<std::uint32_t>(key & 0xffffffffu)), e.uses, e.triangle};
        if (e.uses == 1)
            rep.boundary.push_back(me);
        else if (e.uses > 2)
            rep.non_manifold.push_back(me);
        else if (e.forward != 1)
            rep.misoriented.push_back(me);
    }
    return rep;
}

std::vector<MeshEdge> boundary_edges_off_planes(const std::vector<MeshEdge>& edges,
                                                const std::vector<Plane>& planes, double tol_m) {
    std::vector<MeshEdge> out;
    for (const MeshEdge& e : edges) {
        const bool in_a_plane = std::any_of(planes.begin(), planes.end(), [&](const Plane& p) {
            const Vec3 n = normalized(p.normal);
            return std::abs(dot(e.a - p.point, n)) <= tol_m && std::abs(dot(e.b - p.point, n)) <= tol_m;
        });
        if (!in_a_plane) out.push_back(e);
    }
    return out;
}

std::string describe_edges(const std::vector<MeshEdge>& edges, const char* what) {
    if (edges.empty()) return fmt::format("no {} edges", what);
    const MeshEdge& e = edges.front();
    return fmt::format("{} {} edge{}, the first from ({:.6g}, {:.6g}, {:.6g}) to ({:.6g}, {:.6g}, {:.6g}) "
                       "in triangle {}",
                       edges.size(), what, edges.size() == 1 ? "" : "s", e.a.x, e.a.y, e.a.z, e.b.x, e.b.y,
                       e.b.z, e.triangle + 1);
}

} // namespace ms::dem
