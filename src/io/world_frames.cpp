#include "io/world_frames.hpp"

namespace ms::io {

bool has_mesh_walls(const dem::World& w) {
    for (const auto& wall : w.walls)
        if (wall.mesh.n_triangles() > 0) return true;
    return false;
}

std::vector<std::string> material_names(const dem::World& w) {
    std::vector<std::string> names;
    for (std::size_t m = 0; m < w.materials.size(); ++m)
        names.push_back(w.materials[static_cast<dem::MaterialId>(m)].name);
    return names;
}

std::vector<std::string> group_names(const dem::World& w) {
    std::vector<std::string> names;
    for (const auto& g : w.groups)
        names.push_back(g.name);
    return names;
}

std::vector<std::string> wall_names(const dem::World& w) {
    std::vector<std::string> names;
    for (const auto& wall : w.walls)
        names.push_back(wall.name);
    return names;
}

MeshFrame capture_mesh_frame(const dem::World& w) {
    MeshFrame f;
    std::vector<std::size_t> first_triangle(w.walls.size(), 0);
    for (std::size_t wi = 0; wi < w.walls.size(); ++wi) {
        const dem::Wall& wall = w.walls[wi];
        const dem::WallPose pose = wall.pose_at(w.time());
        const auto base = static_cast<std::uint32_t>(f.points.size());
        first_triangle[wi] = f.triangles.size();
        for (const Vec3& v : wall.mesh.vertices)
            f.points.push_back(pose.to_world(v));
        for (std::size_t t = 0; t < wall.mesh.n_triangles(); ++t) {
            const auto& tri = wall.mesh.triangles[t];
            f.triangles.push_back({tri[0] + base, tri[1] + base, tri[2] + base});
            f.group.push_back(wall.mesh.triangle_group[t]);
            f.wall.push_back(static_cast<std::int32_t>(wi));
        }
    }
    f.group_names = group_names(w);
    f.wall_names = wall_names(w);
    f.force.assign(f.triangles.size(), Vec3{});
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
        const dem::WallSlot* slots = w.wall_slots(i);
        for (int s = 0; s < dem::kWallSlots; ++s) {
            const dem::WallSlot& sl = slots[s];
            if (!sl.active || sl.is_plane || sl.wall >= w.walls.size()) continue;
            if (sl.primitive >= w.walls[sl.wall].mesh.n_triangles()) continue;
            f.force[first_triangle[sl.wall] + sl.primitive] -= sl.force; // slot force acts on the particle
        }
    }
    const auto& sums = w.triangle_force_sums();
    if (w.triangle_force_steps() > 0 && sums.size() == w.walls.size()) {
        f.force_time_avg.assign(f.triangles.size(), Vec3{});
        const double inv = 1.0 / static_cast<double>(w.triangle_force_steps());
        for (std::size_t wi = 0; wi < w.walls.size(); ++wi)
            for (std::size_t t = 0; t < sums[wi].size() && t < w.walls[wi].mesh.n_triangles(); ++t)
                f.force_time_avg[first_triangle[wi] + t] = sums[wi][t] * inv;
    }
    return f;
}

} // namespace ms::io
