#include "dem/triangle_contact.hpp"

#include <algorithm>

namespace ms::dem {

namespace {

// Closest point of segment [a, b] to p (cold path for degenerate triangles).
ClosestPoint closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double len2 = norm2(ab);
    double t = len2 > 0 ? dot(p - a, ab) / len2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    const Vec3 q = a + ab * t;
    const Feature f = (t <= 0 || t >= 1) ? Feature::Vertex : Feature::Edge;
    return {q, f, norm2(p - q)};
}

// A triangle with zero area has no face region; its closest point is on one of
// its three sides. Only reached for degenerate input (the STL reader drops such
// triangles, but meshes built in code may contain them).
ClosestPoint closest_on_degenerate(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    ClosestPoint best = closest_on_segment(p, a, b);
    for (const ClosestPoint& cp : {closest_on_segment(p, b, c), closest_on_segment(p, c, a)})
        if (cp.dist2 < best.dist2) best = cp;
    return best;
}

} // namespace

ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    // Ericson 5.1.5: walk the Voronoi regions of the vertices, then the edges,
    // using only dot products; the face region is what is left.
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return {a, Feature::Vertex, norm2(ap)};

    const Vec3 bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return {b, Feature::Vertex, norm2(bp)};

    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double den = d1 - d3; // = |ab|^2, zero only for a degenerate edge
        if (!(den > 0)) return closest_on_degenerate(p, a, b, c);
        const Vec3 q = a + ab * (d1 / den);
        return {q, Feature::Edge, norm2(p - q)};
    }

    const Vec3 cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return {c, Feature::Vertex, norm2(cp)};

    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double den = d2 - d6; // = |ac|^2
        if (!(den > 0)) return closest_on_degenerate(p, a, b, c);
        const Vec3 q = a + ac * (d2 / den);
        return {q, Feature::Edge, norm2(p - q)};
    }

    const double va = d3 * d6 - d5 * d4;
    const double e43 = d4 - d3, e56 = d5 - d6;
    if (va <= 0 && e43 >= 0 && e56 >= 0) {
        const double den = e43 + e56; // = |bc|^2
        if (!(den > 0)) return closest_on_degenerate(p, a, b, c);
        const Vec3 q = b + (c - b) * (e43 / den);
        return {q, Feature::Edge, norm2(p - q)};
    }

    const double sum = va + vb + vc; // = |ab x ac|^2, independent of p
    if (!(sum > 0)) return closest_on_degenerate(p, a, b, c);
    const double inv = 1.0 / sum;
    const Vec3 q = a + ab * (vb * inv) + ac * (vc * inv);
    return {q, Feature::Face, norm2(p - q)};
}

namespace {

// One triangle within reach of the sphere, before merging. Plain doubles, not
// Vec3, so the stack buffer below is not zero-filled on every call.
struct RawContact {
    double q[3]; // closest point
    double n[3]; // unit normal
    double dist2;
    std::uint32_t tri;
    Feature feature;

    Vec3 point() const { return {q[0], q[1], q[2]}; }
    Vec3 normal() const { return {n[0], n[1], n[2]}; }
};

inline void store(double (&dst)[3], const Vec3& v) {
    dst[0] = v.x;
    dst[1] = v.y;
    dst[2] = v.z;
}

// Strict total order "a is a better representative than b": nearer first,
// then face < edge < vertex, then lower triangle index. Being total on
// distinct triangles, it makes the result independent of candidate order.
inline bool better(const RawContact& a, const RawContact& b) {
    if (a.dist2 != b.dist2) return a.dist2 < b.dist2;
    if (a.feature != b.feature) return a.feature < b.feature;
    return a.tri < b.tri;
}

constexpr int kMaxRaw = 64;

} // namespace

