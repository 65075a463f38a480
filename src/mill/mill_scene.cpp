#include "mill/mill_scene.hpp"

#include <algorithm>

#include "common/error.hpp"
#include "mill/charge_filling.hpp"
#include "mill/filling.hpp"
#include "mill/mill_measure.hpp"

namespace ms::mill {

dem::EngineSettings mill_engine_settings(dem::EngineSettings e, const MillGeometrySpec& g) {
    if (g.periodic) {
        e.periodic_z_length_m = g.length_m;
        e.periodic_z_origin_m = 0;
    }
    e.torque_axis_point = {0, 0, 0};
    e.torque_axis_dir = {0, 0, 1};
    e.accumulate_triangle_forces = true;
    return e;
}

namespace {

/// The classes of a polydisperse charge, filled largest first, each particle
/// with its class's material and that material's density.
void add_charge(const MillCaseSpec& m, const MillScene& sc, dem::World& w) {
    std::vector<dem::MaterialId> material;
    double max_clearance = 0;
    const FillOptions opt;
    for (const ChargeClass& c : sc.op.charge) {
        material.push_back(w.materials.id(c.material));
        max_clearance = std::max(max_clearance, c.diameter_m * (0.5 + opt.wall_gap_frac));
    }
    const LinerClearance liner = m.geometry.user_stl.empty()
                                     ? profile_clearance(m.geometry)
                                     : mesh_clearance(m.geometry, sc.mesh.ring, max_clearance);
    for (const PlacedParticle& p :
         fill_charge(m.geometry, sc.op.charge, liner, static_cast<unsigned>(m.schedule.seed), opt)) {
        const auto k = static_cast<std::size_t>(p.charge_class);
        const ChargeClass& c = sc.op.charge[k];
        w.particles.add(p.pos, {}, {}, c.diameter_m / 2, w.materials[material[k]].density_kg_m3, material[k]);
    }
}

} // namespace

MillScene describe_mill_scene(const MillCaseSpec& m) {
    MillScene sc;
    sc.mesh = m.geometry.user_stl.empty()
                  ? build_mill_mesh(m.geometry, 0)
                  : load_mill_mesh_from_stl(m.geometry.user_stl, 0, m.geometry.length_m);
    // a charge is a bulk fraction of the drum's own internal volume; Table 1 is in kg
    const double internal_volume = m.operating.charge.empty() ? 0 : ring_enclosed_volume_m3(sc.mesh.ring);
    sc.op = resolve_operating(m.geometry, m.operating, internal_volume);
    if (m.operating.charge.empty()) sc.op.charge[0].material = m.ball_material;
    sc.motion.axis_point = {0, 0, 0};
    sc.motion.axis_dir = {0, 0, 1};
    sc.motion.omega_rad_s = sc.op.omega_rad_s;
    sc.motion.ramp_start_s = m.schedule.settle_s;
    sc.motion.ramp_end_s = m.schedule.settle_s + m.schedule.ramp_s;
    sc.ramp_end_s = sc.motion.ramp_end_s;
    sc.revolution_s = 2 * kPi / sc.op.omega_rad_s;
    return sc;
}

MillScene build_mill_scene(const MillCaseSpec& m, dem::World& w) {
    MillScene sc = describe_mill_scene(m);
    const dem::MaterialId ring = w.materials.id(m.ring_material);
    const dem::MaterialId cover = w.materials.id(m.cover_material);

    // walls first, then groups in mesh order so world ids = mesh ids
    const auto base_wall = static_cast<std::uint16_t>(w.walls.size());
    if (!w.groups.empty()) throw Error("a mill case cannot be combined with other walls");
    auto walls = make_mill_walls(sc.mesh, ring, cover, sc.motion);
    // The covers are flat discs: simulate them as planes of the same group (one
    // exact contact instead of a triangle search). The disc meshes become the
    // planes' force maps, for output: the VTK drum shows where each cover is
    // loaded. The drum's ring keeps every particle within the disc radius.
    // A periodic slice (mill.periodic) has no covers: the cover walls and
    // groups stay, without a surface, so every meter and output reads zero
    // for them, and the engine repeats the slice along z
    // (mill_engine_settings).
    walls[1].plane_map = std::move(walls[1].mesh);
    walls[1].mesh = dem::TriangleMesh{};
    walls[2].plane_map = std::move(walls[2].mesh);
    walls[2].mesh = dem::TriangleMesh{};
    if (m.geometry.periodic) {
        walls[1].plane_map = dem::TriangleMesh{};
        walls[2].plane_map = dem::TriangleMesh{};
    } else {
        walls[1].planes = {dem::Plane{{0, 0, 0}, {0, 0, 1}, sc.mesh.cover1_group()}};
        walls[2].planes = {dem::Plane{{0, 0, m.geometry.length_m}, {0, 0, -1}, sc.mesh.cover2_group()}};
    }
    for (auto& wall : walls)
        w.add_wall(std::move(wall));
    for (std::size_t g = 0; g < sc.mesh.group_names.size(); ++g)
        w.add_group(sc.mesh.group_names[g], static_cast<std::uint16_t>(base_wall + sc.mesh.group_wall[g]));

    if (!m.operating.charge.empty()) {
        add_charge(m, sc, w);
        return sc;
    }
    const dem::MaterialId ball = w.materials.id(m.ball_material);
    const double density = w.materials[ball].density_kg_m3;
    // a user's liner is filled clear of its own triangles, not of the parametric profile
    const auto seed = static_cast<unsigned>(m.schedule.seed);
    const auto pos =
        m.geometry.user_stl.empty()
            ? fill_positions(m.geometry, sc.op.ball_count, sc.op.ball_radius_m, seed)
            : fill_positions_clear_of(m.geometry, sc.mesh.ring, sc.op.ball_count, sc.op.ball_radius_m, seed);
    for (const Vec3& x : pos)
        w.particles.add(x, {}, {}, sc.op.ball_radius_m, density, ball);
    return sc;
}

} // namespace ms::mill
