// STL export of the built drum and import of a user's liner geometry. Kept
// apart from mill_mesh.cpp so code that only builds meshes does not pull in
// the STL reader/writer.
#include <filesystem>
#include <regex>

#include <fmt/format.h>

#include "common/error.hpp"
#include "dem/stl.hpp"
#include "mill/mill_mesh.hpp"

namespace ms::mill {

void export_stl(const MillMesh& mesh, const std::string& dir, bool per_group) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw Error(fmt::format("{}: cannot create directory: {}", dir, ec.message()));
    const std::filesystem::path base(dir);
    dem::write_stl_binary((base / "ring.stl").string(), mesh.ring, "ring");
    dem::write_stl_binary((base / "cover1.stl").string(), mesh.cover1, "cover1");
    dem::write_stl_binary((base / "cover2.stl").string(), mesh.cover2, "cover2");
    if (!per_group) return;
    const auto only = [](dem::GroupId g, const void* ctx) {
        return g == *static_cast<const dem::GroupId*>(ctx);
    };
    for (std::size_t k = 0; k < mesh.group_names.size(); ++k) {
        const auto g = static_cast<dem::GroupId>(mesh.first_group + k);
        const dem::TriangleMesh& m =
            mesh.group_wall[k] == 0 ? mesh.ring : (mesh.group_wall[k] == 1 ? mesh.cover1 : mesh.cover2);
        dem::write_stl_binary((base / (mesh.group_names[k] + ".stl")).string(), m, mesh.group_names[k], only,
                              &g);
    }
}

MillMesh load_mill_mesh_from_stl(const std::vector<std::string>& files, dem::GroupId first_group,
                                 double length_m, double scale) {
    if (files.empty()) throw Error("user mill geometry: no STL files given");
    MillMesh mm;
    mm.first_group = first_group;
    mm.length_m = length_m;
    const std::regex lifter_bf(R"(lifter(\d+)_BF)");
    for (const std::string& f : files) {
        const std::string stem = std::filesystem::path(f).stem().string();
        if (mm.has_group(stem)) throw Error(fmt::format("{}: group '{}' given twice", f, stem));
        const auto g = static_cast<dem::GroupId>(first_group + mm.group_names.size());
        const int wall = stem == "cover1" ? 1 : (stem == "cover2" ? 2 : 0);
        mm.group_names.push_back(stem);
        mm.group_wall.push_back(wall);
        const dem::TriangleMesh m = dem::read_stl(f, g, scale);
        (wall == 0 ? mm.ring : (wall == 1 ? mm.cover1 : mm.cover2)).append(m);
        std::smatch sm;
        if (std::regex_match(stem, sm, lifter_bf))
            mm.n_lifters = std::max(mm.n_lifters, std::stoi(sm[1]) + 1);
    }
    if (mm.ring.n_triangles() == 0) throw Error("user mill geometry: no ring (liner) STL among the files");
    return mm;
}

} // namespace ms::mill
