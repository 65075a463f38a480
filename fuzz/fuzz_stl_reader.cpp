// libFuzzer target: dem::read_stl on arbitrary bytes (written to a scratch
// file, since the reader takes a path), then the mesh topology check on what
// it accepted. Every accepted vertex must be finite.
#include <cmath>

#include "dem/mesh_check.hpp"
#include "dem/stl.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = ms::fuzz::scratch_path(".stl");
    ms::fuzz::write_bytes(path, data, size);
    ms::fuzz::expect_only_ms_errors([&] {
        ms::dem::StlReadInfo info;
        const ms::dem::TriangleMesh m = ms::dem::read_stl(path, 3, 1e-3, &info);
        for (const ms::Vec3& v : m.vertices)
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) std::abort();
        if (m.n_triangles() + info.degenerate_dropped != info.triangles_in_file) std::abort();
        (void)ms::dem::mesh_boundary_edges(m, 1e-9);
    });
    return 0;
}