int sphere_mesh_contacts(const TriangleMesh& mesh, const std::uint32_t* candidates, int n_candidates,
                         const Vec3& p, double r, WallContact* out, int max_out, double merge_cos) {
    if (max_out <= 0 || n_candidates <= 0 || !(r > 0)) return 0;
    const double r2 = r * r;
    // Below this distance the centre is "on" the surface and (p - q) has no
    // usable direction; the face normal (vertex winding) is used instead.
    const double on_surface2 = (1e-12 * r) * (1e-12 * r);

    RawContact raw[kMaxRaw];
    int n_raw = 0;
    int worst = -1; // index of the worst kept raw contact once the buffer is full

    const Vec3* vtx = mesh.vertices.data();
    for (int k = 0; k < n_candidates; ++k) {
        const std::uint32_t t = candidates[k];
        const auto& tri = mesh.triangles[t];
        const Vec3 &a = vtx[tri[0]], &b = vtx[tri[1]], &c = vtx[tri[2]];
        // The plane is never farther than the triangle: a sphere that does not
        // reach the plane cannot touch it. This one test rejects most
        // candidates (particles within the skin but not touching) at a third
        // of the cost of the full closest-point walk. It also drops zero-area
        // triangles (n = 0), which have no face of their own.
        const Vec3 n = cross(b - a, c - a);
        const double s = dot(n, p - a);
        if (s * s >= r2 * norm2(n)) continue;
        const ClosestPoint cp = closest_point_on_triangle(p, a, b, c);
        if (!(cp.dist2 < r2)) continue; // touching (overlap 0) or apart: no force
        RawContact rc;
        store(rc.q, cp.point);
        rc.dist2 = cp.dist2;
        rc.tri = t;
        rc.feature = cp.feature;
        if (n_raw == kMaxRaw) {
            // More candidates in reach than the buffer holds (a very fine mesh
            // under a large sphere): keep the kMaxRaw best, an order-independent set.
            if (worst < 0) {
                worst = 0;
                for (int i = 1; i < n_raw; ++i)
                    if (better(raw[worst], raw[i])) worst = i;
            }
            if (!better(rc, raw[worst])) continue;
            raw[worst] = rc;
            worst = -1;
            continue;
        }
        raw[n_raw++] = rc;
    }
    if (n_raw == 0) return 0;

    // Normals (one sqrt per triangle actually in contact).
    for (int i = 0; i < n_raw; ++i) {
        RawContact& rc = raw[i];
        if (rc.dist2 > on_surface2) {
            store(rc.n, (p - rc.point()) / std::sqrt(rc.dist2));
        } else {
            const auto& tri = mesh.triangles[rc.tri];
            const Vec3 n = cross(vtx[tri[1]] - vtx[tri[0]], vtx[tri[2]] - vtx[tri[0]]);
            store(rc.n, norm2(n) > 0 ? normalized(n) : Vec3{0, 0, 1});
        }
    }

    // Candidates in "better" order; each is kept unless (rule 2) a kept one has
    // a normal within merge_cos of it, or (rule 1) it is not a local minimum of
    // the distance. Rule 2 is tested first only because it is cheaper: the kept
    // set is the same either way.
    int order[kMaxRaw];
    for (int i = 0; i < n_raw; ++i)
        order[i] = i;
    std::sort(order, order + n_raw, [&](int x, int y) { return better(raw[x], raw[y]); });

    // Rule 1 tolerance: absorbs rounding of shared vertices written separately
    // per triangle (STL float coordinates); 1e-5 r is 50 nm for a 5 mm ball.
    const double on_tri2 = (1e-5 * r) * (1e-5 * r);
    int n_out = 0;
    for (int oi = 0; oi < n_raw && n_out < max_out; ++oi) {
        const RawContact& rc = raw[order[oi]];

        // Rule 2 (one smooth surface): facets of a finely triangulated curve,
        // and the identical edge/vertex contacts of all triangles sharing the
        // feature, collapse to the deepest one.
        bool merged = false;
        for (int k = 0; k < n_out && !merged; ++k)
            merged = out[k].normal.x * rc.n[0] + out[k].normal.y * rc.n[1] + out[k].normal.z * rc.n[2] >=
                     merge_cos;
        if (merged) continue;

        // Rule 1 (not a local minimum): an edge or vertex contact whose point
        // also lies on a contacting triangle that comes strictly nearer is the
        // sphere seeing a shared edge/vertex of a surface it already touches
        // through that neighbour's interior: the distance over the surface
        // still decreases from there, so it is no contact. Nearer triangles
        // come earlier in the order.
        bool not_minimum = false;
        if (rc.feature != Feature::Face) {
            const Vec3 q = rc.point();
            for (int oj = 0; oj < oi && !not_minimum; ++oj) {
                const RawContact& near = raw[order[oj]];
                if (!(near.dist2 < rc.dist2)) continue;
                const auto& tri = mesh.triangles[near.tri];
                not_minimum =
                    closest_point_on_triangle(q, vtx[tri[0]], vtx[tri[1]], vtx[tri[2]]).dist2 <= on_tri2;
            }
        }
        if (not_minimum) continue;

        WallContact& wc = out[n_out++];
        wc.point = rc.point();
        wc.normal = rc.normal();
        wc.overlap = r - std::sqrt(rc.dist2);
        wc.primitive = rc.tri;
        wc.group = mesh.triangle_group[rc.tri];
        wc.feature = rc.feature;
    }
    return n_out;
}

} // namespace ms::dem
