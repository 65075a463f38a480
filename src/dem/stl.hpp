#pragma once
// STL input/output (binary and ASCII). Readers validate: missing/empty/
// truncated files, NaN or Inf vertices and degenerate triangles give an
// ms::Error naming the file (and line for ASCII, triangle index for binary).
// Degenerate (zero-area) triangles are not an error: they are dropped and
// counted (StlReadInfo), since CAD exporters often emit a few slivers.
//
// Format detection: a file whose size is exactly 84 + 50 n, n being the
// little-endian count at byte 80, is binary (even if its header starts with
// "solid", as some exporters write); otherwise a file starting with "solid"
// is ASCII; anything else is a (truncated or corrupt) binary file.
#include <cstddef>
#include <string>

#include "dem/walls.hpp"

namespace ms::dem {

/// Read binary or ASCII STL (detected from content, not extension). Every
/// triangle gets `group`. Units are scaled by `scale` (e.g. 1e-3 for mm).
TriangleMesh read_stl(const std::string& path, GroupId group, double scale = 1.0);

/// What read_stl found, for the caller's report.
struct StlReadInfo {
    bool binary = false;
    std::size_t triangles_in_file = 0;
    std::size_t degenerate_dropped = 0; // zero-area triangles (2 area <= 1e-10 longest edge^2)
    std::string first_degenerate;       // where the first dropped one was: "line 12" or "triangle 5"
    std::string solid_name;             // ASCII: name after "solid"; binary: the 80-byte header, trimmed
};
/// As above, also reporting into *info (may be null).
TriangleMesh read_stl(const std::string& path, GroupId group, double scale, StlReadInfo* info);
/// Write binary STL of the triangles whose group satisfies keep(g) (all if null).
void write_stl_binary(const std::string& path, const TriangleMesh& mesh, const std::string& solid_name,
                      bool (*keep)(GroupId, const void*) = nullptr, const void* ctx = nullptr);
/// ASCII STL with the same filter; coordinates in shortest round-trip form, so
/// a read-back gives the same doubles (binary STL stores floats).
void write_stl_ascii(const std::string& path, const TriangleMesh& mesh, const std::string& solid_name,
                     bool (*keep)(GroupId, const void*) = nullptr, const void* ctx = nullptr);

} // namespace ms::dem
