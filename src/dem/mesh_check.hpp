#pragma once
// Topology check of a wall mesh. An STL file is a triangle soup: neighbouring
// triangles share vertices only by position. Welding positions within a
// tolerance and counting how many triangles use each edge shows
//  - boundary edges (used once): a hole or an open rim, where a particle can
//    pass between triangles and leave the drum;
//  - non-manifold edges (used 3+ times): fins or doubled faces;
//  - edges whose two triangles run them the same way: one of the two is wound
//    the other way, so its normal points out of the particle side.
// A mill liner is open at both ends on purpose (the covers close it), so a
// caller ignores the rim with boundary_edges_off_planes().
//
// Known limit: a T-junction (a vertex lying on the edge of a neighbour
// without being one of its vertices) is reported as boundary edges although
// it leaves no gap. Exporters rarely write them for closed CAD solids.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common/vec3.hpp"
#include "dem/walls.hpp"

namespace ms::dem {

struct MeshEdge {
    Vec3 a, b;                  // end points (welded positions)
    std::uint32_t uses = 0;     // triangles using it
    std::uint32_t triangle = 0; // index of the first triangle using it
};

struct MeshEdgeReport {
    std::size_t welded_vertices = 0;
    std::size_t edges = 0;
    std::size_t collapsed_triangles = 0; // two or more vertices welded together: ignored
    std::vector<MeshEdge> boundary;      // used by exactly one triangle
    std::vector<MeshEdge> non_manifold;  // used by three or more triangles
    std::vector<MeshEdge> misoriented;   // used twice in the same direction
    bool closed() const { return boundary.empty() && non_manifold.empty(); }
};

/// Weld vertices closer than weld_tol_m (> 0; for a file in metres read from
/// binary STL, whose floats carry 7 digits, 1e-6 of the mesh size is a good
/// choice) and classify every edge. Edges in each list are in the order of
/// their first triangle.
MeshEdgeReport mesh_boundary_edges(const TriangleMesh& mesh, double weld_tol_m);

/// The edges that do not lie in any of the planes (both end points within
/// tol_m of the same plane): for a liner, the planes of the two covers.
std::vector<MeshEdge> boundary_edges_off_planes(const std::vector<MeshEdge>& edges,
                                                const std::vector<Plane>& planes, double tol_m);

/// One line for an error message: how many edges, and where the first is.
std::string describe_edges(const std::vector<MeshEdge>& edges, const char* what);

} // namespace ms::dem
