#pragma once
// Snapshots of a World for the writers (kept apart from the writers so those
// can be tested without an engine).
#include "dem/world.hpp"
#include "io/vtk_writer.hpp"

namespace ms::io {

/// Every wall's output surface (its mesh, then its plane map: the covers'
/// discs) in the world frame at the current time, with the force the
/// particles exert on each triangle this step (from the wall contact slots)
/// and, when the engine accumulates them, the mean since the last reset.
MeshFrame capture_mesh_frame(const dem::World& w);

/// One wall's output surface at the current time with the mean force per
/// triangle since the last reset of the engine's sums (`force` left zero).
MeshFrame wall_average_frame(const dem::World& w, std::size_t wall);

/// Names by id, as the VTK files' FieldData carries them.
std::vector<std::string> material_names(const dem::World& w);
std::vector<std::string> group_names(const dem::World& w);
std::vector<std::string> wall_names(const dem::World& w);

/// True when the world has at least one wall with output triangles (a mesh or a plane map).
bool has_mesh_walls(const dem::World& w);

} // namespace ms::io
