#include "io/world_frames.hpp"

#include <algorithm>

namespace ms::io {

bool has_mesh_walls(const dem::World& w) {
    for (const auto& wall : w.walls)
        if (wall.output_triangles() > 0) return true;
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

namespace {

/// Appends wall wi's output surface (its mesh, then its plane map) turned to the pose.
void append_surface(MeshFrame& f, const dem::Wall& wall, const dem::WallPose& pose, std::size_t wi) {
    for (const dem::TriangleMesh* m : {&wall.mesh, &wall.plane_map}) {
        const auto base = static_cast<std::uint32_t>(f.points.size());
        for (const Vec3& v : m->vertices)
            f.points.push_back(pose.to_world(v));
        for (std::size_t t = 0; t < m->n_triangles(); ++t) {
            const auto& tri = m->triangles[t];
            f.triangles.push_back({tri[0] + base, tri[1] + base, tri[2] + base});
            f.group.push_back(m->triangle_group[t]);
            f.wall.push_back(static_cast<std::int32_t>(wi));
        }
    }
}

} // namespace

MeshFrame capture_mesh_frame(const dem::World& w) {
    MeshFrame f;
    std::vector<std::size_t> first_triangle(w.walls.size(), 0);
    for (std::size_t wi = 0; wi < w.walls.size(); ++wi) {
        first_triangle[wi] = f.triangles.size();
        append_surface(f, w.walls[wi], w.walls[wi].pose_at(w.time()), wi);
    }
    f.group_names = group_names(w);
    f.wall_names = wall_names(w);
    f.force.assign(f.triangles.size(), Vec3{});
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
        const dem::WallSlot* slots = w.wall_slots(i);
        for (int s = 0; s < dem::kWallSlots; ++s) {
            const dem::WallSlot& sl = slots[s];
            if (!sl.active || sl.wall >= w.walls.size()) continue;
            const dem::Wall& wall = w.walls[sl.wall];
            std::int64_t t = sl.primitive; // a triangle of the mesh, or (a plane) the map's under the contact
            if (sl.is_plane) {
                const std::int64_t m = w.plane_map_triangle(sl.wall, w.particles.pos[i]);
                t = m < 0 ? -1 : m + static_cast<std::int64_t>(wall.mesh.n_triangles());
            }
            if (t < 0 || static_cast<std::size_t>(t) >= wall.output_triangles()) continue;
            f.force[first_triangle[sl.wall] + static_cast<std::size_t>(t)] -=
                sl.force; // slot force: on the particle
        }
    }
    const auto& sums = w.triangle_force_sums();
    if (w.triangle_force_steps() > 0 && sums.size() == w.walls.size()) {
        f.force_time_avg.assign(f.triangles.size(), Vec3{});
        const double inv = 1.0 / static_cast<double>(w.triangle_force_steps());
        for (std::size_t wi = 0; wi < w.walls.size(); ++wi)
            for (std::size_t t = 0; t < sums[wi].size() && t < w.walls[wi].output_triangles(); ++t)
                f.force_time_avg[first_triangle[wi] + t] = sums[wi][t] * inv;
    }
    const auto& wear = w.triangle_wear_sums();
    if (wear.size() == w.walls.size()) {
        f.wear_shear_j.assign(f.triangles.size(), 0.0);
        f.wear_impact_j.assign(f.triangles.size(), 0.0);
        for (std::size_t wi = 0; wi < w.walls.size(); ++wi)
            for (std::size_t t = 0; t < wear[wi].size() && t < w.walls[wi].output_triangles(); ++t) {
                f.wear_shear_j[first_triangle[wi] + t] = wear[wi][t].shear_j;
                f.wear_impact_j[first_triangle[wi] + t] = wear[wi][t].impact_j;
            }
    }
    return f;
}

MeshFrame wall_average_frame(const dem::World& w, std::size_t wi) {
    MeshFrame f;
    const dem::Wall& wall = w.walls[wi];
    append_surface(f, wall, wall.pose_at(w.time()), wi);
    f.group_names = group_names(w);
    f.wall_names = wall_names(w);
    f.force.assign(f.triangles.size(), Vec3{});
    f.force_time_avg.assign(f.triangles.size(), Vec3{});
    const auto& sums = w.triangle_force_sums();
    const double inv = 1.0 / static_cast<double>(std::max<std::uint64_t>(w.triangle_force_steps(), 1));
    if (wi < sums.size())
        for (std::size_t t = 0; t < sums[wi].size() && t < f.triangles.size(); ++t)
            f.force_time_avg[t] = sums[wi][t] * inv;
    // the window's contact work per triangle, and per unit area and time (the wear intensity)
    const auto& wear = w.triangle_wear_sums();
    if (wi < wear.size() && wear[wi].size() == f.triangles.size()) {
        const double window_s = static_cast<double>(w.triangle_force_steps()) * w.dt();
        const std::vector<double> area = wall.output_triangle_areas();
        for (std::size_t t = 0; t < f.triangles.size(); ++t) {
            f.wear_shear_j.push_back(wear[wi][t].shear_j);
            f.wear_impact_j.push_back(wear[wi][t].impact_j);
            const double per = window_s > 0 && area[t] > 0 ? 1.0 / (window_s * area[t]) : 0.0;
            f.wear_shear_w_m2.push_back(wear[wi][t].shear_j * per);
            f.wear_impact_w_m2.push_back(wear[wi][t].impact_j * per);
        }
    }
    return f;
}

} // namespace ms::io
