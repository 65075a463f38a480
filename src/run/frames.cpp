#include "run/frames.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "io/csv_writer.hpp"
#include "io/world_frames.hpp"

namespace fs = std::filesystem;

namespace ms::run {

void VtkFrames::begin(RunContext& ctx) {
    const fs::path dir = fs::path(ctx.dir) / "vtk";
    if (!due_.on()) return;
    fs::create_directories(dir);
    const dem::World& w = ctx.world;
    meshes_ = opt_.meshes && io::has_mesh_walls(w);
    if (opt_.particles) pvd_particles_ = std::make_unique<io::PvdSeries>((dir / "particles.pvd").string());
    if (meshes_) pvd_mesh_ = std::make_unique<io::PvdSeries>((dir / "mesh.pvd").string());
    if (ctx.resumed) {
        // frames after the checkpoint are written again: drop them from the index
        const double t_max = w.time() + 0.5 * w.dt();
        if (pvd_particles_) pvd_particles_->load_existing(t_max);
        if (pvd_mesh_) pvd_mesh_->load_existing(t_max);
    } else {
        write_frame(ctx, 0);
    }
}

void VtkFrames::write_frame(RunContext& ctx, std::uint64_t index) {
    dem::World& w = ctx.world;
    const fs::path dir = fs::path(ctx.dir) / "vtk";
    const std::string name = fmt::format("{:06d}", index);
    if (pvd_particles_) {
        io::write_particles_vtp((dir / ("particles_" + name + ".vtp")).string(), w.particles,
                                io::material_names(w));
        pvd_particles_->add(w.time(), "particles_" + name + ".vtp");
    }
    if (pvd_mesh_) {
        io::write_mesh_vtp((dir / ("mesh_" + name + ".vtp")).string(), io::capture_mesh_frame(w));
        pvd_mesh_->add(w.time(), "mesh_" + name + ".vtp");
        w.reset_triangle_force_sums(); // force_time_avg: the mean over the interval before each frame
    }
}

void ParticleCsvFrames::begin(RunContext& ctx) {
    if (!due_.on()) return;
    fs::create_directories(fs::path(ctx.dir) / "particles");
    if (!ctx.resumed) write_frame(ctx, 0);
}

void ParticleCsvFrames::write_frame(RunContext& ctx, std::uint64_t index) {
    const dem::World& w = ctx.world;
    io::write_particles_csv(
        (fs::path(ctx.dir) / "particles" / fmt::format("particles_{:06d}.csv", index)).string(), w.particles,
        w.materials, w.time());
}

} // namespace ms::run
