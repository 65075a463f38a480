#pragma once
// STL input/output (binary and ASCII). Readers validate: missing/empty/
// truncated files, NaN or Inf vertices and degenerate triangles give an
// ms::Error naming the file (and line for ASCII, triangle index for binary).
#include <string>

#include "dem/walls.hpp"

namespace ms::dem {

/// Read binary or ASCII STL (detected from content, not extension). Every
/// triangle gets `group`. Units are scaled by `scale` (e.g. 1e-3 for mm).
TriangleMesh read_stl(const std::string& path, GroupId group, double scale = 1.0);
/// Write binary STL of the triangles whose group satisfies keep(g) (all if null).
void write_stl_binary(const std::string& path, const TriangleMesh& mesh, const std::string& solid_name,
                      bool (*keep)(GroupId, const void*) = nullptr, const void* ctx = nullptr);

} // namespace ms::dem
