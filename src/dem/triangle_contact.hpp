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
    Vec3 point;              // contact point on the surface
    Vec3 normal;             // unit, from the surface towards the sphere centre
    double overlap;          // m, radius - distance
    std::uint32_t primitive; // triangle index
    GroupId group;
    Feature feature;
};

/// All contacts of the sphere (centre p, radius r, body frame) with the
/// candidate triangles (a triangle soup: no adjacency is needed), with
/// duplicates removed so that there is one contact where the smooth surface
/// has one. A triangle counts when its closest point q is strictly nearer than
/// r (zero overlap gives no contact). Normal = (p - q)/|p - q|; when the centre
/// lies on the triangle (|p - q| < 1e-12 r) the face normal given by the vertex
/// winding (right-hand rule, the STL convention: it must point to the particle
/// side) is used instead. Two rules, in this order (see docs/walls.md):
///  1. an edge or vertex contact is dropped when its point q also lies (within
///     1e-5 r) on another contacting triangle that is strictly nearer to p: q is
///     then a shared edge/vertex of a surface the sphere touches through that
///     neighbour, not a local minimum of the distance (triangulated plane);
///  2. of the rest, taken in the order "nearer, then face < edge < vertex, then
///     lower index" (a total order, so the result does not depend on candidate
///     order), a contact is dropped if a kept one has a normal within
///     `merge_cos` (cosine of the angle) of it: facets of a finely triangulated
///     curve and the identical contacts of all triangles sharing an edge or
///     vertex collapse to the deepest one. Surfaces meeting at more than
///     acos(merge_cos) (default 10 deg, e.g. a lifter face and the liner) give
///     separate contacts.
/// Writes at most max_out contacts, deepest first; returns the count. At most
/// 64 triangles in reach are considered (the 64 nearest); zero-area triangles
/// are ignored. No allocation.
int sphere_mesh_contacts(const TriangleMesh& mesh, const std::uint32_t* candidates, int n_candidates,
                         const Vec3& p, double r, WallContact* out, int max_out, double merge_cos = 0.9848);

} // namespace ms::dem
