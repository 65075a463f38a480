#include "mill/liner_wear.hpp"

#include <cmath>
#include <map>

#include <fmt/format.h>

#include "common/error.hpp"

namespace ms::mill {
namespace {

/// A profile point: (x, y) in units of 1e-9 m, exact for the vertices an
/// extrusion copies to both ends.
using PointKey = std::pair<long long, long long>;
PointKey key_of(const Vec3& v) {
    return {std::llround(v.x * 1e9), std::llround(v.y * 1e9)};
}

struct Edge {
    PointKey a, b; // ordered: a < b
    Vec3 normal{}; // xy, into the drum (the mesh normal)
    double area = 0, depth_area = 0;
};

} // namespace

WornRing wear_ring(const dem::TriangleMesh& ring, const std::vector<double>& depth) {
    if (depth.size() != ring.n_triangles())
        throw Error(
            fmt::format("wear step: {} depths for {} ring triangles", depth.size(), ring.n_triangles()));
    WornRing out;
    out.ring = ring;
    out.triangle_edge.resize(ring.n_triangles());
    std::map<std::pair<PointKey, PointKey>, int> edge_of;
    std::vector<Edge> edges;
    for (std::size_t t = 0; t < ring.n_triangles(); ++t) {
        const auto& tri = ring.triangles[t];
        const Vec3 p0 = ring.vertices[tri[0]], p1 = ring.vertices[tri[1]], p2 = ring.vertices[tri[2]];
        const Vec3 c = cross(p1 - p0, p2 - p0);
        const double area = 0.5 * norm(c);
        if (area <= 0) continue;
        const Vec3 n = c / (2 * area);
        if (std::abs(n.z) > 1e-9)
            throw Error(fmt::format("wear step: ring triangle {} is not parallel to the drum axis (normal z "
                                    "{:.3g}): the ring is not an extruded profile",
                                    t, n.z));
        if (!(depth[t] >= 0)) throw Error(fmt::format("wear step: depth {} at triangle {}", depth[t], t));
        // the triangle's two distinct profile points
        PointKey k[3] = {key_of(p0), key_of(p1), key_of(p2)};
        PointKey a = k[0], b = k[1] != k[0] ? k[1] : k[2];
        if (a == b || (k[2] != a && k[2] != b) || (k[1] != a && k[1] != b))
            throw Error(fmt::format("wear step: ring triangle {} does not span one profile edge", t));
        if (b < a) std::swap(a, b);
        auto [it, fresh] = edge_of.emplace(std::pair{a, b}, static_cast<int>(edges.size()));
        if (fresh) edges.push_back({a, b, {n.x, n.y, 0}, 0, 0});
        Edge& e = edges[static_cast<std::size_t>(it->second)];
        e.area += area;
        e.depth_area += depth[t] * area;
        out.triangle_edge[t] = it->second;
    }
    out.edge_depth_m.resize(edges.size());
    std::map<PointKey, std::vector<int>> edges_at;
    for (std::size_t e = 0; e < edges.size(); ++e) {
        out.edge_depth_m[e] = edges[e].depth_area / edges[e].area;
        edges_at[edges[e].a].push_back(static_cast<int>(e));
        edges_at[edges[e].b].push_back(static_cast<int>(e));
    }
    // each point moves by u with u . n_e = -depth_e for both of its edges (into
    // the liner: the normals point into the drum). Edges within 10 deg of each
    // other (the liner's facets, at most 1.5 deg apart) share the mean depth
    // along their mean normal: the exact offset of two nearly parallel edges
    // with different depths slides the point along them by (d_a - d_b) /
    // sin(angle), 40 times the depth at 1.5 deg.
    std::map<PointKey, Vec3> move;
    for (const auto& [pt, es] : edges_at) {
        if (es.size() != 2)
            throw Error(fmt::format("wear step: a profile point at ({:.6g}, {:.6g}) m has {} edges, not 2: "
                                    "the ring is not one closed profile",
                                    static_cast<double>(pt.first) * 1e-9,
                                    static_cast<double>(pt.second) * 1e-9, es.size()));
        const Vec3 na = edges[static_cast<std::size_t>(es[0])].normal,
                   nb = edges[static_cast<std::size_t>(es[1])].normal;
        const double da = out.edge_depth_m[static_cast<std::size_t>(es[0])],
                     db = out.edge_depth_m[static_cast<std::size_t>(es[1])];
        const double det = na.x * nb.y - na.y * nb.x;
        Vec3 u;
        if (std::abs(det) > std::sin(10 * kPi / 180)) {
            u = {(-da * nb.y + db * na.y) / det, (-db * na.x + da * nb.x) / det, 0};
        } else {
            const Vec3 m = normalized(na + nb);
            u = m * (-0.5 * (da + db));
        }
        move[pt] = u;
        out.max_vertex_move_m = std::max(out.max_vertex_move_m, norm(u));
    }
    for (Vec3& v : out.ring.vertices) {
        const Vec3 u = move.at(key_of(v));
        v.x += u.x;
        v.y += u.y;
    }
    // an edge turned over (its normal reversed) means the step was too deep
    for (std::size_t t = 0; t < out.ring.n_triangles(); ++t) {
        const auto& tri = out.ring.triangles[t];
        const Vec3 p0 = out.ring.vertices[tri[0]], p1 = out.ring.vertices[tri[1]],
                   p2 = out.ring.vertices[tri[2]];
        const Vec3 c = cross(p1 - p0, p2 - p0);
        const Vec3 n_old = edges[static_cast<std::size_t>(out.triangle_edge[t])].normal;
        if (norm(c) > 0 && dot(c, n_old) <= 0)
            throw Error(
                fmt::format("wear step: the profile folds over at ring triangle {} (edge depth {:.3g} "
                            "mm): take shorter steps",
                            t, 1e3 * out.edge_depth_m[static_cast<std::size_t>(out.triangle_edge[t])]));
    }
    return out;
}

} // namespace ms::mill
