#pragma once
// A wear step of the liner: the ring's surface moved into the liner by the
// depth its contacts wore off (sensors/wear_meter.hpp gives the work per
// triangle, the [wear] coefficients the volume). The ring is the liner's
// profile extruded along the axis, so the step works on the profile: each
// profile edge (the strip of triangles over it) is worn by the area-weighted
// mean depth of its triangles, i.e. the depth averaged along the drum, as a
// profile measurement of a worn liner reads it; each profile point moves so
// that both edges meeting there are offset by exactly their depths.
#include <vector>

#include "dem/walls.hpp"

namespace ms::mill {

struct WornRing {
    dem::TriangleMesh ring;           // the worn ring, same triangles, groups and vertex order
    std::vector<double> edge_depth_m; // per profile edge (strip), the depth applied
    std::vector<int> triangle_edge;   // per triangle, its profile edge
    double max_vertex_move_m = 0;     // the largest profile-point move
};

/// Moves the ring by triangle_depth_m (m, >= 0, one per triangle). Throws
/// ms::Error when the ring is not an extruded profile (a triangle not
/// parallel to the axis, a profile point not shared by exactly two edges)
/// or when the step would fold an edge over (a depth too large for one step).
WornRing wear_ring(const dem::TriangleMesh& ring, const std::vector<double>& triangle_depth_m);

} // namespace ms::mill
