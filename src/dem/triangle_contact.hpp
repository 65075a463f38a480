#pragma once
// Sphere-triangle contact: closest feature (face, edge, vertex) and the
// duplicate removal that gives one contact where the smooth surface has one.
#include <cstdint>

#include "common/vec3.hpp"
#include "dem/walls.hpp"

namespace ms::dem {

enum class Feature : std::uint8_t { Face = 0, Edge = 1, Vertex = 2 };

struct ClosestPoint {
    Vec3 point;
    Feature feature;
    double dist2;
};

/// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// A contact of a sphere with a wall primitive, in the wall's body frame.
struct WallContact {
    Vec3 point;         // contact point on the surface
    Vec3 normal;        // unit, from the surface towards the sphere centre
    double overlap;     // m, radius - distance
    std::uint32_t primitive; // triangle index
    GroupId group;
    Feature feature;
};

/// All contacts of the sphere (centre p, radius r, body frame) with the
/// candidate triangles, with duplicates merged: contacts whose normals are
/// within `merge_cos` (cosine of the angle) of each other describe one
/// smooth-surface contact (shared edge/vertex of a triangulated plane, or the
/// facets of a finely triangulated cylinder) and only the deepest is kept,
/// faces preferred over edges over vertices at equal depth, lowest index on
/// ties, so the result does not depend on candidate order. Returns the count
/// written to out (at most max_out, deepest first).
int sphere_mesh_contacts(const TriangleMesh& mesh, const std::uint32_t* candidates, int n_candidates,
                         const Vec3& p, double r, WallContact* out, int max_out, double merge_cos = 0.9848);

} // namespace ms::dem
